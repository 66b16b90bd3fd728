"""The gymnasium environment (optional dependency)."""
import pytest

gymnasium = pytest.importorskip("gymnasium")

import pqrep.tasks.gym_env  # noqa: E402,F401  registers pqrep/RobotNav-v0
from gymnasium.utils.env_checker import check_env  # noqa: E402


def test_passes_the_gymnasium_checker():
    env = gymnasium.make("pqrep/RobotNav-v0", d_bin=25, theta_bin=5)
    check_env(env.unwrapped)
    assert env.observation_space.n == 400 and env.action_space.n == 4


def test_follows_the_transition_table(paper_task, paper_truth):
    env = gymnasium.make("pqrep/RobotNav-v0")
    s, _ = env.reset(seed=3)
    assert not paper_task.terminal[s]
    total, done = 0.0, False
    while not done:  # the optimal policy reaches the goal
        a = int(paper_truth["policy"][s])
        s2, r, terminated, truncated, info = env.step(a)
        assert r == paper_task.reward[s, a]
        total, done, s = total + r, terminated or truncated, s2
    assert total == 1000.0 and info["outcome"] == "success" and terminated


def test_failure_and_truncation():
    env = gymnasium.make("pqrep/RobotNav-v0", max_steps=3)
    env.reset(seed=0)
    env.unwrapped.state = 10 * 100 + 95  # 45.5 degrees: turning right loses the goal
    _, r, terminated, _, info = env.step(3)
    assert r == -1000.0 and terminated and info["outcome"] == "failure"
    env.reset(seed=0)
    env.unwrapped.state = 50 * 100 + 50
    results = [env.step(a) for a in (2, 3, 2)]  # left, right, left: no outcome
    assert [x[3] for x in results] == [False, False, True] and not results[-1][2]

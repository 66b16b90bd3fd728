"""The robot navigation task as a gymnasium environment, so that any
gymnasium-compatible agent can be trained on it (optional dependency:
pip install -e '.[gym]').

    import gymnasium, pqrep.tasks.gym_env
    env = gymnasium.make("pqrep/RobotNav-v0")          # the paper's 100 x 100 grid
    env = gymnasium.make("pqrep/RobotNav-v0", d_bin=25, theta_bin=5)

Observations are state ids (docs/method.md, "The task": s = i * n_theta + j); actions
0 fwd30, 1 fwd60, 2 left, 3 right.  An episode terminates on success (+1000),
failure (-1000) or a step into a terminal bin, and is truncated after
max_steps.  When it ends in an outcome that is no grid state, the observation
is the state the last action was taken from and `info["outcome"]` says which.
Start states are uniform over the non-terminal states, as in the replication.
"""
import gymnasium
from gymnasium import spaces

from pqrep.tasks.task import FAILURE, SUCCESS, make_task

ENV_ID = "pqrep/RobotNav-v0"
OUTCOMES = {FAILURE: "failure", SUCCESS: "success"}


class RobotNavEnv(gymnasium.Env):
    metadata = {"render_modes": []}

    def __init__(self, d_bin=5, theta_bin=1, max_steps=1000):
        self.task = make_task(d_bin, theta_bin, max_steps)
        self.observation_space = spaces.Discrete(self.task.grid.n_states)
        self.action_space = spaces.Discrete(self.task.next.shape[1])
        self.state, self.steps = 0, 0

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[int, dict]:
        super().reset(seed=seed)
        self.state = int(self.np_random.choice(self.task.nonterminal))
        self.steps = 0
        return self.state, {}

    def step(self, action: int) -> tuple[int, float, bool, bool, dict]:
        s2 = int(self.task.next[self.state, action])
        reward = float(self.task.reward[self.state, action])
        self.steps += 1
        terminated = s2 < 0 or bool(self.task.terminal[s2])
        truncated = not terminated and self.steps >= self.task.max_steps
        info = {"outcome": OUTCOMES.get(s2, "terminal bin" if terminated else None)}
        if s2 >= 0:
            self.state = s2
        return self.state, reward, terminated, truncated, info


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="pqrep.tasks.gym_env:RobotNavEnv")

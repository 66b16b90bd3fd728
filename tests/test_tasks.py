"""The task interface and the standard tasks of the field: their
tables against gymnasium's, their ground truths by hand, every learner's
kernel against its twin on each task, and the greedy policy's return."""
import math

import numpy as np
import pytest

from pqrep.workflow import config
from pqrep.tasks import standard
from pqrep.tasks.ground_truth import solve
from pqrep.learners.common import BACKUPS
from pqrep.measure.metrics import _stochastic_return, greedy_return, return_gap
from pqrep.tasks.task import Grid, Task, make_task
from twins.dyna_q import dyna_q_twin
from twins.pq import pq_twin
from twins.psweep import psweep_twin
from twins.qlambda import qlambda_twin
from twins.rng import SplitMix64
from twins.scripts import run_script, scripted_experience
from twins.world import stochastic_step

gymnasium = pytest.importorskip("gymnasium")


def rolled_out(policy, table):
    """The deterministic return by the plain method: each start's episode
    stepped to its end or the horizon."""
    total = 0.0
    for s in table["starts"]:
        s, scale = int(s), 1.0
        for _ in range(table["horizon"]):
            a = policy[s]
            total += scale * table["reward"][s, a]
            s = int(table["next"][s, a])
            if s < 0:
                break
            scale *= table["gamma"]
    return total / len(table["starts"])


TASKS = {"frozenlake": {}, "frozenlake_slippery": {"slippery": True}, "cliffwalking": {},
         "taxi": {}, "mountaincar": {"position_bin": 0.1, "velocity_bin": 0.01}}  # coarse: 252 states


def build(key, max_steps=200):
    return make_task(name=key.split("_")[0], max_steps=max_steps, **TASKS[key])


@pytest.fixture(scope="module")
def tasks():
    return {key: build(key) for key in TASKS}


@pytest.fixture(scope="module")
def truths(tasks):
    return {key: solve(t, 0.9, require_positive=False) for key, t in tasks.items()}


def test_shapes_terminals_and_starts(tasks):
    expect = {  # states, actions, terminal (holes + goal; cliff + goal; passenger delivered), starts
        "frozenlake": (64, 4, 11, 1), "frozenlake_slippery": (64, 4, 11, 1),
        "cliffwalking": (48, 4, 11, 1), "taxi": (500, 6, 100, 300)}
    for key, (S, A, n_terminal, n_starts) in expect.items():
        t = tasks[key]
        assert t.next.shape == (S, A) and t.terminal.sum() == n_terminal and t.starts.size == n_starts
    assert tasks["taxi"].layers == 20 and tasks["taxi"].grid.n_d == 5
    assert tasks["mountaincar"].next.shape == (18 * 14, 3)
    assert tasks["frozenlake"].outcomes is None and tasks["frozenlake_slippery"].outcomes is not None


def test_tables_are_gymnasiums(tasks):
    """Every (s, a) of a non-terminal state leads where the env's P says."""
    env = gymnasium.make("FrozenLake-v1", map_name="8x8", is_slippery=True).unwrapped
    onext, oreward, oprob = tasks["frozenlake_slippery"].outcomes
    for s in np.flatnonzero(~tasks["frozenlake_slippery"].terminal):
        for a in range(4):
            for k, (p, s2, r, done) in enumerate(env.P[s][a]):
                assert (oprob[s, a, k], oreward[s, a, k]) == (p, r)
                assert onext[s, a, k] == (standard.END if done else s2)
    env = gymnasium.make("Taxi-v4").unwrapped
    t = tasks["taxi"]
    for s in np.flatnonzero(~t.terminal)[::7]:
        for a in range(6):
            (p, s2, r, done), = env.P[s][a]
            assert t.reward[s, a] == r and t.next[s, a] == (standard.END if done else s2)
        row, col, passenger, destination = env.decode(s)
        assert t.coords[s].tolist() == [passenger * 4 + destination, row, col]


def test_mountaincar_steps_the_env_from_bin_centres(tasks):
    """Every non-terminal bin, every action: the bin the env's own step takes
    its centre to (or the end, at the goal)."""
    t = tasks["mountaincar"]
    env = gymnasium.make("MountainCar-v0").unwrapped
    for s in np.flatnonzero(~t.terminal):
        i, j = divmod(int(s), 14)
        for a in range(3):
            env.state = np.array([-1.2 + 0.1 * (i + 0.5), -0.07 + 0.01 * (j + 0.5)])
            _, _, done, _, _ = env.step(a)
            p, v = env.state
            expect = -1 if done else min(int((p + 1.2) // 0.1), 17) * 14 + min(int((v + 0.07) // 0.01), 13)
            assert t.next[s, a] == expect
    assert (t.reward[~t.terminal] == -1).all() and t.starts.size == 2  # centres -0.55, -0.45


def test_ground_truths_by_hand(truths, tasks):
    gamma = 0.9
    # FrozenLake 8x8, not slippery: 14 steps to the goal, +1 on the last
    assert truths["frozenlake"]["V"][0] == pytest.approx(gamma ** 13, abs=1e-9)
    # CliffWalking: up, 11 right, down; -1 a step
    assert truths["cliffwalking"]["V"][36] == pytest.approx(-(1 - gamma ** 13) / (1 - gamma), abs=1e-9)
    # slippery: worth less than not
    assert 0 < truths["frozenlake_slippery"]["V"][0] < truths["frozenlake"]["V"][0]
    # the paper's second assumption fails where every reward is a cost
    assert (truths["cliffwalking"]["V"][~tasks["cliffwalking"].terminal] < 0).all()
    with pytest.raises(ValueError, match="second assumption"):
        solve(tasks["cliffwalking"], 0.9)


def test_stochastic_draws_follow_the_table(tasks):
    """The kernel's draw of an outcome (through a run) and the twin's step
    give each of FrozenLake's three slips about 1/3 of the time."""
    t = tasks["frozenlake_slippery"]
    stream = SplitMix64(7)
    ends = [stochastic_step(t, 9, 1, stream)[0] for _ in range(3000)]  # state 9, action down
    counts = np.bincount(ends, minlength=64)[[8, 10, 17]]
    assert (abs(counts / 3000 - 1 / 3) < 0.03).all()


CASES = [(algo, twin) for algo, twin in [("pq", pq_twin), ("qlambda", qlambda_twin), ("q", qlambda_twin),
                                          ("dyna_q", dyna_q_twin), ("psweep", psweep_twin)]]


@pytest.mark.usefixtures("kernels")
@pytest.mark.parametrize("key", list(TASKS))
@pytest.mark.parametrize("algo, twin", CASES)
def test_kernels_equal_twins_on_every_task(tasks, truths, key, algo, twin):
    from pqrep.learners import params
    t, truth = tasks[key], truths[key]
    starts, actions = scripted_experience(t, truth, 150, 60, seed=5, teacher_share=0.8)
    Q, counters = run_script(t, truth, algo, {}, starts, actions)
    Q_twin, count = twin(t, params.learner_params(algo, {}), starts, actions, (truth["Q"] > 0).tolist())
    assert np.max(np.abs(Q - np.array(Q_twin))) <= 1e-12
    assert counters[BACKUPS] == count["backups"]
    assert np.count_nonzero(Q) >= 6  # it learned something


def test_pq_propagates_inside_one_layer_only(tasks):
    """On Taxi, spatial propagation from one (u, b) promotes exactly the
    states of u's layer (passenger place and destination) within reach, by
    figure 1's factor of their distance on the 5 x 5 grid."""
    from pqrep.learners.common import N_COUNTERS, referee_of
    from pqrep.learners.pq_spatial import spatial_propagation
    from pqrep.learners.run import make_learner
    from pqrep.learners.params import learner_params
    t = tasks["taxi"]
    learner = make_learner("pq", t, learner_params("pq", {"beta": 0.3}))
    Q = np.zeros((t.n_states, 6))
    u, b = 2 * 5 * 5 * 4 * 1 + 3 * 20 + 7, 1  # some state, action 1
    while t.terminal[u]:
        u += 1
    Q[u, b] = 10.0
    promotable = learner.promotable_table(Q)
    rose = np.zeros(learner.rho.size + 1, dtype=np.int64)
    spatial_propagation(Q, learner.spatial(promotable), u, b, 1e-3, referee_of(np.zeros_like(Q)),
                        np.zeros(N_COUNTERS, dtype=np.int64), rose, 0)
    layer, i, j = t.coords[u]
    for n in range(t.n_states):
        ln, In, jn = t.coords[n]
        rho = 1 - min(1.0, 0.3 * math.hypot(In - i, jn - j))
        expect = 10 * rho if ln == layer and n != u and rho > 0 and not t.terminal[n] else 0.0
        assert Q[n, b] == (10.0 if n == u else expect)


def test_return_gap_of_the_optimal_policy_is_zero(tasks, truths):
    for key in ("frozenlake", "cliffwalking", "taxi", "mountaincar"):
        t, truth = tasks[key], truths[key]
        table = {"next": t.next, "reward": t.reward, "outcomes": None, "slip": 0.0, "starts": t.starts,
                 "gamma": 0.9, "horizon": 1000, "optimum": float(np.mean(truth["V"][t.starts]))}
        assert return_gap(truth["policy"], table) == pytest.approx(0.0, abs=1e-9)
        # three methods, one return: doubling, the plain rollout, the distribution step by step
        for policy in (np.zeros_like(truth["policy"]), truth["policy"],
                       np.random.default_rng(1).integers(0, t.next.shape[1], t.n_states)):
            J = greedy_return(policy, table)
            assert rolled_out(policy, table) == pytest.approx(J, rel=1e-12, abs=1e-12)
            assert _stochastic_return(policy, table) == pytest.approx(J, rel=1e-12, abs=1e-12)


def test_return_by_hand():
    """A chain 0 -> 1 -> 2 -> end with rewards 0, 0, 10: J = 10 gamma^2; cut
    after 2 steps it is 0; the other action loops on itself at -1."""
    nxt = np.array([[1, 0], [2, 1], [-1, 2]])
    reward = np.array([[0.0, -1.0], [0.0, -1.0], [10.0, -1.0]])
    table = {"next": nxt, "reward": reward, "outcomes": None, "slip": 0.0, "starts": np.array([0]),
             "gamma": 0.5, "horizon": 3, "optimum": 2.5}
    for method in (greedy_return, rolled_out):
        assert method(np.array([0, 0, 0]), table) == 2.5
        assert method(np.array([1, 0, 0]), table) == -(1 + 0.5 + 0.25)
        assert method(np.array([0, 0, 0]), {**table, "horizon": 2}) == 0.0
    assert return_gap(np.array([1, 0, 0]), table) == pytest.approx((2.5 + 1.75) / 2.5)


def test_slippery_greedy_return_is_below_the_optimum_only_by_the_cut(tasks, truths):
    t, truth = tasks["frozenlake_slippery"], truths["frozenlake_slippery"]
    table = {"next": t.next, "reward": t.reward, "outcomes": t.outcomes, "slip": 0.0, "starts": t.starts,
             "gamma": 0.9, "horizon": 2000, "optimum": float(truth["V"][0])}
    # V* is policy iteration's, to 1e-10 (relative to a V*(0) of 0.02 here)
    assert return_gap(truth["policy"], table) == pytest.approx(0.0, abs=1e-6)
    assert return_gap(np.zeros(64, dtype=np.int64), table) > 0.5  # always left: rarely arrives


@pytest.mark.parametrize("task, message", [
    ({"name": "frozenlakes"}, "task.name: unknown task 'frozenlakes'"),
    ({"name": "mountaincar", "position_bin": 0.07}, "task.position_bin = 0.07 must divide 1.8"),
    ({"name": "taxi", "slippery": True}, "task.slippery: not a parameter of task taxi"),
    ({"name": "cliffwalking", "slip": 0.1}, "task.slip: applies to the robot task only"),
])
def test_bad_tasks_stop_with_one_line(task, message):
    with pytest.raises(config.ConfigError, match=f"^{message}"):
        config.validate({"task": task})


def test_a_task_without_grid_coordinates_is_refused():
    nxt = np.array([[1], [-1]])
    with pytest.raises(ValueError, match="task mine: it has no grid coordinates"):
        Task(Grid(1.0, 1.0, 1, 2), nxt, np.zeros((2, 1)), np.zeros(2, dtype=bool), 10, name="mine")
    with pytest.raises(ValueError, match="task mine: two states share a grid cell"):
        Task(Grid(1.0, 1.0, 1, 2), nxt, np.zeros((2, 1)), np.zeros(2, dtype=bool), 10, name="mine",
             coords=np.array([[0, 0, 1], [0, 0, 1]]))


def test_the_robot_is_one_instance_of_the_interface():
    robot = make_task()
    assert robot.layers == 1 and robot.coords[123].tolist() == [0, 1, 23]
    assert np.array_equal(robot.starts, robot.nonterminal)
    assert math.isclose(robot.outcomes_per_pair, 1)


def test_tasks_table_and_claims_by_hand():
    """Two tasks, two learners, made-up summaries: the episode and backups at
    which the mean return gap first reaches 5%, who wins, and claims 12, 13."""
    import pandas as pd

    from pqrep.judge import claims
    from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED  # noqa: F401
    from pqrep.judge import tasks as tasks_table
    rows = []
    gaps = {("a", "pq"): [0.5, 0.04, 0.0], ("a", "q"): [0.5, 0.2, 0.01],
            ("b", "pq"): [0.9, 0.9, 0.9], ("b", "q"): [0.5, 0.03, 0.02]}
    for (variant, algo), values in gaps.items():
        for e, g, backups in zip((10, 20, 40), values, (100, 1000, 5000)):
            for metric, mean in (("return_gap", g), ("backups", backups * (2 if algo == "pq" else 1))):
                rows.append({"variant": variant, "regime": "self", "algo": algo, "episode": e,
                             "metric": metric, "n": 5, "mean": mean, "std": 0.0, "ci_low": mean,
                             "ci_high": mean})
    summary = pd.DataFrame(rows)
    diag = {"positive_share": 1.0, "stochastic": False, "overshoot_share": 0.1, "misleading_share": 0.0,
            "assumptions": True}
    frame = tasks_table.table(summary, {"a": ("a", 10, 4, diag),
                                        "b": ("b", 10, 4, {**diag, "positive_share": 0.0, "assumptions": False})})
    pq_a = frame[(frame.task == "a") & (frame.algo == "pq")].iloc[0]
    assert (pq_a.episode_within, pq_a.backups_within) == (20, 2000)
    verdicts = tasks_table.claims(frame)
    assert verdicts.per_episode.tolist() == [True, False]  # a: 20 < 40; b: never < 20
    assert verdicts.per_backup.tolist() == [True, False]   # a: 2000 < 5000
    assert verdicts.why.tolist() == ["", "every value is negative: nothing is ever promoted "
                                         "(assumption 1 fails)"]
    declared = {12: {"family": "tasks"}, 13: {"family": "tasks"}}
    table = claims.table(summary, {}, declared, verdicts)
    c12 = table[table.id == 12].iloc[0]
    assert c12.verdict == PARTLY and c12.measured.startswith(
        "PQ wins 1 of 2 (task, regime) cases of the standard tasks; 1 of 1 of those that satisfy the paper's three "
        "assumptions: a self: PQ 20 vs q 40")
    assert claims.table(summary, {}, declared).set_index("id").loc[13, "verdict"] == UNMEASURED


def test_smoothness_diagnostics_by_hand():
    """Three states in a row, beta 0.5 (only neighbours at distance 1 are in
    reach, rho 0.5), two actions; counted by hand: 4 (u, n) pairs, 6 (u, n, b)
    with Q*(u, b) > 0, of which 4 overshoot, and 1 pair, (1, 2), where action 1
    promoted to 1.5 would beat V*(2) = 1."""
    from pqrep.judge import tasks as tasks_table
    Q = np.array([[10.0, 0.0], [4.0, 3.0], [1.0, 0.0]])
    truth = {"terminal": np.zeros(3, dtype=bool), "Q": Q, "V": Q.max(axis=1),
             "policy": Q.argmax(axis=1), "next": np.array([[1, 0], [2, 0], [-1, 1]]), "reward": np.zeros((3, 2)),
             "outcome_prob": np.zeros((0, 0, 0))}
    d = tasks_table.diagnostics(truth, np.array([[0, 0, 0], [0, 0, 1], [0, 0, 2]]), 0.5)
    # no negative reward, every V* > 0, deterministic: the paper's three assumptions hold
    assert d == {"positive_share": 1.0, "stochastic": False, "overshoot_share": 4 / 6,
                 "misleading_share": 1 / 4, "assumptions": True}

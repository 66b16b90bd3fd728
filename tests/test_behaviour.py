"""The behaviour policy of docs/method.md, "Regimes" (common.behaviour_action), which draws
without branching (common.peek), against a plain-Python twin that draws in
the order the method.md reads: a tie draw only when there is a tie, then u, then
the other action only when u >= 1 - epsilon."""
import numpy as np
import pytest

from pqrep.learners.common import DIRECTED, EXPLORE_ANY, SELF, behaviour_action, greedy_random
from test_params import splitmix64


class Stream:
    """The splitmix64 stream, one draw at a time, as the method.md states it."""

    def __init__(self, state):
        self.state = state

    def uniform(self):
        self.state, z = splitmix64(self.state)
        return (z >> 11) * 2.0 ** -53

    def randint(self, n):
        return min(int(self.uniform() * n), n - 1)


def twin_greedy(row, stream):
    ties = [a for a in range(4) if row[a] == max(row)]
    return ties[0] if len(ties) == 1 else ties[stream.randint(len(ties))]


def twin_behaviour(row, regime, epsilon, teacher_action, stream):
    g = twin_greedy(row, stream) if regime == SELF else teacher_action
    if stream.uniform() < 1.0 - epsilon:
        return g
    k = stream.randint(3)
    return k + (k >= g)


ROWS = [[0.0, 0.0, 0.0, 0.0], [1.0, 5.0, 5.0, -2.0], [3.0, 1.0, 3.0, 3.0],
        [-1000.0, 0.0, 7.5, 0.0], [2.0, 1.0, 0.0, -1.0]]


@pytest.mark.parametrize("regime", [SELF, DIRECTED])
@pytest.mark.parametrize("epsilon", [0.0, 0.4, 0.8, 1.0])
@pytest.mark.parametrize("explore", ["others", "any"])
def test_behaviour_is_its_twin_draw_for_draw(regime, epsilon, explore):
    Q = np.array(ROWS)
    teacher = np.array([3, 0, 1, 2, 0])
    rng = np.array([12345], dtype=np.uint64)
    stream = Stream(12345)
    code, twin = (regime, twin_behaviour) if explore == "others" else (regime | EXPLORE_ANY, twin_behaviour_any)
    for i in range(3000):
        s = i % len(ROWS)
        a = behaviour_action(Q, s, code, epsilon, teacher, rng)
        assert a == twin(ROWS[s], regime, epsilon, teacher[s], stream)
        assert int(rng[0]) == stream.state  # the same number of draws taken


def test_ties_are_broken_uniformly_and_a_single_maximum_draws_nothing():
    Q = np.array(ROWS)
    rng = np.zeros(1, dtype=np.uint64)
    picks = np.bincount([greedy_random(Q, 2, rng) for _ in range(30_000)], minlength=4)
    assert picks[1] == 0 and min(picks[0], picks[2], picks[3]) > 9_500  # ties at 0, 2, 3
    state = int(rng[0])
    assert greedy_random(Q, 4, rng) == 0 and int(rng[0]) == state


def test_exploration_takes_only_the_other_actions():
    Q = np.array(ROWS)
    rng = np.zeros(1, dtype=np.uint64)
    acts = np.bincount([behaviour_action(Q, 4, SELF, 1.0, Q[:, 0].astype(np.int64), rng)
                        for _ in range(30_000)], minlength=4)
    assert acts[0] == 0 and acts[1:].min() > 9_500  # greedy is 0


def test_prefetch_changes_no_value_and_never_faults():
    from numba import njit

    from pqrep.jit import prefetch

    @njit
    def fetch_all(a, far):
        for i in range(-4, a.size + far):  # also outside the array: a hint, never a fault
            prefetch(a, i)
        return a.sum()

    a = np.arange(12.0).reshape(3, 4)
    assert fetch_all(a, 1 << 20) == 66.0
    assert (a == np.arange(12.0).reshape(3, 4)).all()


def twin_behaviour_any(row, regime, epsilon, teacher_action, stream):
    """The reading explore "any" (docs/method.md, "Readings: the paper's open choices"): with probability epsilon one of all four actions."""
    g = twin_greedy(row, stream) if regime == SELF else teacher_action
    if stream.uniform() < 1.0 - epsilon:
        return g
    return stream.randint(4)


def test_explore_any_takes_every_action_the_greedy_one_included():
    Q = np.array(ROWS)
    rng = np.zeros(1, dtype=np.uint64)
    acts = np.bincount([behaviour_action(Q, 4, SELF | EXPLORE_ANY, 1.0, Q[:, 0].astype(np.int64), rng)
                        for _ in range(40_000)], minlength=4)
    assert acts.min() > 9_500  # greedy (0) as often as the others


@pytest.fixture(scope="module")
def ground_starts():
    from numba import njit

    from pqrep.tasks.dynamics import ground_start

    @njit
    def draw(n, terminal, world, rng):
        out = np.zeros((n, 3))
        for k in range(n):
            s, d, theta = ground_start(terminal, world, rng)
            out[k, 0], out[k, 1], out[k, 2] = s, d, theta
        return out

    return draw


def test_ground_start_is_its_twin_draw_for_draw(paper_task, ground_starts):
    from pqrep.tasks.task import make_task
    from pqrep.tasks.dynamics import world
    from twins.rng import SplitMix64
    from twins.starts import ground_start_twin
    task = make_task(5, 1, start="ground")
    rng = np.array([2024], dtype=np.uint64)
    stream = SplitMix64(2024)
    for s, d, theta in ground_starts(500, task.terminal, world(task), rng):
        ts, td, ttheta = ground_start_twin(task, stream)
        assert int(s) == ts and d == pytest.approx(td, abs=1e-9) and theta == pytest.approx(ttheta, abs=1e-9)
    assert int(rng[0]) == stream.state


def square_distance_cdf(r, side=500.0):
    """P(distance <= r) of two points uniform in a square (r <= side): the
    integral of 2t (pi - 4t + t^2) over t = r / side."""
    t = r / side
    return np.pi * t ** 2 - 8 * t ** 3 / 3 + t ** 4 / 2


def test_ground_starts_are_valid_and_follow_the_two_points_in_a_square_law(ground_starts):
    from scipy import stats

    from pqrep.tasks.dynamics import world
    from pqrep.tasks.task import SUCCESS, make_task, outcome
    task = make_task(5, 1, start="ground")
    starts = ground_starts(40_000, task.terminal, world(task), np.array([7], dtype=np.uint64))
    s, d, theta = starts[:, 0].astype(np.int64), starts[:, 1], starts[:, 2]
    assert not task.terminal[s].any() and (d < 500).all() and (np.abs(theta) < 50).all()
    assert all(outcome(x, y) != SUCCESS for x, y in zip(d, theta))
    # theta is the bearing from a uniform heading: uniform, whatever d is
    assert stats.kstest((theta + 50) / 100, "uniform").pvalue > 1e-3
    # d: the law truncated at 500 cm, less the successes (d < 30, |theta| < 3:
    # 6% of the angles) cut out of the first 30 cm
    edges = np.array([0, 30, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500.0])
    p = np.diff(square_distance_cdf(edges))
    p[0] *= 1 - 6 / 100
    expected = p / p.sum() * len(d)
    observed = np.histogram(d, edges)[0]
    assert stats.chisquare(observed, expected).pvalue > 1e-3
    # and a wrong law fails: uniform distances
    uniform = np.diff(edges) / 500 * len(d)
    assert stats.chisquare(observed, uniform).pvalue < 1e-6


@pytest.mark.usefixtures("kernels")
@pytest.mark.parametrize("algo", ["pq", "qlambda", "dyna_q", "psweep"])
@pytest.mark.parametrize("dynamics", ["discrete", "continuous"])
def test_every_learner_runs_from_ground_starts_and_explores_any(small_truth, algo, dynamics):
    """The two options of docs/method.md, "Readings" reach every kernel: a run from ground starts
    with explore "any" learns, and differs from the default run."""
    from pqrep.learners.run import run
    from pqrep.tasks.task import make_task
    ground = make_task(25, 5, max_steps=200, start="ground", dynamics=dynamics)
    states = make_task(25, 5, max_steps=200, dynamics=dynamics)
    a = run(ground, small_truth, algo, {}, "directed", 0.4, 0, [20, 40], explore="any")
    b = run(states, small_truth, algo, {}, "directed", 0.4, 0, [20, 40])
    assert np.isfinite(a["Q"]).all() and (a["Q"][-1] > 0).any() and a["steps"][-1] > 0
    assert not np.array_equal(a["Q"], b["Q"])

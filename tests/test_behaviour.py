"""The behaviour policy of SPEC 3.4 (common.behaviour_action), which draws
without branching (common.peek), against a plain-Python twin that draws in
the order the SPEC reads: a tie draw only when there is a tie, then u, then
the other action only when u >= 1 - epsilon."""
import numpy as np
import pytest

from pqrep.learners.common import DIRECTED, SELF, behaviour_action, greedy_random
from test_params import splitmix64


class Stream:
    """The splitmix64 stream, one draw at a time, as the SPEC states it."""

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
def test_behaviour_is_its_twin_draw_for_draw(regime, epsilon):
    Q = np.array(ROWS)
    teacher = np.array([3, 0, 1, 2, 0])
    rng = np.array([12345], dtype=np.uint64)
    stream = Stream(12345)
    for i in range(3000):
        s = i % len(ROWS)
        a = behaviour_action(Q, s, regime, epsilon, teacher, rng)
        assert a == twin_behaviour(ROWS[s], regime, epsilon, teacher[s], stream)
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

    from pqrep.learners.common import prefetch

    @njit
    def fetch_all(a, far):
        for i in range(-4, a.size + far):  # also outside the array: a hint, never a fault
            prefetch(a, i)
        return a.sum()

    a = np.arange(12.0).reshape(3, 4)
    assert fetch_all(a, 1 << 20) == 66.0
    assert (a == np.arange(12.0).reshape(3, 4)).all()

"""What the planning learners share (PQ-learning, prioritized sweeping,
Dyna-Q): the counted write of a Q value, the one-step backup of eq. 1, and
the predecessor model, every distinct experience (s, a, r) -> s' ever seen,
kept as one linked list of predecessors per state, in order of first sight.
"""
from typing import NamedTuple

import numpy as np
from numba import njit

from pqrep.learners.common import BACKUPS, DECREASES, OVERSHOOTS, count_astray, overshoots, value


@njit(cache=True, inline="always")
def write(Q, s, a, new, referee, counters):
    """Every write of a Q value is a backup; one that lowers a value whose
    Q* > 0 is also counted as a decrease (section 2.2: they should not occur),
    one that raises it above its Q* > 0 as an overshoot (section 2.2: promoted
    values do not exceed their optimums), and the state's strays and the
    negatives raised (common.count_astray)."""
    old = Q[s, a]
    lowered = new < old and referee.positive_optimum[s, a]
    over = overshoots(old, new, referee.ceiling[s, a])
    counters[DECREASES] += lowered
    counters[OVERSHOOTS] += over
    count_astray(s, old, new, lowered, over, referee, counters)
    Q[s, a] = new
    counters[BACKUPS] += 1


@njit(cache=True, inline="always")
def backup(Q, s, a, r, s2, alpha, gamma, referee, counters):
    """Q(s, a) <- Q(s, a) + alpha (r + gamma V(s') - Q(s, a)), eq. 1, counted."""
    write(Q, s, a, Q[s, a] + alpha * (r + gamma * value(Q, s2) - Q[s, a]), referee, counters)


class Predecessors(NamedTuple):
    """Experience k is (s[k], a[k], r[k]); the predecessors of state m are
    k = head[m], link[k], link[link[k]] ... until -1."""
    head: np.ndarray  # int64 [S]: each state's first predecessor, -1 for none
    tail: np.ndarray  # int64 [S]: each state's last
    link: np.ndarray  # int64 [capacity]: the next predecessor of the same state
    s: np.ndarray  # int64 [capacity]
    a: np.ndarray  # int64 [capacity]
    r: np.ndarray  # float64 [capacity]
    n_experiences: np.ndarray  # int64 [1]: the experiences stored


def new_predecessors(n_states: int, capacity: int) -> Predecessors:
    return Predecessors(np.full(n_states, -1, dtype=np.int64), np.full(n_states, -1, dtype=np.int64),
                        np.full(capacity, -1, dtype=np.int64), np.zeros(capacity, dtype=np.int64),
                        np.zeros(capacity, dtype=np.int64), np.zeros(capacity, dtype=np.float64),
                        np.zeros(1, dtype=np.int64))


def predecessors_bytes(model: Predecessors) -> int:
    """The model's memory in use: its per-state heads and the experiences stored."""
    per_experience = model.link.itemsize + model.s.itemsize + model.a.itemsize + model.r.itemsize
    return model.head.nbytes + model.tail.nbytes + per_experience * int(model.n_experiences[0])


@njit(cache=True, inline="always")
def remember(model, s2, s, a, r):
    """Add (s, a, r) to the predecessors of s2 once."""
    k = model.head[s2]
    while k >= 0:
        if model.s[k] == s and model.a[k] == a and model.r[k] == r:
            return
        k = model.link[k]
    k = model.n_experiences[0]
    if k >= model.s.shape[0]:
        raise RuntimeError("experience model is full")
    model.s[k], model.a[k], model.r[k] = s, a, r
    if model.head[s2] < 0:
        model.head[s2] = k
    else:
        model.link[model.tail[s2]] = k
    model.tail[s2] = k
    model.n_experiences[0] = k + 1

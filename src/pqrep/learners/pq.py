"""PQ-learning, section 2.2 of the paper (figures 1-3; docs/method.md, "PQ-learning").

At every real step: the one-step Q-learning update (eq. 1), the experience is
remembered as a predecessor of the next state, then a FIFO queue of
(state, action) pairs is worked off, each pop doing spatial propagation (fig. 1)
and temporal propagation (fig. 2) and queueing what temporal propagation changed.
"""
from typing import NamedTuple

import numpy as np
from numba import njit

from pqrep.jit import kernel
from pqrep.learners.common import (Referee, Script, count_end, count_step, episode_start, next_action,
                                   task_inputs, value)
from pqrep.learners.model import new_predecessors, predecessors_bytes, remember, write
from pqrep.learners.pq_spatial import (SEGMENT, SHIFT, TILED_FROM, Promotable, Spatial,  # noqa: F401
                                       promotable_layout, promotable_table, reach, reducing_factor,
                                       set_promotable, spatial_propagation)
from pqrep.tasks.dynamics import env_step

# What the workflow knows of this learner (pqrep.learners.registry reads it
# without importing this file): the config block learners.pq, its parameters
# with defaults and bounds, and the algos it runs (docs/method.md, "Learners").
LEARNER = {
    "family": "pq",
    "description": "PQ-learning (docs/method.md, PQ-learning); also used by pq_sp and pq_tp",
    "params": {
        "alpha": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.5},
        "beta": {"type": "number", "exclusiveMinimum": 0, "default": 0.2,
                 "description": "distance factor of the reducing factor, per bin"},
        "threshold": {"type": "number", "exclusiveMinimum": 0, "default": 0.001},
        "spatial": {"type": "boolean", "default": True},
        "temporal": {"type": "boolean", "default": True},
    },
    "algos": {
        "pq": {"label": "PQ", "colour": "tab:red"},
        "pq_sp": {"fixes": {"temporal": False}, "label": "PQ, spatial only", "colour": "tab:orange"},
        "pq_tp": {"fixes": {"spatial": False}, "label": "PQ, temporal only", "colour": "tab:purple"},
    },
}


class Params(NamedTuple):
    alpha: float
    gamma: float
    threshold: float
    spatial: bool  # spatial propagation, fig. 1
    temporal: bool  # temporal propagation, fig. 2


class Queue(NamedTuple):
    """The FIFO queue of (state, action, V rose) of one real step, a ring
    buffer of 2**k slots indexed by ever-growing head and tail counters; the
    states whose V rose in the current pop; the most slots a step has used."""
    pairs: np.ndarray  # int64 [2**k, 3]
    rose: np.ndarray  # int64 [neighbourhood + 1]
    peak: np.ndarray  # int64 [1]


@njit(cache=True, inline="always")
def pq_write(Q, sp, s, a, new, referee, counters):
    """A counted write of Q(s, a) (s is never terminal here), mirrored in the
    promotable table."""
    write(Q, s, a, new, referee, counters)
    set_promotable(sp.promotable, a, sp.cell[s], new if new >= 0.0 else np.inf, sp.width >> SHIFT)


# --- figure 2: temporal propagation -----------------------------------------

@njit(cache=True, inline="always")
def temporal_propagation(Q, sp, m, params, model, referee, counters, pairs, q_head, q_tail):
    """Replay every remembered predecessor (p, c, r) of m against the new V(m);
    queue (p, c) when its value moved by more than threshold."""
    k = model.head[m]
    while k >= 0:
        p, c = model.s[k], model.a[k]
        old, v_before = Q[p, c], value(Q, p)
        pq_write(Q, sp, p, c, old + params.alpha * (model.r[k] + params.gamma * value(Q, m) - old),
                 referee, counters)
        if abs(Q[p, c] - old) > params.threshold:
            # V(p) rose by Q(p, c) - v_before when that is positive (a lower
            # Q(p, c) cannot raise it)
            q_tail = push(pairs, q_head, q_tail, p, c, Q[p, c] - v_before > params.threshold)
        k = model.link[k]
    return q_tail


@njit(cache=True, inline="always")
def push(pairs, q_head, q_tail, s, a, v_rose):
    """Append to the FIFO queue."""
    mask = pairs.shape[0] - 1
    if q_tail - q_head > mask:
        raise RuntimeError("PQ propagation queue overflowed")
    slot = q_tail & mask
    pairs[slot, 0], pairs[slot, 1], pairs[slot, 2] = s, a, v_rose
    return q_tail + 1


# --- figure 3: one real step ------------------------------------------------

@njit(cache=True, inline="always")
def pq_update(Q, s, a, r, s2, params, sp, model, referee, counters, queue):
    pairs, rose = queue.pairs, queue.rose
    # 1. one-step Q-learning, eq. 1
    v_before = value(Q, s)
    pq_write(Q, sp, s, a, Q[s, a] + params.alpha * (r + params.gamma * value(Q, s2) - Q[s, a]), referee, counters)
    # 2. remember the experience
    if s2 >= 0:
        remember(model, s2, s, a, r)
    # 3. the propagation queue
    q_head, q_tail = 0, push(pairs, 0, 0, s, a, value(Q, s) - v_before > params.threshold)
    while q_head < q_tail:
        slot = q_head & (pairs.shape[0] - 1)
        u, b, u_rose = pairs[slot, 0], pairs[slot, 1], pairs[slot, 2]
        q_head += 1
        n_rose = 0
        if u_rose:
            rose[0] = u
            n_rose = 1
        if params.spatial:
            n_rose = spatial_propagation(Q, sp, u, b, params.threshold, referee, counters, rose,
                                             n_rose)
        if params.temporal:
            for k in range(n_rose):
                q_tail = temporal_propagation(Q, sp, rose[k], params, model, referee, counters, pairs,
                                              q_head, q_tail)
    # the queue's slots ever used: its memory in use (each step starts at slot 0)
    queue.peak[0] = max(queue.peak[0], min(q_tail, pairs.shape[0]))


@kernel
def run_episodes(n_episodes, env, policy, script, Q, referee, counters, rng, params, sp, model, queue):
    for ep in range(n_episodes):
        s, length, d, theta = episode_start(ep, env, rng, script)
        s2 = s
        for t in range(length):
            a = next_action(Q, s, ep, t, policy, rng, script)
            s2, r, d, theta = env_step(s, a, d, theta, env, rng)
            count_step(s, referee, counters)
            pq_update(Q, s, a, r, s2, params, sp, model, referee, counters, queue)
            if s2 < 0 or env.terminal[s2]:
                break
            s = s2
        count_end(s2, env, counters)


class Learner:
    """The arrays of one PQ learner; `episodes` advances it."""

    def __init__(self, task, params):
        S, A = task.next.shape
        grid = task.grid
        self.task, self.p = task, params
        self.rho = reach(params["beta"], grid.n_d, grid.n_theta)
        R = self.rho.shape[0] // 2
        self.cell, self.state, self.height, self.width = promotable_layout(task, R)
        # the open segments of one band of tiles (none kept below TILED_FROM)
        self.open_segments = np.zeros(self.width // SEGMENT if R >= TILED_FROM else 0,
                                      dtype=np.int64)
        # every distinct (s, a, r, s'): one per (s, a), or one per performed action with slip
        self.model = new_predecessors(S, S * A * task.outcomes_per_pair)
        # 2**k >= 8 S A slots, and at least 2**18: far more than a step has ever
        # queued at once (a small stochastic task's cycles queue 20,000 pairs
        # of its 256: FrozenLake slippery); an overflow raises rather than loses work
        self.queue = np.zeros((1 << max(int(8 * S * A + 1024).bit_length(), 18), 3), dtype=np.int64)
        self.rose = np.zeros(self.rho.size + 1, dtype=np.int64)
        self.peak_queue = np.zeros(1, dtype=np.int64)
        self.promotable = self.promotable_table(np.zeros((S, A)))

    def promotable_table(self, Q: np.ndarray) -> Promotable:
        return promotable_table(Q, self.task.terminal, self.cell, self.height, self.width,
                                self.rho.shape[0] // 2)

    def spatial(self, promotable: Promotable) -> Spatial:
        """What spatial propagation reads and keeps, with this promotable table."""
        return Spatial(self.rho, self.cell, self.state, self.width, self.open_segments, promotable)

    def episodes(self, n: int, Q: np.ndarray, referee: Referee, counters: np.ndarray, rng: np.ndarray,
                 regime: int, epsilon: float, teacher: np.ndarray, script: tuple) -> None:
        p = self.p
        self.promotable = self.promotable_table(Q)  # Q is the caller's: it may have been set
        run_episodes(n, *task_inputs(self.task, regime, epsilon, teacher), Script(*script), Q, referee,
                     counters, rng, Params(float(p["alpha"]), float(p["gamma"]), float(p["threshold"]),
                                           bool(p["spatial"]), bool(p["temporal"])),
                     self.spatial(self.promotable), self.model, Queue(self.queue, self.rose, self.peak_queue))

    def memory_bytes(self) -> int:
        """Bytes in use besides Q: the model's per-state heads and the
        experiences stored, the queue's slots ever used, the neighbourhood and
        the promotable table beside Q with its minima."""
        return (predecessors_bytes(self.model) + self.queue[0].nbytes * int(self.peak_queue[0])
                + self.rho.nbytes + self.rose.nbytes + self.cell.nbytes + self.state.nbytes
                + self.open_segments.nbytes + sum(a.nbytes for a in self.promotable))

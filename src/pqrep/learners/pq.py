"""PQ-learning, section 2.2 of the paper (figures 1-3; docs/method.md,
"PQ-learning"), the numba kernel.  To read beside the paper:
pqrep.learners.pq_figures, the same algorithm in plain Python, line by line
with the figures, equal to this kernel bit for bit
(tests/test_learners_vs_twins.py).

At every real step: the one-step Q-learning update (eq. 1), the experience is
remembered as a predecessor of the next state, then a FIFO queue of
(state, action) pairs is worked off, each pop doing spatial propagation (fig. 1,
pqrep.learners.pq_spatial) and temporal propagation (fig. 2) and queueing what
temporal propagation changed.  Each step is labelled with its figure and line
(counted as in pq_figures), or `ours:` where it is this replication's choice.
"""
from typing import NamedTuple

import numpy as np
from numba import njit

from pqrep.jit import kernel
from pqrep.learners.common import (Referee, Script, count_end, count_step, episode_start, next_action,
                                   task_inputs, value)
from pqrep.learners.model import new_predecessors, predecessors_bytes, remember, write
from pqrep.learners.pq_spatial import (SEGMENT, SHIFT, TILED_FROM, Promotable, Spatial, promotable_layout,
                                       promotable_table, reducing_factors, set_promotable, spatial_propagation)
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
    """The FIFO queue of (state, action, raised) of one real step, raised
    whether the write that queued the pair raised V(state) by more than
    threshold: a ring buffer of 2**k slots indexed by ever-growing head and
    tail counters; the states whose V rose by more than threshold in the
    current pop; the most slots a step has used."""
    pairs: np.ndarray  # int64 [2**k, 3]
    rose: np.ndarray  # int64 [neighbourhood + 1]
    peak: np.ndarray  # int64 [1]


@njit(cache=True, inline="always")
def pq_write(Q, sp, s, a, new, referee, counters):
    """A counted write of Q(s, a) (s is never terminal here), mirrored in the
    promotable table (ours: the counters, and the table of pq_spatial)."""
    write(Q, s, a, new, referee, counters)
    set_promotable(sp.promotable, a, sp.cell[s], new if new >= 0.0 else np.inf, sp.width >> SHIFT)


# --- figure 2: temporal propagation -----------------------------------------

@njit(cache=True, inline="always")
def temporal_propagation(Q, sp, m, params, model, referee, counters, pairs, q_head, q_tail):
    """Figure 2 for a state m whose V rose by more than threshold (its line 1,
    tested where m was found): replay every remembered predecessor (p, c, r)
    of m against the new V(m); queue (p, c) when its value moved by more than
    threshold."""
    k = model.head[m]
    while k >= 0:  # fig. 2, line 2
        p, c = model.s[k], model.a[k]
        old, v_before = Q[p, c], value(Q, p)
        pq_write(Q, sp, p, c, old + params.alpha * (model.r[k] + params.gamma * value(Q, m) - old),
                 referee, counters)  # fig. 2, line 3
        if abs(Q[p, c] - old) > params.threshold:  # ours: "updated" (fig. 3, line 11) is a change above threshold
            # ours: queued with whether V(p) rose by more than threshold: by
            # Q(p, c) - v_before where that is above 0 (a lower Q(p, c) cannot raise it)
            q_tail = push(pairs, q_head, q_tail, p, c, Q[p, c] - v_before > params.threshold)
        k = model.link[k]
    return q_tail


@njit(cache=True, inline="always")
def push(pairs, q_head, q_tail, s, a, raised):
    """Append (s, a, raised) to the FIFO queue."""
    mask = pairs.shape[0] - 1
    if q_tail - q_head > mask:
        raise RuntimeError("PQ propagation queue overflowed")
    slot = q_tail & mask
    pairs[slot, 0], pairs[slot, 1], pairs[slot, 2] = s, a, raised
    return q_tail + 1


# --- figure 3: one real step ------------------------------------------------

@njit(cache=True, inline="always")
def pq_update(Q, s, a, r, s2, params, sp, model, referee, counters, queue):
    """Figure 3, lines 6 to 12, after the real step (s, a, r, s')."""
    pairs, rose = queue.pairs, queue.rose
    # ours: one step of Q-learning (eq. 1) before the queue, and the experience remembered
    v_before = value(Q, s)
    pq_write(Q, sp, s, a, Q[s, a] + params.alpha * (r + params.gamma * value(Q, s2) - Q[s, a]), referee, counters)
    if s2 >= 0:
        remember(model, s2, s, a, r)
    # fig. 3, line 6; ours: the queue holds (state, action, raised)
    q_head, q_tail = 0, push(pairs, 0, 0, s, a, value(Q, s) - v_before > params.threshold)
    while q_head < q_tail:  # fig. 3, lines 7 and 12
        slot = q_head & (pairs.shape[0] - 1)
        u, b, raised = pairs[slot, 0], pairs[slot, 1], pairs[slot, 2]  # fig. 3, line 8
        q_head += 1
        n_rose = 0
        if raised:  # fig. 3, line 9: u itself
            rose[0] = u
            n_rose = 1
        if params.spatial:  # ours: off for pq_tp
            n_rose = spatial_propagation(Q, sp, u, b, params.threshold, referee, counters, rose,
                                         n_rose)  # fig. 3, line 9
        if params.temporal:  # ours: off for pq_sp
            for k in range(n_rose):  # fig. 3, line 10; ours: in the order they rose (u first)
                q_tail = temporal_propagation(Q, sp, rose[k], params, model, referee, counters, pairs,
                                              q_head, q_tail)  # fig. 3, line 11
    # ours: the queue's slots ever used, its memory in use (each step starts at slot 0)
    queue.peak[0] = max(queue.peak[0], min(q_tail, pairs.shape[0]))


@kernel
def run_episodes(n_episodes, env, policy, script, Q, referee, counters, rng, params, sp, model, queue):
    """Figure 3 (Q = 0 at the run's start: the caller's)."""
    for ep in range(n_episodes):  # fig. 3, line 1
        s, length, d, theta = episode_start(ep, env, rng, script)  # fig. 3, line 2
        s2 = s
        for t in range(length):  # fig. 3, line 3; ours: at most max_steps
            a = next_action(Q, s, ep, t, policy, rng, script)  # fig. 3, line 4: the regime's policy, or the script's
            s2, r, d, theta = env_step(s, a, d, theta, env, rng)  # fig. 3, line 5
            count_step(s, referee, counters)  # ours: the counters
            pq_update(Q, s, a, r, s2, params, sp, model, referee, counters, queue)  # fig. 3, lines 6 to 12
            if s2 < 0 or env.terminal[s2]:  # fig. 3, line 14
                break
            s = s2  # fig. 3, line 13
        count_end(s2, env, counters)  # ours: the counters


class Learner:
    """The arrays of one PQ learner; `episodes` advances it."""

    def __init__(self, task, params):
        S, A = task.next.shape
        grid = task.grid
        self.task, self.p = task, params
        self.rho = reducing_factors(params["beta"], grid.n_d, grid.n_theta)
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

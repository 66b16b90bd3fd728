"""PQ-learning, section 2.2 of the paper (figures 1-3; docs/method.md, "PQ-learning").

At every real step: the one-step Q-learning update (eq. 1), the experience is
remembered as a predecessor of the next state, then a FIFO queue of
(state, action) pairs is worked off, each pop doing spatial propagation (fig. 1)
and temporal propagation (fig. 2) and queueing what temporal propagation changed.
"""
import numpy as np
from numba import njit

from pqrep.learners.common import (STEPS, env_step, episode_start, kernel, next_action, task_inputs, value,
                                   write)
from pqrep.learners.pq_spatial import (SEGMENT, SHIFT, TILED_FROM, promotable_layout, promotable_table, reach,  # noqa: F401
                                       reducing_factor, set_promotable, spatial_propagation)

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


# --- the experience model: every distinct (s, a, r) -> s' ever seen ----------
# One linked list of predecessors per state, in order of first sight.

def new_model(n_states: int, capacity: int) -> dict[str, np.ndarray]:
    return {
        "pred_head": np.full(n_states, -1, dtype=np.int64),
        "pred_tail": np.full(n_states, -1, dtype=np.int64),
        "pred_link": np.full(capacity, -1, dtype=np.int64),
        "pred_s": np.zeros(capacity, dtype=np.int64),
        "pred_a": np.zeros(capacity, dtype=np.int64),
        "pred_r": np.zeros(capacity, dtype=np.float64),
        "n_experiences": np.zeros(1, dtype=np.int64),
    }


def model_bytes(model: dict[str, np.ndarray]) -> int:
    """The model's memory in use: its per-state heads and the experiences stored."""
    per_experience = sum(model[k].itemsize for k in ("pred_link", "pred_s", "pred_a", "pred_r"))
    return (model["pred_head"].nbytes + model["pred_tail"].nbytes
            + per_experience * int(model["n_experiences"][0]))


@njit(cache=True, inline="always")
def remember(s2, s, a, r, head, tail, link, ps, pa, pr, n_exp):
    """Add (s, a, r) to the predecessors of s2 once."""
    k = head[s2]
    while k >= 0:
        if ps[k] == s and pa[k] == a and pr[k] == r:
            return
        k = link[k]
    k = n_exp[0]
    if k >= ps.shape[0]:
        raise RuntimeError("PQ experience model is full")
    ps[k], pa[k], pr[k] = s, a, r
    if head[s2] < 0:
        head[s2] = k
    else:
        link[tail[s2]] = k
    tail[s2] = k
    n_exp[0] = k + 1


@njit(cache=True, inline="always")
def pq_write(Q, promotable, cell, width, s, a, new, positive, counters):
    """A counted write of Q(s, a) (s is never terminal here), mirrored in the
    promotable table."""
    write(Q, s, a, new, positive, counters)
    set_promotable(promotable, a, cell[s], new if new >= 0.0 else np.inf, width >> SHIFT)


# --- figure 2: temporal propagation -----------------------------------------

@njit(cache=True, inline="always")
def temporal_propagation(Q, promotable, cell, width, m, alpha, gamma, threshold, head, link,
                         ps, pa, pr, positive, counters, queue, q_head, q_tail):
    """Replay every remembered predecessor (p, c, r) of m against the new V(m);
    queue (p, c) when its value moved by more than threshold."""
    k = head[m]
    while k >= 0:
        p, c = ps[k], pa[k]
        old, v_before = Q[p, c], value(Q, p)
        pq_write(Q, promotable, cell, width, p, c,
                 old + alpha * (pr[k] + gamma * value(Q, m) - old), positive, counters)
        if abs(Q[p, c] - old) > threshold:
            # V(p) rose by Q(p, c) - v_before when that is positive (a lower
            # Q(p, c) cannot raise it)
            q_tail = push(queue, q_head, q_tail, p, c, Q[p, c] - v_before > threshold)
        k = link[k]
    return q_tail


@njit(cache=True, inline="always")
def push(queue, q_head, q_tail, s, a, v_rose):
    """Append to the FIFO queue, a ring buffer of 2**k slots indexed by
    ever-growing head and tail counters."""
    mask = queue.shape[0] - 1
    if q_tail - q_head > mask:
        raise RuntimeError("PQ propagation queue overflowed")
    slot = q_tail & mask
    queue[slot, 0], queue[slot, 1], queue[slot, 2] = s, a, v_rose
    return q_tail + 1


# --- figure 3: one real step ------------------------------------------------

@njit(cache=True, inline="always")
def pq_update(Q, s, a, r, s2, alpha, gamma, threshold, spatial, temporal,
              promotable, cell, state, width, rho, head, tail, link, ps, pa, pr, n_exp,
              positive, counters, queue, rose, open_segments, peak_queue):
    # 1. one-step Q-learning, eq. 1
    v_before = value(Q, s)
    pq_write(Q, promotable, cell, width, s, a,
             Q[s, a] + alpha * (r + gamma * value(Q, s2) - Q[s, a]), positive, counters)
    # 2. remember the experience
    if s2 >= 0:
        remember(s2, s, a, r, head, tail, link, ps, pa, pr, n_exp)
    # 3. the propagation queue
    q_head, q_tail = 0, push(queue, 0, 0, s, a, value(Q, s) - v_before > threshold)
    while q_head < q_tail:
        slot = q_head & (queue.shape[0] - 1)
        u, b, u_rose = queue[slot, 0], queue[slot, 1], queue[slot, 2]
        q_head += 1
        n_rose = 0
        if u_rose:
            rose[0] = u
            n_rose = 1
        if spatial:
            n_rose = spatial_propagation(Q, promotable, cell, state, width, u, b, rho,
                                         threshold, counters, rose, n_rose, open_segments)
        if temporal:
            for k in range(n_rose):
                q_tail = temporal_propagation(Q, promotable, cell, width, rose[k], alpha, gamma,
                                             threshold, head, link, ps, pa, pr, positive,
                                             counters, queue, q_head, q_tail)
    # the queue's slots ever used: its memory in use (each step starts at slot 0)
    peak_queue[0] = max(peak_queue[0], min(q_tail, queue.shape[0]))


@kernel
def run_episodes(n_episodes, nxt, reward, outcomes, terminal, starts, max_steps, world,
                 regime, epsilon, teacher, alpha, gamma, threshold, spatial, temporal,
                 rho, promotable, cell, state, width, head, tail, link, ps, pa, pr, n_exp, Q, positive,
                 counters, rng, queue, rose, open_segments, peak_queue, script_starts, script_actions,
                 script_offsets):
    for ep in range(n_episodes):
        s, length, d, theta = episode_start(ep, starts, terminal, world, rng, script_starts,
                                            script_offsets, max_steps)
        for t in range(length):
            a = next_action(Q, s, ep, t, regime, epsilon, teacher, rng,
                            script_actions, script_offsets)
            s2, r, d, theta = env_step(s, a, d, theta, nxt, reward, outcomes, world, rng)
            counters[STEPS] += 1
            pq_update(Q, s, a, r, s2, alpha, gamma, threshold, spatial, temporal,
                      promotable, cell, state, width, rho, head, tail, link, ps, pa, pr,
                      n_exp, positive, counters, queue, rose, open_segments, peak_queue)
            if s2 < 0 or terminal[s2]:
                break
            s = s2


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
        self.model = new_model(S, S * A * task.outcomes_per_pair)
        # 2**k >= 8 S A slots, and at least 2**18: far more than a step has ever
        # queued at once (a small stochastic task's cycles queue 20,000 pairs
        # of its 256: FrozenLake slippery); an overflow raises rather than loses work
        self.queue = np.zeros((1 << max(int(8 * S * A + 1024).bit_length(), 18), 3), dtype=np.int64)
        self.rose = np.zeros(self.rho.size + 1, dtype=np.int64)
        self.peak_queue = np.zeros(1, dtype=np.int64)
        self.promotable = self.promotable_table(np.zeros((S, A)))

    def promotable_table(self, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return promotable_table(Q, self.task.terminal, self.cell, self.height, self.width,
                                self.rho.shape[0] // 2)

    def episodes(self, n: int, Q: np.ndarray, positive: np.ndarray, counters: np.ndarray, rng: np.ndarray,
                 regime: int, epsilon: float, teacher: np.ndarray, script: tuple) -> None:
        t, p, m = self.task, self.p, self.model
        self.promotable = self.promotable_table(Q)  # Q is the caller's: it may have been set
        run_episodes(n, *task_inputs(t, regime, epsilon, teacher), p["alpha"], p["gamma"],
                     p["threshold"], p["spatial"], p["temporal"], self.rho,
                     self.promotable, self.cell, self.state, self.width,
                     m["pred_head"], m["pred_tail"], m["pred_link"], m["pred_s"], m["pred_a"],
                     m["pred_r"], m["n_experiences"], Q, positive, counters, rng,
                     self.queue, self.rose, self.open_segments, self.peak_queue, *script)

    def memory_bytes(self) -> int:
        """Bytes in use besides Q: the model's per-state heads and the
        experiences stored, the queue's slots ever used, the neighbourhood and
        the promotable table beside Q with its minima."""
        return (model_bytes(self.model) + self.queue[0].nbytes * int(self.peak_queue[0])
                + self.rho.nbytes + self.rose.nbytes + self.cell.nbytes + self.state.nbytes
                + self.open_segments.nbytes + sum(a.nbytes for a in self.promotable))

"""Prioritized sweeping, Moore & Atkeson (1993); Sutton & Barto (2018)
section 8.4, deterministic model (docs/method.md, "Baselines beyond the paper").

Every real step: the model remembers (r, s') for (s, a) and (s, a) as a
predecessor of s'; (s, a) enters the priority queue with priority
|r + gamma V(s') - Q(s, a)| when that exceeds the threshold; then up to n
pairs (n < 0: until the queue is empty) are popped, backed up from the model,
and their predecessors re-prioritised.  The queue is an indexed max-heap: a
pair already queued keeps the higher of its two priorities; equal priorities
pop in the order of the pair's id s * 4 + a.
"""
import numpy as np
from numba import njit

from pqrep.learners.common import (BACKUPS, DECREASES, STEPS, env_step, episode_start, kernel, next_action,
                                   task_inputs, value)
from pqrep.learners.pq import model_bytes, new_model, remember

# What the workflow knows of this learner (pqrep.learners.registry reads it
# without importing this file).  1e999 is the literal of infinity (YAML: .inf).
LEARNER = {
    "family": "psweep",
    "description": "prioritized sweeping, Sutton & Barto (2018) 8.4 (docs/method.md, Baselines beyond the paper)",
    "params": {
        "alpha": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.5},
        "n": {"anyOf": [{"type": "integer", "minimum": 1}, {"const": 1e999}], "default": 10,
              "description": "backups per real step; .inf: until the queue is empty"},
        "threshold": {"type": "number", "exclusiveMinimum": 0, "default": 0.001},
    },
    "algos": {"psweep": {"label": "prioritized sweeping", "colour": "tab:brown"}},
}


@njit(cache=True, inline="always")
def before(i, j, keys, pri):
    """Heap order: higher priority first, then the lower pair id."""
    return pri[i] > pri[j] or (pri[i] == pri[j] and keys[i] < keys[j])


@njit(cache=True, inline="always")
def swap(i, j, keys, pri, pos):
    keys[i], keys[j] = keys[j], keys[i]
    pri[i], pri[j] = pri[j], pri[i]
    pos[keys[i]], pos[keys[j]] = i, j


@njit(cache=True, inline="always")
def sift_up(i, keys, pri, pos):
    while i > 0 and before(i, (i - 1) // 2, keys, pri):
        swap(i, (i - 1) // 2, keys, pri, pos)
        i = (i - 1) // 2


@njit(cache=True, inline="always")
def sift_down(i, size, keys, pri, pos):
    while True:
        best, left = i, 2 * i + 1
        if left < size and before(left, best, keys, pri):
            best = left
        if left + 1 < size and before(left + 1, best, keys, pri):
            best = left + 1
        if best == i:
            return
        swap(i, best, keys, pri, pos)
        i = best


@njit(cache=True, inline="always")
def insert(k, p, size, keys, pri, pos):
    """Queue pair k with priority p, or raise its priority to p; returns the size."""
    i = pos[k]
    if i >= 0:
        if p > pri[i]:
            pri[i] = p
            sift_up(i, keys, pri, pos)
        return size
    keys[size], pri[size], pos[k] = k, p, size
    sift_up(size, keys, pri, pos)
    return size + 1


@njit(cache=True, inline="always")
def pop(size, keys, pri, pos):
    k = keys[0]
    pos[k] = -1
    size -= 1
    if size > 0:
        keys[0], pri[0] = keys[size], pri[size]
        pos[keys[0]] = 0
        sift_down(0, size, keys, pri, pos)
    return k, size


@kernel
def run_episodes(n_episodes, nxt, reward, outcomes, terminal, starts, max_steps, world,
                 regime, epsilon, teacher, alpha, gamma, n_backups, threshold,
                 model_r, model_next, head, tail, link, ps, pa, pr, n_exp,
                 keys, pri, pos, size_arr, Q, positive, counters, rng,
                 script_starts, script_actions, script_offsets):
    size = size_arr[0]
    A = Q.shape[1]
    for ep in range(n_episodes):
        s, length, d, theta = episode_start(ep, starts, terminal, world, rng, script_starts,
                                            script_offsets, max_steps)
        for t in range(length):
            a = next_action(Q, s, ep, t, regime, epsilon, teacher, rng, script_actions, script_offsets)
            s2, r, d, theta = env_step(s, a, d, theta, nxt, reward, outcomes, world, rng)
            counters[STEPS] += 1
            model_r[s, a], model_next[s, a] = r, s2  # (d) Model(S, A) <- R, S'
            if s2 >= 0:
                remember(s2, s, a, r, head, tail, link, ps, pa, pr, n_exp)
            p = abs(r + gamma * value(Q, s2) - Q[s, a])  # (e)
            if p > threshold:  # (f)
                size = insert(s * A + a, p, size, keys, pri, pos)
            done = 0
            while size > 0 and (n_backups < 0 or done < n_backups):  # (g)
                k, size = pop(size, keys, pri, pos)
                u, b = k // A, k % A
                new = Q[u, b] + alpha * (model_r[u, b] + gamma * value(Q, model_next[u, b]) - Q[u, b])
                counters[DECREASES] += new < Q[u, b] and positive[u, b]
                Q[u, b] = new
                counters[BACKUPS] += 1
                done += 1
                j = head[u]  # every (s_bar, a_bar) predicted to lead to u
                while j >= 0:
                    p = abs(pr[j] + gamma * value(Q, u) - Q[ps[j], pa[j]])
                    if p > threshold:
                        size = insert(ps[j] * A + pa[j], p, size, keys, pri, pos)
                    j = link[j]
            if s2 < 0 or terminal[s2]:
                break
            s = s2
    size_arr[0] = size


class Learner:
    """The arrays of one prioritized-sweeping learner; `episodes` advances it."""

    def __init__(self, task, params):
        S, A = task.next.shape
        self.task, self.p = task, params
        self.n = -1 if params["n"] == float("inf") else int(params["n"])
        self.model_r = np.zeros((S, A))
        self.model_next = np.zeros((S, A), dtype=np.int64)
        self.model = new_model(S, S * A * task.outcomes_per_pair)
        self.keys = np.zeros(S * A, dtype=np.int64)
        self.pri = np.zeros(S * A)
        self.pos = np.full(S * A, -1, dtype=np.int64)
        self.size = np.zeros(1, dtype=np.int64)

    def episodes(self, n: int, Q: np.ndarray, positive: np.ndarray, counters: np.ndarray, rng: np.ndarray,
                 regime: int, epsilon: float, teacher: np.ndarray, script: tuple) -> None:
        t, p, m = self.task, self.p, self.model
        run_episodes(n, *task_inputs(t, regime, epsilon, teacher), p["alpha"], p["gamma"], self.n, p["threshold"],
                     self.model_r, self.model_next, m["pred_head"], m["pred_tail"],
                     m["pred_link"], m["pred_s"], m["pred_a"], m["pred_r"], m["n_experiences"],
                     self.keys, self.pri, self.pos, self.size, Q, positive, counters, rng, *script)

    def memory_bytes(self) -> int:
        """Bytes in use besides Q: the model, its predecessor heads and the
        experiences stored, and the priority queue (a heap over (s, a))."""
        return (self.model_r.nbytes + self.model_next.nbytes + model_bytes(self.model)
                + self.keys.nbytes + self.pri.nbytes + self.pos.nbytes)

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
from typing import NamedTuple

import numpy as np
from numba import njit

from pqrep.jit import kernel
from pqrep.learners.common import (Referee, Script, count_end, count_step, episode_start, next_action,
                                   task_inputs, value)
from pqrep.learners.model import backup, new_predecessors, predecessors_bytes, remember
from pqrep.tasks.dynamics import env_step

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


class Params(NamedTuple):
    alpha: float
    gamma: float
    n: int  # backups per real step; -1: until the queue is empty
    threshold: float


class Heap(NamedTuple):
    """The priority queue: an indexed max-heap of pair ids s * A + a."""
    keys: np.ndarray  # int64 [S A]: the pair at each heap slot
    pri: np.ndarray  # float64 [S A]: its priority
    pos: np.ndarray  # int64 [S A]: each pair's slot, -1 when not queued
    size: np.ndarray  # int64 [1]: the pairs queued


@njit(cache=True, inline="always")
def before(i, j, heap):
    """Heap order: higher priority first, then the lower pair id."""
    return heap.pri[i] > heap.pri[j] or (heap.pri[i] == heap.pri[j] and heap.keys[i] < heap.keys[j])


@njit(cache=True, inline="always")
def swap(i, j, heap):
    keys, pri, pos = heap.keys, heap.pri, heap.pos
    keys[i], keys[j] = keys[j], keys[i]
    pri[i], pri[j] = pri[j], pri[i]
    pos[keys[i]], pos[keys[j]] = i, j


@njit(cache=True, inline="always")
def sift_up(i, heap):
    while i > 0 and before(i, (i - 1) // 2, heap):
        swap(i, (i - 1) // 2, heap)
        i = (i - 1) // 2


@njit(cache=True, inline="always")
def sift_down(i, size, heap):
    while True:
        best, left = i, 2 * i + 1
        if left < size and before(left, best, heap):
            best = left
        if left + 1 < size and before(left + 1, best, heap):
            best = left + 1
        if best == i:
            return
        swap(i, best, heap)
        i = best


@njit(cache=True, inline="always")
def insert(k, p, size, heap):
    """Queue pair k with priority p, or raise its priority to p; returns the size."""
    i = heap.pos[k]
    if i >= 0:
        if p > heap.pri[i]:
            heap.pri[i] = p
            sift_up(i, heap)
        return size
    heap.keys[size], heap.pri[size], heap.pos[k] = k, p, size
    sift_up(size, heap)
    return size + 1


@njit(cache=True, inline="always")
def pop(size, heap):
    keys, pri, pos = heap.keys, heap.pri, heap.pos
    k = keys[0]
    pos[k] = -1
    size -= 1
    if size > 0:
        keys[0], pri[0] = keys[size], pri[size]
        pos[keys[0]] = 0
        sift_down(0, size, heap)
    return k, size


@kernel
def run_episodes(n_episodes, env, policy, script, Q, referee, counters, rng, params, model, preds, heap):
    """`model` (r, next): Model(S, A); `preds`: the predecessor model."""
    gamma, threshold = params.gamma, params.threshold
    model_r, model_next = model
    size = heap.size[0]
    A = Q.shape[1]
    for ep in range(n_episodes):
        s, length, d, theta = episode_start(ep, env, rng, script)
        s2 = s
        for t in range(length):
            a = next_action(Q, s, ep, t, policy, rng, script)
            s2, r, d, theta = env_step(s, a, d, theta, env, rng)
            count_step(s, referee, counters)
            model_r[s, a], model_next[s, a] = r, s2  # (d) Model(S, A) <- R, S'
            if s2 >= 0:
                remember(preds, s2, s, a, r)
            p = abs(r + gamma * value(Q, s2) - Q[s, a])  # (e)
            if p > threshold:  # (f)
                size = insert(s * A + a, p, size, heap)
            done = 0
            while size > 0 and (params.n < 0 or done < params.n):  # (g)
                k, size = pop(size, heap)
                u, b = k // A, k % A
                backup(Q, u, b, model_r[u, b], model_next[u, b], params.alpha, gamma, referee, counters)
                done += 1
                j = preds.head[u]  # every (s_bar, a_bar) predicted to lead to u
                while j >= 0:
                    p = abs(preds.r[j] + gamma * value(Q, u) - Q[preds.s[j], preds.a[j]])
                    if p > threshold:
                        size = insert(preds.s[j] * A + preds.a[j], p, size, heap)
                    j = preds.link[j]
            if s2 < 0 or env.terminal[s2]:
                break
            s = s2
        count_end(s2, env, counters)
    heap.size[0] = size


class Learner:
    """The arrays of one prioritized-sweeping learner; `episodes` advances it."""

    def __init__(self, task, params):
        S, A = task.next.shape
        self.task, self.p = task, params
        self.n = -1 if params["n"] == float("inf") else int(params["n"])
        self.model_r = np.zeros((S, A))
        self.model_next = np.zeros((S, A), dtype=np.int64)
        self.model = new_predecessors(S, S * A * task.outcomes_per_pair)
        self.keys = np.zeros(S * A, dtype=np.int64)
        self.pri = np.zeros(S * A)
        self.pos = np.full(S * A, -1, dtype=np.int64)
        self.size = np.zeros(1, dtype=np.int64)

    def episodes(self, n: int, Q: np.ndarray, referee: Referee, counters: np.ndarray, rng: np.ndarray,
                 regime: int, epsilon: float, teacher: np.ndarray, script: tuple) -> None:
        p = self.p
        run_episodes(n, *task_inputs(self.task, regime, epsilon, teacher), Script(*script), Q, referee,
                     counters, rng, Params(float(p["alpha"]), float(p["gamma"]), self.n, float(p["threshold"])),
                     (self.model_r, self.model_next), self.model, Heap(self.keys, self.pri, self.pos, self.size))

    def memory_bytes(self) -> int:
        """Bytes in use besides Q: the model, its predecessor heads and the
        experiences stored, and the priority queue (a heap over (s, a))."""
        return (self.model_r.nbytes + self.model_next.nbytes + predecessors_bytes(self.model)
                + self.keys.nbytes + self.pri.nbytes + self.pos.nbytes)

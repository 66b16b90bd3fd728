"""Dyna-Q, Sutton & Barto (2018) section 8.2 (docs/method.md, "Baselines beyond the paper"), deterministic model.

Every real step: one-step Q-learning (eq. 1), the model remembers (r, s') for
(s, a), then n planning updates, each on a previously observed state chosen
uniformly and an action previously taken in it chosen uniformly.
"""
import numpy as np
from numba import njit

from pqrep.learners.common import (BACKUPS, DECREASES, STEPS, env_step, episode_start, kernel, next_action,
                                   randint, task_inputs, value)

# What the workflow knows of this learner (pqrep.learners.registry reads it
# without importing this file).
LEARNER = {
    "family": "dyna_q",
    "description": "Dyna-Q, Sutton & Barto (2018) 8.2 (docs/method.md, Baselines beyond the paper)",
    "params": {
        "alpha": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.5},
        "n": {"type": "integer", "minimum": 1, "default": 10, "description": "planning updates per real step"},
    },
    "algos": {"dyna_q": {"label": "Dyna-Q", "colour": "tab:green"}},
}


@njit(cache=True, inline="always")
def q_update(Q, s, a, r, s2, alpha, gamma, positive, counters):
    new = Q[s, a] + alpha * (r + gamma * value(Q, s2) - Q[s, a])
    counters[DECREASES] += new < Q[s, a] and positive[s, a]
    Q[s, a] = new
    counters[BACKUPS] += 1


@njit(cache=True, inline="always")
def remember(s, a, r, s2, model_r, model_next, taken, observed, n_observed):
    """Model(s, a) <- r, s'; keep the list of observed states and the actions taken in each."""
    if taken[s] == 0:
        observed[n_observed] = s
        n_observed += 1
    taken[s] |= 1 << a
    model_r[s, a], model_next[s, a] = r, s2
    return n_observed


@njit(cache=True, inline="always")
def random_taken_action(taken_bits, rng, n_actions):
    count = 0
    for b in range(n_actions):
        count += (taken_bits >> b) & 1
    k = randint(rng, count)
    for b in range(n_actions):
        if (taken_bits >> b) & 1:
            if k == 0:
                return b
            k -= 1
    return 0  # not reached


@kernel
def run_episodes(n_episodes, nxt, reward, outcomes, terminal, starts, max_steps, world,
                 regime, epsilon, teacher, alpha, gamma, n_planning,
                 model_r, model_next, taken, observed, n_observed_arr,
                 Q, positive, counters, rng, script_starts, script_actions, script_offsets):
    n_observed = n_observed_arr[0]
    for ep in range(n_episodes):
        s, length, d, theta = episode_start(ep, starts, terminal, world, rng, script_starts,
                                            script_offsets, max_steps)
        for t in range(length):
            a = next_action(Q, s, ep, t, regime, epsilon, teacher, rng, script_actions, script_offsets)
            s2, r, d, theta = env_step(s, a, d, theta, nxt, reward, outcomes, world, rng)
            counters[STEPS] += 1
            q_update(Q, s, a, r, s2, alpha, gamma, positive, counters)  # (d) direct RL
            n_observed = remember(s, a, r, s2, model_r, model_next, taken, observed, n_observed)  # (e)
            for _ in range(n_planning):  # (f) planning
                ps = observed[randint(rng, n_observed)]
                pa = random_taken_action(taken[ps], rng, Q.shape[1])
                q_update(Q, ps, pa, model_r[ps, pa], model_next[ps, pa], alpha, gamma, positive, counters)
            if s2 < 0 or terminal[s2]:
                break
            s = s2
    n_observed_arr[0] = n_observed


class Learner:
    """The arrays of one Dyna-Q learner; `episodes` advances it."""

    def __init__(self, task, params):
        S, A = task.next.shape
        self.task, self.p = task, params
        self.model_r = np.zeros((S, A))
        self.model_next = np.zeros((S, A), dtype=np.int64)
        self.taken = np.zeros(S, dtype=np.int64)  # bit b: action b was taken in s
        self.observed = np.zeros(S, dtype=np.int64)
        self.n_observed = np.zeros(1, dtype=np.int64)

    def episodes(self, n: int, Q: np.ndarray, positive: np.ndarray, counters: np.ndarray, rng: np.ndarray,
                 regime: int, epsilon: float, teacher: np.ndarray, script: tuple) -> None:
        t, p = self.task, self.p
        run_episodes(n, *task_inputs(t, regime, epsilon, teacher), p["alpha"], p["gamma"], p["n"], self.model_r,
                     self.model_next, self.taken, self.observed, self.n_observed, Q, positive,
                     counters, rng, *script)

    def memory_bytes(self) -> int:
        """Bytes in use besides Q: the model and the observed states."""
        return (self.model_r.nbytes + self.model_next.nbytes + self.taken.nbytes
                + self.observed.nbytes)

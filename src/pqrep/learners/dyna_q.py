"""Dyna-Q, Sutton & Barto (2018) section 8.2 (docs/method.md, "Baselines beyond the paper"), deterministic model.

Every real step: one-step Q-learning (eq. 1), the model remembers (r, s') for
(s, a), then n planning updates, each on a previously observed state chosen
uniformly and an action previously taken in it chosen uniformly.
"""
from typing import NamedTuple

import numpy as np
from numba import njit

from pqrep.jit import kernel, randint
from pqrep.learners.common import Referee, Script, count_end, count_step, episode_start, next_action, task_inputs
from pqrep.learners.model import backup
from pqrep.tasks.dynamics import env_step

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


class Params(NamedTuple):
    alpha: float
    gamma: float
    n: int  # planning updates per real step


class Model(NamedTuple):
    """Model(s, a) = (r, s'), and the states observed with the actions taken in each."""
    r: np.ndarray  # float64 [S, A]
    next: np.ndarray  # int64 [S, A]
    taken: np.ndarray  # int64 [S]: bit b, action b was taken in s
    observed: np.ndarray  # int64 [S]: the states observed, in order of first visit
    n_observed: np.ndarray  # int64 [1]


@njit(cache=True, inline="always")
def remember(model, s, a, r, s2, n_observed):
    """Model(s, a) <- r, s'; keep the list of observed states and the actions taken in each."""
    if model.taken[s] == 0:
        model.observed[n_observed] = s
        n_observed += 1
    model.taken[s] |= 1 << a
    model.r[s, a], model.next[s, a] = r, s2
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
def run_episodes(n_episodes, env, policy, script, Q, referee, counters, rng, params, model):
    alpha, gamma = params.alpha, params.gamma
    n_observed = model.n_observed[0]
    for ep in range(n_episodes):
        s, length, d, theta = episode_start(ep, env, rng, script)
        s2 = s
        for t in range(length):
            a = next_action(Q, s, ep, t, policy, rng, script)
            s2, r, d, theta = env_step(s, a, d, theta, env, rng)
            count_step(s, referee, counters)
            backup(Q, s, a, r, s2, alpha, gamma, referee, counters)  # (d) direct RL
            n_observed = remember(model, s, a, r, s2, n_observed)  # (e)
            for _ in range(params.n):  # (f) planning
                ps = model.observed[randint(rng, n_observed)]
                pa = random_taken_action(model.taken[ps], rng, Q.shape[1])
                backup(Q, ps, pa, model.r[ps, pa], model.next[ps, pa], alpha, gamma, referee, counters)
            if s2 < 0 or env.terminal[s2]:
                break
            s = s2
        count_end(s2, env, counters)
    model.n_observed[0] = n_observed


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

    def episodes(self, n: int, Q: np.ndarray, referee: Referee, counters: np.ndarray, rng: np.ndarray,
                 regime: int, epsilon: float, teacher: np.ndarray, script: tuple) -> None:
        p = self.p
        run_episodes(n, *task_inputs(self.task, regime, epsilon, teacher), Script(*script), Q, referee,
                     counters, rng, Params(float(p["alpha"]), float(p["gamma"]), int(p["n"])),
                     Model(self.model_r, self.model_next, self.taken, self.observed, self.n_observed))

    def memory_bytes(self) -> int:
        """Bytes in use besides Q: the model and the observed states."""
        return (self.model_r.nbytes + self.model_next.nbytes + self.taken.nbytes
                + self.observed.nbytes)

"""Watkins's Q(lambda), the paper's baseline (reference [4]; SPEC 3.2).

Sutton & Barto (1998), figure 7.14, with replacing traces (section 7.8: the
trace of the taken pair is set to 1 and those of the state's other actions to 0).
Options: accumulating traces (e <- e + 1), and `naive` (traces never cut after
an exploratory action, Peng-style credit without the correction).
"""
import numpy as np
from numba import njit

from pqrep.learners.common import (BACKUPS, DECREASES, N_ACTIONS, STEPS, env_step, episode_start,
                                   kernel, next_action, start_situation, value)

REPLACING, ACCUMULATING = 0, 1
TRACE_CODES = {"replacing": REPLACING, "accumulating": ACCUMULATING}


@njit(cache=True, inline="always")
def listed_pair(traced, k):
    """(s, a) of the k-th listed pair, kept as s * N_ACTIONS + a."""
    return traced[k] // N_ACTIONS, traced[k] % N_ACTIONS


@njit(cache=True, inline="always")
def clear_traces(e, traced, in_trace, n_traced):
    """Zero the traces of the n_traced listed pairs and empty the list."""
    for k in range(n_traced):
        x, b = listed_pair(traced, k)
        e[x, b] = 0.0
        in_trace[x, b] = False
    return 0


@kernel
def run_episodes(n_episodes, nxt, reward, terminal, nonterminal, max_steps, world,
                 regime, epsilon, teacher, alpha, gamma, lam, trace, naive,
                 Q, positive, counters, rng, e, traced, in_trace,
                 script_starts, script_actions, script_offsets):
    """Figure 7.14 of Sutton & Barto.  The pairs with a trace are listed in
    traced[:n_traced] (as s * N_ACTIONS + a), so an update visits only them."""
    steps, backups, decreases = 0, 0, 0  # kept local: array counters cost 30 ns a write
    for ep in range(n_episodes):
        n_traced = 0
        s, length = episode_start(ep, nonterminal, rng, script_starts, script_offsets, max_steps)
        d, theta = start_situation(s, world, rng)
        a = next_action(Q, s, ep, 0, regime, epsilon, teacher, rng, script_actions, script_offsets)
        for t in range(length):
            # take action a, observe r, s'
            s2, r, d, theta = env_step(s, a, d, theta, nxt, reward, world, rng)
            steps += 1
            done = s2 < 0 or terminal[s2] or t + 1 == length
            v2 = value(Q, s2)  # = Q(s', a*), a* <- argmax_b Q(s', b)
            # choose a' from s'; it is a* (a' if it ties) exactly when Q(s', a') = V(s')
            a2, greedy = -1, False
            if not done:
                a2 = next_action(Q, s2, ep, t + 1, regime, epsilon, teacher, rng,
                                 script_actions, script_offsets)
                greedy = Q[s2, a2] == v2
            # delta <- r + gamma Q(s', a*) - Q(s, a)
            delta = r + gamma * v2 - Q[s, a]
            if trace == REPLACING:
                for b in range(N_ACTIONS):
                    e[s, b] = 0.0  # a pair zeroed here stays listed, skipped below
                e[s, a] = 1.0
            else:
                e[s, a] += 1.0
            if not in_trace[s, a]:
                in_trace[s, a] = True
                traced[n_traced] = s * N_ACTIONS + a
                n_traced += 1
            # for all traced (s, a): Q <- Q + alpha delta e
            for k in range(n_traced):
                x, b = listed_pair(traced, k)
                if e[x, b] != 0.0:  # a counted write, as common.write
                    new = Q[x, b] + alpha * delta * e[x, b]
                    decreases += new < Q[x, b] and positive[x, b]
                    Q[x, b] = new
                    backups += 1
            if done:
                clear_traces(e, traced, in_trace, n_traced)
                break
            # traces decay after a greedy action, are cut after an exploratory one
            if naive or greedy:
                for k in range(n_traced):
                    x, b = listed_pair(traced, k)
                    e[x, b] *= gamma * lam
            else:
                n_traced = clear_traces(e, traced, in_trace, n_traced)
            s, a = s2, a2
    counters[STEPS] += steps
    counters[BACKUPS] += backups
    counters[DECREASES] += decreases


class Learner:
    """The arrays of one Q(lambda) learner; `episodes` advances it."""

    def __init__(self, task, params):
        S, A = task.next.shape
        self.task, self.p = task, params
        self.trace = TRACE_CODES[params["trace"]]
        self.e = np.zeros((S, A), dtype=np.float64)
        self.traced = np.zeros(S * A, dtype=np.int64)  # the pairs with a trace, s * A + a
        self.in_trace = np.zeros((S, A), dtype=bool)

    def episodes(self, n, Q, positive, counters, rng, regime, epsilon, teacher, script):
        t, p = self.task, self.p
        run_episodes(n, t.next, t.reward, t.terminal, t.nonterminal, t.max_steps, t.world(),
                     regime, epsilon, teacher, p["alpha"], p["gamma"], p["lambda"],
                     self.trace, p["naive"], Q, positive, counters, rng,
                     self.e, self.traced, self.in_trace, *script)

    def memory_bytes(self):
        """Bytes in use besides Q: the traces and the list of traced pairs."""
        return self.e.nbytes + self.traced.nbytes + self.in_trace.nbytes

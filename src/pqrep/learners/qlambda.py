"""Watkins's Q(lambda), the paper's baseline (reference [4]; docs/method.md, "Q(λ)").

Sutton & Barto (1998), figure 7.14, with replacing traces (section 7.8: the
trace of the taken pair is set to 1 and those of the state's other actions to 0).
Options: accumulating traces (e <- e + 1), and `naive` (traces never cut after
an exploratory action, Peng-style credit without the correction).
"""
from typing import NamedTuple

import numpy as np
from numba import njit

from pqrep.jit import at, flat, kernel
from pqrep.learners.common import (BACKUPS, DECREASES, OVERSHOOTS, STEPS, TRACE_CUTS, VISITED, Referee, Script,
                                   count_astray, count_end, episode_start, next_action, overshoots, task_inputs,
                                   value)
from pqrep.tasks.dynamics import env_step

# What the workflow knows of this learner (pqrep.learners.registry reads it
# without importing this file).
LEARNER = {
    "family": "qlambda",
    "description": "Watkins's Q(lambda) (docs/method.md, Q(λ)); also used by q",
    "params": {
        "alpha": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.5},
        "lambda": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.9},
        "trace": {"enum": ["replacing", "accumulating"], "default": "replacing"},
        "naive": {"type": "boolean", "default": False},
    },
    "algos": {
        "qlambda": {"label": "Q(λ)", "colour": "tab:blue"},
        "q": {"fixes": {"lambda": 0.0}, "label": "Q", "colour": "tab:gray"},  # one-step Q-learning
    },
}

REPLACING, ACCUMULATING = 0, 1
TRACE_CODES = {"replacing": REPLACING, "accumulating": ACCUMULATING}


class Params(NamedTuple):
    alpha: float
    gamma: float
    lam: float  # lambda
    trace: int  # REPLACING or ACCUMULATING
    naive: bool  # traces never cut after an exploratory action


class Traces(NamedTuple):
    """The eligibility traces, flat: pair (s, a) is p = s * A + a.  The pairs
    with a trace are listed in traced[:n_traced], so an update visits only them."""
    e: np.ndarray  # float64 [S A]
    traced: np.ndarray  # uint64 [S A]
    in_trace: np.ndarray  # bool [S A]


@njit(cache=True, inline="always")
def update(Q_pairs, e, referee, p, step, backups, decreases, n_over, counters, A):
    """Q(p) <- Q(p) + step e(p), with the counters of model.write (referee's
    arrays flat, as Q_pairs; the rare counts of common.count_astray, by the
    pair's state p // A, straight into `counters`).  A pair whose trace was
    zeroed is written unchanged (Q + 0 is Q) but not counted.  Selects, not
    branches: whether e(p) is 0 looks random."""
    old = Q_pairs[p]
    new = old + step * e[p]
    Q_pairs[p] = new
    lowered = (new < old) & referee.positive_optimum[p]
    over = overshoots(old, new, referee.ceiling[p])
    if lowered or over or old < 0.0:
        count_astray(p // A, old, new, lowered, over, referee, counters)
    return backups + (e[p] != 0.0), decreases + lowered, n_over + over


@kernel
def run_episodes(n_episodes, env, policy, script, Q, referee, counters, rng, params, traces, Q_pairs):
    """Figure 7.14 of Sutton & Barto.  The traces and the Q values they update
    are read pair by pair, flat: pair (s, a) is p = s * A + a in the traces,
    the referee's positive_optimum and ceiling, and Q_pairs (a 1-D view of Q).  An
    episode cut at max_steps (docs/method.md, "The task": no terminal reward)
    ends with an update that bootstraps from V(s'), as any other step, and no
    next action."""
    e, traced, in_trace = traces
    alpha, gamma, trace, naive = params.alpha, params.gamma, params.trace, params.naive
    visited = referee.visited
    # kept local: array counters cost 30 ns a write
    steps, backups, decreases, n_over, trace_cuts, n_visited = 0, 0, 0, 0, 0, 0
    decay = gamma * params.lam
    A = Q.shape[1]
    for ep in range(n_episodes):
        n_traced = 0
        s, length, d, theta = episode_start(ep, env, rng, script)
        a = next_action(Q, s, ep, 0, policy, rng, script)
        s2 = s
        for t in range(length):
            # take action a, observe r, s'
            s2, r, d, theta = env_step(s, a, d, theta, env, rng)
            steps += 1
            n_visited += not visited[at(s)]
            visited[at(s)] = True
            done = s2 < 0 or env.terminal[s2] or t + 1 == length
            v2 = value(Q, s2)  # = Q(s', a*), a* <- argmax_b Q(s', b)
            # choose a' from s'; it is a* (a' if it ties) exactly when Q(s', a') = V(s')
            a2, greedy = -1, False
            if not done:
                a2 = next_action(Q, s2, ep, t + 1, policy, rng, script)
                greedy = Q[at(s2), at(a2)] == v2
            row = at(s * A)
            pair = row + at(a)
            # delta <- r + gamma Q(s', a*) - Q(s, a)
            delta = r + gamma * v2 - Q_pairs[pair]
            if trace == REPLACING:
                for b in range(A):
                    e[row + at(b)] = 0.0  # a pair zeroed here stays listed
                e[pair] = 1.0
            else:
                e[pair] += 1.0
            if not in_trace[pair]:
                in_trace[pair] = True
                traced[n_traced] = pair
                n_traced += 1
            # for all traced (s, a): Q <- Q + alpha delta e; then the traces
            # decay after a greedy action and are cut after an exploratory one
            keep = not done and (naive or greedy)
            step = alpha * delta
            for k in range(n_traced):
                backups, decreases, n_over = update(Q_pairs, e, referee, traced[k], step, backups,
                                                    decreases, n_over, counters, A)
                if keep:
                    e[traced[k]] *= decay
                else:
                    e[traced[k]] = 0.0
                    in_trace[traced[k]] = False
            if not keep:
                n_traced = 0
            trace_cuts += not (done or naive or greedy)  # cut after an exploratory a'
            if done:
                break
            s, a = s2, a2
        count_end(s2, env, counters)
    counters[STEPS] += steps
    counters[BACKUPS] += backups
    counters[DECREASES] += decreases
    counters[OVERSHOOTS] += n_over
    counters[TRACE_CUTS] += trace_cuts
    counters[VISITED] += n_visited


class Learner:
    """The arrays of one Q(lambda) learner; `episodes` advances it."""

    def __init__(self, task, params):
        S, A = task.next.shape
        self.task, self.p = task, params
        self.trace = TRACE_CODES[params["trace"]]
        self.e = np.zeros(S * A, dtype=np.float64)  # flat: pair (s, a) is s * A + a
        self.traced = np.zeros(S * A, dtype=np.uint64)  # the pairs with a trace
        self.in_trace = np.zeros(S * A, dtype=bool)

    def episodes(self, n: int, Q: np.ndarray, referee: Referee, counters: np.ndarray, rng: np.ndarray,
                 regime: int, epsilon: float, teacher: np.ndarray, script: tuple) -> None:
        p = self.p
        flat_referee = Referee(flat(referee.positive_optimum), flat(referee.ceiling), referee.visited, referee.strayed)
        run_episodes(n, *task_inputs(self.task, regime, epsilon, teacher), Script(*script), Q, flat_referee,
                     counters, rng, Params(float(p["alpha"]), float(p["gamma"]), float(p["lambda"]), self.trace,
                                           bool(p["naive"])),
                     Traces(self.e, self.traced, self.in_trace), flat(Q))

    def memory_bytes(self) -> int:
        """Bytes in use besides Q: the traces and the list of traced pairs."""
        return self.e.nbytes + self.traced.nbytes + self.in_trace.nbytes

"""Pieces every learner kernel shares: the counters, the behaviour policy of
the two regimes (docs/method.md, "Regimes"), an episode's start and its
actions (drawn, or read from a script), and the groups of arguments every
kernel takes after the number of episodes:

    run_episodes(n_episodes, env, policy, script, Q, referee, counters, rng, ...)

env (pqrep.tasks.dynamics.Env) the task, policy the regime, script the
scripted experience (empty: draw from the behaviour policy), Q the values
learnt, referee what the counters are taken against (Referee: from Q*, read
only to count, never to learn), counters the int64 array of the run's counts
(slots STEPS ... VISITED, layout.RUN_COUNTERS's order), rng the random stream
(pqrep.jit).
"""
from typing import NamedTuple

import numpy as np
from numba import njit

from pqrep.jit import peek, randint, scaled, take
from pqrep.layout import RUN_COUNTERS
from pqrep.tasks import dynamics
from pqrep.tasks.dynamics import ground_start, start_situation
from pqrep.tasks.interface import Task, read_only
from pqrep.tasks.task import FAILURE, SUCCESS

SELF, DIRECTED = 0, 1  # regimes
# slots of the int64 counters array, in the order of the run's arrays of the same names
(STEPS, BACKUPS, DECREASES, OVERSHOOTS, SUCCESSES, FAILURES, CUTS, TRACE_CUTS, VISITED, STRAYED_STATES,
 NEGATIVES_RAISED) = range(len(RUN_COUNTERS))
N_COUNTERS = len(RUN_COUNTERS)
OVERSHOOT_TOL = 1e-9  # a value overshoots Q* > 0 above Q* + OVERSHOOT_TOL max(1, Q*)
# a flag of the regime code: explore among all four actions (docs/method.md, "Readings", explore
# "any"), not only the three other than the greedy or the teacher's
EXPLORE_ANY = 2


class Policy(NamedTuple):
    """The behaviour policy: its regime code (SELF or DIRECTED, with the
    EXPLORE_ANY flag), epsilon, and the teacher's pi* (read in `directed`)."""
    regime: int
    epsilon: float
    teacher: np.ndarray  # int64 [S], read-only


class Referee(NamedTuple):
    """What a run's counters are taken against and keep, never read to learn
    (docs/method.md, "Learners"): Q* enters a kernel only here."""
    positive_optimum: np.ndarray  # bool [S, A], read-only: Q*(s, a) > 0 (decreases)
    ceiling: np.ndarray  # float64 [S, A], read-only: Q* + OVERSHOOT_TOL max(1, Q*) where Q* > 0, else +inf
    visited: np.ndarray  # bool [S]: the states an action has been taken from in the run
    strayed: np.ndarray  # bool [S]: the states one of whose values with Q* > 0 was lowered or overshot


def referee_of(Q_true: np.ndarray) -> Referee:
    """The Referee of a run against the optimum Q_true (Q*, [S, A]); no state visited yet."""
    positive_optimum = Q_true > 0
    ceiling = np.where(positive_optimum, Q_true + OVERSHOOT_TOL * np.maximum(1.0, Q_true), np.inf)
    S = Q_true.shape[0]
    return Referee(read_only(positive_optimum), read_only(ceiling), np.zeros(S, dtype=bool), np.zeros(S, dtype=bool))


@njit(cache=True, inline="always")
def overshoots(old, new, ceiling):
    """1 when a write of old -> new raises a value and leaves it above its
    ceiling (above its optimum Q* > 0), else 0."""
    return (new > old) & (new > ceiling)


@njit(cache=True, inline="always")
def count_astray(s, old, new, lowered, over, referee, counters):
    """The rare counts of a write of old -> new at state s (claims 14 and
    18): s strays the first time one of its values with Q* > 0 is lowered or
    overshot; a value below 0 that rises is a negative raised."""
    if lowered or over:
        counters[STRAYED_STATES] += not referee.strayed[s]
        referee.strayed[s] = True
    if old < 0.0 and new > old:
        counters[NEGATIVES_RAISED] += 1


@njit(cache=True, inline="always")
def count_step(s, referee, counters):
    """A real step taken from s: counts it, and s as visited the first time."""
    counters[STEPS] += 1
    counters[VISITED] += not referee.visited[s]
    referee.visited[s] = True


@njit(cache=True, inline="always")
def count_end(s2, env, counters):
    """Count how an episode ended, from the state or outcome code s2 its last
    step reached: a success (the code SUCCESS or a terminal state), a failure
    (the code FAILURE), else cut at its length cap."""
    if s2 == SUCCESS or (s2 >= 0 and env.terminal[s2]):
        counters[SUCCESSES] += 1
    elif s2 == FAILURE:
        counters[FAILURES] += 1
    else:
        counters[CUTS] += 1


class Script(NamedTuple):
    """Scripted experience: episode e starts at starts[e] and takes
    actions[offsets[e]:offsets[e + 1]] (until the episode ends or is cut at
    max_steps); all empty when the behaviour policy acts."""
    starts: np.ndarray  # int64
    actions: np.ndarray  # int64
    offsets: np.ndarray  # int64


@njit(cache=True, inline="always")
def value(Q, s):
    """V(s) = max_a Q(s, a); outcome codes (s < 0) have value 0."""
    if s < 0:
        return 0.0
    v = Q[s, 0]
    for a in range(1, Q.shape[1]):
        if Q[s, a] > v:
            v = Q[s, a]
    return v


@njit(cache=True, inline="always")
def greedy_lowest(Q, s):
    """The greedy action, ties to the lowest index.  Selects, not branches:
    on values that look random a branch per action costs more than the rest."""
    best, v = 0, Q[s, 0]
    for a in range(1, Q.shape[1]):
        q = Q[s, a]
        best = a if q > v else best
        v = q if q > v else v
    return best


@njit(cache=True, inline="always")
def greedy_random(Q, s, rng):
    """The greedy action, ties broken uniformly at random: the k-th tied
    action for k = randint(number of ties), a draw taken only when there is a
    tie.  Selects, not branches (see peek)."""
    best = greedy_lowest(Q, s)
    v = Q[s, best]
    n_ties = 0
    for a in range(Q.shape[1]):
        n_ties += Q[s, a] == v
    k = scaled(peek(rng, 1), n_ties)
    take(rng, n_ties > 1)
    pick, seen = best, 0
    for a in range(Q.shape[1]):
        tie = Q[s, a] == v
        pick = a if tie and seen == k else pick
        seen += tie
    return pick


@njit(cache=True, inline="always")
def behaviour_action(Q, s, regime, epsilon, teacher, rng):
    """docs/method.md, "Regimes": with probability 1 - epsilon the greedy action (the learner's
    own in `self`, the teacher's pi*(s) in `directed`), otherwise one of the
    other actions uniformly: draw u; if u >= 1 - epsilon, draw k among
    the others (among all actions with the EXPLORE_ANY flag, docs/method.md, "Readings").  Selects,
    not branches (see peek)."""
    if regime & DIRECTED:
        g = teacher[s]
    else:
        g = greedy_random(Q, s, rng)
    explore = not (peek(rng, 1) < 1.0 - epsilon)
    any_action = (regime & EXPLORE_ANY) != 0
    k = scaled(peek(rng, 2), Q.shape[1] - 1 + any_action)
    take(rng, 1 + explore)
    pick = k if any_action else k + (k >= g)
    return g + explore * (pick - g)


@njit(cache=True, inline="always")
def start_state(starts, rng):
    return starts[randint(rng, starts.shape[0])]


@njit(cache=True, inline="always")
def episode_start(ep, env, rng, script):
    """(start state, length cap, true d, true theta) of episode ep: scripted
    when a script is given (its length, at most max_steps); else uniform over
    the task's start states (the robot's: the non-terminal states,
    docs/method.md, "The task", the true situation uniform in its bin) or
    drawn on the ground (docs/method.md, "Readings")."""
    world = env.world
    if script.starts.shape[0] > 0:
        s = script.starts[ep]
        d, theta = start_situation(s, world, rng)
        return s, min(script.offsets[ep + 1] - script.offsets[ep], env.max_steps), d, theta
    if world.ground_start:
        s, d, theta = ground_start(env.terminal, world, rng)
        return s, env.max_steps, d, theta
    s = start_state(env.starts, rng)
    d, theta = start_situation(s, world, rng)
    return s, env.max_steps, d, theta


@njit(cache=True, inline="always")
def next_action(Q, s, ep, t, policy, rng, script):
    """Action for step t of episode ep: the script's, or the behaviour policy's."""
    if script.offsets.shape[0] > 0:
        return script.actions[script.offsets[ep] + t]
    return behaviour_action(Q, s, policy.regime, policy.epsilon, policy.teacher, rng)


def task_inputs(task: Task, regime: int, epsilon: float, teacher: np.ndarray) -> tuple[dynamics.Env, Policy]:
    """(env, policy), the arguments every learner's episode loop takes after
    n, every array read-only (one compiled signature of the loop, whoever calls)."""
    return dynamics.env(task), Policy(int(regime), float(epsilon),
                                      read_only(np.asarray(teacher, dtype=np.int64)))


def no_script() -> Script:
    """An empty script: the kernels then draw from the behaviour policy."""
    empty = np.zeros(0, dtype=np.int64)
    return Script(empty, empty, empty)

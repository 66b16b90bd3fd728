"""Pieces every learner kernel shares: the random stream, the behaviour policy
of the two regimes (docs/method.md, "Regimes"), the start state, the counted write of a Q value.

All are numba functions on plain arrays.  The random stream is splitmix64 on
a one-element uint64 array, so a run's whole state lives in arrays that the
caller owns, and a run cut into chunks draws exactly the same numbers.
"""
import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from pqrep import numba_cache
from pqrep.tasks import task
from pqrep.tasks.task import FAILURE, GROUND, REWARD_FAILURE, REWARD_SUCCESS, SUCCESS, THETA_MAX, read_only

SELF, DIRECTED = 0, 1  # regimes
STEPS, BACKUPS, DECREASES = 0, 1, 2  # slots of the int64 counters array
N_COUNTERS = 3
SLIP, CONTINUOUS, D_BIN, THETA_BIN, N_D, N_THETA, GROUND_START = range(7)  # slots of Task.world()
# a flag of the regime code: explore among all four actions (docs/method.md, "Readings", explore
# "any"), not only the three other than the greedy or the teacher's
EXPLORE_ANY = 2

numba_cache.use_keyed_cache()  # before the first njit(cache=True) below

# the task's own dynamics (docs/method.md, "The task"), compiled: one implementation for the
# transition table and for the continuous simulation, and pqrep.tasks.task (read by
# the Snakefile and the config checks) stays free of numba
move = njit(cache=True, inline="always")(task.move)
outcome = njit(cache=True, inline="always")(task.outcome)

# The decorator of every learner's episode loop.  nogil: the runs of one
# workflow share a process and learn in parallel.  _nrt=False: the loop
# allocates nothing, and without numba's reference counting the arrays handed
# to the inlined helpers are no longer incref'd and decref'd at each call:
# atomic operations that took over half of PQ's time.
kernel = njit(cache=True, nogil=True, _nrt=False)

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)
_S30, _S27, _S31, _S11 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11)
_TO_UNIT = 1.0 / 9007199254740992.0  # 2**-53


@njit(cache=True, inline="always")
def peek(rng, i):
    """The i-th next float in [0, 1) of the splitmix64 stream held in rng[0],
    rng[0] left as it is.  splitmix64 hashes a counter, so a draw can be
    computed before it is known whether it is taken: the behaviour policy then
    needs no branch on random outcomes (a mispredicted branch costs more)."""
    z = rng[0] + _GOLDEN * np.uint64(i)
    z = (z ^ (z >> _S30)) * _MIX1
    z = (z ^ (z >> _S27)) * _MIX2
    z = z ^ (z >> _S31)
    return np.float64(z >> _S11) * _TO_UNIT


@njit(cache=True, inline="always")
def take(rng, n):
    """Advance the stream past n draws."""
    rng[0] += _GOLDEN * np.uint64(n)


@njit(cache=True, inline="always")
def uniform(rng):
    """Next float in [0, 1) of the stream."""
    x = peek(rng, 1)
    take(rng, 1)
    return x


@njit(cache=True, inline="always")
def scaled(u, n):
    """The integer in [0, n) that the float u in [0, 1) picks."""
    return min(np.int64(u * n), n - 1)


@njit(cache=True, inline="always")
def randint(rng, n):
    """Uniform integer in [0, n)."""
    return scaled(uniform(rng), n)


@njit(cache=True, inline="always")
def at(i):
    """i >= 0 as an unsigned index: the same element, but numba then skips the
    check for a negative index (three instructions an index in a hot loop)."""
    return np.uint64(i)


@intrinsic
def prefetch(typingctx, a, i):
    """Ask the CPU for the cache line of the i-th element of the C-contiguous
    array a (counted flat): LLVM's prefetch, which changes no value and never
    faults.  The kernels' steps wait mostly on loads of rows of new states."""
    def codegen(context, builder, sig, args):
        data = context.make_array(sig.args[0])(context, builder, args[0]).data
        i8p, i32 = ir.IntType(8).as_pointer(), ir.IntType(32)
        fn = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]), "llvm.prefetch.p0i8")
        # read, keep in all cache levels, data cache
        builder.call(fn, [builder.bitcast(builder.gep(data, [args[1]]), i8p),
                          ir.Constant(i32, 0), ir.Constant(i32, 3), ir.Constant(i32, 1)])
        return context.get_dummy_value()
    return types.void(a, i), codegen


def flat(a: np.ndarray) -> np.ndarray:
    """A 1-D view of the C-contiguous array a (never a copy: writes reach a)."""
    return np.reshape(a, -1, copy=False)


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
def write(Q, s, a, new, positive, counters):
    """Every write of a Q value is a backup; one that lowers a value whose
    Q* > 0 is also counted as a decrease (section 2.2: they should not occur)."""
    if new < Q[s, a] and positive[s, a]:
        counters[DECREASES] += 1
    Q[s, a] = new
    counters[BACKUPS] += 1


@njit(cache=True, inline="always")
def episode_start(ep, starts, terminal, world, rng, script_starts, script_offsets, max_steps):
    """(start state, length cap, true d, true theta) of episode ep: scripted
    when a script is given; else uniform over the task's start states (the
    robot's: the non-terminal states, docs/method.md, "The task", the true situation uniform in
    its bin) or drawn on the ground (docs/method.md, "Readings")."""
    if script_starts.shape[0] > 0:
        s = script_starts[ep]
        d, theta = start_situation(s, world, rng)
        return s, script_offsets[ep + 1] - script_offsets[ep], d, theta
    if world[GROUND_START] != 0.0:
        s, d, theta = ground_start(terminal, world, rng)
        return s, max_steps, d, theta
    s = start_state(starts, rng)
    d, theta = start_situation(s, world, rng)
    return s, max_steps, d, theta


@njit(cache=True, inline="always")
def ground_start(terminal, world, rng):
    """the readings of docs/method.md start: robot and goal each uniform on the GROUND x GROUND cm
    square, the body heading uniform in [0, 360) degrees; d is their distance,
    theta the goal's bearing from the heading in (-180, 180], positive to the
    left.  Drawn again (five draws each time) until d < 500, |theta| < 50, it
    is not a success, and its bin is not terminal.  (state, d, theta)."""
    while True:
        xr, yr = GROUND * uniform(rng), GROUND * uniform(rng)
        xg, yg = GROUND * uniform(rng), GROUND * uniform(rng)
        heading = 360.0 * uniform(rng)
        d = np.hypot(xg - xr, yg - yr)
        theta = np.degrees(np.arctan2(yg - yr, xg - xr)) - heading
        theta = theta - 360.0 * np.ceil((theta - 180.0) / 360.0)  # into (-180, 180]
        if d < world[N_D] * world[D_BIN] and abs(theta) < THETA_MAX and outcome(d, theta) != SUCCESS:
            s = bin_of(d, theta, world)
            if not terminal[s]:
                return s, d, theta


@njit(cache=True, inline="always")
def bin_of(d, theta, world):
    """The grid state of a continuous situation inside the grid (docs/method.md, "The task")."""
    n_d, n_theta = np.int64(world[N_D]), np.int64(world[N_THETA])
    i = min(np.int64(np.floor(d / world[D_BIN])), n_d - 1)
    j = min(np.int64(np.floor((theta + THETA_MAX) / world[THETA_BIN])), n_theta - 1)
    return i * n_theta + j


@njit(cache=True, inline="always")
def next_action(Q, s, ep, t, regime, epsilon, teacher, rng, script_actions, script_offsets):
    """Action for step t of episode ep: the script's, or the behaviour policy's."""
    if script_offsets.shape[0] > 0:
        return script_actions[script_offsets[ep] + t]
    return behaviour_action(Q, s, regime, epsilon, teacher, rng)


@njit(cache=True, inline="always")
def performed_action(a, slip, rng, n_actions):
    """The action the robot performs: the chosen one, or with probability
    `slip` one of the other three (no draw when slip is 0)."""
    if slip > 0.0 and uniform(rng) < slip:
        k = randint(rng, n_actions - 1)
        return k + (k >= a)
    return a


@njit(cache=True, inline="always")
def start_situation(s, world, rng):
    """The robot's true situation at the start: uniform within the bin of s in
    continuous dynamics (no draw in discrete dynamics, where it is not used)."""
    if world[CONTINUOUS] == 0.0:
        return 0.0, 0.0
    n_theta = np.int64(world[N_THETA])
    i, j = s // n_theta, s % n_theta
    return world[D_BIN] * (i + uniform(rng)), -THETA_MAX + world[THETA_BIN] * (j + uniform(rng))


@njit(cache=True, inline="always")
def env_step(s, a, d, theta, nxt, reward, outcomes, world, rng):
    """One real step: (next state or outcome code, reward, true d, true theta).
    `outcomes`: (next, reward, cumulative probability) of a stochastic table,
    one draw a step; empty for a deterministic one (Task.kernel_outcomes)."""
    c = performed_action(a, world[SLIP], rng, nxt.shape[1])
    onext, oreward, ocum = outcomes
    if onext.shape[0] > 0:
        u, k = uniform(rng), 0
        while not u < ocum[s, c, k]:  # the last outcome's is 1
            k += 1
        return onext[s, c, k], oreward[s, c, k], d, theta
    if world[CONTINUOUS] == 0.0:
        s2 = nxt[at(s), at(c)]
        # the next step reads the rows of s2: fetch them while this one goes on
        row = max(s2, 0) * nxt.shape[1]
        prefetch(nxt, row)
        prefetch(reward, row)
        return s2, reward[at(s), at(c)], d, theta
    d2, theta2 = move(d, theta, c)
    code = outcome(d2, theta2)
    if code == FAILURE:
        return FAILURE, REWARD_FAILURE, d2, theta2
    if code == SUCCESS:
        return SUCCESS, REWARD_SUCCESS, d2, theta2
    return bin_of(d2, theta2, world), 0.0, d2, theta2


def task_inputs(task: task.Task, regime: int, epsilon: float, teacher: np.ndarray) -> tuple:
    """The arguments every learner's episode loop takes after n: the task's
    tables and world, the regime and the teacher, every array read-only (one
    compiled signature of the loop, whoever calls)."""
    return (task.next, task.reward, task.kernel_outcomes(), task.terminal, task.starts, task.max_steps,
            task.world(), regime, epsilon, read_only(np.asarray(teacher, dtype=np.int64)))


def no_script() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empty script arrays: the kernels then draw from the behaviour policy."""
    empty = np.zeros(0, dtype=np.int64)
    return empty, empty, empty

"""The simulated robot navigation task of section 3.1 (SPEC section 1).

The robot sees two features: `d`, the distance to the goal in cm, and `theta`,
the pan angle of its head (the bearing of the goal, positive to the left).
The feature space [0, 500) x (-50, 50) is cut into bins of `d_bin` cm and
`theta_bin` degrees; the paper uses 5 cm and 1 degree, i.e. 100 x 100 states.
"""
import functools
import math
from dataclasses import dataclass

import numpy as np

ACTIONS = ("fwd30", "fwd60", "left", "right")  # this order everywhere
FORWARD_CM = (30.0, 60.0, 0.0, 0.0)
TURN_DEG = 5.0

D_MAX = 500.0  # cm
THETA_MAX = 50.0  # degrees: goal out of sight at |theta| >= 50
SUCCESS_D = 30.0  # cm
SUCCESS_THETA = 3.0  # degrees
REWARD_SUCCESS = 1000.0
REWARD_FAILURE = -1000.0

# codes in next[s, a] for the two outcomes that end an episode
FAILURE = -1
SUCCESS = -2


@dataclass(frozen=True)
class Grid:
    d_bin: float
    theta_bin: float
    n_d: int
    n_theta: int

    @property
    def n_states(self):
        return self.n_d * self.n_theta


def _bins(extent, width, name):
    if not isinstance(width, (int, float)) or isinstance(width, bool) or not width > 0:
        raise ValueError(f"{name} must be a positive number, got {width!r}")
    n = extent / width
    if abs(n - round(n)) > 1e-9 or round(n) < 1:
        raise ValueError(f"{name} = {width} must divide {extent:g} into whole bins")
    return int(round(n))


def make_grid(d_bin=5.0, theta_bin=1.0):
    """The state grid; `d_bin` must divide 500 cm and `theta_bin` 100 degrees."""
    n_d = _bins(D_MAX, d_bin, "d_bin")
    n_theta = _bins(2 * THETA_MAX, theta_bin, "theta_bin")
    return Grid(float(d_bin), float(theta_bin), n_d, n_theta)


def state_id(grid, i, j):
    return i * grid.n_theta + j


def bin_of(grid, d, theta):
    """(i, j) of the bin that holds the continuous situation (d, theta)."""
    i = min(int(math.floor(d / grid.d_bin)), grid.n_d - 1)
    j = min(int(math.floor((theta + THETA_MAX) / grid.theta_bin)), grid.n_theta - 1)
    return i, j


def centre(grid, s):
    """Bin centre (d_c, theta_c) of state s."""
    i, j = divmod(s, grid.n_theta)
    return grid.d_bin * (i + 0.5), -THETA_MAX + grid.theta_bin * (j + 0.5)


def move(d, theta, a):
    """The robot's next continuous situation after action a."""
    if a == 2:  # turn body left: the goal moves to the right of the head
        return d, theta - TURN_DEG
    if a == 3:
        return d, theta + TURN_DEG
    t = theta * math.pi / 180.0
    x = d * math.cos(t) - (30.0 if a == 0 else 60.0)  # FORWARD_CM[a], in a form numba compiles
    y = d * math.sin(t)
    return math.hypot(x, y), math.atan2(y, x) * 180.0 / math.pi


def outcome(d, theta):
    """FAILURE, SUCCESS or 0 for a continuous situation, tested in that order."""
    if abs(theta) >= THETA_MAX:
        return FAILURE
    if d < SUCCESS_D and abs(theta) < SUCCESS_THETA:
        return SUCCESS
    return 0


def is_success_bin(grid, s):
    return outcome(*centre(grid, s)) == SUCCESS


def transition_table(grid):
    """next[s, a], reward[s, a], terminal[s] of the deterministic discrete MDP.

    Each state acts from its bin centre.  Terminal states (success bins) are
    absorbing: next = SUCCESS, reward 0, so their Q* and V* are 0.
    """
    S, A = grid.n_states, len(ACTIONS)
    nxt = np.empty((S, A), dtype=np.int64)
    reward = np.zeros((S, A), dtype=np.float64)
    terminal = np.zeros(S, dtype=bool)
    for s in range(S):
        if is_success_bin(grid, s):
            terminal[s] = True
            nxt[s, :] = SUCCESS
            continue
        d, theta = centre(grid, s)
        for a in range(A):
            d2, theta2 = move(d, theta, a)
            code = outcome(d2, theta2)
            if code == FAILURE:
                nxt[s, a], reward[s, a] = FAILURE, REWARD_FAILURE
            elif code == SUCCESS:
                nxt[s, a], reward[s, a] = SUCCESS, REWARD_SUCCESS
            else:
                nxt[s, a] = state_id(grid, *bin_of(grid, d2, theta2))
    return nxt, reward, terminal


@dataclass(frozen=True)
class Task:
    grid: Grid
    next: np.ndarray  # int64 [S, A]
    reward: np.ndarray  # float64 [S, A]
    terminal: np.ndarray  # bool [S]
    max_steps: int
    slip: float = 0.0  # probability of performing one of the other three actions
    continuous: bool = False  # the robot's true (d, theta) evolves; the learner sees its bin
    ground_start: bool = False  # start: robot and goal uniform on the ground (SPEC 8), not uniform states

    def world(self):
        """What the kernels need to step the robot (slots: learners.common.SLIP ...)."""
        g = self.grid
        return np.array([self.slip, float(self.continuous), g.d_bin, g.theta_bin, g.n_d, g.n_theta,
                         float(self.ground_start)])

    @property
    def nonterminal(self):
        """Ids of the non-terminal states, the start states of episodes."""
        return np.flatnonzero(~self.terminal).astype(np.int64)


STARTS = ("states", "ground")
GROUND = 500.0  # cm: the side of the square playing ground (paper, section 3.1)


def make_task(d_bin=5.0, theta_bin=1.0, max_steps=1000, slip=0.0, dynamics="discrete", start="states"):
    """The task; with `slip` > 0 the robot performs, with that probability, one
    of the other three actions instead of the chosen one (the paper's named
    limit, section 4: noise in the state transitions).  With dynamics
    "continuous" the robot's true situation evolves by SPEC section 1 from a
    point drawn uniformly in the start bin, and the learner sees only its bin;
    the transition table (and so the ground truth) stays the discrete one.
    `start`: "states", uniform over the non-terminal states (SPEC 1), or
    "ground", robot and goal placed on the 5 m x 5 m ground (SPEC 8)."""
    if dynamics not in ("discrete", "continuous"):
        raise ValueError(f"dynamics must be discrete or continuous, got {dynamics!r}")
    if start not in STARTS:
        raise ValueError(f"start must be one of {', '.join(STARTS)}, got {start!r}")
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
        raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
    if isinstance(slip, bool) or not isinstance(slip, (int, float)) or not 0 <= slip < 1:
        raise ValueError(f"slip must lie in [0, 1), got {slip!r}")
    grid = make_grid(d_bin, theta_bin)
    nxt, reward, terminal = shared_transition_table(grid)
    return Task(grid, nxt, reward, terminal, max_steps, float(slip), dynamics == "continuous",
                start == "ground")


@functools.lru_cache(maxsize=8)
def shared_transition_table(grid):
    """transition_table(grid), built once per process (a second at 160,000
    states; the workflow's jobs share a process) and read-only, since it is shared."""
    arrays = transition_table(grid)
    for a in arrays:
        a.flags.writeable = False
    return arrays

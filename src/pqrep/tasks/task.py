"""The simulated robot navigation task of section 3.1 (docs/method.md, "The task").

The robot sees two features: `d`, the distance to the goal in cm, and `theta`,
the pan angle of its head (the bearing of the goal, positive to the left).
The feature space [0, 500) x (-50, 50) is cut into bins of `d_bin` cm and
`theta_bin` degrees; the paper uses 5 cm and 1 degree, i.e. 100 x 100 states.
"""
import functools
import json
import math

import numpy as np

from pqrep.tasks import standard
from pqrep.tasks.interface import Grid, Task, whole_bins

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


def make_grid(d_bin: float = 5.0, theta_bin: float = 1.0) -> Grid:
    """The state grid; `d_bin` must divide 500 cm and `theta_bin` 100 degrees."""
    n_d = whole_bins(D_MAX, d_bin, "d_bin")
    n_theta = whole_bins(2 * THETA_MAX, theta_bin, "theta_bin")
    return Grid(float(d_bin), float(theta_bin), n_d, n_theta)


def state_id(grid: Grid, i: int, j: int) -> int:
    return i * grid.n_theta + j


def bin_of(grid: Grid, d: float, theta: float) -> tuple[int, int]:
    """(i, j) of the bin that holds the continuous situation (d, theta)."""
    i = min(int(math.floor(d / grid.d_bin)), grid.n_d - 1)
    j = min(int(math.floor((theta + THETA_MAX) / grid.theta_bin)), grid.n_theta - 1)
    return i, j


def centre(grid: Grid, s: int) -> tuple[float, float]:
    """Bin centre (d_c, theta_c) of state s."""
    i, j = divmod(s, grid.n_theta)
    return grid.d_bin * (i + 0.5), -THETA_MAX + grid.theta_bin * (j + 0.5)


def move(d: float, theta: float, a: int) -> tuple[float, float]:
    """The robot's next continuous situation after action a."""
    if a == 2:  # turn body left: the goal moves to the right of the head
        return d, theta - TURN_DEG
    if a == 3:
        return d, theta + TURN_DEG
    t = theta * math.pi / 180.0
    x = d * math.cos(t) - (30.0 if a == 0 else 60.0)  # FORWARD_CM[a], in a form numba compiles
    y = d * math.sin(t)
    return math.hypot(x, y), math.atan2(y, x) * 180.0 / math.pi


def outcome(d: float, theta: float) -> int:
    """FAILURE, SUCCESS or 0 for a continuous situation, tested in that order."""
    if abs(theta) >= THETA_MAX:
        return FAILURE
    if d < SUCCESS_D and abs(theta) < SUCCESS_THETA:
        return SUCCESS
    return 0


def is_success_bin(grid: Grid, s: int) -> bool:
    return outcome(*centre(grid, s)) == SUCCESS


FAILURES = ("end", "stay")  # what a failing action does (docs/method.md, "The task")


def transition_table(grid: Grid, failure: str = "end") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """next[s, a], reward[s, a], terminal[s] of the deterministic discrete MDP.

    Each state acts from its bin centre.  Terminal states (success bins) are
    absorbing: next = SUCCESS, reward 0, so their Q* and V* are 0.  A failing
    action gives REWARD_FAILURE and ends the episode (next = FAILURE); with
    `failure` "stay" it leaves the robot where it was (next = s).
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
                nxt[s, a], reward[s, a] = FAILURE if failure == "end" else s, REWARD_FAILURE
            elif code == SUCCESS:
                nxt[s, a], reward[s, a] = SUCCESS, REWARD_SUCCESS
            else:
                nxt[s, a] = state_id(grid, *bin_of(grid, d2, theta2))
    return nxt, reward, terminal


STARTS = ("states", "ground")
GROUND = 500.0  # cm: the side of the square playing ground (paper, section 3.1)


def make_task(*robot_args: object, name: str = "robot", **params: object) -> Task:
    """The task a config's `task` block names: the robot's (the default;
    positional arguments are robot_task's) or one of the standard tasks of
    pqrep.tasks.standard."""
    if name == "robot":
        return robot_task(*robot_args, **params)
    return _standard_task(name, json.dumps(params, sort_keys=True))


@functools.lru_cache(maxsize=16)
def _standard_task(name, params):
    """Built once per process (MountainCar steps its env from every bin);
    shared safely, since a Task holds its arrays read-only."""
    return standard.make(name, **json.loads(params))


def n_states(params: dict) -> int:
    """The number of states of the task `params` names, without building it."""
    if params.get("name", "robot") == "robot":
        return make_grid(params.get("d_bin", 5.0), params.get("theta_bin", 1.0)).n_states
    return standard.n_states(params)


def robot_task(d_bin: float = 5.0, theta_bin: float = 1.0, max_steps: int = 1000, slip: float = 0.0,
               dynamics: str = "discrete", start: str = "states", failure: str = "end") -> Task:
    """The robot's task; with `slip` > 0 the robot performs, with that probability, one
    of the other three actions instead of the chosen one (the paper's named
    limit, section 4: noise in the state transitions).  With dynamics
    "continuous" the robot's true situation evolves by docs/method.md, "The task" from a
    point drawn uniformly in the start bin, and the learner sees only its bin;
    the transition table (and so the ground truth) stays the discrete one.
    `start`: "states", uniform over the non-terminal states (docs/method.md, "The task"), or
    "ground", robot and goal placed on the 5 m x 5 m ground (docs/method.md, "Readings").
    `failure` "stay": a failing action leaves the robot in its state, the
    episode goes on (a diagnosis outside the paper; the discrete table only)."""
    if dynamics not in ("discrete", "continuous"):
        raise ValueError(f"dynamics must be discrete or continuous, got {dynamics!r}")
    check_failure(failure, dynamics)
    if start not in STARTS:
        raise ValueError(f"start must be one of {', '.join(STARTS)}, got {start!r}")
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
        raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
    if isinstance(slip, bool) or not isinstance(slip, (int, float)) or not 0 <= slip < 1:
        raise ValueError(f"slip must lie in [0, 1), got {slip!r}")
    grid = make_grid(d_bin, theta_bin)
    nxt, reward, terminal = shared_transition_table(grid, failure)
    return Task(grid, nxt, reward, terminal, max_steps, float(slip), dynamics == "continuous",
                start == "ground")


def check_failure(failure: str, dynamics: str = "discrete") -> None:
    """`failure` "stay" changes the transition table, which continuous dynamics do not step."""
    if failure not in FAILURES:
        raise ValueError(f"failure must be one of {', '.join(FAILURES)}, got {failure!r}")
    if failure == "stay" and dynamics != "discrete":
        raise ValueError("failure: stay applies to the discrete dynamics only, not to dynamics: continuous")


@functools.lru_cache(maxsize=8)
def shared_transition_table(grid: Grid, failure: str = "end") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """transition_table(grid, failure), built once per process (a second at 160,000
    states; the workflow's jobs share a process) and read-only, since it is shared."""
    arrays = transition_table(grid, failure)
    for a in arrays:
        a.flags.writeable = False
    return arrays

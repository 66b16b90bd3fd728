"""The simulated robot navigation task of section 3.1 (docs/method.md, "The task").

The robot sees two features: `d`, the distance to the goal in cm, and `theta`,
the pan angle of its head (the bearing of the goal, positive to the left).
The feature space [0, 500) x (-50, 50) is cut into bins of `d_bin` cm and
`theta_bin` degrees; the paper uses 5 cm and 1 degree, i.e. 100 x 100 states.
"""
import functools
import json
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
    def n_states(self) -> int:
        return self.n_d * self.n_theta


def whole_bins(extent: float, width: float, name: str) -> int:
    if not isinstance(width, (int, float)) or isinstance(width, bool) or not width > 0:
        raise ValueError(f"{name} must be a positive number, got {width!r}")
    n = extent / width
    if abs(n - round(n)) > 1e-9 or round(n) < 1:
        raise ValueError(f"{name} = {width} must divide {extent:g} into whole bins")
    return int(round(n))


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


def transition_table(grid: Grid) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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


# a stochastic table: (next, reward, prob), each [S, A, K]
Outcomes = tuple[np.ndarray, np.ndarray, np.ndarray]


def read_only(a: np.ndarray | list) -> np.ndarray:
    """A read-only view of `a`.  Every array a kernel only reads reaches it
    read-only, whoever calls: numba compiles a kernel once per combination of
    writable and read-only arguments (about 20 s for PQ)."""
    view = np.asarray(a).view()
    view.flags.writeable = False
    return view


@dataclass(frozen=True)
class Task:
    """The task interface every learner, the ground truth, the regimes and the
    metrics take.  The robot is one instance (`make_task`); the
    standard tasks of pqrep.tasks.standard are others.

    A state s is a row of the transition table; `coords[s]` = (layer, i, j)
    places it on a grid of `layers` layers of grid.n_d x grid.n_theta cells,
    the distance spatial propagation measures (in cells, inside one layer
    only).  Outcome codes (< 0) in `next` end an episode with value 0.  With
    `outcomes` = (next, reward, prob), each [S, A, K], the table is
    stochastic: the performed action leads to next[s, a, k] with reward[s, a,
    k] with probability prob[s, a, k] (and `next`, `reward` hold the first
    outcome).  An episode starts at a state drawn uniformly from `starts`."""
    grid: Grid
    next: np.ndarray  # int64 [S, A]
    reward: np.ndarray  # float64 [S, A]
    terminal: np.ndarray  # bool [S]
    max_steps: int
    slip: float = 0.0  # probability of performing one of the other actions
    continuous: bool = False  # the robot's true (d, theta) evolves; the learner sees its bin
    ground_start: bool = False  # start: robot and goal uniform on the ground (docs/method.md, "Readings"), not uniform states
    name: str = "robot"
    layers: int = 1
    coords: np.ndarray = None  # int64 [S, 3]; the robot's: one layer, row-major
    starts: np.ndarray = None  # int64; the robot's: its non-terminal states
    outcomes: Outcomes | None = None  # None: deterministic

    def __post_init__(self):
        S = self.next.shape[0]
        for name in ("next", "reward", "terminal"):
            object.__setattr__(self, name, read_only(getattr(self, name)))
        if self.outcomes is not None:
            object.__setattr__(self, "outcomes", tuple(read_only(a) for a in self.outcomes))
        if self.coords is None:
            if self.name != "robot":
                raise ValueError(f"task {self.name}: it has no grid coordinates (coords: layer, i, j "
                                 "of every state) for spatial propagation")
            object.__setattr__(self, "coords", np.stack(
                [np.zeros(S, dtype=np.int64), *np.divmod(np.arange(S), self.grid.n_theta)], axis=1))
        if self.starts is None:
            object.__setattr__(self, "starts", self.nonterminal)
        check_coords(self)
        object.__setattr__(self, "coords", read_only(self.coords))
        object.__setattr__(self, "starts", read_only(self.starts))

    def world(self) -> np.ndarray:
        """What the kernels need to step the robot (slots: learners.common.SLIP ...)."""
        g = self.grid
        return read_only([self.slip, float(self.continuous), g.d_bin, g.theta_bin, g.n_d, g.n_theta,
                          float(self.ground_start)])

    @property
    def n_states(self) -> int:
        return self.next.shape[0]

    @property
    def outcomes_per_pair(self) -> int:
        """The most distinct (r, s') one (s, a) can lead to."""
        if self.outcomes is not None:
            return self.outcomes[0].shape[2]
        return self.next.shape[1] if self.slip > 0 else 1

    @property
    def nonterminal(self) -> np.ndarray:
        """Ids of the non-terminal states."""
        return np.flatnonzero(~self.terminal).astype(np.int64)

    def outcome_arrays(self) -> Outcomes:
        """`outcomes` (next, reward, prob), or empty [0, 0, 0] arrays when the
        table is deterministic."""
        if self.outcomes is None:
            empty = (np.zeros((0, 0, 0), dtype=np.int64), np.zeros((0, 0, 0)), np.zeros((0, 0, 0)))
            return tuple(read_only(a) for a in empty)
        return self.outcomes

    def kernel_outcomes(self) -> Outcomes:
        """(next, reward, cumulative probability) of a stochastic table, the
        cumulative probability 1 from its last possible outcome on (so a draw
        u < 1 always finds one); empty arrays when it is deterministic (the
        kernels then read `next`)."""
        if self.outcomes is None:
            return self.outcome_arrays()
        onext, oreward, oprob = self.outcomes
        cum = np.cumsum(oprob, axis=2)
        last = oprob.shape[2] - 1 - np.argmax(oprob[:, :, ::-1] > 0, axis=2)
        cum[np.arange(cum.shape[2]) >= last[:, :, None]] = 1.0
        return onext, oreward, read_only(cum)


def check_coords(task: Task) -> None:
    """Every state on a cell of its layer's grid, no two on one cell."""
    S, c, g = task.n_states, task.coords, task.grid
    name = f"task {task.name}"
    if not isinstance(c, np.ndarray) or c.shape != (S, 3):
        raise ValueError(f"{name}: coords must give (layer, i, j) for each of its {S} states")
    inside = ((0 <= c[:, 0]) & (c[:, 0] < task.layers) & (0 <= c[:, 1]) & (c[:, 1] < g.n_d)
              & (0 <= c[:, 2]) & (c[:, 2] < g.n_theta))
    if not inside.all():
        raise ValueError(f"{name}: state {int(np.flatnonzero(~inside)[0])} lies outside its "
                         f"{task.layers} layer(s) of {g.n_d} x {g.n_theta} cells")
    cells = (c[:, 0] * g.n_d + c[:, 1]) * g.n_theta + c[:, 2]
    if np.unique(cells).size != S:
        raise ValueError(f"{name}: two states share a grid cell")
    if task.starts.size == 0 or task.terminal[task.starts].any():
        raise ValueError(f"{name}: its start states must be non-terminal, and there must be one")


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
    from pqrep.tasks import standard
    return standard.make(name, **json.loads(params))


def n_states(params: dict) -> int:
    """The number of states of the task `params` names, without building it."""
    if params.get("name", "robot") == "robot":
        return make_grid(params.get("d_bin", 5.0), params.get("theta_bin", 1.0)).n_states
    from pqrep.tasks import standard
    return standard.n_states(params)


def robot_task(d_bin: float = 5.0, theta_bin: float = 1.0, max_steps: int = 1000, slip: float = 0.0,
               dynamics: str = "discrete", start: str = "states") -> Task:
    """The robot's task; with `slip` > 0 the robot performs, with that probability, one
    of the other three actions instead of the chosen one (the paper's named
    limit, section 4: noise in the state transitions).  With dynamics
    "continuous" the robot's true situation evolves by docs/method.md, "The task" from a
    point drawn uniformly in the start bin, and the learner sees only its bin;
    the transition table (and so the ground truth) stays the discrete one.
    `start`: "states", uniform over the non-terminal states (docs/method.md, "The task"), or
    "ground", robot and goal placed on the 5 m x 5 m ground (docs/method.md, "Readings")."""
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
def shared_transition_table(grid: Grid) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """transition_table(grid), built once per process (a second at 160,000
    states; the workflow's jobs share a process) and read-only, since it is shared."""
    arrays = transition_table(grid)
    for a in arrays:
        a.flags.writeable = False
    return arrays

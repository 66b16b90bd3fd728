"""Standard tasks of the field as instances of the task interface
(pqrep.tasks.task.Task), built from gymnasium itself, not copied:

- frozenlake: FrozenLake-v1 8x8, `slippery` false or true (its table `P`);
- cliffwalking: CliffWalking-v1 (its `P`);
- taxi: Taxi-v4 (its `P`; one 5 x 5 layer per passenger place and destination);
- mountaincar: MountainCar-v0 discretised into bins of `position_bin` x
  `velocity_bin`, the env's own `step` taken from each bin centre (as method.md
  section 1 does for the robot).

gymnasium 1.4 refuses CliffWalking-v0 and Taxi-v3 as deprecated; v1 and v4
are the same tasks (docs/replication.md).  A transition that ends the episode
leads to the outcome code END (value 0).  States the task can never be in
(unreachable from its starts without ending) and absorbing ones count as
terminal: no start, no metric, value 0.
"""
import math

import numpy as np

from pqrep.tasks.interface import Grid, Task, whole_bins

END = -1  # the outcome code of a transition that ends the episode
TASKS = ("frozenlake", "cliffwalking", "taxi", "mountaincar")
OWN = {"frozenlake": {"slippery": False}, "cliffwalking": {}, "taxi": {},
       "mountaincar": {"position_bin": 0.02, "velocity_bin": 0.002}}
# the robot's parameters: the config fills them in for every task; here they
# must keep the robot's defaults (None: not read, whatever the value: the
# grid's bins, and the start, since every task draws its own)
ROBOT = {"slip": 0, "dynamics": "discrete", "start": None, "failure": "end", "d_bin": None,
         "theta_bin": None}
POSITION = (-1.2, 0.6)  # MountainCar-v0's range
SPEED = 0.07
START_POSITION = (-0.6, -0.4)  # its start: position uniform in this range, velocity 0


def check(name: str, params: dict) -> dict:
    """The task's parameters with its defaults; ValueError naming the field."""
    if name not in TASKS:
        raise ValueError(f"name: unknown task {name!r} (one of robot, {', '.join(TASKS)})")
    out = dict(OWN[name])
    for key, value in params.items():
        if key in ROBOT:
            if ROBOT[key] is not None and value != ROBOT[key]:
                raise ValueError(f"{key}: applies to the robot task only, not to {name}")
        elif key == "max_steps":
            out[key] = value
        elif key in out:
            out[key] = value
        else:
            raise ValueError(f"{key}: not a parameter of task {name} "
                             f"(its own: {', '.join(OWN[name]) or 'none'}, and max_steps)")
    if name == "mountaincar":
        mountaincar_shape(out["position_bin"], out["velocity_bin"])
    return out


def mountaincar_shape(position_bin: float, velocity_bin: float) -> tuple[int, int]:
    """(position bins, velocity bins); each width must divide its range."""
    return (whole_bins(POSITION[1] - POSITION[0], position_bin, "position_bin"),
            whole_bins(2 * SPEED, velocity_bin, "velocity_bin"))


def n_states(params: dict) -> int:
    p = check(params["name"], {k: v for k, v in params.items() if k != "name"})
    name = params["name"]
    if name == "mountaincar":
        n_p, n_v = mountaincar_shape(p["position_bin"], p["velocity_bin"])
        return n_p * n_v
    return {"frozenlake": 64, "cliffwalking": 48, "taxi": 500}[name]


def make(name: str, max_steps: int = 1000, **params: object) -> Task:
    p = check(name, params)
    return BUILDERS[name](max_steps=max_steps, **{k: v for k, v in p.items() if k != "max_steps"})


def _env(env_id, **kwargs):
    import gymnasium
    return gymnasium.make(env_id, **kwargs).unwrapped


def frozenlake(max_steps: int, slippery: bool) -> Task:
    env = _env("FrozenLake-v1", map_name="8x8", is_slippery=slippery)
    coords = _one_layer(8, 8)
    return from_table(env.P, f"frozenlake{'_slippery' if slippery else ''}", Grid(1.0, 1.0, 8, 8), 1,
                      coords, np.flatnonzero(env.initial_state_distrib), max_steps)


def cliffwalking(max_steps: int) -> Task:
    env = _env("CliffWalking-v1")
    rows, cols = env.shape
    return from_table(env.P, "cliffwalking", Grid(1.0, 1.0, rows, cols), 1, _one_layer(rows, cols),
                      np.array([env.start_state_index]), max_steps)


def taxi(max_steps: int) -> Task:
    env = _env("Taxi-v4")
    coords = []
    for s in range(env.observation_space.n):
        row, col, passenger, destination = env.decode(s)
        coords.append((passenger * 4 + destination, row, col))
    return from_table(env.P, "taxi", Grid(1.0, 1.0, 5, 5), 20, np.array(coords, dtype=np.int64),
                      np.flatnonzero(env.initial_state_distrib), max_steps)


def mountaincar(max_steps: int, position_bin: float, velocity_bin: float) -> Task:
    """Bin (i, j) acts from its centre (position, velocity) by the env's own
    step; the next state is the bin the env's next (position, velocity) falls in."""
    env = _env("MountainCar-v0")
    n_p, n_v = mountaincar_shape(position_bin, velocity_bin)

    def bin_of(position, velocity):
        i = min(int(math.floor((position - POSITION[0]) / position_bin)), n_p - 1)
        j = min(int(math.floor((velocity + SPEED) / velocity_bin)), n_v - 1)
        return i * n_v + j

    P = {}
    for i in range(n_p):
        for j in range(n_v):
            centre = (POSITION[0] + position_bin * (i + 0.5), -SPEED + velocity_bin * (j + 0.5))
            P[i * n_v + j] = {}
            for a in range(env.action_space.n):
                env.state = np.array(centre)
                _, reward, terminated, _, _ = env.step(a)
                P[i * n_v + j][a] = [(1.0, bin_of(*env.state), reward, terminated)]
    zero = bin_of(0.0, 0.0) % n_v
    starts = [i * n_v + zero for i in range(n_p)
              if START_POSITION[0] <= POSITION[0] + position_bin * (i + 0.5) <= START_POSITION[1]]
    return from_table(P, "mountaincar", Grid(position_bin, velocity_bin, n_p, n_v), 1,
                      _one_layer(n_p, n_v), np.array(starts), max_steps)


BUILDERS = {"frozenlake": frozenlake, "cliffwalking": cliffwalking, "taxi": taxi,
            "mountaincar": mountaincar}


def _one_layer(rows, cols):
    s = np.arange(rows * cols)
    return np.stack([np.zeros_like(s), s // cols, s % cols], axis=1).astype(np.int64)


def from_table(P: dict, name: str, grid: Grid, layers: int, coords: np.ndarray, starts: np.ndarray,
               max_steps: int) -> Task:
    """A Task from a gymnasium table P[s][a] = [(prob, s', reward, done), ...]."""
    S, A = len(P), len(P[0])
    K = max(len(P[s][a]) for s in range(S) for a in range(A))
    onext = np.full((S, A, K), END, dtype=np.int64)
    oreward = np.zeros((S, A, K))
    oprob = np.zeros((S, A, K))
    for s in range(S):
        for a in range(A):
            for k, (prob, s2, reward, done) in enumerate(P[s][a]):
                onext[s, a, k] = END if done else int(s2)
                oreward[s, a, k], oprob[s, a, k] = reward, prob
    absorbing = np.array([all(len(P[s][a]) == 1 and P[s][a][0][1] == s and P[s][a][0][3]
                              for a in range(A)) for s in range(S)])
    terminal = absorbing | ~_reachable(onext, oprob, starts)
    onext[terminal], oreward[terminal], oprob[terminal] = END, 0.0, 0.0
    oprob[terminal, :, 0] = 1.0
    stochastic = K > 1 and (oprob[~terminal] > 0).sum(axis=2).max() > 1
    return Task(grid, np.ascontiguousarray(onext[:, :, 0]), np.ascontiguousarray(oreward[:, :, 0]),
                terminal, int(max_steps), name=name, layers=layers, coords=coords,
                starts=np.asarray(starts, dtype=np.int64),
                outcomes=(onext, oreward, oprob) if stochastic else None)


def _reachable(onext, oprob, starts):
    seen = np.zeros(onext.shape[0], dtype=bool)
    seen[starts] = True
    todo = list(starts)
    while todo:
        s = todo.pop()
        for s2 in onext[s][(oprob[s] > 0) & (onext[s] >= 0)]:
            if not seen[s2]:
                seen[s2] = True
                todo.append(int(s2))
    return seen

"""Dyna-Q, Sutton & Barto (2018) section 8.2 (tabular, deterministic model), in plain Python."""
from __future__ import annotations

from typing import TYPE_CHECKING

from twins.counts import Counts
from twins.rng import SplitMix64
from twins.world import World

if TYPE_CHECKING:
    from pqrep.tasks.task import Task


def dyna_q_twin(task: Task, p: dict, starts: list[int], actions: list[list[int]],
                Q_true: list[list[float]], seed: int = 0) -> tuple[list[list[float]], dict[str, int]]:
    S, A = task.next.shape
    Q = [[0.0] * A for _ in range(S)]
    model = {}  # (s, a) -> (r, s')
    observed = []  # states in order of first visit
    taken = {}  # s -> actions taken in s
    rng = SplitMix64(seed)  # the kernels' stream: the task's draws and the planning's
    world = World(task, rng)
    counts = Counts(task, Q_true)

    def update(s, a, r, s2):
        v2 = 0.0 if s2 < 0 else max(Q[s2])
        counts.write(Q, s, a, Q[s][a] + p["alpha"] * (r + p["gamma"] * v2 - Q[s][a]))

    for s, acts in zip(starts, actions):
        s = world.start(s)
        for a in acts[:task.max_steps]:
            s2, r = world.step(s, a)
            counts.step(s)
            update(s, a, r, s2)  # (d)
            if s not in taken:
                observed.append(s)
                taken[s] = set()
            taken[s].add(a)
            model[(s, a)] = (r, s2)  # (e)
            for _ in range(p["n"]):  # (f)
                ps = observed[rng.randint(len(observed))]
                pa = sorted(taken[ps])[rng.randint(len(taken[ps]))]
                update(ps, pa, *model[(ps, pa)])
            if s2 < 0 or task.terminal[s2]:
                break
            s = s2
        counts.end(s2)
    return Q, counts.count

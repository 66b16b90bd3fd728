"""PQ-learning, figures 1-3 of the paper, in plain Python."""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from twins.counts import Counts
from twins.rng import SplitMix64
from twins.world import World

if TYPE_CHECKING:
    from pqrep.tasks.task import Task


def pq_twin(task: Task, p: dict, starts: list[int], actions: list[list[int]],
            Q_true: list[list[float]]) -> tuple[list[list[float]], dict[str, int]]:
    S, A = task.next.shape
    layer, row, col = (task.coords[:, k].tolist() for k in range(3))
    # fig. 1 goes row by row: the states of a layer in grid order
    in_grid_order = sorted(range(S), key=lambda n: (layer[n], row[n], col[n]))
    world = World(task, SplitMix64(0))  # the kernels' stream in run_script
    Q = [[0.0] * A for _ in range(S)]
    predecessors = [[] for _ in range(S)]  # distinct (s, a, r) seen before s'
    counts = Counts(task, Q_true)

    def V(s):
        return 0.0 if s < 0 else max(Q[s])

    def write(s, a, new):
        counts.write(Q, s, a, new)

    def spatial_propagation(u, b):  # figure 1
        rose = []
        if Q[u][b] <= 0:  # rho Q(u, b) <= 0 <= any Q(n, b) it may raise
            return rose
        for n in in_grid_order:
            if n == u or task.terminal[n] or layer[n] != layer[u]:
                continue
            dist = math.sqrt((row[n] - row[u]) ** 2 + (col[n] - col[u]) ** 2)
            reducing_factor = 1.0 - min(1.0, p["beta"] * dist)
            if reducing_factor <= 0 or Q[n][b] < 0:
                continue
            if reducing_factor * Q[u][b] > Q[n][b]:
                before = V(n)
                write(n, b, reducing_factor * Q[u][b])
                if V(n) - before > p["threshold"]:
                    rose.append(n)
        return rose

    def temporal_propagation(m, queue):  # figure 2
        for (s, a, r) in predecessors[m]:
            old, before = Q[s][a], V(s)
            write(s, a, old + p["alpha"] * (r + p["gamma"] * V(m) - old))
            if abs(Q[s][a] - old) > p["threshold"]:
                queue.append((s, a, V(s) - before > p["threshold"]))

    for s, acts in zip(starts, actions):  # figure 3
        s = world.start(s)
        for a in acts[:task.max_steps]:
            s2, r = world.step(s, a)
            counts.step(s)
            before = V(s)
            write(s, a, Q[s][a] + p["alpha"] * (r + p["gamma"] * V(s2) - Q[s][a]))
            if s2 >= 0 and (s, a, r) not in predecessors[s2]:
                predecessors[s2].append((s, a, r))
            queue = [(s, a, V(s) - before > p["threshold"])]
            while queue:
                u, b, u_rose = queue.pop(0)
                rose = [u] if u_rose else []
                if p["spatial"]:
                    rose += spatial_propagation(u, b)
                if p["temporal"]:
                    for m in rose:
                        temporal_propagation(m, queue)
            if s2 < 0 or task.terminal[s2]:
                break
            s = s2
        counts.end(s2)
    return Q, counts.count

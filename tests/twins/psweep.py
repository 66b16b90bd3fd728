"""Prioritized sweeping, Sutton & Barto (2018) section 8.4 (deterministic
model), in plain Python: the queue is a dict, its first element found by a
scan (highest priority, then lowest pair id s * A + a)."""
from __future__ import annotations

from typing import TYPE_CHECKING

from twins.counts import Counts
from twins.rng import SplitMix64
from twins.world import World

if TYPE_CHECKING:
    from pqrep.tasks.task import Task


def psweep_twin(task: Task, p: dict, starts: list[int], actions: list[list[int]],
                Q_true: list[list[float]]) -> tuple[list[list[float]], dict[str, int]]:
    S, A = task.next.shape
    Q = [[0.0] * A for _ in range(S)]
    model = {}  # (s, a) -> (r, s')
    leads_to = [[] for _ in range(S)]  # s' -> [(s, a, r)], in order of first sight
    queue = {}  # (s, a) -> priority
    n = p["n"]
    counts = Counts(task, Q_true)
    world = World(task, SplitMix64(0))  # the kernels' stream in run_script

    def V(s):
        return 0.0 if s < 0 else max(Q[s])

    def insert(s, a, priority):
        if priority > queue.get((s, a), -1.0):
            queue[(s, a)] = priority

    for s, acts in zip(starts, actions):
        s = world.start(s)
        for a in acts[:task.max_steps]:
            s2, r = world.step(s, a)  # (c)
            counts.step(s)
            model[(s, a)] = (r, s2)  # (d)
            if s2 >= 0 and (s, a, r) not in leads_to[s2]:
                leads_to[s2].append((s, a, r))
            priority = abs(r + p["gamma"] * V(s2) - Q[s][a])  # (e)
            if priority > p["threshold"]:  # (f)
                insert(s, a, priority)
            done = 0
            while queue and done < n:  # (g)
                u, b = max(queue, key=lambda k: (queue[k], -(k[0] * A + k[1])))
                del queue[(u, b)]
                ru, su = model[(u, b)]
                counts.write(Q, u, b, Q[u][b] + p["alpha"] * (ru + p["gamma"] * V(su) - Q[u][b]))
                done += 1
                for (sb, ab, rb) in leads_to[u]:
                    priority = abs(rb + p["gamma"] * V(u) - Q[sb][ab])
                    if priority > p["threshold"]:
                        insert(sb, ab, priority)
            if s2 < 0 or task.terminal[s2]:
                break
            s = s2
        counts.end(s2)
    return Q, counts.count

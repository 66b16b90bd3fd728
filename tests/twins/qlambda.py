"""Watkins's Q(lambda), Sutton & Barto (1998) figure 7.14, in plain Python."""
from __future__ import annotations

from typing import TYPE_CHECKING

from twins.counts import Counts
from twins.rng import SplitMix64
from twins.world import World

if TYPE_CHECKING:
    from pqrep.tasks.task import Task


def qlambda_twin(task: Task, p: dict, starts: list[int], actions: list[list[int]],
                 Q_true: list[list[float]]) -> tuple[list[list[float]], dict[str, int]]:
    S, A = task.next.shape
    Q = [[0.0] * A for _ in range(S)]
    counts = Counts(task, Q_true)
    world = World(task, SplitMix64(0))  # the kernels' stream in run_script

    for s, acts in zip(starts, actions):
        s = world.start(s)
        e = {}  # (s, a) -> trace; absent means 0
        a = acts[0]
        length = min(len(acts), task.max_steps)
        for t in range(length):
            s2, r = world.step(s, a)  # take a, observe r, s'
            counts.step(s)
            # the episode ends at an outcome or a terminal state (V = 0), or is
            # cut after its last step (the script's or max_steps'): no terminal
            # reward, delta bootstraps from V(s') as on any step, and no a'
            cut = t + 1 == length
            done = s2 < 0 or task.terminal[s2] or cut
            v2 = 0.0 if s2 < 0 else max(Q[s2])
            if not done:
                a2 = acts[t + 1]  # choose a' from s'
                a_star = a2 if Q[s2][a2] == v2 else Q[s2].index(v2)
            delta = r + p["gamma"] * v2 - Q[s][a]
            if p["trace"] == "replacing":  # section 7.8: other actions of s to 0
                for b in range(A):
                    e.pop((s, b), None)
                e[(s, a)] = 1.0
            else:
                e[(s, a)] = e.get((s, a), 0.0) + 1.0
            for (x, b), trace in e.items():
                if trace != 0.0:
                    counts.write(Q, x, b, Q[x][b] + p["alpha"] * delta * trace)
            if done:
                break
            if p["naive"] or a2 == a_star:
                e = {k: v * (p["gamma"] * p["lambda"]) for k, v in e.items()}
            else:  # an exploratory a': the traces are cut
                e = {}
                counts.count["trace_cuts"] += 1
            s, a = s2, a2
        counts.end(s2)
    return Q, counts.count

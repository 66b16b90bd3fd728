"""splitmix64 in plain Python: the twins' copy of learners.common.uniform."""
from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from pqrep.tasks.task import Task

MASK = (1 << 64) - 1


class SplitMix64:
    def __init__(self, seed):
        self.state = seed & MASK

    def next(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def uniform(self) -> float:
        return (self.next() >> 11) * 2.0 ** -53

    def randint(self, n: int) -> int:
        return min(int(self.uniform() * n), n - 1)


def step(task: Task, s: int, a: int, stream: SplitMix64) -> tuple[int, float]:
    """(s', r) of one real step on the task's table: the one outcome of a
    deterministic table, or, for a stochastic one, the first outcome whose
    running sum of probabilities exceeds a draw u from `stream` (the last
    possible outcome when rounding leaves the sum below u)."""
    if task.outcomes is None:
        return int(task.next[s, a]), float(task.reward[s, a])
    onext, oreward, oprob = task.outcomes
    possible = [k for k in range(oprob.shape[2]) if oprob[s, a, k] > 0]
    u, total = stream.uniform(), 0.0
    for k in possible:
        total += oprob[s, a, k]
        if u < total or k == possible[-1]:
            return int(onext[s, a, k]), float(oreward[s, a, k])

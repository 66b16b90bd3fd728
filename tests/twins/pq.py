"""PQ-learning's twin: the package's plain PQ of figures 1 to 3
(pqrep.learners.pq_figures) on the twins' world and counts."""
from __future__ import annotations

from typing import TYPE_CHECKING

from pqrep.learners.pq_figures import pq_learning
from twins.counts import Counts
from twins.rng import SplitMix64
from twins.world import World

if TYPE_CHECKING:
    from pqrep.tasks.task import Task


def pq_twin(task: Task, p: dict, starts: list[int], actions: list[list[int]],
            Q_true: list[list[float]]) -> tuple[list[list[float]], dict[str, int]]:
    counts = Counts(task, Q_true)
    Q = pq_learning(task, p, starts, actions, World(task, SplitMix64(0)), counts)  # the kernels' stream in run_script
    return Q, counts.count

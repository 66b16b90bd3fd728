"""Scripted experience for the kernel-vs-twin tests."""
from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from pqrep.tasks.task import Task


def scripted_experience(task: Task, truth: dict[str, np.ndarray], n_episodes: int, length: int, seed: int,
                        teacher_share: float = 0.6,
                        starts_from: Sequence[int] | None = None) -> tuple[list[int], list[list[int]]]:
    """Episodes that follow pi* with probability teacher_share, otherwise a
    random action, cut to the steps they really take (so that the twins and the
    kernels consume exactly the same list).  Start states are drawn from
    `starts_from` (default: every non-terminal state)."""
    rng = np.random.default_rng(seed)
    nonterminal = task.nonterminal if starts_from is None else np.asarray(starts_from)
    starts, actions = [], []
    for _ in range(n_episodes):
        s = int(rng.choice(nonterminal))
        starts.append(s)
        acts = []
        for _ in range(length):
            a = (int(truth["policy"][s]) if rng.random() < teacher_share
                 else int(rng.integers(task.next.shape[1])))
            acts.append(a)
            s2 = task.next[s, a]
            if s2 < 0 or task.terminal[s2]:
                break
            s = int(s2)
        actions.append(acts)
    return starts, actions

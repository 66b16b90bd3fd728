"""Scripted experience, and the driver that feeds it to a kernel, for the
kernel-vs-twin tests: episode e starts at starts[e] and takes the actions in
actions[e] until the list ends, the episode ends, or it is cut at max_steps."""
from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from pqrep.learners import params
from pqrep.learners.common import N_COUNTERS, Script, referee_of
from pqrep.learners.run import make_learner

if TYPE_CHECKING:
    from pqrep.tasks.task import Task


def script_arrays(starts: Sequence[int], actions: Sequence[Sequence[int]]) -> Script:
    """The flat arrays the kernels read a script from (learners.common.Script)."""
    if any(len(acts) == 0 for acts in actions):
        raise ValueError("every scripted episode needs at least one action")
    offsets = np.concatenate([[0], np.cumsum([len(x) for x in actions])]).astype(np.int64)
    flat = np.fromiter((a for acts in actions for a in acts), dtype=np.int64, count=offsets[-1])
    return Script(np.asarray(starts, dtype=np.int64), flat, offsets)


def run_script(task: Task, truth: dict[str, np.ndarray], algo: str, learner_params: dict,
               starts: Sequence[int], actions: Sequence[Sequence[int]]) -> tuple[np.ndarray, np.ndarray]:
    """Drive a learner by scripted experience from the random stream's seed 0
    (the twins' too: slip, continuous starts and planning draw from it).
    Returns the final Q and counters."""
    learner = make_learner(algo, task, params.learner_params(algo, learner_params))
    S, A = task.next.shape
    Q = np.zeros((S, A))
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    rng = np.zeros(1, dtype=np.uint64)
    teacher = np.zeros(S, dtype=np.int64)
    learner.episodes(len(starts), Q, referee_of(truth["Q"]), counters, rng, 0, 0.0, teacher,
                     script_arrays(starts, actions))
    return Q, counters


def scripted_experience(task: Task, truth: dict[str, np.ndarray], n_episodes: int, length: int, seed: int,
                        teacher_share: float = 0.6,
                        starts_from: Sequence[int] | None = None) -> tuple[list[int], list[list[int]]]:
    """Episodes that follow pi* with probability teacher_share, otherwise a
    random action, cut to the steps they take on the task's table (so that
    the twins and the kernels consume exactly the same list when the task
    neither slips nor moves continuously).  Start states are drawn from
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

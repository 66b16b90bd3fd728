"""The counts every twin keeps, in plain Python, written from docs/method.md,
"Learners": each write of a Q value against its optimum Q*, each step's
state, each episode's end.  Q(lambda)'s twin counts its trace cuts itself."""
from __future__ import annotations

from typing import TYPE_CHECKING

from pqrep.tasks.task import FAILURE

if TYPE_CHECKING:
    from pqrep.tasks.task import Task

NAMES = ("steps", "backups", "decreases", "overshoots", "successes", "failures", "cuts", "trace_cuts", "visited",
         "strayed_states", "negatives_raised")


class Counts:
    """count[name] for each of NAMES; Q_true the optimum Q* (lists of floats)."""

    def __init__(self, task: Task, Q_true: list[list[float]]):
        self.task, self.Q_true = task, Q_true
        self.count = dict.fromkeys(NAMES, 0)
        self.visited = set()
        self.strayed = set()

    def step(self, s: int) -> None:
        """A real step taken from state s."""
        self.count["steps"] += 1
        self.visited.add(s)
        self.count["visited"] = len(self.visited)

    def write(self, Q: list[list[float]], s: int, a: int, new: float) -> None:
        """Q(s, a) <- new: a backup; a decrease when it lowers a value whose
        Q* > 0; an overshoot when it raises one above Q* + 1e-9 max(1, Q*);
        either makes s a strayed state; a value below 0 that rises, a
        negative raised."""
        old, optimum = Q[s][a], self.Q_true[s][a]
        lowered = optimum > 0 and new < old
        over = optimum > 0 and new > old and new > optimum + 1e-9 * max(1.0, optimum)
        self.count["decreases"] += lowered
        self.count["overshoots"] += over
        if lowered or over:
            self.strayed.add(s)
            self.count["strayed_states"] = len(self.strayed)
        if old < 0 and new > old:
            self.count["negatives_raised"] += 1
        Q[s][a] = new
        self.count["backups"] += 1

    def end(self, s2: int) -> None:
        """An episode whose last step reached s2 (a state or an outcome code)."""
        if not (s2 < 0 or self.task.terminal[s2]):
            self.count["cuts"] += 1  # its length cap: the script's or max_steps
        elif s2 == FAILURE:
            self.count["failures"] += 1
        else:  # SUCCESS, or a terminal state
            self.count["successes"] += 1

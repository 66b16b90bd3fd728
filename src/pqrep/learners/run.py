"""One learning run: a learner, a regime and a seed over the checkpoint
schedule (docs/method.md, "Regimes"), returning the Q snapshots and cumulative counters."""
import time
from collections.abc import Callable

import numpy as np

from pqrep.learners import learner_class, params
from pqrep.layout import RUN_COUNTERS
from pqrep.learners.common import N_COUNTERS, no_script, referee_of
from pqrep.learners.teacher import teacher_actions
from pqrep.tasks.task import Task

PROGRESS_CHUNK = 256  # episodes between progress reports


def make_learner(algo: str, task: Task, learner_params: dict) -> object:
    return learner_class(algo)(task, learner_params)


def run(task: Task, truth: dict[str, np.ndarray], algo: str, learner_params: dict, regime: str,
        epsilon: float, seed: int, checkpoints: list[int], progress: Callable | None = None,
        explore: str = "others", teacher: str = "optimal", teacher_error: float = 0.0) -> dict[str, np.ndarray]:
    """Run `algo` for max(checkpoints) episodes; snapshot Q at each checkpoint.

    `truth` supplies the teacher's pi* (directed regime; `teacher` and
    `teacher_error` make it wrong, learners.teacher) and Q*, used only to
    count `decreases` and `overshoots` (learners.common.Referee); the learner
    never reads Q*.
    `progress(episode, total, counters)` is called every PROGRESS_CHUNK episodes.
    """
    p = params.learner_params(algo, learner_params)
    regime_code, epsilon = params.regime_params(regime, epsilon, explore, teacher, teacher_error)
    checkpoints = params.checkpoints(checkpoints)
    learner = make_learner(algo, task, p)
    S, A = task.next.shape
    Q = np.zeros((S, A))
    referee = referee_of(truth["Q"])
    taught = teacher_actions(truth["policy"], task.terminal, params.seed(seed), teacher, teacher_error, A)
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    rng = np.array([params.seed(seed)], dtype=np.uint64)
    script = no_script()

    def advance(n):
        learner.episodes(n, Q, referee, counters, rng, regime_code, epsilon, taught, script)

    advance(0)  # compile (or load from numba's cache) before the clock starts
    K = len(checkpoints)
    out = {"episodes": np.array(checkpoints, dtype=np.int64),
           "Q": np.zeros((K, S, A)),
           **{name: np.zeros(K, dtype=np.int64) for name in RUN_COUNTERS},
           "cpu_seconds": np.zeros(K),
           "memory_bytes": np.zeros(K, dtype=np.int64)}
    done, cpu = 0, 0.0
    for k, target in enumerate(checkpoints):
        while done < target:
            n = min(PROGRESS_CHUNK, target - done)
            t0 = time.thread_time()  # this thread's CPU: workflow jobs may share a process
            advance(n)
            cpu += time.thread_time() - t0
            done += n
            if not np.isfinite(Q).all():
                raise FloatingPointError(f"{algo}: Q holds NaN or infinity after episode {done}")
            if progress is not None:
                progress(done, checkpoints[-1], counters)
        out["Q"][k] = Q
        for slot, name in enumerate(RUN_COUNTERS):  # the counters' slots are in this order
            out[name][k] = counters[slot]
        out["cpu_seconds"][k] = cpu
        out["memory_bytes"][k] = Q.nbytes + learner.memory_bytes()  # its arrays in use
    return out

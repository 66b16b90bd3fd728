"""Every learner's kernel compiled into numba's cache, two processes at a
time, before the first test that runs a learner (the `kernels` fixture of
tests/conftest.py).  Without it, from a cold cache (a fresh clone, or after
an edit of a learner), both pytest-xdist workers and the workflows the tests
run compile the same kernels side by side, each about 5 to 20 s."""
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

import numpy as np

TOY = Path(__file__).resolve().parent / "learners" / "sarsa.py"
ALGOS = ("pq", "psweep", "qlambda", "dyna_q", "sarsa")  # the longest to compile first


def compile_learner(algo: str) -> str:
    """Compile (or load) `algo`'s kernel: a scripted run of no episodes
    compiles the same signature as every run (learners.common.task_inputs)."""
    from pqrep.learners import registry
    from twins.scripts import run_script
    from pqrep.tasks.task import make_task

    if algo not in registry.algos():
        registry.add([str(TOY)])
    task = make_task(25, 5)
    run_script(task, {"Q": np.zeros(task.next.shape)}, algo, {}, [], [])
    return algo


def compile_kernels(processes: int = 2) -> list[str]:
    with ProcessPoolExecutor(processes, mp_context=get_context("spawn")) as pool:
        return list(pool.map(compile_learner, ALGOS))

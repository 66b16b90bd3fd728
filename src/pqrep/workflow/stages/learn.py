"""The learn stage: one run of one learner, and its metrics from the
snapshots in memory."""
import contextlib
import sys
from types import SimpleNamespace

import numpy as np

from pqrep import artefacts, provenance
from pqrep.layout import RUN_KEYS, TRUTH_KEYS
from pqrep.learners import family
from pqrep.learners.params import snapshot_episodes
from pqrep.measure.metrics import RUN_COLUMNS, run_rows
from pqrep.measure.metrics import return_table as metric_table
from pqrep.tasks.task import Task, make_task
from pqrep.workflow.runs import TEACHER
from pqrep.workflow.stages.jobs import params_array
from pqrep.workflow.stages.truth import load_truth


def return_table(truth: dict[str, np.ndarray], task: Task, task_params: dict, gamma: float) -> dict:
    """What the return_gap metric needs: the truth's arrays, the task's start
    states, slip and episode cap (a validated task has all three), gamma."""
    return metric_table(truth, task.starts, task_params["slip"], gamma, task_params["max_steps"])


def learn(truth_path: str, out: SimpleNamespace, spec: dict, log: str | None = None, threads: int = 1,
          table: dict | None = None) -> None:
    """One run.  `spec`: variant, regime, algo, seed, task, gamma, learners,
    epsilon, explore, episodes, checkpoints, and a directed run's teacher
    and teacher_error (as the workflow's learn rule passes them).
    With `table`, the run's metrics are written there too, from the snapshots
    in memory (the same rows as run_metrics reads back from the file).
    Progress is appended to the file `log` (standard error without one).
    Numba's threads (of this thread) are capped to the job's `threads`."""
    import numba

    from pqrep.learners.run import run  # numba: imported by the jobs that run it
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    task, truth = load_truth(truth_path, spec["task"])
    algo = spec["algo"]
    given = {**spec["learners"][family(algo)], "gamma": spec["gamma"]}  # merged with the defaults by run()
    checkpoints = snapshot_episodes(spec)
    name = f"{spec['variant']}/{spec['regime']}/{algo}/seed{spec['seed']}"

    with open(log, "a") if log else contextlib.nullcontext(sys.stderr) as log_file:
        def progress(done, total, counters):
            print(f"{name}: episode {done}/{total}, {counters[0]} steps, {counters[1]} backups",
                  file=log_file, flush=True)

        result = run(task, truth, algo, given, spec["regime"], spec["epsilon"], spec["seed"],
                     checkpoints, progress=progress, explore=spec["explore"],
                     **{k: spec[k] for k in TEACHER if k in spec})
    provenance.save_npz(out, {**result, "params": params_array(spec)})
    if table is not None:
        artefacts.save_rows(table, RUN_COLUMNS, run_rows(result, truth["Q"], truth["V"], truth["terminal"],
                                                  return_table(truth, task, spec["task"], spec["gamma"])))


def run_metrics(run_path: str, truth_path: str, out: str) -> None:
    """A run's metrics table from its .npz alone (the workflow's learn job
    writes it from memory; this reads a cached run back)."""
    truth = artefacts.load_npz(truth_path, TRUTH_KEYS)
    result = artefacts.load_npz(run_path, RUN_KEYS)
    if result["Q"].shape[1:] != truth["Q"].shape:
        raise artefacts.ArtefactError(f"{run_path}: Q has shape {result['Q'].shape[1:]}, "
                               f"the ground truth {truth['Q'].shape}")
    if not np.isfinite(result["Q"]).all():
        raise artefacts.ArtefactError(f"{run_path}: Q holds NaN or infinity")
    spec = artefacts.read_params(run_path)
    table = return_table(truth, make_task(**spec["task"]), spec["task"], spec["gamma"])
    artefacts.save_rows(out, RUN_COLUMNS, run_rows(result, truth["Q"], truth["V"], truth["terminal"], table))

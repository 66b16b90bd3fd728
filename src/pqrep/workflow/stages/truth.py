"""The ground truth stage (equation 2 of the paper) and how a learn job reads
a ground truth back."""
import functools
import json
import threading
from types import SimpleNamespace

import numpy as np

from pqrep import artefacts, provenance
from pqrep.layout import TRUTH_KEYS
from pqrep.tasks.task import Task, make_task
from pqrep.workflow.stages.jobs import params_array


def ground_truth(out: SimpleNamespace, task_params: dict, gamma: float, require_positive: bool, code: str) -> None:
    """The ground truth of a task (its parameters without its start states:
    where episodes start changes no value, so variants that differ only there
    share one file, pqrep.workflow.runs.truth_task); `code`, the hash of the
    code that made it, is kept with the task, gamma and the V* > 0 check in
    the .npz's params."""
    params = {"task": task_params, "gamma": gamma, "require_positive": require_positive, "code": code}
    task = make_task(**task_params)
    truth = _solved(json.dumps([task_params, gamma, require_positive], sort_keys=True))
    provenance.save_npz(out, {**task_arrays(task), **truth, "params": params_array(params)})


def task_arrays(task: Task) -> dict[str, np.ndarray]:
    """The task's table as a ground truth file keeps it (a deterministic
    table's outcome arrays are empty; the start states are the runs')."""
    onext, oreward, oprob = task.outcome_arrays()
    return {"next": task.next, "reward": task.reward, "terminal": task.terminal,
            "coords": task.coords, "outcome_next": onext,
            "outcome_reward": oreward, "outcome_prob": oprob}


@functools.lru_cache(maxsize=16)
def _solved(key):
    """Policy iteration once per (task, gamma) in a process: a sweep's variants
    that change only the learners share one ground truth (their files are
    written each, with the same arrays).  Read-only, since it is shared."""
    from pqrep.tasks.ground_truth import solve
    task_params, gamma, require_positive = json.loads(key)
    truth = solve(make_task(**task_params), gamma, require_positive)
    for a in truth.values():
        a.flags.writeable = False
    return truth


_TRUTHS = {}  # (fingerprint, task) -> (task, truth): the last few read in this process
_TRUTHS_LOCK = threading.Lock()  # the learn jobs are threads
KEEP_TRUTHS = 8


def load_truth(path: str, task_params: dict) -> dict[str, np.ndarray]:
    """The ground truth and the task it belongs to; refuses a stale or foreign file.
    The learn jobs of a workflow share one process and a sweep's runs mostly
    one ground truth (its variants change the learners): a truth is read once
    per content, known by the fingerprint its writer left (reading
    it was half of a test-grid run's time).  Read-only, since it is shared."""
    try:
        key = (provenance.fingerprint(path), json.dumps(task_params, sort_keys=True))
    except FileNotFoundError:
        raise artefacts.ArtefactError(f"{path}: missing") from None
    hit = _TRUTHS.get(key)
    if hit is None:
        truth = artefacts.load_npz(path, TRUTH_KEYS)
        task = make_task(**task_params)
        if truth["next"].shape != task.next.shape or not np.array_equal(truth["next"], task.next):
            raise artefacts.ArtefactError(f"{path}: its transition table is not that of task {task_params}")
        for a in truth.values():
            a.flags.writeable = False
        with _TRUTHS_LOCK:
            while len(_TRUTHS) >= KEEP_TRUTHS:
                _TRUTHS.pop(next(iter(_TRUTHS)))
            _TRUTHS[key] = hit = (task, truth)
    return hit

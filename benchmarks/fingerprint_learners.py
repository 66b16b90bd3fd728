"""One hash of what every learner computes: the Q snapshots and the steps,
backups and decreases of each learner setting x regime x seeds 0 and 1 on
three tasks (the paper's grid, slip 0.1, a coarse continuous grid).

    .venv/bin/python benchmarks/fingerprint_learners.py

A kernel rewritten for speed must print the same hash before and after
(4 s).  The one for the kernels of 2026-12-13 is 5010643f6a8396cb...
"""
import hashlib
import os
from pathlib import Path

os.environ.setdefault("NUMBA_CACHE_DIR", str(Path(__file__).resolve().parents[1] / ".numba_cache"))

import numpy as np  # noqa: E402

from pqrep.tasks.ground_truth import solve  # noqa: E402
from pqrep.learners.run import run  # noqa: E402
from pqrep.tasks.task import make_task  # noqa: E402

TASKS = [dict(d_bin=5.0, theta_bin=1.0), dict(d_bin=5.0, theta_bin=1.0, slip=0.1),
         dict(d_bin=10.0, theta_bin=2.0, dynamics="continuous")]
SETTINGS = [("pq", {}), ("pq", {"spatial": False}), ("pq", {"temporal": False}), ("qlambda", {}),
            ("qlambda", {"trace": "accumulating"}), ("qlambda", {"naive": True}),
            ("qlambda", {"lambda": 0.0}), ("dyna_q", {}), ("psweep", {})]


def main():
    h = hashlib.sha256()
    for task_args in TASKS:
        task = make_task(**task_args)
        truth = solve(task, 0.9)
        for algo, learner_params in SETTINGS:
            for regime, epsilon in [("self", 0.8), ("directed", 0.4)]:
                for seed in (0, 1):
                    out = run(task, truth, algo, learner_params, regime, epsilon, seed, [10, 100, 300])
                    for k in ("Q", "steps", "backups", "decreases"):
                        h.update(np.ascontiguousarray(out[k]).tobytes())
    print(h.hexdigest())


if __name__ == "__main__":
    main()

"""What a learn job would pay before it learns if it ran in a process of its
own (Snakemake's `script:` or a `run:` job outside the default profile's
threads): Python, numpy, numba and pqrep imported, PQ's kernel loaded from
numba's cache and run on a small grid for no episodes.  Timed from
outside, paired against a bare `python -c pass`:

    farm-bench -n 10 --vs '.venv/bin/python -c pass' -- .venv/bin/python benchmarks/bench_job_startup.py

docs/design.md ("Jobs share a few worker processes") sets its median beside
the median learn job's wall time (results/benchmarks/learn/); that gap is
why the stages run in worker processes started once per workflow.
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "tests"))

from kernel_cache import compile_learner  # noqa: E402

compile_learner("pq")

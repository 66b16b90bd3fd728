import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))

import pytest  # noqa: E402

from pqrep.tasks.ground_truth import solve  # noqa: E402
from pqrep.tasks.task import make_task  # noqa: E402


def pytest_collection_modifyitems(items):
    """The tests of the shared end-to-end run last: while one worker makes
    it, the other runs the unit tests instead of waiting on it."""
    items.sort(key=lambda item: "done" in getattr(item, "fixturenames", ()))


@pytest.fixture(scope="session")
def kernels(tmp_path_factory, worker_id):
    """Every learner's kernel in numba's cache (tests/kernel_cache.py), once
    a session, before the first test that runs a learner: in its process, or
    through a workflow (`done`, `searched`).  Such a test asks for this
    fixture; one that runs none compiles nothing.  Under pytest-xdist the
    first worker to ask compiles and the other waits on its lock, so no
    kernel is compiled twice at once."""
    from kernel_cache import compile_kernels
    from workflow_helpers import shared
    with shared(tmp_path_factory, worker_id, "kernels") as (_, made):
        if not made:
            compile_kernels()


@pytest.fixture(scope="session")
def paper_task():
    return make_task(5, 1)


@pytest.fixture(scope="session")
def paper_truth(paper_task):
    return solve(paper_task, 0.9)


@pytest.fixture(scope="session")
def small_task():
    """20 x 20 states, 2 terminal: small enough for the slow twins."""
    return make_task(25, 5)


@pytest.fixture(scope="session")
def small_truth(small_task):
    return solve(small_task, 0.9)


@pytest.fixture(scope="session")
def done(tmp_path_factory, worker_id, kernels):
    """The workflow run once on config/test.yaml in a temporary folder (and
    its report), shared by every pytest-xdist worker; tests only read it."""
    from workflow_helpers import shared, snakemake
    with shared(tmp_path_factory, worker_id, "replication") as (work, made):
        if not made:
            snakemake(work, "--cores", "2")
            snakemake(work, "--report", "results/report.html")
    return work

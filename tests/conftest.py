import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))

import pytest  # noqa: E402

from pqrep.ground_truth import solve  # noqa: E402
from pqrep.task import make_task  # noqa: E402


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
def done(tmp_path_factory):
    """The workflow run once on config/test.yaml in a temporary folder (and its report)."""
    from workflow_helpers import snakemake
    work = tmp_path_factory.mktemp("replication")
    snakemake(work, "--cores", "2")
    snakemake(work, "--report", "results/report.html")
    return work

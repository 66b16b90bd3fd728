"""numba's cache is kept per version of the compiled sources (numba_cache.py):
its own check sees only the file holding a kernel, not the helpers it inlines."""
import ast
import os
from pathlib import Path

import numba
import numpy as np
import pytest

from pqrep import numba_cache
from pqrep.learners import common  # noqa: F401  (keys the cache on import)


def test_kernels_cache_in_the_folder_of_the_current_sources():
    folder = Path(numba.config.CACHE_DIR)
    assert folder.name == numba_cache.key()
    assert folder.parent.name != numba_cache.key()  # keyed once, not nested
    assert os.environ["NUMBA_CACHE_DIR"] == str(folder)


def test_keying_twice_does_not_nest():
    before = os.environ["NUMBA_CACHE_DIR"]
    numba_cache.use_keyed_cache()
    assert os.environ["NUMBA_CACHE_DIR"] == before


def imports_numba(path):
    """Whether the module at `path` imports numba at its top (a compiled module)."""
    return any(isinstance(node, ast.Import) and any(a.name.split(".")[0] == "numba" for a in node.names)
               or isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "numba"
               for node in ast.parse(path.read_text()).body)


def test_the_compiled_sources_are_every_compiled_module_and_what_they_compile():
    package = Path(numba_cache.__file__).parent
    compiled = {p for p in package.rglob("*.py") if imports_numba(p)}
    sources = set(numba_cache.compiled_sources())
    assert compiled <= sources
    # beside them tasks/task.py, whose plain move and outcome tasks/dynamics.py compiles, and
    # the learners' other files (a learner's file is found by the folder it lies in)
    assert {p for p in sources - compiled if p.parent.name != "learners"} == {package / "tasks" / "task.py"}
    assert {p.relative_to(package).as_posix() for p in compiled} >= {
        "jit.py", "tasks/dynamics.py", "learners/common.py", "learners/model.py", "learners/pq.py",
        "measure/returns.py"}


def test_key_covers_the_inlined_helpers(tmp_path):
    files = [tmp_path / "common.py", tmp_path / "pq.py"]
    files[0].write_text("def helper(): return 1\n")
    files[1].write_text("kernel\n")
    k1 = numba_cache.key(files)
    files[0].write_text("def helper(): return 2\n")  # an edit of the helper alone
    assert numba_cache.key(files) != k1


@pytest.mark.usefixtures("kernels")
def test_every_caller_reaches_one_compiled_signature(paper_task, paper_truth):
    """The task's tables, its outcomes and the teacher reach a kernel read-only
    whoever calls (learners.common.task_inputs): a writable array where a
    read-only one was seen compiles the kernel again (about 20 s for PQ)."""
    from pqrep.learners import qlambda
    from pqrep.learners.run import run
    from twins.scripts import run_script
    from pqrep.tasks.task import make_task

    slippery = make_task(name="frozenlake", slippery=True)
    frozen_policy = paper_truth["policy"].copy()
    frozen_policy.flags.writeable = False
    run(paper_task, {**paper_truth, "policy": frozen_policy}, "qlambda", {}, "directed", 0.4, 0, [1])
    run(paper_task, paper_truth, "qlambda", {}, "directed", 0.4, 0, [1])  # a writable policy
    run(slippery, {"Q": np.zeros((64, 4)), "policy": np.zeros(64, dtype=np.int64)}, "qlambda", {},
        "self", 0.4, 0, [1])
    run_script(paper_task, paper_truth, "qlambda", {}, [0], [[1]])
    assert len(qlambda.run_episodes.signatures) == 1

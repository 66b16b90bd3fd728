"""Running the workflow from the tests: a clean folder, the test config."""
import fcntl
import os
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")
TEST_CONFIG = ROOT / "config" / "test.yaml"
ENV = {"NUMBA_CACHE_DIR": str(ROOT / ".numba_cache")}


def snakemake(workdir, *args, config=TEST_CONFIG, check=True, timeout=900):
    """`snakemake` as a user types it, on the test config (config=None: none
    given, the workflow's default)."""
    chosen = ["--configfile", str(config)] if config else []
    cmd = [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "--directory", str(workdir), *args, *chosen]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env={**os.environ, **ENV})
    if check and p.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{p.stdout[-3000:]}\n{p.stderr[-5000:]}")
    return p


class Finished:
    def __init__(self, returncode, output):
        self.returncode, self.stdout, self.stderr = returncode, output, output


def forked_snakemake(workdir, *args):
    """The `snakemake` command line, run by snakemake.cli.main in a forked
    child of this process: the same code path as the console script, without
    its 1.5 s of imports (for the many planning-only cases of the tests).
    stdout and stderr are read together."""
    import snakemake.cli  # noqa: F401  (imported once, before the fork)
    argv = ["-s", str(ROOT / "Snakefile"), "--directory", str(workdir), *args]
    with tempfile.TemporaryFile("w+") as out:
        pid = os.fork()
        if pid == 0:  # the child: never returns into pytest
            code = 1
            try:
                os.dup2(out.fileno(), 1)
                os.dup2(out.fileno(), 2)
                # pytest's capture may have replaced the streams: write to the fds
                sys.stdout = open(1, "w", closefd=False)
                sys.stderr = open(2, "w", closefd=False)
                os.environ.update(ENV)
                snakemake.cli.main(argv)
            except SystemExit as e:  # what the interpreter does with sys.exit(...)
                if isinstance(e.code, str):
                    print(e.code, file=sys.stderr)
                code = e.code if isinstance(e.code, int) else 1
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        _, status = os.waitpid(pid, 0)
        out.seek(0)
        return Finished(os.waitstatus_to_exitcode(status), out.read())


@contextmanager
def shared(tmp_path_factory, worker_id, name):
    """A folder made once per test session, whichever pytest-xdist worker asks
    first; the others wait for it.  Yields (folder, made): build it when not
    made (an exception leaves it unmade for the next to try)."""
    if worker_id == "master":  # not under xdist
        yield tmp_path_factory.mktemp(name), False
        return
    root = tmp_path_factory.getbasetemp().parent
    folder, marker = root / name, root / f"{name}.made"
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        made = marker.exists()
        folder.mkdir(exist_ok=True)
        yield folder, made
        marker.touch()

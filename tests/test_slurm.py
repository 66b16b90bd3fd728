"""The SLURM path on a real SLURM: a one-node SLURM with accounting started
on this machine (tests/slurm/one_node.sh), the project's own profiles/slurm
with its two placeholders given on the command line.  A learn job cancelled
with scancel while it runs stops the workflow with a message that names the
job and its log, nothing already written is lost, and the same command run
again completes with the local run's results (make test-slurm; CI runs it last)."""
import hashlib
import os
import re
import subprocess
import time

import pytest
import yaml

from pqrep import layout

from test_cluster import fingerprints
from workflow_helpers import ENV, ROOT, SNAKEMAKE, TEST_CONFIG

pytestmark = pytest.mark.slurm
ONE_NODE = ROOT / "tests" / "slurm" / "one_node.sh"
PARTITION = ACCOUNT = "pqrep"  # what one_node.sh sets up


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    if os.geteuid() != 0:
        if os.environ.get("PQREP_REQUIRE_SLURM"):
            pytest.fail("PQREP_REQUIRE_SLURM is set but this is not root: one_node.sh starts daemons as root")
        pytest.skip("a one-node SLURM needs root (tests/slurm/one_node.sh)")
    state = tmp_path_factory.mktemp("slurm")
    subprocess.run([str(ONE_NODE), "start", str(state)], check=True, timeout=900)
    yield state
    subprocess.run([str(ONE_NODE), "stop", str(state)], timeout=120)


def profile_command(work):
    """`snakemake --profile profiles/slurm` with the profile's placeholders
    given on the command line (--default-resources replaces the profile's
    list whole, so the rest of it is repeated)."""
    profile = yaml.safe_load((ROOT / "profiles/slurm/profile.yaml").read_text())
    resources = {**profile["default-resources"], "slurm_partition": PARTITION, "slurm_account": ACCOUNT}
    return [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "--directory", str(work),
            "--profile", str(ROOT / "profiles/slurm"),
            "--default-resources", *[f"{k}={v}" for k, v in resources.items()],
            "--configfile", str(TEST_CONFIG)]


def squeue():
    """(job id, state, comment) of every job in the queue."""
    out = subprocess.run(["squeue", "-h", "-o", "%i|%T|%k"], capture_output=True, text=True).stdout
    return [tuple(line.split("|", 2)) for line in out.splitlines()]


def job_ids():
    out = subprocess.run(["sacct", "-X", "-n", "-o", "JobID", "-S", "now-1day"], capture_output=True, text=True)
    return {line.strip() for line in out.stdout.splitlines() if line.strip()}


def digests(work):
    """sha256 of every artefact of the tree. Snakemake's benchmark files are
    left out: they time one execution of a job (outside the manifest), and a
    job cut short by the cancel leaves its execution's timing, which the
    job's rerun replaces with its own."""
    return {str(p.relative_to(work)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in (work / "results").rglob("*") if p.is_file() and not p.name.startswith(".")
            and not p.is_relative_to(work / layout.BENCHMARKS)}


def test_the_test_config_through_slurm_with_a_cancelled_learn_job(slurm, done, tmp_path):
    work = tmp_path / "work"
    env = {**os.environ, **ENV}
    # 1. the fault: the first learn group job to run is cancelled while it runs
    before = job_ids()
    first = subprocess.Popen(profile_command(work), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True, env=env)
    deadline, victim = time.time() + 300, None
    while victim is None and time.time() < deadline and first.poll() is None:
        running = [j for j, state, comment in squeue() if state == "RUNNING" and "ground_truth" not in comment]
        victim = running[0] if running else None
        time.sleep(0.5)
    assert victim, "no learn group job ran within 5 minutes"
    time.sleep(3)  # inside it, the learn jobs have started
    subprocess.run(["scancel", victim], check=True)
    out, _ = first.communicate(timeout=600)
    assert first.returncode != 0
    # the error names the group job's SLURM log, whose end (shown) says the job was cancelled,
    # and each learn job in it with its own log
    assert re.search(rf"log: \S+/\.snakemake/slurm_logs/group_runs_learn/{victim}\.log", out), out[-3000:]
    assert re.search(rf"\*\*\* JOB {victim} ON \S+ CANCELLED AT", out), out[-3000:]
    assert re.search(r"rule learn:\n\s+jobid: \d+\n\s+output: results/runs/\S+\.npz", out)
    kept = digests(work)
    assert any(p.startswith("results/ground_truth/") for p in kept)

    # 2. the same command again completes; nothing written before is lost or rewritten
    between = job_ids()
    t0 = time.time()
    second = subprocess.run(profile_command(work), capture_output=True, text=True, env=env, timeout=900)
    wall = time.time() - t0
    assert second.returncode == 0, second.stdout[-3000:] + second.stderr[-3000:]
    after = digests(work)
    assert [p for p, d in kept.items() if after.get(p) != d] == []

    # every learn job went through sbatch, in group jobs of the profile's size
    log = second.stdout + second.stderr
    lines = log.splitlines()
    groups = [line for line in lines if "Group job runs (jobs in lexicogr. order):" in line]
    grouped = [line for line in lines if line == "    rule learn:"]  # a job inside a group job
    assert not [line for line in lines if line in ("rule learn:", "localrule learn:")]  # none alone
    assert groups and len(grouped) == len(
        [p for p in after if p.startswith("results/runs/") and p.endswith(".npz") and p not in kept])
    submissions = job_ids() - between
    assert 1 <= len(submissions) <= len(groups) + 5  # the group jobs, and ground truths not yet made
    # the results are a local run's (CPU seconds aside)
    ours, local = fingerprints(work), fingerprints(done)
    same = [p for p in local if p.startswith(("results/runs/", "results/ground_truth/"))]
    assert len(same) > 50 and all(ours[p] == local[p] for p in same)
    assert (work / "results/tables/claims.csv").read_bytes() == (done / "results/tables/claims.csv").read_bytes()
    print(f"\nSLURM: the rerun took {wall:.0f} s in {len(submissions)} submissions "
          f"({len(groups)} group jobs); the fault run made {len(between - before)}")

"""What Snakemake itself costs per job: a workflow of N jobs that do
nothing but write their outputs, shaped like pqrep's learn jobs (three
outputs and a log each, params, a `run:` block in a thread) and run with the
default profile's scheduling settings.  No job of a workflow can cost less, so
N times this is the floor of a sweep of N runs with one job per run.

    .venv/bin/python benchmarks/bench_snakemake_floor.py [--jobs 808] [--repeats 3] [--cores 2]

Prints each run's wall time, then the median per job, with Snakemake's
default job-rate limit (100 jobs a second) and with it lifted.
"""
import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")

SNAKEFILE = '''
rule all:
    input: expand("out/{{i}}.npz", i=range({jobs}))
    localrule: True

rule one:
    output: run="out/{{i}}.npz", table="out/{{i}}.csv", prov="prov/{{i}}.json"
    log: "logs/{{i}}.log"
    params: spec=lambda w: {{"seed": w.i, "checkpoints": [10, 20, 40, 80]}}, code="0123456789abcdef"
    threads: 1
    resources: mem_mb=1000, runtime=10
    run:
        for path in output:
            with open(path, "w") as f:
                f.write("x")
        with open(log[0], "w") as f:
            f.write("done")
'''


def profile(folder):
    """The default profile's scheduling settings (not its `cores`: given here)."""
    settings = yaml.safe_load((ROOT / "profiles/default/profile.yaml").read_text())
    keep = {k: settings[k] for k in ("force-use-threads", "scheduler", "scheduler-subsample") if k in settings}
    path = Path(folder) / "profile"
    path.mkdir()
    (path / "profile.yaml").write_text(yaml.safe_dump(keep))
    return path


def timed(folder, cores, jobs, *args):
    Path(folder).mkdir()
    (Path(folder) / "Snakefile").write_text(SNAKEFILE.format(jobs=jobs))
    cmd = [SNAKEMAKE, "--directory", str(folder), "-s", str(Path(folder) / "Snakefile"),
           "--workflow-profile", str(profile(folder)), "--cores", str(cores), "-q", *args]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"bench_snakemake_floor: {' '.join(cmd)} failed:\n{p.stderr[-3000:]}")
    return seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=808)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cores", type=int, default=2)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="pqrep-floor-") as scratch:
        for name, extra in (("default rate limit", ()), ("rate limit lifted", ("--max-jobs-per-timespan", "100000/1s"))):
            runs = []
            for k in range(args.repeats):
                runs.append(timed(Path(scratch) / f"{len(extra)}-{k}", args.cores, args.jobs, *extra))
                print(f"{name}: run {k + 1}: {runs[-1]:.2f} s", flush=True)
            print(f"{name}: {args.jobs} jobs, median {statistics.median(runs):.2f} s, "
                  f"{statistics.median(runs) / args.jobs * 1e3:.1f} ms a job", flush=True)


if __name__ == "__main__":
    main()

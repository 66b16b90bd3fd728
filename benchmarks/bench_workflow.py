"""Wall time of the whole workflow, from an empty folder, and of
`snakemake -n` on the finished folder ("Nothing to be done").

    .venv/bin/python benchmarks/bench_workflow.py [--repeats 3] [--cores 2]
                                                  [--configs paper default beyond sweep]

The configs: `paper`, config/config.yaml without ablation families (the paper's
own DAG); `default`, config/config.yaml as it is (the paper and its two
ablations, beta and switches: what `make replicate` runs); `beyond`,
config/studies/beyond.yaml (the studies beyond the paper, part of `make all`);
`sweep`, 100 variants x PQ and Q(lambda) x 2 regimes x 2 seeds on the test
grid of config/test.yaml, 808 runs whose kernels take milliseconds: what the
pipeline costs per run (printed as wall time per run).  Each run is
a fresh temporary folder with the default workflow profile, as `make replicate` runs it; the numba cache
is the repository's (the kernels compiled once, as after `make setup`).
Prints every run's time and the median.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")
CONFIGS = ("paper", "default", "beyond", "sweep")
SWEEP_VARIANTS = 100


def config_file(name, folder):
    """The config file of `name` (see the module doc)."""
    if name in ("default", "beyond"):
        return ROOT / "config" / "config.yaml" if name == "default" else ROOT / "config" / "studies" / "beyond.yaml"
    if name == "paper":  # run with --config ablations={} (PAPER_ONLY): the paper's own DAG
        config = {}
    else:
        config = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())
        variants = {f"alpha_{0.3 + 0.005 * k:.3f}": {"learners.pq.alpha": round(0.3 + 0.005 * k, 3)}
                    for k in range(SWEEP_VARIANTS)}
        config["ablations"] = {"sweep": {"algos": ["pq", "qlambda"], "variants": variants}}
        config["claims"] = {}
    path = Path(folder) / f"{name}.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return path


PAPER_ONLY = ["--config", "ablations={}"]


def timed(workdir, config, cores, *args):
    only = PAPER_ONLY if Path(config).stem == "paper" else []
    cmd = [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
           "--workflow-profile", str(ROOT / "profiles" / "default"), "--cores", str(cores),
           "-q", *args, "--configfile", str(config), *only]
    env = {**os.environ, "NUMBA_CACHE_DIR": str(ROOT / ".numba_cache")}
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    seconds = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"bench_workflow: {' '.join(cmd)} failed:\n{p.stderr[-3000:]}")
    return seconds, p.stdout + p.stderr


def runs_listed(workdir):
    """One line per learning run of a finished folder."""
    return "\n".join(str(p.relative_to(workdir / "results/runs").with_suffix(""))
                     for p in sorted((Path(workdir) / "results/runs").glob("*/*/*/seed*.npz")))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--configs", nargs="+", default=list(CONFIGS), choices=CONFIGS)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="pqrep-bench-") as scratch:
        for name in args.configs:
            config = config_file(name, scratch)
            runs, dry = [], []
            for k in range(args.repeats):
                workdir = Path(scratch) / f"{name}-{k}"
                runs.append(timed(workdir, config, args.cores)[0])
                print(f"{name}: run {k + 1}: {runs[-1]:.1f} s", flush=True)
            for _ in range(args.repeats):
                seconds, out = timed(workdir, config, args.cores, "-n")
                if "Nothing to be done" not in out:
                    sys.exit(f"bench_workflow: -n on a finished {name} run has work left:\n{out[-2000:]}")
                dry.append(seconds)
            n_runs = len(re.findall(r"^\S+/seed\d+$", runs_listed(workdir), re.M))
            print(f"{name}: {n_runs} runs, {statistics.median(runs) / n_runs * 1e3:.0f} ms of wall time per run")
            print(f"{name}: from empty {statistics.median(runs):.1f} s (median of {len(runs)}: "
                  f"{', '.join(f'{t:.1f}' for t in runs)}); -n on the finished folder "
                  f"{statistics.median(dry):.2f} s ({', '.join(f'{t:.2f}' for t in dry)})", flush=True)


if __name__ == "__main__":
    main()

"""How each learner's cost grows with the number of states (scale).

    .venv/bin/python benchmarks/bench_scale.py [--multipliers 1 2 4] [--regime directed]

For resolution multipliers m (d_bin = 5/m cm, theta_bin = 1/m deg: 10,000 m^2
states) and every learner, one run of 5,120 episodes (seed 0) in its own
process: CPU seconds of the learning, peak resident memory of the process,
backups, and the first checkpoint with 90% of the states learned.  Then the
exponent k of CPU seconds ~ states^k, fitted over the multipliers.  beta stays
0.2 per bin (so PQ's neighbourhood is the same number of bins at every
resolution, a smaller physical radius).
"""
import argparse
import json
import os
import resource
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
ALGOS = ("pq", "qlambda", "q", "dyna_q", "psweep")
CHECKPOINTS = [10 * 2 ** k for k in range(10)]


def one(algo, m, regime):
    os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))
    from pqrep.tasks.ground_truth import solve
    from pqrep.measure.metrics import metrics
    from pqrep.learners.run import run
    from pqrep.tasks.task import make_task
    task = make_task(5 / m, 1 / m)
    truth = solve(task, 0.9, require_positive=False)  # reported below instead
    nonpositive = int(np.sum(truth["V"][~task.terminal] <= 0))
    out = run(task, truth, algo, {}, regime, 0.8 if regime == "self" else 0.4, 0, CHECKPOINTS)
    learned = [metrics(q, truth["Q"], truth["V"], task.terminal)["pct_learned"] for q in out["Q"]]
    to_90 = next((int(e) for e, p in zip(out["episodes"], learned) if p >= 0.9), None)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {"algo": algo, "m": m, "states": task.grid.n_states, "cpu_seconds": float(out["cpu_seconds"][-1]),
            "peak_mb": peak_mb, "backups": int(out["backups"][-1]), "steps": int(out["steps"][-1]),
            "episodes_to_90pct": to_90, "states_with_V_le_0": nonpositive}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--multipliers", type=int, nargs="+", default=[1, 2, 4])
    ap.add_argument("--regime", default="directed", choices=["self", "directed"])
    ap.add_argument("--algos", nargs="+", default=list(ALGOS))
    ap.add_argument("--one", nargs=2, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        print(json.dumps(one(args.one[0], int(args.one[1]), args.regime)))
        return
    rows = []
    for algo in args.algos:
        for m in args.multipliers:
            p = subprocess.run([sys.executable, __file__, "--regime", args.regime, "--one", algo, str(m)],
                               capture_output=True, text=True, check=True)
            r = json.loads(p.stdout.strip().splitlines()[-1])
            rows.append(r)
            print(f"{algo:8s} x{m}  {r['states']:7d} states  {r['cpu_seconds']:8.2f} CPU s  "
                  f"{r['peak_mb']:7.0f} MB peak  {r['backups']:11d} backups  "
                  f"90% learned at {r['episodes_to_90pct']}  ({r['states_with_V_le_0']} states with V* <= 0)",
                  flush=True)
    print(f"\nexponent k of CPU seconds ~ states^k ({args.regime}, 5,120 episodes):")
    for algo in args.algos:
        rs = [r for r in rows if r["algo"] == algo]
        if len(rs) > 1:
            k = np.polyfit(np.log([r["states"] for r in rs]), np.log([r["cpu_seconds"] for r in rs]), 1)[0]
            kb = np.polyfit(np.log([r["states"] for r in rs]), np.log([r["backups"] for r in rs]), 1)[0]
            print(f"  {algo:8s} CPU k = {k:.2f}, backups k = {kb:.2f}")


if __name__ == "__main__":
    main()

"""Where a results tree's learning CPU went: the runs' own CPU seconds (the
last snapshot's `cpu_seconds`), summed by learner and, for PQ, by its
distance factor beta.

    .venv/bin/python benchmarks/cpu_by_setting.py results/
"""
import argparse
import collections
import json
from pathlib import Path

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path)
    args = ap.parse_args()
    total, count = collections.defaultdict(float), collections.Counter()
    for path in sorted((args.results / "runs").glob("*/*/*/seed*.npz")):
        with np.load(path) as z:
            cpu = float(z["cpu_seconds"][-1])
            spec = json.loads(str(z["params"]))
        algo = spec["algo"]
        key = f"{algo}, beta {spec['learners']['pq']['beta']}" if algo == "pq" else algo
        total[key] += cpu
        count[key] += 1
    print(f"{'runs of':<22}{'runs':>7}{'CPU s':>10}{'s a run':>10}")
    for key in sorted(total, key=lambda k: -total[k]):
        print(f"{key:<22}{count[key]:>7}{total[key]:>10.1f}{total[key] / count[key]:>10.3f}")
    print(f"{'all':<22}{sum(count.values()):>7}{sum(total.values()):>10.1f}")


if __name__ == "__main__":
    main()

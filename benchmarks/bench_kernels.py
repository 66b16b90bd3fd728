"""Speed of the kernels on the paper's configuration (5,120 episodes, seed 0):
PQ and Q(lambda) in both regimes, Dyna-Q and prioritized sweeping
self-learning, and PQ and Q(lambda) against their plain-Python twins
(tests/twins) on the same scripted work, in one invocation.

    .venv/bin/python benchmarks/bench_kernels.py [--repeats 5] [--no-twins]

Prints medians over the repeats of the CPU time of the timing thread (on
a shared machine wall time counts the waits for a core too).  Targets: PQ <= 20 ns per backup,
Q(lambda) >= 20 million steps per second, each kernel >= 100x its twin;
PQ at beta 0.02 at most 3 times its time at beta 0.2 (not met: 24 times).
"""
import argparse
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))
sys.path.insert(0, str(ROOT / "tests"))  # the twins live with the tests

import numpy as np  # noqa: E402

from pqrep.learners import params  # noqa: E402
from pqrep.tasks.ground_truth import solve  # noqa: E402
from pqrep.learners.common import BACKUPS, N_COUNTERS, STEPS, no_script, referee_of  # noqa: E402
from pqrep.learners.run import make_learner  # noqa: E402
from pqrep.tasks.task import make_task  # noqa: E402
from twins.pq import pq_twin  # noqa: E402
from twins.qlambda import qlambda_twin  # noqa: E402
from twins.scripts import script_arrays, scripted_experience  # noqa: E402

EPISODES = 5120


def kernel_run(task, truth, algo, regime, epsilon, given=None):
    """One timed run of EPISODES episodes in a single kernel call."""
    learner = make_learner(algo, task, params.learner_params(algo, given or {}))
    S, A = task.next.shape
    Q, counters = np.zeros((S, A)), np.zeros(N_COUNTERS, dtype=np.int64)
    rng = np.zeros(1, dtype=np.uint64)
    regime_code, _ = params.regime_params(regime, epsilon)
    args = (Q, referee_of(truth["Q"]), counters, rng, regime_code, epsilon, truth["policy"], no_script())
    learner.episodes(0, *args)  # compile / load from cache
    t0 = time.thread_time()
    learner.episodes(EPISODES, *args)
    return time.thread_time() - t0, counters


def twin_ratio(task, truth, algo, twin, n_episodes, teacher_share, repeats):
    """Kernel and twin on the same scripted episodes; only the learning is
    timed.  Medians of `repeats` runs of each (the twin once when a run of it
    takes over 5 s)."""
    starts, actions = scripted_experience(task, truth, n_episodes, 200, 0, teacher_share)
    p = params.learner_params(algo, {})
    S, A = task.next.shape
    script = script_arrays(starts, actions)
    kernel_times, twin_times = [], []
    for k in range(repeats + 1):  # the first call compiles or loads from cache
        learner = make_learner(algo, task, p)
        Q, counters = np.zeros((S, A)), np.zeros(N_COUNTERS, dtype=np.int64)
        t0 = time.thread_time()
        learner.episodes(len(starts), Q, referee_of(truth["Q"]), counters, np.zeros(1, dtype=np.uint64), 0, 0.0,
                         truth["policy"], script)
        if k:
            kernel_times.append(time.thread_time() - t0)
    while len(twin_times) < repeats and sum(twin_times) < 5.0:
        t0 = time.thread_time()
        Q_twin, _ = twin(task, p, starts, actions, truth["Q"].tolist())
        twin_times.append(time.thread_time() - t0)
    assert np.max(np.abs(Q - np.array(Q_twin))) <= 1e-12
    tk, tt = statistics.median(kernel_times), statistics.median(twin_times)
    return tt / tk, tk, tt, len(twin_times), counters


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--no-twins", action="store_true", help="the kernels alone, not against their twins")
    args = ap.parse_args()
    task = make_task(5, 1)
    truth = solve(task, 0.9)
    print(f"paper configuration: {task.grid.n_states} states, {EPISODES} episodes, seed 0, "
          f"median of {args.repeats}")
    for algo, regime, eps in [("pq", "self", 0.8), ("qlambda", "self", 0.8),
                              ("pq", "directed", 0.4), ("qlambda", "directed", 0.4),
                              ("dyna_q", "self", 0.8), ("psweep", "self", 0.8)]:
        runs = [kernel_run(task, truth, algo, regime, eps) for _ in range(args.repeats)]
        secs = statistics.median(r[0] for r in runs)
        c = runs[0][1]
        print(f"{algo:8s} {regime:8s} {secs * 1e3:8.2f} ms  {EPISODES / secs:10.0f} episodes/s  "
              f"{c[STEPS] / secs / 1e6:7.2f} M steps/s  {secs / c[BACKUPS] * 1e9:7.1f} ns/backup  "
              f"({c[STEPS]} steps, {c[BACKUPS]} backups)")
    # PQ's neighbourhood has (2 ceil(1 / beta) + 1)^2 cells
    base = None
    for beta in (0.2, 0.05, 0.02):
        secs = statistics.median(kernel_run(task, truth, "pq", "self", 0.8, {"beta": beta})[0]
                                 for _ in range(args.repeats))
        base = base or secs
        print(f"pq       self     beta {beta:<4}  {secs * 1e3:8.2f} ms  ({secs / base:.2f} x beta 0.2)")
    twins = [] if args.no_twins else [("pq", pq_twin, 40, 0.8), ("qlambda", qlambda_twin, 5000, 0.2)]
    for algo, twin, n, share in twins:
        ratio, tk, tt, n_twin, c = twin_ratio(task, truth, algo, twin, n, share, args.repeats)
        print(f"{algo:8s} vs twin on {n} scripted episodes ({c[STEPS]} steps, {c[BACKUPS]} backups): "
              f"kernel {tk * 1e3:.2f} ms (median of {args.repeats}), twin {tt * 1e3:.0f} ms "
              f"(median of {n_twin}), ratio {ratio:.0f}x")


if __name__ == "__main__":
    main()

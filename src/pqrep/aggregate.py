"""Tables: one run's metrics per checkpoint, every run in long form, and the
summary over seeds with a seeded bootstrap confidence interval."""
import warnings

import numpy as np
import pandas as pd

from pqrep.metrics import METRICS

COUNTER_COLUMNS = ("steps", "backups", "cpu_seconds", "memory_bytes")  # per run and checkpoint
LONG_COLUMNS = ("variant", "regime", "algo", "seed", "episode", *COUNTER_COLUMNS, "metric", "value")
SUMMARY_COLUMNS = ("variant", "regime", "algo", "episode", "metric", "n", "mean", "std",
                   "ci_low", "ci_high")
LONG_METRICS = (*METRICS, "decreases")  # the rows of metrics.csv
SUMMARY_METRICS = (*LONG_METRICS, *COUNTER_COLUMNS)


def long_table(tables):
    """`tables`: (variant, regime, algo, seed, run_table) -> metrics.csv."""
    parts = []
    for variant, regime, algo, seed, t in tables:
        part = t.melt(id_vars=["episode", *COUNTER_COLUMNS],
                      value_vars=list(LONG_METRICS), var_name="metric", value_name="value")
        part.insert(0, "seed", seed)
        part.insert(0, "algo", algo)
        part.insert(0, "regime", regime)
        part.insert(0, "variant", variant)
        parts.append(part)
    out = pd.concat(parts, ignore_index=True)[list(LONG_COLUMNS)]
    return out.sort_values(["variant", "regime", "algo", "seed", "metric", "episode"],
                           kind="stable").reset_index(drop=True)


def interval(values, confidence, resamples, method, seed):
    """(low, high) of the bootstrap interval of the mean; NaN for fewer than 2."""
    x = np.asarray(values, dtype=float)
    if x.size < 2:
        return float("nan"), float("nan")
    if np.all(x == x[0]):
        return float(x[0]), float(x[0])
    from scipy import stats  # 0.3 s to import: only where an interval is drawn
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = stats.bootstrap((x,), np.mean, n_resamples=resamples, confidence_level=confidence,
                            method=method, rng=np.random.default_rng(seed))
    return float(r.confidence_interval.low), float(r.confidence_interval.high)


def summary(long, confidence=0.95, resamples=10_000, method="percentile", seed=0):
    """Over seeds, for every (variant, regime, algo, episode, metric): n (seeds
    with a defined value), mean, std (ddof 1) and the bootstrap interval."""
    run_keys = ["variant", "regime", "algo", "seed", "episode"]
    counters = long.drop_duplicates(run_keys)[run_keys + list(COUNTER_COLUMNS)]
    counters = counters.melt(id_vars=["variant", "regime", "algo", "seed", "episode"],
                             value_vars=list(COUNTER_COLUMNS),
                             var_name="metric", value_name="value")
    both = pd.concat([long[counters.columns], counters], ignore_index=True)
    rows = []
    keys = ["variant", "regime", "algo", "episode", "metric"]
    for key, group in both.groupby(keys, sort=True):
        x = group["value"].dropna().to_numpy(dtype=float)
        low, high = interval(x, confidence, resamples, method, seed)
        rows.append({**dict(zip(keys, key)), "n": x.size,
                     "mean": x.mean() if x.size else np.nan,
                     "std": x.std(ddof=1) if x.size > 1 else np.nan,
                     "ci_low": low, "ci_high": high})
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))

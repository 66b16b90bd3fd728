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


def intervals(samples, confidence, resamples, method, seed):
    """(low, high) of the bootstrap interval of the mean of each sample; NaN
    for fewer than 2 values.  Every sample is resampled from the same seed, so
    its interval does not depend on the others: samples of one size go through
    scipy in one vectorised call, which draws the same resamples as one call
    per sample would."""
    out = [(float("nan"), float("nan"))] * len(samples)
    by_size = {}
    for k, x in enumerate(samples):
        if x.size >= 2 and np.all(x == x[0]):
            out[k] = (float(x[0]), float(x[0]))
        elif x.size >= 2:
            by_size.setdefault(x.size, []).append(k)
    if not by_size:
        return out
    from scipy import stats  # 0.3 s to import: only where an interval is drawn
    for ks in by_size.values():
        for chunk in range(0, len(ks), BATCH):
            batch = ks[chunk:chunk + BATCH]
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                r = stats.bootstrap((np.stack([samples[k] for k in batch]),), np.mean, axis=-1,
                                    vectorized=True, n_resamples=resamples,
                                    confidence_level=confidence, method=method,
                                    rng=np.random.default_rng(seed))
            for k, low, high in zip(batch, r.confidence_interval.low, r.confidence_interval.high):
                out[k] = (float(low), float(high))
    return out


BATCH = 100  # samples per scipy call: 100 x resamples x n means in memory at once


def summary(long, confidence=0.95, resamples=10_000, method="percentile", seed=0):
    """Over seeds, for every (variant, regime, algo, episode, metric): n (seeds
    with a defined value), mean, std (ddof 1) and the bootstrap interval."""
    run_keys = ["variant", "regime", "algo", "seed", "episode"]
    counters = long.drop_duplicates(run_keys)[run_keys + list(COUNTER_COLUMNS)]
    counters = counters.melt(id_vars=["variant", "regime", "algo", "seed", "episode"],
                             value_vars=list(COUNTER_COLUMNS),
                             var_name="metric", value_name="value")
    both = pd.concat([long[counters.columns], counters], ignore_index=True)
    keys = ["variant", "regime", "algo", "episode", "metric"]
    groups = [(key, group["value"].dropna().to_numpy(dtype=float))
              for key, group in both.groupby(keys, sort=True)]
    cis = intervals([x for _, x in groups], confidence, resamples, method, seed)
    rows = [{**dict(zip(keys, key)), "n": x.size,
             "mean": x.mean() if x.size else np.nan,
             "std": x.std(ddof=1) if x.size > 1 else np.nan,
             "ci_low": low, "ci_high": high}
            for (key, x), (low, high) in zip(groups, cis)]
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))

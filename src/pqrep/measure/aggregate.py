"""Tables: one run's metrics per checkpoint, every run in long form, and the
summary over seeds with a seeded bootstrap confidence interval."""
import warnings

import numpy as np
import pandas as pd

from pqrep.layout import RUN_COUNTERS
from pqrep.measure.metric_records import RECORDS as METRIC_RECORDS
from pqrep.measure.metrics import METRICS

COUNTER_COLUMNS = ("steps", "backups", "cpu_seconds", "memory_bytes")  # per run and checkpoint
LONG_COLUMNS = ("variant", "regime", "algo", "seed", "episode", *COUNTER_COLUMNS, "metric", "value")
SUMMARY_COLUMNS = ("variant", "regime", "algo", "episode", "metric", "n", "mean", "std",
                   "ci_low", "ci_high", "few_learned")
# a run's other counts (decreases, overshoots, ...): rows of metrics.csv, as the metrics are
COUNTED = tuple(c for c in RUN_COUNTERS if c not in COUNTER_COLUMNS)
LONG_METRICS = (*METRICS, *COUNTED)  # the rows of metrics.csv
# A share or mean taken over a learner's learned states counts only where it
# has learned at least MIN_LEARNED of the states (mean over seeds): below
# that, a handful of states decides it.  This replication's threshold (the
# paper gives none): 1% is about 100 states of the paper's 10,000, where one
# state moves an accuracy by one point.
MIN_LEARNED = 0.01
OVER_LEARNED = tuple(name for name, m in METRIC_RECORDS.items() if m.over_learned)
SUMMARY_METRICS = (*LONG_METRICS, *COUNTER_COLUMNS)


WIDE_COLUMNS = ["episode", *COUNTER_COLUMNS, *LONG_METRICS]  # of a run's table, in metrics.csv


def long_table(tables: list[tuple]) -> pd.DataFrame:
    """`tables`: (variant, regime, algo, seed, run_table) -> metrics.csv."""
    wide = pd.concat([t[WIDE_COLUMNS] for *_, t in tables], ignore_index=True)
    return wide_to_long(wide, [run[:4] for run in tables], [len(t) for *_, t in tables])


def wide_to_long(wide: pd.DataFrame, runs: list[tuple], sizes: list[int]) -> pd.DataFrame:
    """Every run's table one after another (`wide`, WIDE_COLUMNS), `runs` its
    (variant, regime, algo, seed) and `sizes` its rows -> metrics.csv."""
    # one melt of all runs (one per run costs milliseconds each in a sweep)
    wide = wide[WIDE_COLUMNS].reset_index(drop=True)
    for k, name in enumerate(("variant", "regime", "algo", "seed")):
        wide.insert(k, name, np.repeat([run[k] for run in runs], sizes))
    out = wide.melt(id_vars=list(LONG_COLUMNS[:-2]), value_vars=list(LONG_METRICS),
                    var_name="metric", value_name="value")[list(LONG_COLUMNS)]
    return out.sort_values(["variant", "regime", "algo", "seed", "metric", "episode"],
                           kind="stable").reset_index(drop=True)


def intervals(samples: list[np.ndarray], confidence: float, resamples: int, method: str,
              seed: int) -> list[tuple[float, float]]:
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


def _groups(frame, keys):
    """(key, its values without NaN) per group, keys in sorted order and values
    in the frame's order, as groupby(keys, sort=True) gives them; found with
    one sort instead of a filter per group (a sweep has tens of thousands)."""
    if frame.empty:
        return []
    frame = frame.sort_values(keys, kind="stable", ignore_index=True)
    columns = [frame[k].to_numpy() for k in keys]
    starts = np.flatnonzero(np.r_[True, np.any([c[1:] != c[:-1] for c in columns], axis=0)])
    values = frame["value"].to_numpy(dtype=float)
    out = []
    for a, b in zip(starts, np.r_[starts[1:], len(frame)]):
        x = values[a:b]
        out.append((tuple(c[a] for c in columns), x[~np.isnan(x)]))
    return out


def summary(long: pd.DataFrame, confidence: float = 0.95, resamples: int = 10_000,
            method: str = "percentile", seed: int = 0) -> pd.DataFrame:
    """Over seeds, for every (variant, regime, algo, episode, metric): n (seeds
    with a defined value), mean, std (ddof 1) and the bootstrap interval."""
    run_keys = ["variant", "regime", "algo", "seed", "episode"]
    counters = long.drop_duplicates(run_keys)[run_keys + list(COUNTER_COLUMNS)]
    counters = counters.melt(id_vars=["variant", "regime", "algo", "seed", "episode"],
                             value_vars=list(COUNTER_COLUMNS),
                             var_name="metric", value_name="value")
    both = pd.concat([long[counters.columns], counters], ignore_index=True)
    keys = ["variant", "regime", "algo", "episode", "metric"]
    groups = _groups(both, keys)
    cis = intervals([x for _, x in groups], confidence, resamples, method, seed)
    rows = [{**dict(zip(keys, key)), "n": x.size,
             "mean": x.mean() if x.size else np.nan,
             "std": x.std(ddof=1) if x.size > 1 else np.nan,
             "ci_low": low, "ci_high": high}
            for (key, x), (low, high) in zip(groups, cis)]
    out = pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))
    out["few_learned"] = few_learned(out)
    return out


def few_learned(summary: pd.DataFrame) -> pd.Series:
    """True on the rows of a measure over learned states (OVER_LEARNED) at a
    checkpoint where the learner's mean share of learned states is below
    MIN_LEARNED: marked in the tables, greyed in the figures, read by no rule."""
    keys = ["variant", "regime", "algo", "episode"]
    learned = summary[summary.metric == "pct_learned"].set_index(keys)["mean"]
    share = pd.Series(learned.reindex(pd.MultiIndex.from_frame(summary[keys])).to_numpy(), index=summary.index)
    return summary.metric.isin(OVER_LEARNED) & (share < MIN_LEARNED)

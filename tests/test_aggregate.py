"""The summary over seeds (aggregate.summary): counts, means, std and the
seeded bootstrap interval, on a hand-made long table."""
import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pqrep import aggregate

VALUES = {  # (algo, metric) -> the seeds' values at episode 10
    ("pq", "pct_learned"): [0.2, 0.4, 0.9, 0.5, 0.3],
    ("pq", "value_error"): [0.5, 0.5, 0.5, 0.5, 0.5],  # constant: a point interval
    ("qlambda", "pct_learned"): [0.1, np.nan, 0.3, 0.2, np.nan],  # 3 defined values
    ("qlambda", "value_error"): [0.7, np.nan, np.nan, np.nan, np.nan],  # 1: no interval
}


def long_table():
    rows = []
    for (algo, metric), values in VALUES.items():
        for seed, v in enumerate(values):
            rows.append({"variant": "paper", "regime": "self", "algo": algo, "seed": seed,
                         "episode": 10, "steps": 100 + seed, "backups": 7, "cpu_seconds": 0.5,
                         "memory_bytes": 64, "metric": metric, "value": v})
    return pd.DataFrame(rows, columns=list(aggregate.LONG_COLUMNS))


def scipy_interval(x, seed=3):
    r = stats.bootstrap((np.asarray(x),), np.mean, n_resamples=2000, confidence_level=0.9,
                        method="percentile", rng=np.random.default_rng(seed))
    return r.confidence_interval.low, r.confidence_interval.high


def test_summary_by_hand():
    s = aggregate.summary(long_table(), confidence=0.9, resamples=2000, seed=3)
    s = s.set_index(["algo", "metric"])
    row = s.loc[("pq", "pct_learned")]
    assert row.n == 5 and row["mean"] == pytest.approx(0.46) and row["std"] == pytest.approx(
        np.std([0.2, 0.4, 0.9, 0.5, 0.3], ddof=1))
    # each interval is the one scipy gives for that sample alone, from the same seed
    assert (row.ci_low, row.ci_high) == scipy_interval([0.2, 0.4, 0.9, 0.5, 0.3])
    assert 0.2 < row.ci_low < 0.46 < row.ci_high < 0.9
    assert tuple(s.loc[("pq", "value_error"), ["ci_low", "ci_high"]]) == (0.5, 0.5)
    row = s.loc[("qlambda", "pct_learned")]
    assert row.n == 3 and row["mean"] == pytest.approx(0.2)
    assert (row.ci_low, row.ci_high) == scipy_interval([0.1, 0.3, 0.2])
    row = s.loc[("qlambda", "value_error")]
    assert row.n == 1 and row["mean"] == 0.7 and np.isnan(row["std"]) and np.isnan(row.ci_low)
    # the counters are summarised too: steps 100..104 for every (algo, metric) row
    steps = s.loc[("pq", "steps")]
    assert steps.n == 5 and steps["mean"] == 102.0


def test_intervals_do_not_depend_on_batching(monkeypatch):
    samples = [np.array(v) for v in ([1.0, 2.0, 4.0], [3.0, 3.5], [0.0, 1.0, 5.0, 2.0], [2.0, 9.0, 1.0])]
    whole = aggregate.intervals(samples, 0.95, 500, "percentile", 0)
    monkeypatch.setattr(aggregate, "BATCH", 1)
    assert aggregate.intervals(samples, 0.95, 500, "percentile", 0) == whole

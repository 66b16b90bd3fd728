"""The summary over seeds (aggregate.summary): counts, means, std and the
seeded bootstrap interval, on a hand-made long table."""
import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pqrep.measure import aggregate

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

    # every (algo, metric) the table has, and the four counters per algo, once each
    assert sorted(s.index) == sorted([*VALUES, *((a, c) for a in ("pq", "qlambda")
                                                 for c in aggregate.COUNTER_COLUMNS)])
    backups = s.loc[("qlambda", "backups")]  # 7 at every seed: a point interval
    assert (backups.n, backups["mean"], backups["std"], backups.ci_low, backups.ci_high) == (5, 7, 0, 7, 7)


def test_summary_s_defaults_are_the_schema_s():
    """Called without settings, the interval is the config's default one (the
    schema's bootstrap block: 95%, 10,000 resamples, percentile, seed 0), on
    20 seeds' values: so many distinct resample means that another seed or
    count of resamples would move the interval."""
    from pqrep.workflow import schema
    b = {k: v["default"] for k, v in schema.schema()["properties"]["bootstrap"]["properties"].items()}
    x = np.random.default_rng(7).uniform(size=20)
    long = pd.DataFrame([("paper", "self", "pq", seed, 10, 1, 1, 1.0, 1, "pct_learned", v) for seed, v in enumerate(x)],
                        columns=list(aggregate.LONG_COLUMNS))
    row = aggregate.summary(long).set_index("metric").loc["pct_learned"]
    r = stats.bootstrap((x,), np.mean, n_resamples=b["resamples"], confidence_level=b["confidence"],
                        method=b["method"], rng=np.random.default_rng(b["seed"]))
    assert (row.ci_low, row.ci_high) == (r.confidence_interval.low, r.confidence_interval.high)


def test_two_seeds_have_a_std_and_one_has_none():
    """std with ddof 1: two values a and b give |a - b| / sqrt(2)."""
    long = long_table()
    long = long[long.seed < 2]  # pq's pct_learned 0.2, 0.4; qlambda's value error 0.7 alone
    s = aggregate.summary(long, resamples=200).set_index(["algo", "metric"])
    assert s.loc[("pq", "pct_learned"), "std"] == pytest.approx(0.2 / np.sqrt(2))
    assert s.loc[("qlambda", "value_error"), "n"] == 1 and np.isnan(s.loc[("qlambda", "value_error"), "std"])


def test_a_constant_sample_s_interval_is_its_value_for_every_method():
    """Every resample of a constant sample has the same mean, so its
    interval is that value, also for BCa (which scipy leaves NaN on a
    sample of two equal values)."""
    samples = [np.array([0.1, 0.1]), np.array([2.0, 2.0, 2.0]), np.array([3.0]), np.array([1.0, 3.0])]
    for method in ("percentile", "basic", "BCa"):
        got = aggregate.intervals(samples, 0.9, 200, method, 0)
        assert got[:2] == [(0.1, 0.1), (2.0, 2.0)]
        assert np.isnan(got[2]).all() and got[3][0] < got[3][1]  # one value: none; two: a width


def test_a_table_without_rows_has_a_summary_without_rows():
    empty = aggregate.summary(long_table().iloc[:0])
    assert list(empty.columns) == list(aggregate.SUMMARY_COLUMNS) and len(empty) == 0


def test_each_interval_is_scipy_s_for_its_sample_alone():
    """Continuous samples of two sizes, drawn through one call per size: each
    interval is the one scipy's own call on that sample alone gives, to
    rounding (the same resamples, but their means summed in another order:
    the last bit may differ)."""
    rng = np.random.default_rng(3)
    samples = [rng.normal(size=n) for n in (20, 20, 20, 12)]
    for method in ("percentile", "BCa"):
        alone = []
        for x in samples:
            r = stats.bootstrap((x,), np.mean, n_resamples=2000, confidence_level=0.95, method=method,
                                rng=np.random.default_rng(0))
            alone.append(pytest.approx((r.confidence_interval.low, r.confidence_interval.high), rel=1e-12))
        assert aggregate.intervals(samples, 0.95, 2000, method, 0) == alone


def test_intervals_do_not_depend_on_batching(monkeypatch):
    samples = [np.array(v) for v in ([1.0, 2.0, 4.0], [3.0, 3.5], [0.0, 1.0, 5.0, 2.0], [2.0, 9.0, 1.0])]
    whole = aggregate.intervals(samples, 0.95, 500, "percentile", 0)
    monkeypatch.setattr(aggregate, "BATCH", 1)
    assert aggregate.intervals(samples, 0.95, 500, "percentile", 0) == whole


def run_csv(path, episodes, nan_value_error=False, seed=0):
    """A run's metrics table as a learn job writes it (io.save_rows)."""
    from pqrep.artefacts import save_rows
    from pqrep.measure.metrics import COUNTERS, METRICS, RUN_COLUMNS
    rows = [[e, *(10 * e + seed for _ in COUNTERS),
             *((float("nan") if nan_value_error and m == "value_error" else 0.125 * k + 1e-3 * e + seed)
               for k, m in enumerate(METRICS))] for e in episodes]
    save_rows(path, RUN_COLUMNS, rows)
    return path


def test_joined_run_tables_read_what_each_file_read_alone_reads(tmp_path):
    from pqrep.workflow.stages import tables as stages
    paths = [run_csv(tmp_path / "a.csv", [10, 20], seed=1), run_csv(tmp_path / "b.csv", [10, 20, 40]),
             run_csv(tmp_path / "c.csv", [10, 20], nan_value_error=True, seed=2)]
    episodes = [[10, 20], [10, 20, 40], [10, 20]]
    frame, sizes = stages.joined_run_tables(paths, episodes)
    assert sizes == [2, 3, 2]
    alone = [stages.load_run_table(p, e) for p, e in zip(paths, episodes)]
    runs = [("v", "self", "pq", 0), ("v", "self", "pq", 1), ("w", "directed", "q", 0)]
    joined_long = aggregate.wide_to_long(frame, runs, sizes)
    pd.testing.assert_frame_equal(joined_long, aggregate.long_table([(*r, t) for r, t in zip(runs, alone)]))
    assert joined_long[(joined_long.variant == "w") & (joined_long.metric == "value_error")].value.isna().all()


def test_joined_run_tables_step_aside_for_a_bad_file(tmp_path):
    from pqrep.workflow.stages import tables as stages
    good = run_csv(tmp_path / "a.csv", [10, 20])
    cut = run_csv(tmp_path / "b.csv", [10, 20])
    text = cut.read_text()
    cut.write_text(text[:text.rindex("\n", 0, -1) + 5])  # the last row cut after its episode
    other = tmp_path / "c.csv"
    other.write_text("episode,steps\n10,1\n")
    for bad, episodes in ((cut, [10, 20]), (other, [10]), (tmp_path / "missing.csv", [10]), (good, [10, 40])):
        assert stages.joined_run_tables([good, bad], [[10, 20], episodes]) is None
    with pytest.raises(stages.artefacts.ArtefactError, match="b.csv: truncated or corrupt"):
        stages.load_run_table(cut, [10, 20])


def test_the_long_table_has_a_row_per_run_metric_and_episode_in_sorted_order():
    """Two hand-made run tables, the later run given first and one's rows out
    of episode order: the long table written out by a plain loop."""
    counters = aggregate.COUNTER_COLUMNS
    runs = [(("w", "directed", "q", 1), [(20, 0.5), (10, 0.25)]), (("v", "self", "pq", 0), [(10, 0.125)])]
    tables, expected = [], []
    for run, rows in runs:
        table = pd.DataFrame([{"episode": e, **{c: 10 * e + k for k, c in enumerate(counters)},
                               **{m: x + j for j, m in enumerate(aggregate.LONG_METRICS)}} for e, x in rows],
                             index=[7, 3][:len(rows)])  # an index the long table does not keep
        tables.append((*run, table.assign(unused=1)))
        for j, m in enumerate(aggregate.LONG_METRICS):
            for e, x in sorted(rows):
                expected.append((*run, e, *(10 * e + k for k in range(len(counters))), m, x + j))
    expected.sort(key=lambda r: (r[0], r[1], r[2], r[3], r[-2], r[4]))
    long = aggregate.long_table(tables)
    assert list(long.columns) == list(aggregate.LONG_COLUMNS) and list(long.index) == list(range(len(expected)))
    assert [tuple(r) for r in long.itertuples(index=False)] == expected


def learned_long(pq_learned, ql_learned, metrics=("value_error", "acc_optimal", "acc_semi", "return_gap")):
    """Two seeds of PQ and Q(λ) at episodes 10 and 20: at 10 each learner's
    share of learned states is `pq_learned` / `ql_learned` (its two seeds
    about it), at 20 both 0.5; every other metric 0.25."""
    rows = []
    for algo, share in (("pq", pq_learned), ("qlambda", ql_learned)):
        for seed, offset in enumerate((-0.001, 0.001)):
            for episode, learned in ((10, share + offset), (20, 0.5)):
                for metric in ("pct_learned", *metrics):
                    rows.append(("paper", "self", algo, seed, episode, 1, 1, 1.0, 1, metric,
                                 learned if metric == "pct_learned" else 0.25))
    return pd.DataFrame(rows, columns=list(aggregate.LONG_COLUMNS))


def test_a_measure_over_learned_states_is_marked_where_too_few_were_learned():
    """PQ has learned 0.5% of the states at episode 10 (mean of 0.4% and
    0.6%): its value error and accuracies there are marked few_learned; its
    learned share itself, its return gap (a measure of the policy, not of the
    learned states), its counters, its rows at 20 and Q(λ)'s (50%) are not."""
    s = aggregate.summary(learned_long(0.005, 0.5), resamples=100)
    assert s.few_learned.dtype == bool
    marked = s[s.few_learned]
    assert sorted(zip(marked.algo, marked.episode, marked.metric)) == [
        ("pq", 10, "acc_optimal"), ("pq", 10, "acc_semi"), ("pq", 10, "value_error")]
    row = s.set_index(["algo", "episode", "metric"]).loc[("pq", 10, "pct_learned")]
    assert row["mean"] == pytest.approx(0.005) and not row.few_learned


@pytest.mark.parametrize("share, marked", [(0.01, False), (float(np.nextafter(0.01, 0)), True), (0.0, True)])
def test_few_learned_is_below_min_learned(share, marked):
    """On a summary built by hand: 1% exactly counts, the float below it does
    not (docs/method.md: "below `MIN_LEARNED = 1%`")."""
    rows = [("paper", "self", "pq", 10, m, 5, mean, 0.0, mean, mean, False)
            for m, mean in (("pct_learned", share), ("value_error", 0.25), ("value_error_v", 0.5),
                            ("acc_semi_at_least", 0.75), ("steps", 100.0))]
    summary = pd.DataFrame(rows, columns=list(aggregate.SUMMARY_COLUMNS))
    assert aggregate.few_learned(summary).tolist() == [False, marked, marked, marked, False]


def test_few_learned_marks_the_metrics_whose_record_says_over_learned_states():
    """Where too few states are learned, exactly the metrics whose record is
    taken over the learned states (pqrep.measure.metric_records) are marked."""
    from pqrep.measure.metric_records import RECORDS
    rows = [("paper", "self", "pq", 10, m, 5, 0.0, 0.0, 0.0, 0.0, False) for m in RECORDS]
    summary = pd.DataFrame(rows, columns=list(aggregate.SUMMARY_COLUMNS))
    assert aggregate.few_learned(summary).tolist() == [m.over_learned for m in RECORDS.values()]


def test_few_learned_without_a_learned_share_marks_nothing():
    """A learner (or checkpoint) with no pct_learned row: nothing to read, nothing marked."""
    rows = [("paper", "self", "pq", 10, "value_error", 5, 0.25, 0.0, 0.25, 0.25, False),
            ("paper", "self", "qlambda", 10, "pct_learned", 5, 0.0, 0.0, 0.0, 0.0, False),
            ("paper", "self", "qlambda", 20, "value_error", 5, 0.25, 0.0, 0.25, 0.25, False)]
    summary = pd.DataFrame(rows, columns=list(aggregate.SUMMARY_COLUMNS))
    assert aggregate.few_learned(summary).tolist() == [False, False, False]

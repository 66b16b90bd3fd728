"""judge.readings.statistic per claim: the number each paper claim's verdict
turns on, and its 95% interval, read off a hand-made summary."""
import math

import pytest

from claim_frames import summary
from pqrep.judge import readings

NAN3 = (math.nan, math.nan, math.nan)


def same(a, b):
    return all((math.isnan(x) and math.isnan(y)) or x == pytest.approx(y, abs=1e-12) for x, y in zip(a, b))


# every row the six claims read, at episodes 100 and 200, each value distinct
VALUES = {
    ("self", "pq", "pct_learned"): {100: (0.61, 0.55, 0.67), 200: (0.7, 0.6, 0.8)},
    ("self", "qlambda", "pct_learned"): {100: (0.42, 0.40, 0.44), 200: (0.5, 0.4, 0.6)},
    ("self", "pq", "value_error"): {100: (0.07, 0.05, 0.09), 200: (0.01, 0.0, 0.02)},
    ("self", "qlambda", "value_error"): {100: (0.4, 0.3, 0.5)},
    ("directed", "pq", "value_error"): {100: (0.15, 0.12, 0.18), 200: (0.1, 0.1, 0.1)},
    ("directed", "pq", "pct_learned"): {100: (0.99, 0.98, 1.0)},
    ("self", "pq", "acc_optimal"): {100: (0.8, 0.75, 0.86)},
    ("self", "qlambda", "acc_optimal"): {100: (0.3, 0.2, 0.45)},
    ("self", "pq", "acc_semi"): {100: (0.9, 0.85, 0.95)},
    ("self", "qlambda", "acc_semi"): {100: (0.6, 0.5, 0.7)},
    ("self", "pq", "decreases"): {100: (2.0, 1.0, 3.0)},
    ("directed", "pq", "decreases"): {100: (6.0, 5.0, 7.0)},
    ("self", "pq", "backups"): {100: (1000.0, 900.0, 1100.0)},
    ("directed", "pq", "backups"): {100: (3000.0, 2900.0, 3100.0)},
}


@pytest.mark.parametrize("cid, expected", [
    (1, (0.61, 0.55, 0.67)),  # PQ's share of learned states, self-learning
    (2, (0.42, 0.40, 0.44)),  # Q(λ)'s
    (3, (0.07, 0.05, 0.09)),  # PQ's value error, self-learning
    (4, (0.5, 0.75 - 0.45, 0.86 - 0.2)),  # PQ's optimal accuracy less Q(λ)'s: [low - high, high - low]
    (5, (0.15, 0.12, 0.18)),  # PQ's value error, directed
    (6, (8.0 / 4000.0, math.nan, math.nan)),  # decreases per backup, both regimes summed
])
def test_statistic_of_each_claim(cid, expected):
    assert same(readings.statistic(cid, summary(VALUES), 100), expected)


def test_statistic_reads_the_episode_asked():
    s = summary(VALUES)
    assert same(readings.statistic(1, s, 200), (0.7, 0.6, 0.8))
    assert same(readings.statistic(2, s, 200), (0.5, 0.4, 0.6))
    assert same(readings.statistic(3, s, 200), (0.01, 0.0, 0.02))
    assert same(readings.statistic(5, s, 200), (0.1, 0.1, 0.1))


@pytest.mark.parametrize("cid", [1, 2, 3, 4, 5, 6])
def test_statistic_is_nan_when_not_measured(cid):
    s = summary(VALUES)
    assert same(readings.statistic(cid, s, None), NAN3)
    assert same(readings.statistic(cid, s, ""), NAN3)
    assert same(readings.statistic(cid, s, 300), NAN3)  # no row at 300


@pytest.mark.parametrize("missing, cid", [
    (("self", "qlambda", "acc_optimal"), 4), (("self", "pq", "acc_optimal"), 4),
    (("directed", "pq", "decreases"), 6), (("self", "pq", "backups"), 6),
])
def test_statistic_is_nan_when_one_of_its_rows_is_missing(missing, cid):
    values = {k: v for k, v in VALUES.items() if k != missing}
    assert same(readings.statistic(cid, summary(values), 100), NAN3)


def test_statistic_at_the_episode_each_claim_is_read_at():
    """At the episode its judge returns: claims 1 (first checkpoint from 100
    on) and 5 (last up to 100) read 100; 4 the last checkpoint it counts (both
    learners' accuracies at 100 alone); 6 the last checkpoint, 200 (where
    none of its counters is); 2 and 3 have no checkpoint
    from 1000 or 5000 on, so no statistic."""
    s = summary(VALUES)
    episodes = {cid: claim(s, 10_000, {})[0] for cid, _, _, claim in readings.PAPER_CLAIMS}
    assert episodes == {1: 100, 2: None, 3: None, 4: 100, 5: 100, 6: 200}
    assert same(readings.statistic(1, s, episodes[1]), (0.61, 0.55, 0.67))
    assert same(readings.statistic(2, s, episodes[2]), NAN3)
    assert same(readings.statistic(4, s, episodes[4]), (0.5, 0.75 - 0.45, 0.86 - 0.2))
    assert same(readings.statistic(4, s, 200), NAN3)  # no accuracy rows at 200

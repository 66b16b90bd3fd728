"""The scale study's numbers: each learner's memory in use, computed by hand,
and the table's exponents and episodes to 90% learned on a hand-made summary."""
import math
import tracemalloc

import numpy as np
import pandas as pd
import pytest

from pqrep.learners import params
from pqrep.learners.common import N_COUNTERS, referee_of
from pqrep.measure import scale
from pqrep.measure.aggregate import SUMMARY_COLUMNS
from pqrep.learners.run import make_learner
from twins.scripts import script_arrays


def test_exponent_of_a_power_law():
    assert scale.exponent([1e4, 4e4, 1.6e5], [2.0, 4.0, 8.0]) == pytest.approx(0.5)
    assert scale.exponent([1e4, 4e4], [3.0, 48.0]) == pytest.approx(2.0)
    assert math.isnan(scale.exponent([1e4], [1.0]))
    assert math.isnan(scale.exponent([1e4, 4e4], [1.0, math.nan]))
    # a cost of 0 or below has no logarithm: left out of the fit
    assert scale.exponent([1e4, 4e4, 1.6e5], [2.0, 4.0, 0.0]) == pytest.approx(0.5)
    assert scale.exponent([1e4, 4e4, 1.6e5], [2.0, 4.0, -8.0]) == pytest.approx(0.5)


def summary(rows, regime="directed"):
    out = []
    for (variant, metric), by_episode in rows.items():
        for e, m in by_episode.items():
            out.append({"variant": variant, "regime": regime, "algo": "pq", "episode": e,
                        "metric": metric, "n": 3, "mean": m, "std": 0.0, "ci_low": m - 0.125, "ci_high": m + 0.25})
    return pd.DataFrame(out, columns=list(SUMMARY_COLUMNS))


def test_table_from_a_hand_made_summary():
    rows = {("a", "cpu_seconds"): {10: 0.5, 20: 1.0}, ("b", "cpu_seconds"): {10: 1.0, 20: 4.0},
            ("a", "memory_bytes"): {10: 2**20, 20: 2**21}, ("b", "memory_bytes"): {10: 2**21, 20: 2**23},
            ("a", "pct_learned"): {10: 0.5, 20: 0.95}, ("b", "pct_learned"): {10: 0.2, 20: 0.6}}
    t = scale.table(summary(rows), [("a", "pq", 100), ("b", "pq", 400)], ["directed"])
    assert t.variant.tolist() == ["a", "b"] and t.states.tolist() == [100, 400]
    assert t.cpu_seconds.tolist() == [1.0, 4.0] and t.memory_mb.tolist() == [2.0, 8.0]
    assert t.episodes_to_90.iloc[0] == 20 and math.isnan(t.episodes_to_90.iloc[1])
    assert np.allclose(t.cpu_exponent, 1.0) and np.allclose(t.memory_exponent, 1.0)


def allocated_by(build):
    """(the object build() returns, the bytes Python's allocator handed out
    while it ran, numpy's arrays included): memory counted another way than
    memory_bytes's sum of array sizes."""
    build()  # once before: what a first call caches is not the learner's
    tracemalloc.start()
    try:
        made = build()
        return made, tracemalloc.get_traced_memory()[0]
    finally:
        tracemalloc.stop()


def test_the_whole_table_two_regimes_points_out_of_order():
    """Every column of every row: the last of three checkpoints, the CPU
    interval, both regimes kept, the points sorted by states (not by name),
    episodes to 90% at exactly 90%."""
    rows = {("small", "cpu_seconds"): {10: 9.0, 20: 9.0, 40: 1.0}, ("big", "cpu_seconds"): {10: 9.0, 20: 9.0, 40: 2.0},
            ("small", "memory_bytes"): {10: 9.0, 20: 9.0, 40: 2**20}, ("big", "memory_bytes"): {10: 9.0, 20: 9.0, 40: 2**22},
            ("small", "pct_learned"): {10: 0.5, 20: 0.9, 40: 1.0}, ("big", "pct_learned"): {10: 0.1, 20: 0.2, 40: 0.95}}
    both = pd.concat([summary(rows, "self"), summary(rows, "directed")], ignore_index=True)
    t = scale.table(both, [("big", "pq", 400), ("small", "pq", 100)], ["self", "directed"])
    assert list(t.columns) == list(scale.COLUMNS)
    expected = [[regime, "pq", v, n, 40, cpu, cpu - 0.125, cpu + 0.25, mem, e90, 0.5, 1.0]
                for regime in ("self", "directed")
                for v, n, cpu, mem, e90 in (("small", 100, 1.0, 1.0, 20.0), ("big", 400, 2.0, 4.0, 40.0))]
    assert len(t) == len(expected)
    for got, want in zip(t.values.tolist(), expected):
        assert got[:5] == want[:5] and got[5:] == pytest.approx(want[5:])


def test_an_empty_family_gives_the_columns_alone():
    t = scale.table(summary({}), [], ["directed"])
    assert t.empty and list(t.columns) == list(scale.COLUMNS)


def test_a_point_without_its_cpu_rows_is_named():
    rows = {("a", "memory_bytes"): {10: 1.0}, ("a", "cpu_seconds"): {10: 1.0}, ("b", "memory_bytes"): {10: 1.0}}
    with pytest.raises(ValueError, match="^summary has no rows for b/directed/pq$"):
        scale.table(summary(rows), [("a", "pq", 100), ("b", "pq", 400)], ["directed"])


@pytest.mark.parametrize("algo", ["qlambda", "dyna_q"])
def test_memory_of_the_table_learners_is_what_they_allocate(small_task, algo):
    """Q(lambda) and Dyna-Q allocate all their tables when made: memory_bytes
    is what they allocated, less the learner's Python objects (the object
    and its named tuples of parameters and state): under 2 KB, far less than
    one of its tables (400 states x 4 actions x 8 bytes), so a table left
    out of memory_bytes fails it."""
    learner, allocated = allocated_by(lambda: make_learner(algo, small_task, params.learner_params(algo, {})))
    assert 0 <= allocated - learner.memory_bytes() < 2048


@pytest.mark.parametrize("algo", ["pq", "psweep"])
def test_memory_of_the_model_learners_is_at_most_what_they_allocate(small_task, algo):
    """PQ and prioritized sweeping allocate room for experiences they have not
    stored yet, and count only what is in use."""
    learner, allocated = allocated_by(lambda: make_learner(algo, small_task, params.learner_params(algo, {})))
    S, A = small_task.next.shape
    assert S * A < learner.memory_bytes() < allocated


@pytest.mark.usefixtures("kernels")
def test_memory_of_pq_counts_what_it_stored(small_task, small_truth):
    # one scripted step that earns nothing: one experience stored, one queue slot used
    learner = make_learner("pq", small_task, params.learner_params("pq", {}))
    before = learner.memory_bytes()
    s = int(np.flatnonzero(~small_task.terminal & (small_task.reward.max(axis=1) == 0))[0])
    a = int(np.flatnonzero(small_task.reward[s] == 0)[0])
    n = small_task.next.shape[0]
    learner.episodes(1, np.zeros((n, 4)), referee_of(small_truth["Q"]), np.zeros(N_COUNTERS, dtype=np.int64),
                     np.zeros(1, dtype=np.uint64), 0, 0.0, np.zeros(n, dtype=np.int64),
                     script_arrays([s], [[a]]))
    assert int(learner.model.n_experiences[0]) == 1 and int(learner.peak_queue[0]) == 1
    assert learner.memory_bytes() - before == 32 + 24  # (link, s, a, r) + one (s, a, rose) slot

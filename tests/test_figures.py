"""The figures' table helpers, by hand: what a figure draws is found once per
curve, only for the variants and regimes it shows, in episode order; many
curves are drawn as one collection that breaks at NaN as a line does."""
import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from pqrep.plots.curves import by_curve, line_handles, many_curves, summary_curves, summary_of


def summary_rows():
    rows = []
    for variant in ("b", "a"):  # not in order
        for regime in ("self", "directed"):
            for episode in (100, 1, 10):  # not in order
                rows.append({"variant": variant, "regime": regime, "algo": "pq", "metric": "value_error",
                             "episode": episode, "mean": episode + (variant == "b") / 2,
                             "ci_low": episode - 1, "ci_high": episode + 1})
    return pd.DataFrame(rows)


def test_by_curve_keeps_only_the_variants_and_regimes_asked_for():
    curves = by_curve(summary_rows(), ["b"], ["self"])
    assert list(curves) == [("b", "self", "pq", "value_error")]
    assert sorted(curves[("b", "self", "pq", "value_error")].episode) == [1, 10, 100]
    assert len(by_curve(summary_rows(), ["a", "b"], ["self", "directed"])) == 4
    assert by_curve(summary_rows(), ["c"], ["self"]) == {}


def test_summary_curves_sorts_every_column_with_the_episodes():
    curves = summary_curves(summary_rows(), ["a", "b"], ["directed"])
    assert sorted(curves) == [("a", "directed", "pq", "value_error"), ("b", "directed", "pq", "value_error")]
    s = curves[("b", "directed", "pq", "value_error")]
    assert s["episode"].tolist() == [1, 10, 100]
    assert np.array_equal(s["mean"], [1.5, 10.5, 100.5])
    assert np.array_equal(s["ci_low"], [0, 9, 99]) and np.array_equal(s["ci_high"], [2, 11, 101])
    assert curves[("a", "directed", "pq", "value_error")]["mean"].tolist() == [1, 10, 100]
    assert summary_curves(summary_rows(), ["c"], ["self"]) == {}
    with pytest.raises(ValueError, match="summary has no rows for c/self/pq/value_error"):
        summary_of(curves, "c", "self", "pq", "value_error")


def test_many_curves_breaks_at_nan_and_names_every_curve():
    ax = Figure().subplots()
    x = np.array([1.0, 2, 4, 8, 16])
    lines = [(x, np.array([1.0, 2, np.nan, 4, 5]), "red", "-", "first"),
             (x, np.array([np.nan, 1.0, np.nan, np.nan, 3]), "blue", "--", "second")]
    many_curves(ax, lines)
    handles = line_handles(lines)
    (collection,) = ax.collections
    # the first curve in two pieces, the second none (single points draw nothing, as a line's)
    assert [s.tolist() for s in collection.get_segments()] == [[[1, 1], [2, 2]], [[8, 4], [16, 5]]]
    assert [h.get_label() for h in handles] == ["first", "second"]
    assert [h.get_color() for h in handles] == ["red", "blue"] and handles[1].get_linestyle() == "--"

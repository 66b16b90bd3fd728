"""The figures' table helpers, by hand: what a figure draws is found once per
curve, only for the variants and regimes it shows, in episode order."""
import numpy as np
import pandas as pd

from pqrep.figures import by_curve, in_episode_order


def summary_rows():
    rows = []
    for variant in ("a", "b"):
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


def test_in_episode_order_sorts_every_column_with_the_episodes():
    rows = by_curve(summary_rows(), ["b"], ["directed"])[("b", "directed", "pq", "value_error")]
    s = in_episode_order(rows)
    assert s["episode"].tolist() == [1, 10, 100]
    assert np.array_equal(s["mean"], [1.5, 10.5, 100.5])
    assert np.array_equal(s["ci_low"], [0, 9, 99]) and np.array_equal(s["ci_high"], [2, 11, 101])

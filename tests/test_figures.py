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


# --- what the figures show, read from the drawn matplotlib objects ------------

CHECKPOINTS = [10, 20, 40, 80, 160, 320, 640, 1280, 2560, 5120]


def paper_summary(metrics=("value_error", "pct_learned"), variant="paper", regimes=("self",)):
    rows = []
    for regime in regimes:
        for algo, level in (("pq", 0.3), ("qlambda", 0.7)):
            for metric in metrics:
                for e in CHECKPOINTS:
                    rows.append({"variant": variant, "regime": regime, "algo": algo, "metric": metric,
                                 "episode": e, "n": 2, "mean": level, "std": 0.0,
                                 "ci_low": level - 0.05, "ci_high": level + 0.05})
    return pd.DataFrame(rows)


def long_rows(summary):
    return summary.assign(seed=0, value=summary["mean"])[["variant", "regime", "algo", "metric", "episode",
                                                          "seed", "value"]]


def overlaps(fig, a, b):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    return a.get_window_extent(renderer).overlaps(b.get_window_extent(renderer))


def target_lines(ax):
    """(vertical x, horizontal y) of the dashed target lines."""
    xs = [ln.get_xdata()[0] for ln in ax.lines if ln.get_linestyle() == "--" and ln.get_xdata()[0] == ln.get_xdata()[1]]
    ys = [ln.get_ydata()[0] for ln in ax.lines if ln.get_linestyle() == "--" and ln.get_ydata()[0] == ln.get_ydata()[1]]
    return xs, ys


def test_value_error_figures_show_the_paper_s_8_and_40_percent():
    from pqrep.plots.curves import curves_figure
    from pqrep.workflow.plan import TARGETS
    s = paper_summary()
    fig = curves_figure(s, long_rows(s), "paper", "self", ["value_error"], ["pq", "qlambda"], "t", 2,
                        TARGETS["fig5"])
    ax = fig.axes[0]
    _, ys = target_lines(ax)
    assert sorted(ys) == [8.0, 40.0]
    low, high = ax.get_ylim()
    assert low <= 0 and high >= 70  # the targets and the curves (30% and 70%) in range
    assert [int(x) for x in ax.get_xticks()] == CHECKPOINTS
    assert [t.get_text() for t in ax.get_xticklabels()][-3:] == ["1,280", "2,560", "5,120"]
    assert not overlaps(fig, ax, ax.get_legend())  # the legend is off the data
    assert TARGETS["fig9"] == TARGETS["fig5"]


def test_figure_4_marks_100_and_1000_episodes_and_half_the_states():
    from pqrep.plots.curves import curves_figure
    from pqrep.workflow.plan import TARGETS
    s = paper_summary(("pct_learned",))
    fig = curves_figure(s, long_rows(s), "paper", "self", ["pct_learned"], ["pq", "qlambda"], "t", 2,
                        TARGETS["fig4"])
    xs, ys = target_lines(fig.axes[0])
    assert sorted(xs) == [100, 1000] and ys == [50.0]
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert "paper: PQ has learned most states" in texts and "paper: Q(λ) about half" in texts


def test_ablation_panels_are_titled_in_words():
    from pqrep.plots.curves import ablation_figure, compute_figure
    s = paper_summary(("value_error", "pct_learned", "steps", "backups", "cpu_seconds"), regimes=("self", "directed"))
    fig = ablation_figure(s, long_rows(s), [("paper", "pq"), ("paper", "qlambda")], ["self", "directed"],
                          ["pct_learned", "value_error"], "Ablation")
    titles = [ax.get_title() for ax in fig.axes]
    assert titles == ["self-learning: states learned", "directed learning: states learned",
                      "self-learning: value error", "directed learning: value error"]
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["PQ, paper", "Q(λ), paper"]
    fig = compute_figure(s, [("paper", "pq")], ["self"], "value_error", "compute")
    assert all("_" not in ax.get_title() for ax in fig.axes)


def readings_table():
    rows = []
    for k, (verdict, stat) in enumerate([("does not hold", 0.1), ("partly", 0.2), ("holds", 0.3)] * 4):
        for cid in (1, 3):
            rows.append({"reading": k, "gamma": ["0.9", "0.99"][k % 2], "beta": ["0.2", "0.02"][k % 2],
                         "claim": cid, "statistic": stat, "low": stat - 0.01, "high": stat + 0.01,
                         "verdict": verdict})
    return pd.DataFrame(rows)


def test_specification_curves_show_every_verdict_in_percent():
    from pqrep.judge.paper import THRESHOLDS
    from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY
    from pqrep.plots.readings import STATISTICS, specification_figure
    fig = specification_figure(readings_table(), ["gamma", "beta"], THRESHOLDS, {1: "claim 1", 3: "claim 3"})
    tops = [ax for ax in fig.axes if ax.get_visible() and ax.get_ylabel() in STATISTICS.values()]
    assert [ax.get_ylabel() for ax in tops] == [STATISTICS[1], STATISTICS[3]]
    for ax in tops:
        points = {ln.get_label(): ln for ln in ax.lines if ln.get_marker() == "o"}
        # holds above partly above does not hold, and in percent
        assert points[HOLDS].get_zorder() > points[PARTLY].get_zorder() > points[FAILS].get_zorder()
        assert sorted(set(points[HOLDS].get_ydata())) == [30.0]
    _, ys = target_lines(tops[1])
    assert ys == [8.0]
    matrices = [ax for ax in fig.axes if ax.images]
    assert all(t.get_fontsize() >= 7 for ax in matrices for t in ax.get_yticklabels())
    assert any("dark cell" in t.get_text() for t in fig.texts)


def test_tasks_figure_starts_at_zero_with_intervals_and_pq_on_top():
    from pqrep.plots.tasks import tasks_figure
    s = paper_summary(("return_gap",), variant="lake")
    frame = pd.DataFrame({"task": ["lake"] * 2, "variant": ["lake"] * 2, "regime": ["self"] * 2,
                          "algo": ["qlambda", "pq"]})
    fig = tasks_figure(s, frame)
    ax = fig.axes[0]
    assert ax.get_ylim()[0] == 0
    assert len(ax.collections) == 2  # a 95% band per learner
    lines = {ln.get_label(): ln.get_zorder() for ln in ax.lines if not ln.get_label().startswith("_")}
    assert lines["PQ"] > lines["Q(λ)"]

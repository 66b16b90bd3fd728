"""The figures' table helpers, by hand: what a figure draws is found once per
curve, only for the variants and regimes it shows, in episode order; many
curves are drawn as one collection that breaks at NaN as a line does."""
import math
import textwrap

import matplotlib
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


def distinct_summary(regimes=("self", "directed"), algos=("pq", "qlambda"), variant="paper",
                     metrics=("pct_learned", "value_error", "acc_optimal", "acc_semi")):
    """A summary whose every row has its own mean and interval (so a curve
    drawn from the wrong row shows), and its long table of two seeds."""
    rng = np.random.default_rng(7)
    rows, long = [], []
    for regime in regimes:
        for algo in algos:
            for metric in metrics:
                for e in CHECKPOINTS:
                    mean, d = rng.uniform(0.1, 0.9), rng.uniform(0.01, 0.05)
                    rows.append({"variant": variant, "regime": regime, "algo": algo, "metric": metric,
                                 "episode": e, "n": 2, "mean": mean, "std": d,
                                 "ci_low": mean - d, "ci_high": mean + 2 * d})
                    long += [{"variant": variant, "regime": regime, "algo": algo, "metric": metric,
                              "episode": e, "seed": seed, "value": mean + sign * d}
                             for seed, sign in ((0, -1), (1, 1))]
    return pd.DataFrame(rows), pd.DataFrame(long)


def rows_of(summary, regime, algo, metric, variant="paper"):
    r = summary[(summary.variant == variant) & (summary.regime == regime) & (summary.algo == algo)
                & (summary.metric == metric)]
    return r.sort_values("episode")


def mean_lines(ax):
    """label -> the line of a curve's means (drawn with markers and named in
    the legend; the hollow rings over its too-few-learned checkpoints are not)."""
    return {ln.get_label(): ln for ln in ax.lines if ln.get_marker() == "o" and not ln.get_label().startswith("_")}


def paper_figure(fig, summary, long):
    """A paper's figure with the marks judge.targets gives it at the summary's checkpoints."""
    from pqrep.judge import targets
    from pqrep.plots.curves import curves_figure
    from pqrep.workflow.plan import CURVES
    regime, metrics, title = CURVES[fig]
    marks = targets.marks(fig, regime, ["pq", "qlambda"], metrics, sorted(summary.episode.unique()))
    return curves_figure(summary, long, "paper", regime, metrics, ["pq", "qlambda"], title, 2, marks)


def assert_from_zero_or_said(ax):
    """A percentage's axis starts at 0, or at a whole percent below every
    point it draws and says so in its corner."""
    low, high = ax.get_ylim()
    notes = [t.get_text() for t in ax.texts if "not 0" in t.get_text()]
    if low == 0:
        assert notes == []
        return
    drawn = np.concatenate([ln.get_ydata() for ln in ax.lines] + [np.zeros(0)]).astype(float)
    assert low == int(low) and low >= high / 2 - 1 and not (drawn < low).any()
    assert notes == [f"y axis starts at {low:g}%, not 0"]


def assert_draws_the_summary(ax, summary, long, regime, metrics, algos=("pq", "qlambda")):
    """Each curve of the paper's figure `ax`: its means, the ends of its band
    and each seed's line are the rows of `summary` and `long` (filtered here,
    not by the figure's helpers), in percent, at every checkpoint."""
    names = {"pq": "PQ", "qlambda": "Q(λ)"}
    words = {"acc_optimal": ", optimal", "acc_semi": ", semi-optimal"}
    lines = mean_lines(ax)
    assert len(lines) == len(algos) * len(metrics)
    for metric in metrics:
        for algo in algos:
            rows = rows_of(summary, regime, algo, metric)
            line = lines[names[algo] + (words[metric] if len(metrics) > 1 else "")]
            assert line.get_xdata().tolist() == rows.episode.tolist()
            assert np.allclose(line.get_ydata(), 100 * rows["mean"], equal_nan=True)
            band = [c for c in ax.collections if np.allclose(c.get_facecolor()[0][:3],
                                                             matplotlib.colors.to_rgb(line.get_color()))]
            ends = {tuple(np.round(v, 9)) for c in band for p in c.get_paths() for v in p.vertices}
            for e, low, high in zip(rows.episode, rows.ci_low, rows.ci_high):
                if np.isfinite(low):
                    assert (e, round(100 * low, 9)) in ends and (e, round(100 * high, 9)) in ends
            seeds = [ln for ln in ax.lines if ln.get_alpha() == 0.2 and ln.get_color() == line.get_color()
                     and ln.get_linestyle() == line.get_linestyle()]
            values = long[(long.variant == "paper") & (long.regime == regime) & (long.algo == algo)
                          & (long.metric == metric)]
            drawn = sorted(str(np.round(ln.get_ydata(), 9)) for ln in seeds)  # as text: NaN equals NaN
            assert drawn == sorted(str(np.round(100 * v.sort_values("episode").value.to_numpy(), 9))
                                   for _, v in values.groupby("seed"))
    shown = summary[(summary.variant == "paper") & (summary.regime == regime) & summary.metric.isin(metrics)]
    assert_from_zero_or_said(ax)
    assert not ax.get_ylim()[1] < 100 * shown[["mean", "ci_high"]].max().max()  # NaN: nothing measured


@pytest.mark.parametrize("fig", ["fig4", "fig5", "fig7", "fig8", "fig9", "fig10"])
def test_paper_figures_draw_the_summary_s_means_intervals_and_seeds(fig):
    from pqrep.workflow.plan import CURVES
    summary, long = distinct_summary()
    regime, metrics, _ = CURVES[fig]
    assert_draws_the_summary(paper_figure(fig, summary, long).axes[0], summary, long, regime, metrics)


def test_accuracies_high_on_their_axis_keep_it_cut_and_say_so():
    summary, long = distinct_summary()
    high = summary.metric.isin(["acc_optimal", "acc_semi"])  # 80% to 96%
    summary.loc[high, ["mean", "ci_low", "ci_high"]] = 0.8 + summary.loc[high, ["mean", "ci_low", "ci_high"]] / 6
    high = long.metric.isin(["acc_optimal", "acc_semi"])
    long.loc[high, "value"] = 0.8 + long.loc[high, "value"] / 6
    ax = paper_figure("fig7", summary, long).axes[0]
    low = ax.get_ylim()[0]
    assert 0 < low <= 100 * summary[summary.metric == "acc_semi"].ci_low.min()
    assert [t.get_text() for t in ax.texts] == [f"y axis starts at {low:g}%, not 0"]
    assert_from_zero_or_said(ax)
    # the learned share of figure 4 spans the axis: from 0, no note
    ax = paper_figure("fig4", summary, long).axes[0]
    assert ax.get_ylim()[0] == 0 and not ax.texts


def marks(fig):
    """The paper's marks (lines labelled "the paper: ...") and the rules'
    boxes of a figure, by label."""
    ax = fig.axes[0]
    said = {ln.get_label(): ln for ln in ax.lines if ln.get_label().startswith("the paper")}
    rules = {p.get_label(): p for p in ax.patches if p.get_label().startswith("this replication's rule")}
    return said, rules


def box(patch):
    """(episode, low, high) of a rule's box: its x centre on the log axis."""
    x0, y0 = patch.get_xy()
    return math.sqrt(x0 * (x0 + patch.get_width())), y0, y0 + patch.get_height()


# "most" has no number in the paper: its band is labelled as this replication's reading
MOST_LABEL = "the paper: PQ, 'most states' after 100 episodes (more than 50%: this replication's reading of 'most')"


def test_figure_4_marks_the_paper_s_words_at_100_and_1000_episodes_and_the_rules_where_they_read():
    summary, long = distinct_summary()
    fig = paper_figure("fig4", summary, long)
    said, rules = marks(fig)
    # the paper: "most states were learned after 100 episodes while only half
    # states were learned with Q(λ)-learning in 1000 episodes"
    most, half = said[MOST_LABEL], said["the paper: Q(λ), half the states in 1,000 episodes"]
    assert most.get_xdata().tolist() == [100, 100] and most.get_ydata().tolist() == [50, 100]
    assert half.get_xdata().tolist() == [1000] and half.get_ydata().tolist() == [50]
    # the rules read the first checkpoint at or after 100 and 1000 episodes: 160 and 1280
    assert sorted(rules) == ["this replication's rule (claim 1): PQ > 50% at 160 episodes",
                             "this replication's rule (claim 2): Q(λ) within 35% to 65% at 1,280 episodes"]
    one, two = (box(rules[k]) for k in sorted(rules))
    # docs/method.md: claim 1 "more than 50%", claim 2 "in [35%, 65%]"
    assert one == pytest.approx((160, 50, 100))
    assert two == pytest.approx((1280, 35, 65))
    # every mark is named in the legend below the axes, every curve beside it
    below = [t.get_text() for t in fig.legends[0].get_texts()]
    assert sorted(below) == sorted([*said, *rules])
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["PQ", "Q(λ)"]
    assert not overlaps(fig, fig.axes[0], fig.axes[0].get_legend()) and not overlaps(fig, fig.axes[0], fig.legends[0])
    assert fig.axes[0].get_ylim()[1] >= 100  # "most" reaches all the states


def test_figure_5_marks_8_and_40_percent_at_5000_episodes_alone():
    summary, long = distinct_summary()
    said, rules = marks(paper_figure("fig5", summary, long))
    # "In 5000 episodes ... (less than 8% in error) ... Q(λ)-learning was around 40%"
    below, around = said["the paper: PQ, less than 8% in 5,000 episodes"], said["the paper: Q(λ), around 40% in 5,000 episodes"]
    assert below.get_xdata().tolist() == [5000, 5000] and below.get_ydata().tolist() == [0, 8]
    assert around.get_xdata().tolist() == [5000] and around.get_ydata().tolist() == [40]
    assert len(said) == 2  # drawn at 5000 episodes, not across the axis
    # claim 3's rule (docs/method.md): PQ's "< 8%" and Q(λ)'s "in [30%, 50%]"
    assert sorted(tuple(np.round(box(p), 9)) for p in rules.values()) == [(5120, 0, 8), (5120, 30, 50)]


@pytest.mark.parametrize("fig", ["fig7", "fig8", "fig9", "fig10"])
def test_figures_without_a_number_of_the_paper_draw_none(fig):
    """Directed learning (figures 8 to 10): words alone ("remarkable accuracies
    ... in tens of learning episodes"); figure 7: "outperformed"."""
    summary, long = distinct_summary()
    f = paper_figure(fig, summary, long)
    said, rules = marks(f)
    texts = [t.get_text() for t in f.texts] + [t.get_text() for lg in f.legends for t in lg.get_texts()]
    assert said == {} and not any("paper" in t for t in texts)
    # claim 5's rule, at the last checkpoint at or before 100 episodes (80): "`value_error` <= 20%"
    # and "`acc_semi` >= 90%" (docs/method.md)
    expected = {"fig9": [(80, 0, 20)], "fig10": [(80, 90, 100)]}
    assert [tuple(np.round(box(p), 9)) for p in rules.values()] == expected.get(fig, [])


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
    for ax in fig.axes:
        assert_from_zero_or_said(ax)
    fig = compute_figure(s, [("paper", "pq")], ["self"], "value_error", "compute")
    assert all("_" not in ax.get_title() for ax in fig.axes)
    for ax in fig.axes:
        assert_from_zero_or_said(ax)


def test_a_metric_is_drawn_in_the_words_of_its_record():
    """Every metric's axis label, panel title, legend word and scale in the
    figures are those its record gives (pqrep.measure.metric_records)."""
    from pqrep.measure.metric_records import RECORDS
    from pqrep.measure.metrics import METRICS
    from pqrep.plots.curves import ablation_figure, curves_figure
    s = paper_summary(METRICS)
    fig = ablation_figure(s, long_rows(s), [("paper", "pq")], ["self"], list(METRICS), "Ablation")
    for ax, m in zip(fig.axes, METRICS, strict=True):
        record = RECORDS[m]
        assert (ax.get_ylabel(), ax.get_title()) == (record.label, f"self-learning: {record.title}")
        (pq,) = mean_lines(ax).values()
        assert pq.get_ydata()[0] == pytest.approx(0.3 * (100 if record.percent else 1))
    fig = curves_figure(s, long_rows(s), "paper", "self", ["acc_optimal", "acc_semi"], ["pq"], "fig7", 2)
    assert list(mean_lines(fig.axes[0])) == [f"PQ, {RECORDS[m].short}" for m in ("acc_optimal", "acc_semi")]


def readings_table():
    """readings.csv's convention: claim 1 (PQ's learned share) depends on gamma
    and beta, its trace cell empty; claim 2 (Q(λ)'s) on gamma and trace; 120
    readings of claim 3 on all three (more than the matrix's columns)."""
    rows = []
    options = {"gamma": ["0.9", "0.99"], "beta": ["0.2", "0.02"], "trace": ["watkins", "naive"]}
    verdicts = ["does not hold", "partly", "holds"]
    for cid, decisions, n in ((1, ("gamma", "beta"), 4), (2, ("gamma", "trace"), 4), (3, tuple(options), 120)):
        for k in range(n):
            stat = (k * 7 % n) / n  # every reading its own statistic, not in reading order
            cells = {d: "" for d in options}
            cells.update({d: options[d][(k >> i) & 1] for i, d in enumerate(decisions)})
            rows.append({**cells, "reading": k, "claim": cid, "statistic": stat, "low": stat - 0.01,
                         "high": stat + 0.01, "verdict": verdicts[k % 3], "default": k == 2})
    return pd.DataFrame(rows)


# each claim's thresholds in percent, as docs/method.md's rules state them: claim 1 "more than
# 50%", claim 2 "in [35%, 65%]", claim 3 PQ's "< 8%"
RULE_LINES = {1: [50], 2: [35, 65], 3: [8]}


def test_specification_curves_draw_each_claim_s_own_readings_and_decisions(tmp_path):
    from pqrep import artefacts
    from pqrep.judge import targets
    from pqrep.judge.paper import CLAIMS
    from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY
    from pqrep.plots.readings import COLUMNS, DEFAULT, specification_figure
    artefacts.save_csv(tmp_path / "readings.csv", readings_table())
    table = artefacts.load_csv(tmp_path / "readings.csv", text=["gamma", "beta", "trace"])  # as the stage reads it
    fig = specification_figure(table, ["gamma", "beta", "trace"], CLAIMS, targets.STATISTIC_TARGETS)
    axes = fig.get_axes()
    labels = [CLAIMS[cid].statistic_label for cid in (1, 2, 3)]
    tops = [ax for ax in axes if ax.get_ylabel() in labels]
    matrices = [ax for ax in axes if ax.images]
    assert [ax.get_ylabel() for ax in tops] == labels
    assert [ax.get_title() for ax in tops] == [textwrap.fill(f"claim {c}: {CLAIMS[c].words}", 55) for c in (1, 2, 3)]
    for cid, top, matrix in zip((1, 2, 3), tops, matrices):
        t = table[table.claim == cid]
        points = {ln.get_label(): ln for ln in top.lines if ln.get_marker() == "o"}
        # holds above partly above does not hold, in percent, ranked
        assert points[HOLDS].get_zorder() > points[PARTLY].get_zorder() > points[FAILS].get_zorder()
        drawn = sorted(y for ln in points.values() for y in ln.get_ydata())
        assert drawn == pytest.approx(sorted(100 * t.statistic)) and len(drawn) == len(t)
        # the default reading (reading 2) starred at its rank
        (star,) = [ln for ln in top.lines if ln.get_label() == DEFAULT]
        default = t[t["default"]].statistic.iloc[0]
        assert star.get_xdata().tolist() == [(t.statistic < default).sum()]
        assert star.get_ydata().tolist() == [100 * default]
        # this replication's thresholds, dotted and named as its rule's, never the paper's
        rules = [ln for ln in top.lines if ln.get_linestyle() == ":"]
        assert sorted(ln.get_ydata()[0] for ln in rules) == pytest.approx(RULE_LINES[cid])
        texts = [tx.get_text() for tx in top.texts]
        assert sorted(tx for tx in texts if tx.startswith("rule")) == [f"rule: {y}%" for y in RULE_LINES[cid]]
        assert [tx for tx in texts if "paper" in tx] == [targets.STATISTIC_TARGETS[cid].label]
        # the matrix: the options of the claim's own decisions alone
        labels = [tx.get_text() for tx in matrix.get_yticklabels()]
        wanted = {1: ["gamma: 0.9", "gamma: 0.99", "beta: 0.2", "beta: 0.02"],
                  2: ["gamma: 0.9", "gamma: 0.99", "trace: watkins", "trace: naive"]}
        assert labels == wanted.get(cid, wanted[1] + wanted[2][2:])
    # claim 1: a column per reading, ranked: readings 0, 3, 2, 1 (statistics 0, .25, .5, .75)
    one = matrices[0].images[0].get_array()
    assert one.tolist() == [[1, 0, 1, 0], [0, 1, 0, 1], [1, 0, 0, 1], [0, 1, 1, 0]]
    # claim 3: 120 readings in COLUMNS groups, each cell the share of its group that takes the option
    three = matrices[2].images[0].get_array()
    assert three.shape == (6, COLUMNS)
    ranked = table[table.claim == 3].sort_values("statistic")
    first = ranked.iloc[:2]  # 120 readings in 96 columns: the first 24 columns hold 2 readings each
    assert three[0, 0] == (first.gamma == "0.9").mean() and three[5, 0] == (first.trace == "naive").mean()
    assert all(tx.get_fontsize() >= 8 for ax in matrices for tx in ax.get_yticklabels())
    notes = [tx.get_text() for sub in fig.subfigs for tx in sub.texts]
    assert any("dark cell" in n for n in notes)
    words = [tx.get_text() for ax in axes for tx in ax.texts] + notes
    assert not any("paper's threshold" in w for w in words)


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


def test_figure_6_draws_each_action_s_values_on_one_gray_scale_with_its_bar():
    from pqrep.plots.maps import maps_figure
    # 2 distances x 3 head angles, 4 actions; the largest value, 510, is the scale's top
    truth = np.arange(24, dtype=float).reshape(6, 4) * 10 + 280
    truth[5, 3] = 510
    learned = truth / 2
    learned[0, 0] = -7  # negative: black
    fig = maps_figure([("ground truth", truth), ("PQ", learned)], 2, 3, "Figure 6(a)")
    images = [ax for ax in fig.axes if ax.images]
    assert len(images) == 8
    for r, Q in enumerate((truth, learned)):
        for a in range(4):
            im = images[4 * r + a].images[0]
            # value v -> gray round(255 v / 510), row = distance bin, column = angle bin
            expected = [[round(max(Q[3 * d + t, a], 0) / 2) for t in range(3)] for d in range(2)]
            assert im.get_array().tolist() == expected
            assert im.get_extent() == [-50, 50, 500, 0]
            assert im.get_clim() == (0, 255)
    assert images[4].images[0].get_array()[0, 0] == 0
    assert [ax.get_title() for ax in images[:4]] == ["forward 30 cm", "forward 60 cm", "turn left", "turn right"]
    assert [images[0].get_ylabel(), images[4].get_ylabel()] == ["ground truth\ndistance (cm)", "PQ\ndistance (cm)"]
    (bar,) = [ax for ax in fig.axes if not ax.images]
    # the colour bar: values 0 to the largest, in gray, named
    assert bar.get_ylim() == (0, 510)
    assert "gray 0..255 = 0..510" in bar.get_ylabel() and "negative: black" in bar.get_ylabel()
    assert not any(overlaps(fig, bar, ax) for ax in images)


def test_sweep_figure_draws_the_last_checkpoint_against_the_slip_probability_in_words():
    from pqrep.plots.curves import sweep_figure
    parts = [distinct_summary(("directed",), variant=v, metrics=("value_error", "acc_semi"))[0]
             for v in ("paper", "slip_0.1", "slip_0.2")]
    # and a variant of longer runs, not swept: its last checkpoint is not the sweep's
    longer = parts[0].assign(variant="long", episode=parts[0].episode * 16)
    summary = pd.concat([*parts, longer], ignore_index=True)
    summary["mean"] += np.arange(len(summary)) * 1e-4  # every row its own value
    points = [(0, "paper", a) for a in ("pq", "qlambda")] + \
             [(x, f"slip_{x}", a) for x in (0.2, 0.1) for a in ("pq", "qlambda")]  # not in order
    fig = sweep_figure(summary, points, ["directed"], ["value_error", "acc_semi"], "task.slip", "noise")
    for ax, metric in zip(fig.axes, ("value_error", "acc_semi")):
        assert ax.get_xlabel() == "slip probability"
        words = {"value_error": "value error", "acc_semi": "semi-optimal accuracy"}[metric]
        assert ax.get_title() == f"directed learning: {words}, episode 5,120"
        assert_from_zero_or_said(ax)
        for line in ax.lines:
            algo = {"PQ": "pq", "Q(λ)": "qlambda"}[line.get_label()]
            assert line.get_xdata().tolist() == [0, 0.1, 0.2]
            last = [rows_of(summary, "directed", algo, metric, v).iloc[-1] for v in ("paper", "slip_0.1", "slip_0.2")]
            assert all(r.episode == 5120 for r in last)
            assert np.allclose(line.get_ydata(), [100 * r["mean"] for r in last])
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["PQ", "Q(λ)"]


def test_scale_figure_draws_the_scale_table_from_the_summary():
    from pqrep.measure import scale
    from pqrep.plots.scale import scale_figure
    rows = []
    for variant, states in (("x1", 400), ("x2", 1600)):
        for algo in ("pq", "qlambda"):
            for e in CHECKPOINTS:
                learned = 0.95 * e / 5120 if algo == "pq" else 0.1  # PQ reaches 90% at 5120; Q(λ) never
                for metric, mean in (("cpu_seconds", e * states / 1e5 * (2 if algo == "pq" else 1)),
                                     ("memory_bytes", states * 2**10 * (3 if algo == "pq" else 1)),
                                     ("pct_learned", learned)):
                    rows.append({"variant": variant, "regime": "directed", "algo": algo, "metric": metric,
                                 "episode": e, "n": 2, "mean": mean, "std": 0.0,
                                 "ci_low": 0.9 * mean, "ci_high": 1.1 * mean})
    summary = pd.DataFrame(rows)
    table = scale.table(summary, [(v, a, s) for v, s in (("x1", 400), ("x2", 1600)) for a in ("pq", "qlambda")],
                        ["directed"])
    fig = scale_figure(table, "scale")
    cpu, memory, to_90 = fig.axes
    lines = {(ax.get_ylabel(), ln.get_label()): ln for ax in fig.axes for ln in ax.lines}
    # at the last checkpoint: PQ's CPU seconds 5120 * states / 1e5 * 2, memory 3 KiB per state, k = 1
    pq_cpu = lines[("CPU seconds per run", "PQ (k = 1.00)")]
    assert pq_cpu.get_xdata().tolist() == [400, 1600]
    assert np.allclose(pq_cpu.get_ydata(), [5120 * 400 / 1e5 * 2, 5120 * 1600 / 1e5 * 2])
    pq_memory = lines[("memory in use (MB)", "PQ (k = 1.00)")]
    assert np.allclose(pq_memory.get_ydata(), [400 * 3 / 1024, 1600 * 3 / 1024])
    assert np.allclose(lines[("memory in use (MB)", "Q(λ) (k = 1.00)")].get_ydata(), [400 / 1024, 1600 / 1024])
    assert lines[("episodes to 90% learned states", "PQ")].get_ydata().tolist() == [5120, 5120]
    assert np.isnan(lines[("episodes to 90% learned states", "Q(λ) (never within the episodes run)")].get_ydata()).all()
    assert [ax.get_xlabel() for ax in fig.axes] == ["states"] * 3


def test_tasks_why_writes_never_for_a_task_never_solved_and_no_nan(tmp_path):
    from pqrep import artefacts
    from pqrep.judge import tasks as task_judge
    from pqrep.plots.tasks import tasks_why_figure
    nan = math.nan
    verdicts = pd.DataFrame([
        {"task": "robot (paper)", "regime": "self", "pq_episode": 160, "best_by_episode": "qlambda",
         "best_episode": 640, "per_episode": True, "pq_backups": 3.0e5, "best_by_backups": "qlambda",
         "best_backups": 2.0e4, "per_backup": False, "why": ""},
        {"task": "cliff", "regime": "self", "pq_episode": nan, "best_by_episode": "dyna_q",
         "best_episode": 80, "per_episode": False, "pq_backups": nan, "best_by_backups": "dyna_q",
         "best_backups": 5.0e3, "per_backup": False, "why": "only 3% of the states have V* > 0"}],
        columns=task_judge.CLAIM_COLUMNS)
    artefacts.save_csv(tmp_path / "claims.csv", verdicts)  # as the stage reads it: "" comes back NaN
    verdicts = artefacts.load_csv(tmp_path / "claims.csv", task_judge.CLAIM_COLUMNS)
    frame = pd.DataFrame({"task": ["robot (paper)", "cliff"], "regime": ["self", "self"],
                          "episodes_budget": [5120, 2560]})
    fig = tasks_why_figure(frame, verdicts)
    episodes, backups = fig.axes
    texts = [t.get_text() for t in fig.texts] + [t.get_text() for ax in fig.axes for t in ax.texts]
    assert not any("nan" in t for t in texts)
    assert "cliff: only 3% of the states have V* > 0" in texts and not any(t.startswith("robot") for t in texts)
    # bars only for what was reached, as long as the table says
    assert sorted(p.get_width() for p in episodes.patches) == [80, 160, 640]
    assert sorted(p.get_width() for p in backups.patches) == [5.0e3, 2.0e4, 3.0e5]
    for ax in (episodes, backups):
        assert [t.get_text() for t in ax.texts if "never" in t.get_text()] == ["PQ: never, in 2,560 episodes"]
    assert [t.get_text() for t in episodes.get_yticklabels()] == ["robot (paper), self", "cliff, self"]


def test_the_paper_s_numbers_are_drawn_only_where_the_runs_reach_their_episodes():
    summary, long = distinct_summary()
    short = summary[summary.episode <= 640], long[long.episode <= 640]
    said, rules = marks(paper_figure("fig4", *short))
    # 100 episodes within the runs, 1,000 not; claim 2's rule reads no checkpoint at or after 1,000
    assert list(said) == [MOST_LABEL]
    assert list(rules) == ["this replication's rule (claim 1): PQ > 50% at 160 episodes"]
    assert marks(paper_figure("fig5", *short)) == ({}, {})
    assert max(paper_figure("fig5", *short).axes[0].get_xlim()) < 1000  # no axis stretched to 5,000


# --- the test tree's figures: what make all draws, from its own tables ------

def test_the_test_tree_s_figures_draw_its_tables(done, tmp_path, monkeypatch):
    """Each figure of the test config's tree, drawn again from the tree's
    tables by the stage's own code, draws the tree's summary.csv and
    snapshots (read here directly), and is the figure the tree holds, byte
    for byte."""
    from pqrep.judge import paper
    from pqrep.plots.scale import scale_figure
    from pqrep.plots.style import save
    from pqrep.workflow import config, plan
    from pqrep.workflow.stages import figures as stage
    from workflow_helpers import TEST_CONFIG
    built = plan.build(config.load([config.DEFAULT_FILE, TEST_CONFIG]))
    monkeypatch.chdir(done)  # the plan's paths are the tree's, relative

    def same_bytes(fig, name, palette=True):
        save(fig, tmp_path / f"{name}.png", palette=palette)
        assert (tmp_path / f"{name}.png").read_bytes() == (done / f"results/figures/{name}.png").read_bytes()

    summary, long = pd.read_csv("results/tables/summary.csv"), pd.read_csv("results/tables/metrics.csv")
    for fig, (regime, metrics, _) in built.curves.items():
        drawn = stage.draw_curves(summary, long, built.curve_spec(fig))
        assert_draws_the_summary(drawn.axes[0], summary, long, regime, metrics)
        # 80 episodes: no number of the paper is reached; claim 5's rule reads episode 80
        said, rules = marks(drawn)
        assert said == {} and all(box(p)[0] == pytest.approx(80) for p in rules.values())
        assert len(rules) == {"fig9": 1, "fig10": 1}.get(fig, 0)
        same_bytes(drawn, fig)
    for fig, (_, episode, _) in built.maps.items():
        runs = [built.source[r].path() for r in built.map_runs(fig)]
        drawn = stage.draw_maps(built.truth_path("paper"), runs, built.map_spec(fig))
        Qs = [np.load(built.truth_path("paper"))["Q"]]
        for path in runs:
            with np.load(path) as run:
                Qs.append(run["Q"][list(run["episodes"]).index(episode)])
        top = max(float(Q.max()) for Q in Qs)
        n_d, n_theta = built.grid
        images = [ax.images[0].get_array() for ax in drawn.axes if ax.images]
        expected = [np.round(255 * np.clip(Q[:, a], 0, None) / top).reshape(n_d, n_theta) for Q in Qs for a in range(4)]
        assert len(images) == len(expected) == 12
        assert all(np.array_equal(i, e) for i, e in zip(images, expected))
        (bar,) = [ax for ax in drawn.axes if not ax.images]
        assert bar.get_ylim() == pytest.approx((0, top))
        same_bytes(drawn, fig, palette=False)  # the maps keep every gray level
    for family in built.sweeps:
        spec = built.sweep_spec(family)
        drawn = stage.draw_sweep(summary, spec)
        last = summary[summary.episode == summary.episode.max()]
        for ax, metric in zip(drawn.axes, ("value_error", "acc_semi")):
            for line in ax.lines:
                algo = {"PQ": "pq", "Q(λ)": "qlambda"}[line.get_label()]
                points = sorted((x, v) for x, v, a in spec["points"] if a == algo)
                rows = [last[(last.variant == v) & (last.regime == "directed") & (last.algo == algo)
                             & (last.metric == metric)]["mean"].iloc[0] for _, v in points]
                assert list(line.get_xdata()) == [x for x, _ in points]
                assert np.allclose(line.get_ydata(), 100 * np.array(rows))
        assert "_" not in drawn.axes[0].get_xlabel() and "." not in drawn.axes[0].get_xlabel()
        same_bytes(drawn, f"sweep_{family}")
    for family in built.scales:
        table = pd.read_csv(f"results/tables/scale_{family}.csv")
        drawn = scale_figure(table, f"{family}: cost against the number of states")
        lines = {(ax.get_ylabel(), ln.get_label().split(" (")[0]): ln for ax in drawn.axes for ln in ax.lines}
        for (variant, algo, states) in built.scale_spec(family)["points"]:
            cpu = rows_of(summary, "directed", algo, "cpu_seconds", variant).iloc[-1]["mean"]
            memory = rows_of(summary, "directed", algo, "memory_bytes", variant).iloc[-1]["mean"] / 2**20
            learned = rows_of(summary, "directed", algo, "pct_learned", variant)
            reached = learned[learned["mean"] >= 0.9].episode
            name = {"pq": "PQ", "qlambda": "Q(λ)"}[algo]
            for label, value in (("CPU seconds per run", cpu), ("memory in use (MB)", memory),
                                 ("episodes to 90% learned states", reached.min() if len(reached) else np.nan)):
                line = lines[(label, name)]
                k = list(line.get_xdata()).index(states)
                assert line.get_ydata()[k] == pytest.approx(value, nan_ok=True)
        same_bytes(drawn, f"scale_{family}")
    assert paper.checkpoints(summary) == [10, 20, 40, 80]


@pytest.mark.parametrize("checkpoints", [[10, 100, 200], [10, 50, 99, 101, 1000, 4999, 5000], [10, 80, 160, 5120],
                                         [10, 20], [200, 6000]])
def test_a_rule_s_box_is_at_the_checkpoint_its_claim_is_judged_at(checkpoints):
    """judge.targets places each rule where judge.paper's claim reads it
    (a checkpoint at exactly the claim's episode included)."""
    from pqrep.judge import paper, targets
    rows = [{"variant": "paper", "regime": regime, "algo": algo, "metric": metric, "episode": e, "n": 2,
             "mean": 0.5, "std": 0.0, "ci_low": 0.4, "ci_high": 0.6}
            for e in checkpoints for regime in ("self", "directed") for algo in ("pq", "qlambda")
            for metric in ("pct_learned", "value_error", "acc_semi")]
    summary = pd.DataFrame(rows)
    claims = {cid: judge for cid, _, _, judge in paper.PAPER_CLAIMS}
    for rule in targets.RULES:
        episode = claims[rule.claim](summary, {}, {})[0]
        assert rule.read_at(checkpoints) == episode


def test_log_axes_write_plain_numbers_with_thousands_separators():
    from pqrep.plots.style import plain
    assert [plain(x) for x in (0.01, 0.5, 1, 10, 1024, 10_000, 1e6)] == \
        ["0.01", "0.5", "1", "10", "1,024", "10,000", "1,000,000"]


def test_a_saved_png_keeps_the_picture_in_a_palette_and_the_maps_every_level(tmp_path):
    """A line figure is stored with at most 256 colours and looks the same
    (on average within a level of the full-colour drawing, fewer than 1 in
    1,000 pixels off by more than 16 levels: antialiased edges); a value map
    keeps its full colours, so its 256 gray levels stay the data."""
    from PIL import Image
    from matplotlib.figure import Figure

    from pqrep.plots.style import save
    fig = Figure(figsize=(3, 2))
    ax = fig.subplots()
    for k in range(5):
        ax.plot(np.arange(10), np.arange(10) * (k + 1), label=f"line {k}")
    ax.fill_between(np.arange(10), 0, 5, alpha=0.3)
    save(fig, tmp_path / "line.png")
    save(fig, tmp_path / "full.png", palette=False)
    line, full = Image.open(tmp_path / "line.png"), Image.open(tmp_path / "full.png")
    assert line.mode == "P" and full.mode == "RGBA" and line.size == full.size
    a = np.asarray(line.convert("RGB"), dtype=int)
    b = np.asarray(full.convert("RGB"), dtype=int)
    off = np.abs(a - b).max(axis=2)
    assert off.mean() < 1 and (off > 16).mean() < 1e-3
    assert (tmp_path / "line.png").stat().st_size < (tmp_path / "full.png").stat().st_size


def test_a_long_title_wraps_inside_the_figure_and_dashes_show_in_the_legend():
    """A one-regime family's title of 120 characters on a 5-inch figure: every
    line of it inside the figure; the legend's two curves of one colour, solid
    and dashed, drawn long enough that the dashed one shows a gap."""
    from pqrep.plots.style import legend_below
    fig = Figure(figsize=(5, 3.3))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1], color="C0", ls="-", label="PQ, paper")
    ax.plot([0, 1], [1, 0], color="C0", ls="--", label="PQ, beta_0.1")
    title = "Ablation a_family_with_a_long_name: " + ", ".join(f"variant_{k}" for k in range(8))
    assert len(title) > 100
    legend_below(fig, np.array([[ax]]), title)
    fig.canvas.draw()
    box = fig._suptitle.get_window_extent()
    assert 0 <= box.x0 and box.x1 <= fig.bbox.x1 and "\n" in fig._suptitle.get_text()
    dashed = fig.legends[0].get_lines()[1]
    on, off = dashed._dash_pattern[1][:2]  # points of ink, then of gap
    assert off > 0 and fig.legends[0].handlelength * 7 > 2 * (on + off)  # at least two dashes in the handle

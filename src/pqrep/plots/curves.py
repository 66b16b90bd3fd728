"""Curves against episodes (figures 4, 5, 7 to 10, ablation families) and
final metrics against a swept parameter or against compute: the mean over
seeds with its confidence band and faint per-seed lines."""
from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import matplotlib
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from pqrep.plots.style import (MANY, METRIC_LABELS, METRIC_TITLES, METRIC_WORDS, PAPER_STYLE, REGIME_TITLES,
                               RULE_STYLE, from_zero, learner_colour, learner_label, legend_below, log2_episodes, log_x,
                               parameter_label, scale_of, span_episodes, subplots)

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

CURVE_KEYS = ["variant", "regime", "algo", "metric"]


def _rows_of(frame, variants, regimes):
    return frame[frame.variant.isin(list(variants)) & frame.regime.isin(list(regimes))]


def by_curve(frame: pd.DataFrame, variants: Iterable[str], regimes: Iterable[str]) -> dict[tuple, pd.DataFrame]:
    """The rows of each curve of these variants and regimes (a table of
    seeds' values: the faint per-seed lines), found once."""
    return {key: r for key, r in _rows_of(frame, variants, regimes).groupby(CURVE_KEYS, sort=False)}


SUMMARY_ARRAYS = ("episode", "mean", "ci_low", "ci_high", "few_learned")
FEW_LEARNED = "hollow grey: too few states learned to count (read by no rule)"


def summary_curves(frame: pd.DataFrame, variants: Iterable[str], regimes: Iterable[str]) -> dict[tuple, dict[str, np.ndarray]]:
    """Each curve of these variants and regimes in the summary table, as arrays
    in the order of its (distinct) episodes: one sort of the rows a figure
    draws, then slices.  A figure of a sweep draws hundreds of curves;
    filtering the table for each, or grouping it into frames, cost seconds."""
    rows = _rows_of(frame, variants, regimes).sort_values(CURVE_KEYS + ["episode"], kind="mergesort")
    keys = list(zip(*(rows[c].tolist() for c in CURVE_KEYS)))
    flags = rows["few_learned"].astype(str).eq("True") if "few_learned" in rows else np.zeros(len(rows), bool)
    columns = {c: rows[c].to_numpy() for c in SUMMARY_ARRAYS if c != "few_learned"}
    columns["few_learned"] = np.asarray(flags, dtype=bool)
    starts = [i for i in range(len(keys)) if i == 0 or keys[i] != keys[i - 1]]
    return {keys[a]: {c: v[a:b] for c, v in columns.items()} for a, b in zip(starts, starts[1:] + [len(keys)])}


def summary_of(summary: dict[tuple, dict[str, np.ndarray]], variant: str, regime: str, algo: str, metric: str) -> dict[str, np.ndarray]:
    """One curve of summary_curves, or a one-line error naming it."""
    key = (variant, regime, algo, metric)
    if key not in summary:
        raise ValueError(f"summary has no rows for {variant}/{regime}/{algo}/{metric}")
    return summary[key]


def curve(ax: Axes, summary: dict[tuple, dict[str, np.ndarray]], long: dict[tuple, pd.DataFrame], variant: str, regime: str, algo: str,
          metric: str, label: str, color: str, linestyle: str = "-") -> bool:
    """Mean over seeds, its confidence band, and each seed faintly; `summary`
    as summary_curves gives it, `long` as by_curve.  A checkpoint where the
    learner has learned too few states for the metric to count (few_learned)
    is drawn hollow and grey; True if there is one."""
    s = summary_of(summary, variant, regime, algo, metric)
    k = scale_of(metric)
    runs = long.get((variant, regime, algo, metric))
    for _, r in runs.groupby("seed") if runs is not None else ():
        r = r.sort_values("episode")
        ax.plot(r.episode, k * r.value, color=color, linestyle=linestyle, alpha=0.2, lw=0.7)
    ax.fill_between(s["episode"], k * s["ci_low"], k * s["ci_high"], color=color, alpha=0.2, lw=0)
    ax.plot(s["episode"], k * s["mean"], color=color, linestyle=linestyle, marker="o", ms=3, lw=1.5,
            label=label)
    few = s["few_learned"]
    if few.any():
        ax.plot(s["episode"][few], k * s["mean"][few], ls="none", marker="o", ms=6, mfc="white", mec="0.55",
                mew=1.2, zorder=6)
    span_episodes(ax, s["episode"])
    return bool(few.any())


def many_curves(ax: Axes, lines: list[tuple], lw: float = 1.0) -> None:
    """More than MANY curves in a panel: the lines alone (no markers, bands or
    seeds), as one LineCollection rather than a Line2D each: a sweep's family
    figure drew 6,322 lines, most of its time.  `lines`: (x, y, color,
    linestyle, label) each; like a Line2D, a curve breaks where x or y is NaN."""
    segments, colors, styles = [], [], []
    for x, y, color, style, _ in lines:
        finite = np.isfinite(x) & np.isfinite(y)
        breaks = np.flatnonzero(finite[1:] != finite[:-1]) + 1
        for run in np.split(np.arange(len(x)), breaks):
            if len(run) > 1 and finite[run[0]]:
                segments.append(np.column_stack([x[run], y[run]]))
                colors.append(color)
                styles.append(style)
    ax.add_collection(LineCollection(segments, colors=colors, linestyles=styles, linewidths=lw))


def line_handles(lines: list[tuple], lw: float = 1.0) -> list[Line2D]:
    """The legend's handle of each of many_curves' `lines` (one panel's: every
    panel draws the same curves)."""
    return [Line2D([], [], color=color, linestyle=style, lw=lw, label=label) for _, _, color, style, label in lines]


def curves_figure(summary: pd.DataFrame, long: pd.DataFrame, variant: str, regime: str, metrics: list[str],
                  algos: list[str], title: str, n_seeds: int, marks: list[dict] | None = None) -> Figure:
    """One axes: a curve per (algo, metric); several metrics get line styles;
    the episode axis ticked at the checkpoints; `marks`: the paper's numbers
    and this replication's rules on these curves (judge.targets.marks)."""
    fig, ax = subplots(figsize=(7.2, 3.8))
    summary, long = summary_curves(summary, [variant], [regime]), by_curve(long, [variant], [regime])
    styles = ["-", "--", ":", "-."]
    few = False
    for m, metric in enumerate(metrics):
        for algo in algos:
            label = learner_label(algo)
            if len(metrics) > 1:
                label += ", " + METRIC_WORDS.get(metric, metric)
            few |= curve(ax, summary, long, variant, regime, algo, metric, label,
                         learner_colour(algo), styles[m % len(styles)])
    log2_episodes(ax, ticks=checkpoints(summary))
    ax.set_ylabel(METRIC_LABELS.get(metrics[0], metrics[0]))
    curves = ax.get_legend_handles_labels()
    if few:
        curves[0].append(Line2D([], [], ls="none", marker="o", ms=6, mfc="white", mec="0.55", mew=1.2))
        curves[1].append(FEW_LEARNED)
    marks = paper_marks(ax, marks or [])
    from_zero(ax, metrics[0])
    ax.set_title(title, fontsize=10)
    # beside the axes, never over a curve; the marks' names below it
    ax.legend(*curves, loc="upper left", bbox_to_anchor=(1.02, 1), fontsize=8, frameon=False,
              title=f"mean of {n_seeds} seeds, 95% CI", title_fontsize=7, alignment="left")
    if marks:
        fig.legend(marks, [h.get_label() for h in marks], loc="lower left", fontsize=7, frameon=False,
                   ncol=1, bbox_to_anchor=(0.01, 0.0))
    fig.tight_layout(rect=(0, (0.08 + 0.16 * len(marks)) / fig.get_figheight(), 1, 1))
    return fig


RULE_WIDTH = 2 ** 0.3  # a rule's box spans its checkpoint / RULE_WIDTH to * RULE_WIDTH on the log axis


def paper_marks(ax: Axes, marks: list[dict]) -> list:
    """Draw judge.targets.marks: the paper's numbers at the episode its words
    name, a bar for a band and a diamond for a value, and this replication's
    rules as a dotted box, in the learner's colour, over the band in which
    they hold at the checkpoint they read.  Returns their handles, each
    labelled; widens the axes to hold them."""
    handles, tops = [], []
    for m in marks:
        (low, high), k, episode = m["band"], scale_of(m["metric"]), m["episode"]
        if m["kind"] == "paper" and low == high:
            (h,) = ax.plot([episode], [k * low], marker="D", ms=6, mfc="white", mew=1.5, label=m["label"],
                           **PAPER_STYLE)
        elif m["kind"] == "paper":
            (h,) = ax.plot([episode] * 2, [k * low, k * high], marker="_", ms=9, label=m["label"], **PAPER_STYLE)
        else:
            h = ax.add_patch(Rectangle((episode / RULE_WIDTH, k * low), episode * (RULE_WIDTH - 1 / RULE_WIDTH),
                                       k * (high - low), label=m["label"],
                                       edgecolor=learner_colour(m["learner"], "0.3"), **RULE_STYLE))
            left, right = ax.get_xlim()
            ax.set_xlim(min(left, episode / RULE_WIDTH ** 1.5), max(right, episode * RULE_WIDTH ** 1.5))  # in view
        handles.append(h)
        tops.append(k * high)
    if tops:
        ax.set_ylim(top=max(ax.get_ylim()[1], 1.02 * max(tops)))  # a cap at 100% in view
    return handles


def checkpoints(summary: dict[tuple, dict[str, np.ndarray]]) -> list[int]:
    """The episodes the curves of summary_curves are measured at."""
    return sorted({int(e) for s in summary.values() for e in s["episode"]})


def ablation_figure(summary: pd.DataFrame, long: pd.DataFrame, curves: list[tuple[str, str]], regimes: list[str],
                    metrics: list[str], title: str) -> Figure:
    """A family of variants side by side: rows metrics, columns regimes; one
    curve per (variant, algo) of `curves`, colour by variant, style by algo
    (a family of one variant beside the paper's: colour by algo, style by variant)."""
    fig, axes = subplots(len(metrics), len(regimes), figsize=(5 * len(regimes), 3.3 * len(metrics)),
                         squeeze=False)
    variants = list(dict.fromkeys(v for v, _ in curves))
    algos = list(dict.fromkeys(a for _, a in curves))
    detail = len(curves) <= MANY  # each seed drawn, or the means alone
    summary = summary_curves(summary, variants, regimes)
    long = by_curve(long, variants, regimes) if detail else {}
    cmap = matplotlib.colormaps["viridis"]
    styles = ["-", "--", ":", "-."]
    handles = None
    for c, regime in enumerate(regimes):
        for r, metric in enumerate(metrics):
            ax = axes[r, c]
            lines = []
            for variant, algo in curves:
                v = variants.index(variant)
                if len(variants) <= 2:
                    color, style = learner_colour(algo), styles[v % len(styles)]
                else:
                    color = cmap(0.9 * v / max(1, len(variants) - 1))
                    style = styles[algos.index(algo) % len(styles)]
                label = f"{learner_label(algo)}, {variant}"
                if detail:
                    curve(ax, summary, long, variant, regime, algo, metric, label, color, style)
                else:
                    s = summary_of(summary, variant, regime, algo, metric)
                    lines.append((s["episode"], scale_of(metric) * s["mean"], color, style, label))
                    span_episodes(ax, s["episode"])
            if lines:
                many_curves(ax, lines)
                handles = handles or line_handles(lines)
            log2_episodes(ax, ticks=checkpoints(summary))
            ax.set_ylabel(METRIC_LABELS.get(metric, metric))
            from_zero(ax, metric)
            ax.set_title(f"{REGIME_TITLES.get(regime, regime)}: {METRIC_TITLES.get(metric, metric)}", fontsize=9)
    legend_below(fig, axes, title, handles)
    return fig


def sweep_figure(summary: pd.DataFrame, points: list[tuple], regimes: list[str], metrics: list[str],
                 parameter: str, title: str) -> Figure:
    """Final-checkpoint metrics (rows) against a swept parameter, one line per
    learner, one column per regime.  `points`: (value, variant, algo)."""
    fig, axes = subplots(len(metrics), len(regimes), figsize=(4.5 * len(regimes), 3 * len(metrics)),
                         squeeze=False)
    # the last checkpoint of the swept runs (another variant's, a longer run's, is not theirs)
    swept = {(v, a) for _, v, a in points}
    mine = summary[[pair in swept for pair in zip(summary.variant, summary.algo)]]
    episode = mine.episode.max()
    last = mine[mine.episode == episode]
    # (variant, regime, algo, metric) -> (mean, ci_low, ci_high) at the last checkpoint
    final = dict(zip(zip(last.variant, last.regime, last.algo, last.metric),
                     zip(last["mean"], last.ci_low, last.ci_high)))
    algos = list(dict.fromkeys(a for _, _, a in points))
    for c, regime in enumerate(regimes):
        for r, metric in enumerate(metrics):
            ax = axes[r, c]
            k = scale_of(metric)
            for algo in algos:
                xs, ys, lo, hi = [], [], [], []
                for x, variant, _ in sorted(p for p in points if p[2] == algo):
                    if (variant, regime, algo, metric) in final:
                        mean, ci_low, ci_high = final[(variant, regime, algo, metric)]
                        xs.append(x), ys.append(k * mean), lo.append(k * ci_low), hi.append(k * ci_high)
                ax.fill_between(xs, lo, hi, color=learner_colour(algo), alpha=0.15, lw=0)
                ax.plot(xs, ys, marker="o", ms=4, color=learner_colour(algo), label=learner_label(algo))
            ax.set_xlabel(parameter_label(parameter))
            ax.set_ylabel(METRIC_LABELS.get(metric, metric))
            from_zero(ax, metric)
            ax.set_title(f"{REGIME_TITLES.get(regime, regime)}: {METRIC_TITLES.get(metric, metric)}, "
                         f"episode {int(episode):,}", fontsize=9)
            ax.grid(True, alpha=0.3)
    legend_below(fig, axes, title)
    return fig


COMPUTE = {"episode": "learning episodes", "steps": "environment steps",
           "backups": "backups (writes of a Q value)", "cpu_seconds": "CPU seconds"}


def compute_figure(summary: pd.DataFrame, curves: list[tuple[str, str]], regimes: list[str], metric: str,
                   title: str) -> Figure:
    """The metric against episodes, steps, backups and CPU seconds (rows),
    one column per regime: is a learner better per unit of compute?"""
    fig, axes = subplots(len(COMPUTE), len(regimes), figsize=(5 * len(regimes), 3.1 * len(COMPUTE)),
                         squeeze=False)
    k = scale_of(metric)
    summary = summary_curves(summary, [v for v, _ in curves], regimes)
    detail = len(curves) <= MANY
    handles = None
    for c, regime in enumerate(regimes):
        for r, (x, xlabel) in enumerate(COMPUTE.items()):
            ax = axes[r, c]
            lines = []
            for i, (variant, algo) in enumerate(curves):
                y = summary_of(summary, variant, regime, algo, metric)
                xs = y["episode"] if x == "episode" else summary_of(summary, variant, regime, algo, x)["mean"]
                color = learner_colour(algo, matplotlib.colormaps["tab10"](i % 10))
                label = f"{learner_label(algo)}, {variant}"
                if detail:
                    ax.fill_between(xs, k * y["ci_low"], k * y["ci_high"], color=color, alpha=0.15, lw=0)
                    ax.plot(xs, k * y["mean"], color=color, marker="o", ms=3, lw=1.3, label=label)
                else:
                    lines.append((xs, k * y["mean"], color, "-", label))
            if lines:
                many_curves(ax, lines, lw=0.8)
                handles = handles or line_handles(lines, lw=0.8)
            if x == "episode":
                log2_episodes(ax, xlabel, ticks=checkpoints(summary))
            else:
                log_x(ax, 10)
                ax.set_xlabel(xlabel)
            ax.set_ylabel(METRIC_LABELS.get(metric, metric))
            from_zero(ax, metric)
            ax.grid(True, alpha=0.3)
            ax.set_title(f"{REGIME_TITLES.get(regime, regime)}: {METRIC_TITLES.get(metric, metric)} "
                         f"against {xlabel}", fontsize=9)
    legend_below(fig, axes, title, handles)
    return fig

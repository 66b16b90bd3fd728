"""The standard tasks: the greedy return's gap against episodes, and PQ
against the best baseline in episodes and backups."""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from matplotlib import ticker

from pqrep.plots.curves import summary_curves
from pqrep.plots.style import (REGIME_TITLES, learner_colour, learner_label, log2_episodes, log_x, scale_of,
                               span_episodes, subplots)

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure


def tasks_figure(summary: pd.DataFrame, frame: pd.DataFrame) -> Figure:
    """The greedy policy's return gap against episodes, one column per task,
    one row per regime, a curve per learner with its 95% interval over
    seeds, PQ drawn on top; this replication's threshold (judge.tasks.WITHIN) dashed.  The gap is never negative:
    the axis starts at 0 (a gap of -1e-16 from rounding is drawn as 0)."""
    from pqrep.judge.tasks import WITHIN
    tasks = list(dict.fromkeys(zip(frame.task, frame.variant)))
    regimes = list(dict.fromkeys(frame.regime))
    fig, axes = subplots(len(regimes), len(tasks), figsize=(2.6 * len(tasks), 2.4 * len(regimes) + 1),
                         squeeze=False)
    rows = summary_curves(summary, [v for _, v in tasks], regimes)
    algos = list(dict.fromkeys(frame.algo))
    for c, (label, variant) in enumerate(tasks):
        for r, regime in enumerate(regimes):
            ax = axes[r, c]
            for algo in algos:
                if (variant, regime, algo, "return_gap") in rows:
                    s = rows[(variant, regime, algo, "return_gap")]
                    k, z = scale_of("return_gap"), 4 if algo == "pq" else 2
                    ax.fill_between(s["episode"], np.clip(k * s["ci_low"], 0, None), np.clip(k * s["ci_high"], 0, None),
                                    color=learner_colour(algo), alpha=0.15, lw=0, zorder=z - 1)
                    ax.plot(s["episode"], np.clip(k * s["mean"], 0, None), color=learner_colour(algo),
                            lw=1.6 if algo == "pq" else 1.0, label=learner_label(algo), zorder=z)
                    span_episodes(ax, s["episode"])
            ax.axhline(100 * WITHIN, color="k", ls="--", lw=0.8, zorder=5)
            ax.set_yscale("symlog", linthresh=1)
            ax.set_ylim(bottom=0)
            log2_episodes(ax, "episodes" if r == len(regimes) - 1 else "")
            ax.set_title(f"{label}, {REGIME_TITLES.get(regime, regime)}", fontsize=8)
            if c == 0:
                ax.set_ylabel("return gap (%)", fontsize=8)
    handles = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=len(handles),
               fontsize=7, frameon=False)
    fig.suptitle("Greedy return below the optimum on each task (mean of seeds, 95% interval); "
                 f"dashed: this replication's threshold, {100 * WITHIN:g}%", fontsize=10)
    fig.tight_layout(rect=(0, 0.6 / fig.get_figheight(), 1, 1))
    return fig


def tasks_why_figure(frame: pd.DataFrame, verdicts: pd.DataFrame) -> Figure:
    """Episodes (left) and backups (right) until the greedy return is within
    5% of the optimum, PQ against the best baseline, per task and regime; a
    learner that never got there has no bar but the word "never" with the
    episodes it ran (a bar at the budget would rank it beside the fastest on
    the log axis), and what stands against PQ is written under its task."""
    from pqrep.judge.tasks import WITHIN
    fig, axes = subplots(1, 2, figsize=(11, 1.0 + 0.55 * len(verdicts) + 1.2))
    labels = [f"{r.task}, {r.regime}" for r in verdicts.itertuples()]
    y = np.arange(len(verdicts))
    for ax, (kind, pq_col, best_col, best_algo) in zip(axes, (
            ("episodes", "pq_episode", "best_episode", "best_by_episode"),
            ("backups", "pq_backups", "best_backups", "best_by_backups"))):
        for k, r in enumerate(verdicts.itertuples()):
            budget = int(frame[(frame.task == r.task) & (frame.regime == r.regime)].episodes_budget.max())
            for dy, value, colour, name in ((-0.2, getattr(r, pq_col), learner_colour("pq"), learner_label("pq")),
                                            (0.2, getattr(r, best_col), "tab:gray",
                                             learner_label(getattr(r, best_algo)))):
                if np.isfinite(value):
                    ax.barh(k + dy, value, height=0.38, color=colour, alpha=0.9)
                    ax.text(value, k + dy, f" {name}", va="center", fontsize=6)
                else:
                    ax.text(0.01, k + dy, f"{name}: never, in {budget:,} episodes", va="center", fontsize=6,
                            color=colour, fontweight="bold", transform=ax.get_yaxis_transform())
        log_x(ax, 10)
        low, high = ax.get_xlim()
        # 1, 2 and 5 in each decade where they fit; the decades alone over more than two
        ax.xaxis.set_major_locator(ticker.LogLocator(10, subs=(1, 2, 5) if high < 1000 * low else (1,)))
        ax.set_yticks(y, labels if kind == "episodes" else [""] * len(y), fontsize=7)
        ax.set_ylim(len(y) - 0.5, -0.5)  # the first task on top
        ax.set_xlabel(f"{kind} until the greedy return is within {100 * WITHIN:g}% of the optimum")
        ax.grid(True, axis="x", alpha=0.3)
    reasons = [f"{r.task}: {r.why}" for r in verdicts.drop_duplicates("task").itertuples()
               if isinstance(r.why, str) and r.why]  # an empty cell reads back as NaN
    fig.suptitle("PQ against the best baseline on each task", fontsize=10)
    fig.text(0.01, 0.01, "\n".join(reasons) or "nothing in the tasks stands against PQ", fontsize=7,
             va="bottom")
    fig.tight_layout(rect=(0, (0.25 + 0.14 * len(reasons)) / fig.get_figheight(), 1, 1))
    return fig

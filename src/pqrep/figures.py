"""The paper's figures, drawn from the tables and snapshots only (never from
learning).  Curves: the mean over seeds with its confidence band and faint
per-seed lines, episodes on a log2 axis.  Maps: figure 6's gray-level grid."""
import io
import threading

import matplotlib
import numpy as np
from matplotlib import ticker
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from pqrep.io import save_bytes
from pqrep.task import ACTIONS

# Figures are built without pyplot (no global figure registry) and the
# workflow's figure jobs share one process, so one job draws at a time:
# `with DRAWING:` around building and saving a figure.
DRAWING = threading.Lock()

LABELS = {"pq": "PQ", "qlambda": "Q(λ)", "pq_sp": "PQ, spatial only", "pq_tp": "PQ, temporal only",
          "q": "Q", "dyna_q": "Dyna-Q", "psweep": "prioritized sweeping"}
COLORS = {"pq": "tab:red", "qlambda": "tab:blue", "pq_sp": "tab:orange", "pq_tp": "tab:purple",
          "q": "tab:gray", "dyna_q": "tab:green", "psweep": "tab:brown"}
METRIC_LABELS = {
    "pct_learned": "states learned (%)",
    "value_error": "averaged value error (%)",
    "value_error_all": "averaged value error, all states (%)",
    "acc_optimal": "prediction accuracy (%)",
    "acc_semi": "prediction accuracy (%)",
    "return_gap": "greedy return below the optimum (%)",
}
PERCENT = {"pct_learned", "value_error", "value_error_all", "acc_optimal", "acc_semi", "return_gap"}
ACTION_TITLES = {"fwd30": "forward 30 cm", "fwd60": "forward 60 cm", "left": "turn left",
                 "right": "turn right"}


def subplots(nrows=1, ncols=1, figsize=None, **kwargs):
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(nrows, ncols, **kwargs)


MANY = 12  # curves in a panel beyond which seeds are not drawn and the legend is thinned


def legend_below(fig, axes, title, handles=None):
    """One legend for all panels, below them, out of the data (every panel of
    these figures draws the same curves: the first panel's, or `handles`),
    then the layout around it.  Of many curves (a sweep's family), every k-th
    is named, MANY at most."""
    if handles is None:
        handles, labels = axes.flat[0].get_legend_handles_labels()
    else:
        labels = [h.get_label() for h in handles]
    if len(labels) > MANY:
        k = -(-len(labels) // MANY)
        title = f"{title} ({len(labels)} curves, every {k}th named)"
        handles, labels = handles[::k], labels[::k]
    ncol = min(len(labels), 3)
    rows = -(-len(labels) // ncol)
    bottom = (0.2 * rows + 0.15) / fig.get_figheight()
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=7, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, bottom, 1, 1))


def _scale(metric):
    return 100.0 if metric in PERCENT else 1.0


CURVE_KEYS = ["variant", "regime", "algo", "metric"]


def _rows_of(frame, variants, regimes):
    return frame[frame.variant.isin(list(variants)) & frame.regime.isin(list(regimes))]


def by_curve(frame, variants, regimes):
    """The rows of each curve of these variants and regimes (a table of
    seeds' values: the faint per-seed lines), found once."""
    return {key: r for key, r in _rows_of(frame, variants, regimes).groupby(CURVE_KEYS, sort=False)}


SUMMARY_ARRAYS = ("episode", "mean", "ci_low", "ci_high")


def summary_curves(frame, variants, regimes):
    """Each curve of these variants and regimes in the summary table, as arrays
    in the order of its (distinct) episodes: one sort of the rows a figure
    draws, then slices.  A figure of a sweep draws hundreds of curves;
    filtering the table for each, or grouping it into frames, cost seconds."""
    rows = _rows_of(frame, variants, regimes).sort_values(CURVE_KEYS + ["episode"], kind="mergesort")
    keys = list(zip(*(rows[c].tolist() for c in CURVE_KEYS)))
    columns = {c: rows[c].to_numpy() for c in SUMMARY_ARRAYS}
    starts = [i for i in range(len(keys)) if i == 0 or keys[i] != keys[i - 1]]
    return {keys[a]: {c: v[a:b] for c, v in columns.items()} for a, b in zip(starts, starts[1:] + [len(keys)])}


def summary_of(summary, variant, regime, algo, metric):
    """One curve of summary_curves, or a one-line error naming it."""
    key = (variant, regime, algo, metric)
    if key not in summary:
        raise ValueError(f"summary has no rows for {variant}/{regime}/{algo}/{metric}")
    return summary[key]


def span_episodes(ax, episodes):
    """The episodes span the x axis even where nothing was measured (all NaN):
    a log axis without data cannot place its ticks."""
    ax.update_datalim(np.column_stack([episodes, np.zeros(len(episodes))]), updatey=False)


def curve(ax, summary, long, variant, regime, algo, metric, label, color, linestyle="-"):
    """Mean over seeds, its confidence band, and each seed faintly; `summary`
    as summary_curves gives it, `long` as by_curve."""
    s = summary_of(summary, variant, regime, algo, metric)
    k = _scale(metric)
    runs = long.get((variant, regime, algo, metric))
    for _, r in runs.groupby("seed") if runs is not None else ():
        r = r.sort_values("episode")
        ax.plot(r.episode, k * r.value, color=color, linestyle=linestyle, alpha=0.2, lw=0.7)
    ax.fill_between(s["episode"], k * s["ci_low"], k * s["ci_high"], color=color, alpha=0.2, lw=0)
    ax.plot(s["episode"], k * s["mean"], color=color, linestyle=linestyle, marker="o", ms=3, lw=1.5,
            label=label)
    span_episodes(ax, s["episode"])


def many_curves(ax, lines, lw=1.0):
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


def line_handles(lines, lw=1.0):
    """The legend's handle of each of many_curves' `lines` (one panel's: every
    panel draws the same curves)."""
    return [Line2D([], [], color=color, linestyle=style, lw=lw, label=label) for _, _, color, style, label in lines]


def log_x(ax, base):
    """A log x axis labelled with plain numbers: matplotlib's default labels
    are mathtext, which costs most of a figure's drawing time."""
    ax.set_xscale("log", base=base)
    ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda x, _: f"{x:g}"))
    ax.xaxis.set_minor_locator(ticker.NullLocator())  # unlabelled minor ticks: drawing time


def log2_episodes(ax, xlabel="learning episodes"):
    log_x(ax, 2)
    ax.set_xlabel(xlabel)
    ax.grid(True, which="major", alpha=0.3)


def curves_figure(summary, long, variant, regime, metrics, algos, title, n_seeds):
    """One axes: a curve per (algo, metric); several metrics get line styles."""
    fig, ax = subplots(figsize=(7.2, 3.8))
    summary, long = summary_curves(summary, [variant], [regime]), by_curve(long, [variant], [regime])
    styles = ["-", "--", ":", "-."]
    for m, metric in enumerate(metrics):
        for algo in algos:
            label = LABELS.get(algo, algo)
            if len(metrics) > 1:
                label += ", " + ("optimal" if metric == "acc_optimal" else
                                 "semi-optimal" if metric == "acc_semi" else metric)
            curve(ax, summary, long, variant, regime, algo, metric, label,
                  COLORS.get(algo), styles[m % len(styles)])
    log2_episodes(ax)
    ax.set_ylabel(METRIC_LABELS.get(metrics[0], metrics[0]))
    ax.set_title(title, fontsize=10)
    # beside the axes, never over a curve
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1), fontsize=8, frameon=False,
              title=f"mean of {n_seeds} seeds, 95% CI", title_fontsize=7, alignment="left")
    fig.tight_layout()
    return fig


def maps_figure(rows, n_d, n_theta, title):
    """Figure 6: rows (label, Q table), columns the four actions; x the head
    angle -50..50 left to right, y the distance 0..500 top to bottom; values
    linearly scaled to gray 0..255 on one shared scale, negative values black."""
    vmax = max(float(np.max(Q)) for _, Q in rows)
    vmax = vmax if vmax > 0 else 1.0
    fig, axes = subplots(len(rows), len(ACTIONS), figsize=(2.2 * len(ACTIONS), 2.3 * len(rows)),
                         squeeze=False)
    for r, (label, Q) in enumerate(rows):
        for a, action in enumerate(ACTIONS):
            gray = np.round(255 * np.clip(Q[:, a], 0, None) / vmax).reshape(n_d, n_theta)
            ax = axes[r, a]
            ax.imshow(gray, cmap="gray", vmin=0, vmax=255, extent=(-50, 50, 500, 0),
                      aspect="auto", interpolation="nearest")
            if r == 0:
                ax.set_title(ACTION_TITLES[action], fontsize=9)
            if a == 0:
                ax.set_ylabel(f"{label}\ndistance (cm)", fontsize=8)
            else:
                ax.set_yticklabels([])
            if r == len(rows) - 1:
                ax.set_xlabel("head angle (deg)", fontsize=8)
            else:
                ax.set_xticklabels([])
            ax.tick_params(labelsize=7)
    fig.suptitle(f"{title} (gray 0..255 = value 0..{vmax:.0f})", fontsize=10)
    fig.tight_layout()
    return fig


def ablation_figure(summary, long, curves, regimes, metrics, title):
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
                    color, style = COLORS.get(algo), styles[v % len(styles)]
                else:
                    color = cmap(0.9 * v / max(1, len(variants) - 1))
                    style = styles[algos.index(algo) % len(styles)]
                label = f"{variant} {LABELS.get(algo, algo)}"
                if detail:
                    curve(ax, summary, long, variant, regime, algo, metric, label, color, style)
                else:
                    s = summary_of(summary, variant, regime, algo, metric)
                    lines.append((s["episode"], _scale(metric) * s["mean"], color, style, label))
                    span_episodes(ax, s["episode"])
            if lines:
                many_curves(ax, lines)
                handles = handles or line_handles(lines)
            log2_episodes(ax)
            ax.set_ylabel(METRIC_LABELS.get(metric, metric))
            ax.set_title(f"{regime}: {metric}", fontsize=9)
    legend_below(fig, axes, title, handles)
    return fig


def sweep_figure(summary, points, regimes, metrics, parameter, title):
    """Final-checkpoint metrics (rows) against a swept parameter, one line per
    learner, one column per regime.  `points`: (value, variant, algo)."""
    fig, axes = subplots(len(metrics), len(regimes), figsize=(4.5 * len(regimes), 3 * len(metrics)),
                         squeeze=False)
    episode = summary.episode.max()
    last = summary[summary.episode == episode]
    # (variant, regime, algo, metric) -> (mean, ci_low, ci_high) at the last checkpoint
    final = dict(zip(zip(last.variant, last.regime, last.algo, last.metric),
                     zip(last["mean"], last.ci_low, last.ci_high)))
    algos = list(dict.fromkeys(a for _, _, a in points))
    for c, regime in enumerate(regimes):
        for r, metric in enumerate(metrics):
            ax = axes[r, c]
            k = _scale(metric)
            for algo in algos:
                xs, ys, lo, hi = [], [], [], []
                for x, variant, _ in sorted(p for p in points if p[2] == algo):
                    if (variant, regime, algo, metric) in final:
                        mean, ci_low, ci_high = final[(variant, regime, algo, metric)]
                        xs.append(x), ys.append(k * mean), lo.append(k * ci_low), hi.append(k * ci_high)
                ax.fill_between(xs, lo, hi, color=COLORS.get(algo), alpha=0.15, lw=0)
                ax.plot(xs, ys, marker="o", ms=4, color=COLORS.get(algo), label=LABELS.get(algo, algo))
            ax.set_xlabel(parameter)
            ax.set_ylabel(METRIC_LABELS.get(metric, metric))
            ax.set_title(f"{regime}, episode {int(episode)}", fontsize=9)
            ax.grid(True, alpha=0.3)
    legend_below(fig, axes, title)
    return fig


COMPUTE = {"episode": "learning episodes", "steps": "environment steps",
           "backups": "backups (writes of a Q value)", "cpu_seconds": "CPU seconds"}


def compute_figure(summary, curves, regimes, metric, title):
    """The metric against episodes, steps, backups and CPU seconds (rows),
    one column per regime: is a learner better per unit of compute?"""
    fig, axes = subplots(len(COMPUTE), len(regimes), figsize=(5 * len(regimes), 3.1 * len(COMPUTE)),
                         squeeze=False)
    k = _scale(metric)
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
                color = COLORS.get(algo, matplotlib.colormaps["tab10"](i % 10))
                label = f"{LABELS.get(algo, algo)} ({variant})"
                if detail:
                    ax.fill_between(xs, k * y["ci_low"], k * y["ci_high"], color=color, alpha=0.15, lw=0)
                    ax.plot(xs, k * y["mean"], color=color, marker="o", ms=3, lw=1.3, label=label)
                else:
                    lines.append((xs, k * y["mean"], color, "-", label))
            if lines:
                many_curves(ax, lines, lw=0.8)
                handles = handles or line_handles(lines, lw=0.8)
            log_x(ax, 2 if x == "episode" else 10)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(METRIC_LABELS.get(metric, metric))
            ax.grid(True, alpha=0.3)
            ax.set_title(regime, fontsize=9)
    legend_below(fig, axes, title, handles)
    return fig


SCALE = {"cpu_seconds": "CPU seconds per run", "memory_mb": "memory in use (MB)",
         "episodes_to_90": "episodes to 90% learned states"}


def scale_figure(table, title):
    """Issue 7, scale: CPU seconds, memory and episodes to 90% learned states
    (columns) against the number of states, one row per regime, log-log; the
    legend gives each learner's fitted exponents (see pqrep.scale)."""
    regimes = list(dict.fromkeys(table.regime))
    fig, axes = subplots(len(regimes), len(SCALE), figsize=(4.6 * len(SCALE), 3.4 * len(regimes)),
                         squeeze=False)
    for r, regime in enumerate(regimes):
        rows = table[table.regime == regime]
        for c, (column, label) in enumerate(SCALE.items()):
            ax = axes[r, c]
            for i, (algo, t) in enumerate(rows.groupby("algo", sort=False)):
                color = COLORS.get(algo, matplotlib.colormaps["tab10"](i % 10))
                name = LABELS.get(algo, algo)
                if column == "cpu_seconds":
                    ax.fill_between(t.states, t.cpu_low, t.cpu_high, color=color, alpha=0.15, lw=0)
                    name += f" (k = {t.cpu_exponent.iloc[0]:.2f})"
                elif column == "memory_mb":
                    name += f" (k = {t.memory_exponent.iloc[0]:.2f})"
                elif t[column].isna().all():
                    name += " (never within the episodes run)"
                ax.plot(t.states, t[column], color=color, marker="o", ms=4, lw=1.3, label=name)
            log_x(ax, 10)
            ax.set_yscale("log", base=2 if column == "episodes_to_90" else 10)
            ax.yaxis.set_major_formatter(ticker.FuncFormatter(lambda y, _: f"{y:g}"))
            ax.yaxis.set_minor_locator(ticker.NullLocator())
            ax.set_xlabel("states")
            ax.set_ylabel(label)
            ax.set_title(f"{regime}", fontsize=9)
            ax.grid(True, which="major", alpha=0.3)
            ax.legend(loc="upper left", fontsize=6)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def save(fig, png, pdf=None):
    """PNG and PDF, byte-stable (no dates in the metadata), written atomically."""
    # tight_layout() leaves a placeholder layout engine behind, which makes each
    # savefig draw the whole figure once more; the layout is already done
    fig.set_layout_engine(None)
    for path, fmt, meta in ((png, "png", {"Software": None}),
                            (pdf, "pdf", {"CreationDate": None, "Producer": None, "Creator": None})):
        if path is None:
            continue
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, dpi=150, metadata=meta)
        save_bytes(path, buf.getvalue())


VERDICT_COLORS = {"holds": "tab:green", "partly": "tab:orange", "does not hold": "tab:red",
                  "not measured": "tab:gray"}


def specification_figure(table, decisions, thresholds, titles, per_row=3):
    """SPEC 8's specification curves, one pair of panels per claim: above, the
    readings ranked by the statistic the verdict turns on, with their 95%
    intervals, coloured by verdict, and the paper's threshold (dashed); below,
    the options each reading takes (one row per option, grouped by
    decision), in the same order."""
    import textwrap
    claims = sorted(table.claim.unique())
    option_rows = [(d, o) for d in decisions for o in dict.fromkeys(table[d])]
    n_rows = -(-len(claims) // per_row)
    matrix_height = 0.5 + 0.16 * len(option_rows)
    fig = Figure(figsize=(4.6 * per_row, n_rows * (2.4 + matrix_height) + 0.6))
    axes = fig.subplots(2 * n_rows, per_row, squeeze=False,
                        gridspec_kw={"height_ratios": [2.0, matrix_height] * n_rows})
    for c, cid in enumerate(claims):
        top, bottom = axes[2 * (c // per_row), c % per_row], axes[2 * (c // per_row) + 1, c % per_row]
        t = table[table.claim == cid].sort_values("statistic", kind="stable", na_position="last")
        x = np.arange(len(t))
        for verdict, color in VERDICT_COLORS.items():
            m = (t.verdict == verdict).to_numpy()
            if m.any():
                top.vlines(x[m], t.low.to_numpy()[m], t.high.to_numpy()[m], color=color, alpha=0.3, lw=0.6)
                top.plot(x[m], t.statistic.to_numpy()[m], "o", ms=2, color=color, label=verdict)
        for y in thresholds.get(cid, []):
            top.axhline(y, color="black", lw=0.8, ls="--")
        top.set_xlim(-0.5, len(t) - 0.5)
        top.set_title("\n".join(textwrap.wrap(titles[cid], 60)), fontsize=7)
        top.grid(True, alpha=0.3)
        top.tick_params(labelsize=6, labelbottom=False)
        matrix = np.array([(t[d] == o).to_numpy() for d, o in option_rows], dtype=float)
        bottom.imshow(matrix, aspect="auto", cmap="Greys", interpolation="nearest",
                      extent=(-0.5, len(t) - 0.5, len(option_rows) - 0.5, -0.5), vmin=0, vmax=1)
        bottom.set_yticks(range(len(option_rows)))
        bottom.set_yticklabels([f"{d}: {o}" for d, o in option_rows], fontsize=5)
        bottom.set_xlabel("readings, ranked by the statistic", fontsize=6)
        bottom.tick_params(labelsize=5)
    for k in range(len(claims), n_rows * per_row):  # unused panels
        axes[2 * (k // per_row), k % per_row].set_visible(False)
        axes[2 * (k // per_row) + 1, k % per_row].set_visible(False)
    seen = {}
    for ax in axes[::2].flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen), loc="lower center", ncol=4, fontsize=7, frameon=False)
    fig.suptitle("Each claim under every reading of the paper's open choices (dashed: the paper's threshold)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.35 / fig.get_figheight(), 1, 1))
    return fig


def tasks_figure(summary, frame):
    """Issue 17: the greedy policy's return gap against episodes, one column
    per task, one row per regime, a curve per learner; the 5% line dashed."""
    from pqrep.tasks_table import WITHIN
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
                    ax.plot(s["episode"], _scale("return_gap") * s["mean"], color=COLORS.get(algo), lw=1.0,
                            label=LABELS.get(algo, algo))
                    span_episodes(ax, s["episode"])
            ax.axhline(100 * WITHIN, color="k", ls="--", lw=0.8)
            ax.set_yscale("symlog", linthresh=1)
            log2_episodes(ax, "episodes" if r == len(regimes) - 1 else "")
            ax.set_title(f"{label}, {regime}", fontsize=8)
            if c == 0:
                ax.set_ylabel("return gap (%)", fontsize=8)
    handles = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=len(handles),
               fontsize=7, frameon=False)
    fig.suptitle("Greedy return below the optimum on each task (mean of seeds); dashed: 5%", fontsize=10)
    fig.tight_layout(rect=(0, 0.6 / fig.get_figheight(), 1, 1))
    return fig


def tasks_why_figure(frame, verdicts):
    """Issue 17: episodes (left) and backups (right) until the greedy return
    is within 5% of the optimum, PQ against the best baseline, per task and
    regime; a bar that never got there is drawn hatched at the budget, and
    what stands against PQ is written under its task."""
    fig, axes = subplots(1, 2, figsize=(11, 1.0 + 0.55 * len(verdicts) + 1.2))
    labels = [f"{r.task}, {r.regime}" for r in verdicts.itertuples()]
    y = np.arange(len(verdicts))
    for ax, (kind, pq_col, best_col, best_algo) in zip(axes, (
            ("episodes", "pq_episode", "best_episode", "best_by_episode"),
            ("backups", "pq_backups", "best_backups", "best_by_backups"))):
        for k, r in enumerate(verdicts.itertuples()):
            budget = frame[(frame.task == r.task) & (frame.regime == r.regime)]
            cap = float(budget.episodes_budget.max()) if kind == "episodes" else \
                float(np.nanmax(np.r_[budget.backups_within.to_numpy(), 1.0]))
            for dy, value, colour, name in ((-0.2, getattr(r, pq_col), COLORS["pq"], "PQ"),
                                            (0.2, getattr(r, best_col), "tab:gray",
                                             LABELS.get(getattr(r, best_algo), getattr(r, best_algo)))):
                never = not np.isfinite(value)
                ax.barh(k + dy, cap if never else value, height=0.38, color=colour,
                        alpha=0.35 if never else 0.9, hatch="//" if never else None)
                ax.text(cap if never else value, k + dy, f" {name}" + (" (never)" if never else ""),
                        va="center", fontsize=6)
        ax.set_xscale("log")
        ax.set_yticks(y, labels if kind == "episodes" else [""] * len(y), fontsize=7)
        ax.invert_yaxis()
        ax.set_xlabel(f"{kind} until the greedy return is within 5% of the optimum")
        ax.grid(True, axis="x", alpha=0.3)
    reasons = [f"{r.task}: {r.why}" for r in verdicts.drop_duplicates("task").itertuples() if r.why]
    fig.suptitle("PQ against the best baseline on each task", fontsize=10)
    fig.text(0.01, 0.01, "\n".join(reasons) or "nothing in the tasks stands against PQ", fontsize=7,
             va="bottom")
    fig.tight_layout(rect=(0, (0.25 + 0.14 * len(reasons)) / fig.get_figheight(), 1, 1))
    return fig

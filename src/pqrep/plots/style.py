"""The figures' shared style: learners' labels and colours, metric labels,
the legend below the panels, log axes with plain labels, byte-stable saving."""
from __future__ import annotations

import io
import math
import textwrap
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib import ticker
from matplotlib.figure import Figure

from pqrep.artefacts import save_bytes
from pqrep.learners import registry
from pqrep.measure.metric_records import RECORDS as METRIC_RECORDS

if TYPE_CHECKING:
    from matplotlib.axes import Axes

# Figures are built without pyplot (no global figure registry).  The figure
# jobs of the worker pool (pqrep.workflow.stages.workers) run one at a time in
# each worker, but with PQREP_WORKERS=0 they are threads of one process, so
# one job draws at a time: `with DRAWING:` around building and saving a
# figure.  A workflow script's figure is drawn in a process of its own.
DRAWING = threading.Lock()
TITLE_CHARS_PER_INCH = 13  # characters of a 10-point title that fit an inch of figure


def learner_label(algo: str) -> str:
    """The learner's name in the figures, as its file declares it (pqrep.learners.registry)."""
    return registry.labels().get(algo, algo)


def learner_colour(algo: str, fallback: str | None = None) -> str | None:
    """The learner's colour, as its file declares it."""
    return registry.colours().get(algo, fallback)


# the metrics' words, as their records give them (pqrep.measure.metric_records)
METRIC_LABELS = {name: m.label for name, m in METRIC_RECORDS.items()}
METRIC_TITLES = {name: m.title for name, m in METRIC_RECORDS.items()}  # a panel's title in words
METRIC_WORDS = {name: m.short or name for name, m in METRIC_RECORDS.items()}  # beside another metric in a legend
PERCENT = {name for name, m in METRIC_RECORDS.items() if m.percent}
# a swept config key in words (a sweep figure's x axis)
PARAMETERS = {"task.slip": "slip probability", "task.dynamics": "dynamics",
              "learners.psweep.n": "prioritized sweeping's backups per real step"}
REGIME_TITLES = {"self": "self-learning", "directed": "directed learning"}
# the paper's stated numbers (judge.targets.TARGETS): solid black, a bar
# for a band and a diamond for a value; this replication's rules
# (judge.targets.RULES): a dotted outline in the learner's colour
PAPER_STYLE = {"color": "black", "lw": 2.2, "zorder": 8, "solid_capstyle": "butt"}
RULE_STYLE = {"ls": ":", "lw": 1.5, "fill": False, "zorder": 7}


def subplots(nrows: int = 1, ncols: int = 1, figsize: tuple[float, float] | None = None,
             **kwargs: object) -> tuple[Figure, Axes | np.ndarray]:
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(nrows, ncols, **kwargs)


MANY = 12  # curves in a panel beyond which seeds are not drawn and the legend is thinned


def legend_below(fig: Figure, axes: np.ndarray, title: str, handles: list | None = None) -> None:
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
    # handles long enough to show a dash's pattern: two curves of one colour
    # told apart by their dashes must not look alike in the legend
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=7, frameon=False, handlelength=4)
    # a title wider than the figure wraps instead of being cut at both edges
    fig.suptitle(textwrap.fill(title, width=int(TITLE_CHARS_PER_INCH * fig.get_figwidth())), fontsize=10)
    fig.tight_layout(rect=(0, bottom, 1, 1))


def parameter_label(key: str) -> str:
    """A swept config key in words; a key without words as its last part."""
    return PARAMETERS.get(key, key.rsplit(".", 1)[-1].replace("_", " "))


def scale_of(metric: str) -> float:
    return 100.0 if metric in PERCENT else 1.0


def span_episodes(ax: Axes, episodes: np.ndarray) -> None:
    """The episodes span the x axis even where nothing was measured (all NaN):
    a log axis without data cannot place its ticks."""
    ax.update_datalim(np.column_stack([episodes, np.zeros(len(episodes))]), updatey=False)


def plain(x: float, _: object = None) -> str:
    """A tick's number as a reader writes it: 10,000 and 0.01, never 1e+04."""
    return f"{x:,.0f}" if x >= 1 and x == round(x) else f"{x:,g}"


def log_x(ax: Axes, base: float) -> None:
    """A log x axis labelled with plain numbers: matplotlib's default labels
    are mathtext, which costs most of a figure's drawing time."""
    ax.set_xscale("log", base=base)
    ax.xaxis.set_major_formatter(ticker.FuncFormatter(plain))
    ax.xaxis.set_minor_locator(ticker.NullLocator())  # unlabelled minor ticks: drawing time


def log2_episodes(ax: Axes, xlabel: str = "learning episodes", ticks: Sequence[int] | None = None) -> None:
    """A log2 episode axis; ticked at `ticks` (the checkpoints) when given."""
    log_x(ax, 2)
    if ticks is not None and len(ticks):
        ax.set_xticks(list(ticks))
        ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda x, _: f"{x:,.0f}"))
        ax.tick_params(axis="x", labelsize=7)
    ax.set_xlabel(xlabel)
    ax.grid(True, which="major", alpha=0.3)


CUT_NOTE = "y axis starts at {low:g}%, not 0"


def from_zero(ax: Axes, metric: str) -> None:
    """A percentage's axis starts at 0, so that no gap between curves is
    magnified unseen; where its curves lie in the axis' upper half (the
    accuracies: 0 would squash them into a sliver) it stays cut, and says so
    in its corner."""
    if metric not in PERCENT:
        return
    low, high = ax.get_ylim()
    if low <= 0 or low < high / 2:
        ax.set_ylim(bottom=0)
        return
    low = math.floor(low)  # a whole percent, below the data
    ax.set_ylim(bottom=low)
    ax.text(0.01, 0.02, CUT_NOTE.format(low=low), transform=ax.transAxes, fontsize=7, ha="left",
            va="bottom", color="0.2", bbox={"facecolor": "white", "edgecolor": "0.6", "lw": 0.5, "pad": 1.5},
            zorder=20)


def save(fig: Figure, png: str | Path, pdf: str | Path | None = None, palette: bool = True) -> None:
    """PNG and PDF, byte-stable (no dates in the metadata), written atomically.
    The PNG is stored with a palette of at most 256 colours (no dithering):
    a line figure has few colours, and the report and docs that embed every
    figure come out about three times smaller; `palette=False` keeps every
    colour (the value maps, whose 256 gray levels are the data)."""
    # tight_layout() leaves a placeholder layout engine behind, which makes each
    # savefig draw the whole figure once more; the layout is already done
    fig.set_layout_engine(None)
    for path, fmt, meta in ((png, "png", {"Software": None}),
                            (pdf, "pdf", {"CreationDate": None, "Producer": None, "Creator": None})):
        if path is None:
            continue
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, dpi=150, metadata=meta)
        data = buf.getvalue()
        if fmt == "png" and palette:
            data = _paletted(data)
        save_bytes(path, data)


def _paletted(png: bytes) -> bytes:
    """The same picture with at most 256 colours (median cut, no dithering)."""
    from PIL import Image
    image = Image.open(io.BytesIO(png)).convert("RGB")
    out = io.BytesIO()
    image.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
        out, format="PNG", optimize=True)
    return out.getvalue()

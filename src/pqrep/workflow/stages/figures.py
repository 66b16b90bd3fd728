"""The figure stages: drawn from the tables and snapshots only, never from
learning, so that a plotting change reruns these alone."""
from __future__ import annotations

from types import SimpleNamespace
from typing import TYPE_CHECKING

import numpy as np

from pqrep import artefacts
from pqrep.layout import RUN_KEYS, TRUTH_KEYS
from pqrep.measure import scale as cost_scale
from pqrep.plots import curves as curve_plots
from pqrep.plots import maps as map_plots
from pqrep.plots import scale as scale_plots
from pqrep.plots.style import DRAWING, parameter_label, save
from pqrep.workflow.stages.tables import load_summary, load_tables

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure


def curves(summary_path: str, metrics_path: str, spec: dict, png: str, pdf: str) -> None:
    """Figures 4, 5, 7-10: `spec` names variant, regime, metrics, algos, title, n_seeds and the
    marks of the paper's numbers and this replication's rules (judge.targets.marks)."""
    summary, long = load_tables(summary_path, metrics_path)
    with DRAWING:
        save(draw_curves(summary, long, spec), png, pdf)


def draw_curves(summary: pd.DataFrame, long: pd.DataFrame, spec: dict) -> Figure:
    return curve_plots.curves_figure(summary, long, spec["variant"], spec["regime"], spec["metrics"],
                                     spec["algos"], spec["title"], spec["n_seeds"], spec["marks"])


def snapshot(path: str, episode: int) -> np.ndarray:
    """The Q table a run kept at `episode`, or a one-line error naming the file."""
    result = artefacts.load_npz(path, RUN_KEYS)
    k = np.flatnonzero(result["episodes"] == episode)
    if k.size != 1:
        raise artefacts.ArtefactError(f"{path}: has no snapshot at episode {episode}")
    return result["Q"][k[0]]


def maps(truth_path: str, run_paths: list[str], spec: dict, png: str, pdf: str) -> None:
    """Figure 6: the ground truth and the snapshot at spec["episode"] of each
    run, one row each, labelled by spec["labels"]."""
    with DRAWING:
        save(draw_maps(truth_path, run_paths, spec), png, pdf, palette=False)


def draw_maps(truth_path: str, run_paths: list[str], spec: dict) -> Figure:
    truth = artefacts.load_npz(truth_path, TRUTH_KEYS)
    rows = [("ground truth", truth["Q"])]
    rows += [(label, snapshot(path, spec["episode"])) for label, path in zip(spec["labels"], run_paths, strict=True)]
    return map_plots.maps_figure(rows, spec["n_d"], spec["n_theta"], spec["title"])


def ablation(summary_path: str, metrics_path: str, spec: dict, out: SimpleNamespace) -> None:
    """A family's comparison figure, the same against compute (steps, backups,
    CPU seconds), and its table at the last checkpoint: the paths `out.png`,
    `out.pdf`, `out.compute_png`, `out.compute_pdf`, `out.table`."""
    summary, long = load_tables(summary_path, metrics_path)
    curves_ = [tuple(c) for c in spec["curves"]]
    with DRAWING:
        fig = curve_plots.ablation_figure(summary, long, curves_, spec["regimes"], spec["metrics"], spec["title"])
        save(fig, out.png, out.pdf)
        metric = spec["compute_metric"]
        fig = curve_plots.compute_figure(summary, curves_, spec["regimes"], metric,
                                         f"{spec['family']}: {metric.replace('_', ' ')} per unit of compute")
        save(fig, out.compute_png, out.compute_pdf)
    wanted = set(curves_)
    last = summary[[pair in wanted for pair in zip(summary.variant, summary.algo)]]
    last = last[last.episode == last.episode.max()]
    artefacts.save_csv(out.table, last.reset_index(drop=True))


def sweep(summary_path: str, spec: dict, png: str, pdf: str) -> None:
    """A family that sweeps one parameter: final metrics against its value."""
    summary = load_summary(summary_path)
    with DRAWING:
        save(draw_sweep(summary, spec), png, pdf)


def draw_sweep(summary: pd.DataFrame, spec: dict) -> Figure:
    return curve_plots.sweep_figure(summary, [tuple(p) for p in spec["points"]], spec["regimes"],
                                    ["value_error", "acc_semi"], spec["parameter"],
                                    f"{spec['family']}: final metrics against {parameter_label(spec['parameter'])}")


def scale(summary_path: str, spec: dict, out: SimpleNamespace) -> None:
    """A family that changes the resolution: its scale table (`out.table`)
    and figure (`out.png`, `out.pdf`).  `spec`: family, points (variant, algo,
    states), regimes."""
    summary = load_summary(summary_path)
    table = cost_scale.table(summary, [tuple(p) for p in spec["points"]], spec["regimes"])
    artefacts.save_csv(out.table, table)
    with DRAWING:
        fig = scale_plots.scale_figure(table, scale_title(spec))
        save(fig, out.png, out.pdf)


def scale_title(spec: dict) -> str:
    """The scale figure's title, warning when the variants differ in more than size."""
    title = f"{spec['family']}: cost against the number of states"
    also = spec.get("also_differ") or []
    if also:
        title += f"\n(its variants also differ in {', '.join(also)}: the exponents are not of size alone)"
    return title

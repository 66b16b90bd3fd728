"""The reading search's figures: the specification curves, and the paper's
figures drawn from the runs of the reading that holds the most claims."""
import textwrap
from pathlib import Path

from pqrep import artefacts
from pqrep.judge import paper
from pqrep.judge import readings as readings_judge
from pqrep.judge import targets
from pqrep.layout import PAPER, TRUTH_KEYS
from pqrep.learners import registry
from pqrep.plots import curves as curve_plots
from pqrep.plots import maps as map_plots
from pqrep.plots import readings as reading_plots
from pqrep.plots.style import DRAWING, save
from pqrep.workflow.stages.figures import snapshot
from pqrep.workflow.stages.tables import load_tables


def readings(table_path: str, plan: dict, png: str, pdf: str) -> None:
    """The specification curves of a reading search, from readings.csv."""
    table = artefacts.load_csv(table_path, text=plan["decisions"])
    with DRAWING:
        fig = reading_plots.specification_figure(table, plan["decisions"], readings_judge.CLAIMS,
                                                 targets.STATISTIC_TARGETS)
        save(fig, png, pdf)


def best_reading(summary_path: str, metrics_path: str, table_path: str, plan: dict, out_dir: str) -> None:
    """The paper's figures 4, 5 and 7 to 10 (and 6 from the seed-0 snapshots)
    drawn from the runs of the reading that holds the most claims, into
    `out_dir` (fig4.png ...), with reading.txt naming it.  `plan` as for
    readings, with `curves` (figure -> regime, metrics, title), `maps`
    (figure -> regime, episode, title), `seed`, `n_seeds`, `grid` (n_d, n_theta),
    and `truths` and `runs`: variant -> its ground truth's path, and
    "variant/regime/algo" -> the path of that run's seed-`seed` snapshot."""
    summary, long = load_tables(summary_path, metrics_path)
    table = artefacts.load_csv(table_path, text=plan["decisions"])
    held = readings_judge.held_by_reading(table, plan["readings"])
    k = int(held.idxmax())  # the first of those that hold the most
    reading, chosen = plan["readings"][k], plan["assignment"][k]
    metric = readings_judge.measured_metrics(reading, plan["measures"])
    s = readings_judge.reading_summary(readings_judge.by_setting(summary), chosen, metric)
    m = readings_judge.reading_summary(readings_judge.by_setting(long), chosen, metric)
    out_dir = Path(out_dir)
    name = ", ".join(f"{d} {o}" for d, o in reading.items())
    with DRAWING:
        for fig, (regime, metrics, title) in plan["curves"].items():
            f = curve_plots.curves_figure(s, m, PAPER, regime, metrics, list(paper.PAPER_ALGOS),
                                          "\n".join(textwrap.wrap(f"{title} (reading: {name})", 60)),
                                          plan["n_seeds"],
                                          targets.marks(fig, regime, list(paper.PAPER_ALGOS), metrics,
                                                        paper.checkpoints(s)))
            save(f, out_dir / f"{fig}.png", out_dir / f"{fig}.pdf")
        for fig, (regime, episode, title) in plan["maps"].items():
            truth = artefacts.load_npz(plan["truths"][chosen["pq"]], TRUTH_KEYS)
            rows = [("ground truth", truth["Q"])]
            for algo in plan["map_algos"]:
                rows.append((registry.labels()[algo], snapshot(plan["runs"][f"{chosen[algo]}/{regime}/{algo}"], episode)))
            f = map_plots.maps_figure(rows, *plan["grid"], "\n".join(
                textwrap.wrap(f"{title} in {episode:,} episodes (reading: {name})", 90)))
            save(f, out_dir / f"{fig}.png", out_dir / f"{fig}.pdf", palette=False)
    artefacts.save_text(out_dir / "reading.txt", f"reading {k}: {name}; holds {int(held[k])} of 6 claims\n")

# The paper's figures (docs/method.md, Figures): one rule per figure, drawn
# from the tables (curves) or the snapshots (maps) only.  Restyling one
# figure reruns that rule alone.
from pqrep.layout import PAPER, truth_path
from pqrep.provenance import provenance_path
from pqrep.workflow.stages import lazy
from pqrep.workflow.stages.jobs import run_stage

figures_stage = lazy("figures")


def figure_labels(fig, title):
    """The report lists figures by their labels, sorted as text: 04, 05, 06a, ... 10."""
    number = fig.removeprefix("fig")
    return {"figure": number.zfill(2 + number[-1].isalpha()), "caption": title}


for fig, (regime, metrics, title) in PLAN.curves.items():

    rule:
        name:
            fig
        localrule: True
        input:
            summary="results/tables/summary.csv",
            metrics="results/tables/metrics.csv",
        output:
            png=report(f"results/figures/{fig}.png", caption=f"../report/{fig}.rst",
                       category="Figures of the paper", labels=figure_labels(fig, title)),
            pdf=f"results/figures/{fig}.pdf",
            prov=provenance_path(f"results/figures/{fig}.png"),
        params:
            spec=PLAN.curve_spec(fig),
            code=PLAN.code("figures"),
        log:
            f"logs/figures/{fig}.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, figures_stage.curves, input.summary,
                      input.metrics, params.spec, output.png, output.pdf)


for fig, (regime, episode, title) in PLAN.maps.items():

    rule:
        name:
            fig
        localrule: True
        input:
            truth=truth_path(PAPER),
            runs=PLAN.map_runs(fig),
        output:
            png=report(f"results/figures/{fig}.png", caption=f"../report/{fig}.rst",
                       category="Figures of the paper", labels=figure_labels(fig, title)),
            pdf=f"results/figures/{fig}.pdf",
            prov=provenance_path(f"results/figures/{fig}.png"),
        params:
            spec=PLAN.map_spec(fig),
            code=PLAN.code("figures"),
        log:
            f"logs/figures/{fig}.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, figures_stage.maps, input.truth,
                      input.runs, params.spec, output.png, output.pdf)

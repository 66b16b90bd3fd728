# The reading search (docs/method.md, Readings), when the config declares
# one: every reading judged on claims 1 to 6 from the summary, by the claims
# table's own rules; its run settings are the ablation families readings_pq
# and readings_qlambda (pqrep.workflow.config.reading_plan).
from pqrep.provenance import provenance_path
from pqrep.workflow.plan import BEST
from pqrep.workflow.stages import lazy
from pqrep.workflow.stages.jobs import run_stage

reading_figures_stage = lazy("reading_figures")
readings_stage = lazy("readings")


if PLAN.reading_plan:

    rule readings:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary="results/tables/summary.csv",
        output:
            table="results/tables/readings.csv",
            summary=report("results/tables/readings_summary.csv", caption="../report/readings.rst",
                           category="Study readings", labels={"shows": "per claim: readings that hold"}),
            md="results/tables/readings_summary.md",
            landing="results/tables/readings_landing.html",
            shares="results/tables/readings_shares.csv",
            variants="results/tables/reading_variants.csv",
            prov=provenance_path("results/tables/readings.csv"),
        params:
            plan=PLAN.reading_plan,
            code=PLAN.code("readings"),
        log:
            "logs/readings.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, readings_stage.readings, input.summary,
                      params.plan, output)

    rule readings_figure:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            table="results/tables/readings.csv",
        output:
            png=report("results/figures/readings.png", caption="../report/readings.rst",
                       category="Study readings", labels={"shows": "specification curves"}),
            pdf="results/figures/readings.pdf",
            prov=provenance_path("results/figures/readings.png"),
        params:
            plan={"decisions": PLAN.reading_plan["decisions"]},
            code=PLAN.code("reading_figures"),
        log:
            "logs/figures/readings.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, reading_figures_stage.readings,
                      input.table, params.plan, output.png, output.pdf)

    rule best_reading:
        # the paper's figures from the runs of the reading holding the most claims
        localrule: True
        input:
            summary="results/tables/summary.csv",
            metrics="results/tables/metrics.csv",
            table="results/tables/readings.csv",
            runs=sorted(set(PLAN.best_reading_spec()["runs"].values())),
            truths=sorted(set(PLAN.best_reading_spec()["truths"].values())),
        output:
            figures=[report(f"results/figures/best/{f}.png", category="Study readings",
                            labels={"shows": f"best reading: {f}"}) for f in BEST],
            pdfs=[f"results/figures/best/{f}.pdf" for f in BEST],
            name="results/figures/best/reading.txt",
            prov=provenance_path("results/figures/best/fig4.png"),
        params:
            plan=PLAN.best_reading_spec(),
            code=PLAN.code("reading_figures"),
        log:
            "logs/best_reading.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, reading_figures_stage.best_reading,
                      input.summary, input.metrics, input.table, params.plan, "results/figures/best")

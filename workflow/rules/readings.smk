# The reading search (docs/method.md, Readings), when the config declares
# one: every reading judged on claims 1 to 6 from the summary, by the claims
# table's own rules; its run settings are the ablation families readings_pq
# and readings_qlambda (pqrep.workflow.config.reading_plan).
from pathlib import Path

BEST = ["fig4", "fig5", "fig6a", "fig6b", "fig7", "fig8", "fig9", "fig10"]  # the best reading's figures
# ... of which the report shows the two the docs show: each report entry repeats
# its job's parameters, and eight made the report larger by megabytes
BEST_SHOWN = ["fig5", "fig9"]


if PLAN.reading_plan:

    rule readings:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary=expand(rules.variant_tables.output.summary, variant=PLAN.readings_read),
        output:
            table="results/tables/readings.csv",
            summary=report("results/tables/readings_summary.csv", caption="../report/readings.rst",
                           category="Study readings", labels={"shows": "per claim: readings that hold"}),
            md="results/tables/readings_summary.md",
            landing="results/tables/readings_landing.html",
            shares="results/tables/readings_shares.csv",
            variants="results/tables/reading_variants.csv",
            best="results/tables/readings_best.csv",
            prov="results/provenance/tables/readings.csv.json",
        params:
            plan=PLAN.reading_plan,
            code=code("readings"),
        log:
            "logs/readings.log",
        benchmark:
            "results/benchmarks/readings/readings.tsv"
        conda:
            "../envs/pqrep.yaml"
        script:
            "../scripts/readings.py"

    made(rules.readings)

    rule readings_figure:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            table=rules.readings.output.table,
        output:
            png=report("results/figures/readings.png", caption="../report/readings.rst", category="Study readings",
                       labels={"shows": "specification curves"}),
            pdf="results/figures/readings.pdf",
            prov="results/provenance/figures/readings.png.json",
        params:
            plan={"decisions": PLAN.reading_plan["decisions"]},
            code=code("reading_figures"),
        log:
            "logs/figures/readings.log",
        benchmark:
            "results/benchmarks/readings_figure/readings_figure.tsv"
        conda:
            "../envs/pqrep.yaml"
        script:
            "../scripts/readings_figure.py"

    made(rules.readings_figure)

    rule best_reading:
        # the paper's figures from the runs of the reading holding the most claims;
        # the report shows two of them (each entry repeats the job's parameters)
        localrule: True
        input:
            summary=expand(rules.variant_tables.output.summary, variant=PLAN.readings_read),
            metrics=expand(rules.variant_tables.output.metrics, variant=PLAN.readings_read),
            table=rules.readings.output.table,
            runs=expand(rules.learn.output.run, zip, **PLAN.computing(PLAN.best_reading_runs())),
            truths=expand(rules.ground_truth.output.truth, variant=PLAN.best_reading_truths()),
        output:
            figures=[report(f"results/figures/best/{f}.png", category="Study readings",
                            labels={"shows": f"best reading: {f}"}) for f in BEST_SHOWN],
            more=[f"results/figures/best/{f}.png" for f in BEST if f not in BEST_SHOWN],
            pdfs=[f"results/figures/best/{f}.pdf" for f in BEST],
            name="results/figures/best/reading.txt",
            prov="results/provenance/figures/best/fig5.png.json",
        params:
            plan=PLAN.best_reading_spec(),
            code=code("reading_figures"),
        log:
            "logs/best_reading.log",
        benchmark:
            "results/benchmarks/best_reading/best_reading.tsv"
        run:
            run_stage(rule, input, output, params, wildcards, log, stage("reading_figures", "best_reading"),
                      input.summary, input.metrics, input.table, params.plan, str(Path(output.name).parent))

    made(rules.best_reading)

# The reading search in a browser (docs/design.md, "The reading search's
# page"): one self-contained page from the search's four tables, when the
# config declares a search.
from pqrep.workflow import readings as reading_space


if PLAN.reading_plan:

    rule explorer:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            table=rules.readings.output.table,
            variants=rules.readings.output.variants,
            summary=rules.readings.output.summary,
            curves=expand(rules.variant_tables.output.summary, variant=PLAN.readings_read),
        output:
            page=report("results/explorer.html", caption="../report/explorer.rst", category="Study readings",
                        labels={"shows": "the reading search, explorable"}),
            prov="results/provenance/explorer.html.json",
        params:
            plan={"options": reading_space.options(PLAN.cfg["readings"]), "measures": PLAN.reading_plan["measures"]},
            code=code("explorer"),
        log:
            "logs/explorer.log",
        benchmark:
            "results/benchmarks/explorer/explorer.tsv"
        run:
            run_stage(rule, input, output, params, wildcards, log, stage("explorer", "explorer_page"),
                      dict(input.items()), params.plan, output.page)

    made(rules.explorer)

# The claims table (docs/method.md, Claims): the paper's claims, and those
# of every study the config runs, beside what was measured.
from pqrep.provenance import provenance_path
from pqrep.workflow.stages import lazy
from pqrep.workflow.stages.jobs import run_stage

claims_stage = lazy("claims")


rule claims:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary="results/tables/summary.csv",
        tasks=["results/tables/tasks_claims.csv"] if PLAN.task_variants else [],
        readings=["results/tables/readings_summary.csv"] if PLAN.reading_plan else [],
    output:
        csv=report("results/tables/claims.csv", caption="../report/claims.rst", category="Claims",
                   labels={"table": "the same, as CSV"}),
        md="results/tables/claims.md",
        html=report("results/tables/claims.html", caption="../report/claims.rst", category="Claims",
                    labels={"table": "the paper's claims, with verdicts"}),
        landing="results/tables/claims_landing.html",
        prov=provenance_path("results/tables/claims.csv"),
    params:
        states=PLAN.states,
        declared=PLAN.claims,
        code=PLAN.code("claims"),
    log:
        "logs/claims.log",
    run:
        run_stage(rule, input, output, params, wildcards, log, claims_stage.claims, input.summary,
                  params.states, params.declared, output, input.tasks, input.readings)

# The claims table (docs/method.md, Claims): the paper's claims, and those
# of every study the config runs, beside what was measured.


rule claims:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary=rules.aggregate.output.summary,
        tasks=[rules.tasks.output.claims] if PLAN.task_variants else [],
        readings=[rules.readings.output.summary] if PLAN.reading_plan else [],
    output:
        csv=report("results/tables/claims.csv", caption="../report/claims.rst", category="Claims",
                   labels={"table": "the same, as CSV"}),
        md="results/tables/claims.md",
        html=report("results/tables/claims.html", caption="../report/claims.rst", category="Claims",
                    labels={"table": "the paper's claims, with verdicts"}),
        landing="results/tables/claims_landing.html",
        inputs="results/tables/claims_inputs.csv",
        prov="results/provenance/tables/claims.csv.json",
    params:
        states=PLAN.states,
        declared=PLAN.claims,
        code=code("claims"),
    log:
        "logs/claims.log",
    benchmark:
        "results/benchmarks/claims/claims.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("claims", "claims"), input.summary,
                  params.states, params.declared, output, input.tasks, input.readings)


made(rules.claims)

# Why Q(λ) learns so few states (claims 2 and 3): the paper variant's episodes,
# their outcomes, the states visited and Q(λ)'s trace cuts; the value errors
# over the states both learners learned; the variants outside the paper's
# text beside the paper's Q(λ).  And the paper's claims over more seeds.


rule diagnosis:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary=expand(rules.variant_tables.output.summary, variant=PLAN.diagnosis_read),
        truth=rules.ground_truth.output.truth.format(variant=PAPER),
        runs=expand(rules.learn.output.run, zip, **PLAN.computing(PLAN.diagnosis_runs())),
    output:
        png=report("results/figures/diagnosis.png", caption="../report/diagnosis.rst", category="Claims",
                   labels={"table": "why Q(λ) learns so little"}),
        pdf="results/figures/diagnosis.pdf",
        table="results/tables/diagnosis.csv",
        both="results/tables/both_learned.csv",
        outside="results/tables/diagnosis_outside.csv",
        md="results/tables/diagnosis.md",
        prov="results/provenance/tables/diagnosis.csv.json",
    params:
        spec=PLAN.diagnosis_spec(),
        code=code("diagnosis"),
    log:
        "logs/figures/diagnosis.log",
    benchmark:
        "results/benchmarks/diagnosis/diagnosis.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("diagnosis", "diagnosis"), input.summary,
                  input.truth, params.spec, output)


made(rules.diagnosis)


if PLAN.more_seeds:

    rule claims_seeds:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary=expand(rules.variant_tables.output.summary, variant=PLAN.more_seeds_read),
            claims=rules.claims.output.csv,
        output:
            csv="results/tables/claims_seeds.csv",
            md="results/tables/claims_seeds.md",
            prov="results/provenance/tables/claims_seeds.csv.json",
        params:
            variant=PLAN.more_seeds,
            states=PLAN.states,
            code=code("claims"),
        log:
            "logs/claims_seeds.log",
        benchmark:
            "results/benchmarks/claims_seeds/claims_seeds.tsv"
        conda:
            "../envs/pqrep.yaml"
        script:
            "../scripts/claims_seeds.py"

    made(rules.claims_seeds)

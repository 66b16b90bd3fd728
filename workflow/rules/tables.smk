# Every run's metrics (written by its learn job) in long form, and over seeds
# (docs/method.md, Metrics).  A run shared by several variants is read
# once for each, under each one's name.


rule aggregate:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        runs=expand(rules.learn.output.table, zip, **PLAN.computing(PLAN.runs)),
    output:
        # too large to embed in the report: its front page names them
        metrics="results/tables/metrics.csv",
        summary="results/tables/summary.csv",
        prov="results/provenance/tables/metrics.csv.json",
    params:
        runs=[(r.variant, r.regime, r.algo, r.seed) for r in PLAN.runs],
        spec={"bootstrap": PLAN.cfg["bootstrap"], "episodes": PLAN.episodes},
        code=code("tables"),
    log:
        "logs/aggregate.log",
    benchmark:
        "results/benchmarks/aggregate/aggregate.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("tables", "aggregate_tables"),
                  params.runs, input.runs, output.metrics, output.summary, params.spec)


made(rules.aggregate)

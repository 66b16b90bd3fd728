# SPEC section 4: metrics per run, then every run in long form and over seeds.


rule run_metrics:
    input:
        run="results/runs/{variant}/{regime}/{algo}/seed{seed}.npz",
        truth="results/ground_truth/{variant}.npz",
    output:
        table="results/runs/{variant}/{regime}/{algo}/seed{seed}.csv",
        prov=prov("results/runs/{variant}/{regime}/{algo}/seed{seed}.csv"),
    params:
        code=CODE["run_metrics"],
    log:
        "logs/run_metrics/{variant}/{regime}/{algo}/seed{seed}.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.run_metrics(input.run, input.truth, output.table)


rule aggregate:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        [run_path(*run, ext="csv") for run in RUNS],
    output:
        metrics=report("results/tables/metrics.csv", category="Tables", caption="../report/metrics.rst",
                       labels={"table": "2 every run's metrics, long form"}),
        summary=report("results/tables/summary.csv", category="Tables", caption="../report/summary.rst",
                       labels={"table": "1 over seeds: mean, std, 95% CI"}),
        prov=prov("results/tables/metrics.csv"),
    params:
        runs=RUNS,
        spec={"bootstrap": CFG["bootstrap"],
              "episodes": {name: stages.snapshot_episodes(v["run"]) for name, v in VARIANTS.items()}},
        code=CODE["aggregate"],
    log:
        "logs/aggregate.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.aggregate_tables(params.runs, input, output.metrics, output.summary, params.spec)

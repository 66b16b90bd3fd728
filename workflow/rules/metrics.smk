# SPEC section 4: every run's metrics (written by its learn job) in long form
# and over seeds.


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

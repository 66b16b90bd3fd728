# SPEC sections 3 and 4: one learning run per (variant, regime, algo, seed),
# and its metrics, measured on the snapshots while they are in memory.


rule learn:
    input:
        truth="results/ground_truth/{variant}.npz",
    output:
        run="results/runs/{variant}/{regime}/{algo}/seed{seed}.npz",
        table="results/runs/{variant}/{regime}/{algo}/seed{seed}.csv",
        prov=prov("results/runs/{variant}/{regime}/{algo}/seed{seed}.npz"),
    params:
        spec=lambda w: C.run_spec(VARIANTS, w.variant, w.regime, w.algo, w.seed),
        code=lambda w: CODE["learn"][w.algo],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        "logs/learn/{variant}/{regime}/{algo}/seed{seed}.log",
    run:
        with job(rule, input, output, params, wildcards, log) as progress:
            stages.learn(input.truth, output.run, params.spec, log=progress, threads=threads,
                         table=output.table)

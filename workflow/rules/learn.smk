# One learning run per (variant, regime, algo, seed) that the plan computes
# (docs/method.md, Learners and "Metrics"), and its metrics, measured on
# the snapshots while they are in memory.  A variant whose task another
# variant shares reads that one's ground truth (PLAN.truth_of).
from pqrep.workflow.runs import Run


rule learn:
    input:
        truth=lambda w: rules.ground_truth.output.truth.format(variant=PLAN.truth_of[w.variant]),
    output:
        run="results/runs/{variant}/{regime}/{algo}/seed{seed}.npz",
        table="results/runs/{variant}/{regime}/{algo}/seed{seed}.csv",
        prov="results/provenance/runs/{variant}/{regime}/{algo}/seed{seed}.npz.json",
    params:
        spec=lambda w: PLAN.run_spec(Run(w.variant, w.regime, w.algo, int(w.seed))),
        code=lambda w: PLAN.learn_code(w.algo),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        "logs/learn/{variant}/{regime}/{algo}/seed{seed}.log",
    benchmark:
        "results/benchmarks/learn/{variant}/{regime}/{algo}/seed{seed}.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("learn", "learn"), input.truth,
                  output.run, params.spec, log=log[0], threads=threads, table=output.table)

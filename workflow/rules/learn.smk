# One learning run per (variant, regime, algo, seed) that the plan computes
# (docs/method.md, Learners and "Metrics"), and its metrics, measured on
# the snapshots while they are in memory.
from pqrep.provenance import provenance_path
from pqrep.workflow.runs import Run
from pqrep.workflow.stages import lazy
from pqrep.workflow.stages.jobs import run_stage

learn_stage = lazy("learn")


rule learn:
    input:
        truth=lambda w: PLAN.truth_path(w.variant),
    output:
        run="results/runs/{variant}/{regime}/{algo}/seed{seed}.npz",
        table="results/runs/{variant}/{regime}/{algo}/seed{seed}.csv",
        prov=provenance_path("results/runs/{variant}/{regime}/{algo}/seed{seed}.npz"),
    params:
        spec=lambda w: PLAN.run_spec(Run(w.variant, w.regime, w.algo, int(w.seed))),
        code=lambda w: PLAN.learn_code(w.algo),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        "logs/learn/{variant}/{regime}/{algo}/seed{seed}.log",
    run:
        run_stage(rule, input, output, params, wildcards, log, learn_stage.learn, input.truth,
                  output.run, params.spec, log=log[0], threads=threads, table=output.table)

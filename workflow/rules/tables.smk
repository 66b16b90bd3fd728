# Every run's metrics (written by its learn job) in long form, and over seeds
# (docs/method.md, Metrics): first each variant's own tables, which the jobs
# drawing that variant read (a new family reruns no job of another), then
# the same of every variant, one after another, which the claims and the
# article read.  A run shared by several variants is read once for each,
# under each one's name.


rule variant_tables:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        runs=lambda w: expand(rules.learn.output.table, zip, **PLAN.computing(PLAN.runs_of(w.variant))),
    output:
        metrics="results/tables/variants/{variant}/metrics.csv",
        summary="results/tables/variants/{variant}/summary.csv",
        prov="results/provenance/tables/variants/{variant}/metrics.csv.json",
    wildcard_constraints:
        variant=one_of(PLAN.tabled),
    params:
        runs=lambda w: [(r.variant, r.regime, r.algo, r.seed) for r in PLAN.runs_of(w.variant)],
        spec=lambda w: {"bootstrap": PLAN.cfg["bootstrap"], "episodes": {w.variant: PLAN.episodes[w.variant]}},
        code=code("tables"),
    log:
        "logs/tables/{variant}.log",
    benchmark:
        "results/benchmarks/variant_tables/{variant}.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("tables", "aggregate_tables"),
                  params.runs, input.runs, output.metrics, output.summary, params.spec)


made(rules.variant_tables, variant=PLAN.tabled)


rule aggregate:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        metrics=expand(rules.variant_tables.output.metrics, variant=PLAN.tabled),
        summary=expand(rules.variant_tables.output.summary, variant=PLAN.tabled),
    output:
        # too large to embed in the report: its front page names them
        metrics="results/tables/metrics.csv",
        summary="results/tables/summary.csv",
        prov="results/provenance/tables/metrics.csv.json",
    params:
        code=code("tables"),
    log:
        "logs/aggregate.log",
    benchmark:
        "results/benchmarks/aggregate/aggregate.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("tables", "joined_tables"),
                  input.metrics, input.summary, output.metrics, output.summary)


made(rules.aggregate)

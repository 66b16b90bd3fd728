# Ablation families declared in the config (ablations: <family>: variants:
# ...): each family gets a comparison figure, the same against compute and a
# table; a family that sweeps one parameter also gets its final metrics
# against the value, and one that changes the resolution its cost against the
# number of states.  In the report, each family sits under its study.


rule ablation:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary=lambda w: expand(rules.variant_tables.output.summary, variant=PLAN.family_read(w.family)),
        metrics=lambda w: expand(rules.variant_tables.output.metrics, variant=PLAN.family_read(w.family)),
    output:
        png=family_report("results/figures/ablation_{family}.png", "ablation.rst", "1 metrics against episodes"),
        pdf="results/figures/ablation_{family}.pdf",
        table=family_report("results/tables/ablation_{family}.csv", "ablation_table.rst",
                            "5 table at the last checkpoint"),
        compute_png=family_report("results/figures/compute_{family}.png", "compute.rst",
                                  "2 value error against steps, backups, CPU seconds"),
        compute_pdf="results/figures/compute_{family}.pdf",
        prov="results/provenance/figures/ablation_{family}.png.json",
    wildcard_constraints:
        family=one_of(PLAN.drawn),
    params:
        spec=lambda w: PLAN.ablation_spec(w.family),
        code=code("figures"),
    log:
        "logs/figures/ablation_{family}.log",
    benchmark:
        "results/benchmarks/ablation/{family}.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("figures", "ablation"),
                  input.summary, input.metrics, params.spec, output)

made(rules.ablation, family=PLAN.drawn)


rule sweep:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary=lambda w: expand(rules.variant_tables.output.summary, variant=PLAN.family_read(w.family)),
    output:
        png=family_report("results/figures/sweep_{family}.png", "sweep.rst", "3 final metrics against the swept value"),
        pdf="results/figures/sweep_{family}.pdf",
        prov="results/provenance/figures/sweep_{family}.png.json",
    wildcard_constraints:
        family=one_of(PLAN.sweeps),
    params:
        spec=lambda w: PLAN.sweep_spec(w.family),
        code=code("figures"),
    log:
        "logs/figures/sweep_{family}.log",
    benchmark:
        "results/benchmarks/sweep/{family}.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("figures", "sweep"), input.summary,
                  params.spec, output.png, output.pdf)

made(rules.sweep, family=PLAN.sweeps)


rule scale:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary=lambda w: expand(rules.variant_tables.output.summary, variant=PLAN.family_read(w.family)),
    output:
        png=family_report("results/figures/scale_{family}.png", "scale.rst", "4 cost against the number of states"),
        pdf="results/figures/scale_{family}.pdf",
        table=family_report("results/tables/scale_{family}.csv", "scale_table.rst", "6 scale table"),
        prov="results/provenance/figures/scale_{family}.png.json",
    wildcard_constraints:
        family=one_of(PLAN.scales),
    params:
        spec=lambda w: PLAN.scale_spec(w.family),
        code=code("figures"),
    log:
        "logs/figures/scale_{family}.log",
    benchmark:
        "results/benchmarks/scale/{family}.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("figures", "scale"), input.summary,
                  params.spec, output)

made(rules.scale, family=PLAN.scales)

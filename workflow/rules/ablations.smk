# Ablations declared in the config (ablations: <family>: variants: ...): each
# variant has its own ground truth, runs and tables (the rules above, with its
# name as the variant wildcard); each family gets a comparison figure and table.

ABLATION_OUTPUTS = [f"results/{kind}/{name}_{fam}.{ext}" for fam in FAMILIES
                    for kind, name, ext in (("figures", "ablation", "png"), ("figures", "ablation", "pdf"),
                                            ("figures", "compute", "png"), ("figures", "compute", "pdf"),
                                            ("tables", "ablation", "csv"))]
# families that sweep one parameter also get final metrics against its value
ABLATION_OUTPUTS += [f"results/figures/sweep_{fam}.{ext}" for fam in SWEEPS for ext in ("png", "pdf")]
# families that change the resolution also get their cost against the number of states
ABLATION_OUTPUTS += [f"results/{kind}/scale_{fam}.{ext}" for fam in SCALES
                     for kind, ext in (("figures", "png"), ("figures", "pdf"), ("tables", "csv"))]


rule ablation_figure:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        **TABLES,
    output:
        png=report("results/figures/ablation_{family}.png", caption="../report/ablation.rst",
                   category="Ablations", subcategory="{family}", labels={"shows": "1 metrics against episodes"}),
        pdf="results/figures/ablation_{family}.pdf",
        table=report("results/tables/ablation_{family}.csv", caption="../report/ablation_table.rst",
                     category="Ablations", subcategory="{family}", labels={"shows": "5 table at the last checkpoint"}),
        compute_png=report("results/figures/compute_{family}.png", caption="../report/compute.rst",
                           category="Ablations", subcategory="{family}",
                           labels={"shows": "2 value error against steps, backups, CPU seconds"}),
        compute_pdf="results/figures/compute_{family}.pdf",
        prov=prov("results/figures/ablation_{family}.png"),
    params:
        spec=ablation_spec,
        code=CODE["figures"],
    log:
        "logs/figures/ablation_{family}.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.ablation(input.summary, input.metrics, params.spec, output)


rule sweep_figure:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary="results/tables/summary.csv",
    output:
        png=report("results/figures/sweep_{family}.png", caption="../report/sweep.rst",
                   category="Ablations", subcategory="{family}", labels={"shows": "3 final metrics against the swept value"}),
        pdf="results/figures/sweep_{family}.pdf",
        prov=prov("results/figures/sweep_{family}.png"),
    params:
        spec=sweep_spec,
        code=CODE["figures"],
    log:
        "logs/figures/sweep_{family}.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.sweep(input.summary, params.spec, output.png, output.pdf)


rule scale_figure:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary="results/tables/summary.csv",
    output:
        png=report("results/figures/scale_{family}.png", caption="../report/scale.rst",
                   category="Ablations", subcategory="{family}", labels={"shows": "4 cost against the number of states"}),
        pdf="results/figures/scale_{family}.pdf",
        table=report("results/tables/scale_{family}.csv", caption="../report/scale_table.rst",
                     category="Ablations", subcategory="{family}", labels={"shows": "6 scale table"}),
        prov=prov("results/figures/scale_{family}.png"),
    params:
        spec=scale_spec,
        code=code("scale.py", "figures.py", "io.py"),
    log:
        "logs/figures/scale_{family}.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.scale(input.summary, params.spec, output)

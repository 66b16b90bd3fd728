# The paper's figures (docs/method.md, Figures): the curves (figures 4, 5
# and 7 to 10) from the tables, the maps (figure 6) from the snapshots, one
# job per figure.  Restyling one figure reruns that job alone.


rule curve_figure:
    localrule: True
    input:
        summary=rules.variant_tables.output.summary.format(variant=PAPER),
        metrics=rules.variant_tables.output.metrics.format(variant=PAPER),
    output:
        png=report("results/figures/{fig}.png", caption="../report/curves.rst", category=PAPER_FIGURES,
                   labels=lambda w: figure_labels(w.fig, PLAN.curves[w.fig][2])),
        pdf="results/figures/{fig}.pdf",
        prov="results/provenance/figures/{fig}.png.json",
    wildcard_constraints:
        fig=one_of(PLAN.curves),
    params:
        spec=lambda w: PLAN.curve_spec(w.fig),
        code=code("figures"),
    log:
        "logs/figures/{fig}.log",
    benchmark:
        "results/benchmarks/curve_figure/{fig}.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("figures", "curves"), input.summary,
                  input.metrics, params.spec, output.png, output.pdf)

made(rules.curve_figure, fig=list(PLAN.curves))


rule map_figure:
    localrule: True
    input:
        truth=rules.ground_truth.output.truth.format(variant=PAPER),
        runs=lambda w: expand(rules.learn.output.run, zip, **PLAN.computing(PLAN.map_runs(w.fig))),
    output:
        png=report("results/figures/{fig}.png", caption="../report/maps.rst", category=PAPER_FIGURES,
                   labels=lambda w: figure_labels(w.fig, PLAN.maps[w.fig][2])),
        pdf="results/figures/{fig}.pdf",
        prov="results/provenance/figures/{fig}.png.json",
    wildcard_constraints:
        fig=one_of(PLAN.maps),
    params:
        spec=lambda w: PLAN.map_spec(w.fig),
        code=code("figures"),
    log:
        "logs/figures/{fig}.log",
    benchmark:
        "results/benchmarks/map_figure/{fig}.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("figures", "maps"), input.truth,
                  input.runs, params.spec, output.png, output.pdf)

made(rules.map_figure, fig=list(PLAN.maps))

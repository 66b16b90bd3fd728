from pqrep.stages import ablation, script_context

with script_context(snakemake):
    out = snakemake.output
    ablation(snakemake.input.summary, snakemake.input.metrics, snakemake.params.spec,
             out.png, out.pdf, out.table, out.compute_png, out.compute_pdf)

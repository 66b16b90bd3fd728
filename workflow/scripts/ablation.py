from pqrep.stages import ablation, script_context

with script_context(snakemake):
    ablation(snakemake.input.summary, snakemake.input.metrics, snakemake.params.spec,
             snakemake.output.png, snakemake.output.pdf, snakemake.output.table)

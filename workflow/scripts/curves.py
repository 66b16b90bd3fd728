from pqrep.stages import curves, script_context

with script_context(snakemake):
    curves(snakemake.input.summary, snakemake.input.metrics, snakemake.params.spec,
           snakemake.output.png, snakemake.output.pdf)

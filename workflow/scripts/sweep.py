from pqrep.stages import script_context, sweep

with script_context(snakemake):
    sweep(snakemake.input.summary, snakemake.params.spec, snakemake.output.png, snakemake.output.pdf)

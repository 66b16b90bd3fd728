from pqrep.stages import claims, script_context

with script_context(snakemake):
    claims(snakemake.input.summary, snakemake.output.csv, snakemake.output.md)

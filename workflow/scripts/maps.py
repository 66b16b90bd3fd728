from pqrep.stages import maps, script_context

with script_context(snakemake):
    runs = list(zip(snakemake.params.spec["labels"], snakemake.input.runs))
    maps(snakemake.input.truth, runs, snakemake.params.spec, snakemake.output.png,
         snakemake.output.pdf)

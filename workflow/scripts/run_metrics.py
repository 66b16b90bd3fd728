from pqrep.stages import run_metrics, script_context

with script_context(snakemake):
    run_metrics(snakemake.input.run, snakemake.input.truth, snakemake.output[0])

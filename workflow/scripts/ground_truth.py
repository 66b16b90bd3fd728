from pqrep.stages import ground_truth, script_context

with script_context(snakemake):
    ground_truth(snakemake.output[0], snakemake.params.task, snakemake.params.gamma)

from pqrep.stages import ground_truth, script_context

with script_context(snakemake):
    params = {"task": snakemake.params.task, "gamma": snakemake.params.gamma,
              "code": snakemake.params.code}
    ground_truth(snakemake.output[0], params)

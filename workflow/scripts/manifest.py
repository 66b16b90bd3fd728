from pqrep.stages import manifest, script_context

with script_context(snakemake):
    manifest(snakemake.input.prov, snakemake.input.truth, snakemake.output[0],
             snakemake.params.repo, snakemake.params.config_file, snakemake.params.config)

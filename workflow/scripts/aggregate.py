from pqrep.stages import aggregate_tables, script_context

with script_context(snakemake):
    runs = [(*run, path) for run, path in zip(snakemake.params.runs, snakemake.input)]
    aggregate_tables(runs, snakemake.output.metrics, snakemake.output.summary,
                     snakemake.params.bootstrap, snakemake.params.episodes)

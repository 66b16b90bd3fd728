"""Rule aggregate: every variant's tables joined into results/tables/{metrics,summary}.csv."""
from pqrep.workflow.stages.tables import joined_tables
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    joined_tables(snakemake.input.metrics, snakemake.input.summary, snakemake.output.metrics, snakemake.output.summary)

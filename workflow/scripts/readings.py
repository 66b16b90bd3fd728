"""Rule readings: every reading of the search judged on claims 1 to 6."""
from pqrep.workflow.stages.readings import readings
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    readings(snakemake.input.summary, snakemake.params.plan, snakemake.output)

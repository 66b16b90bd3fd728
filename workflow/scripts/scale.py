"""Rule scale: a resolution family's cost against the number of states, and its table."""
from pqrep.workflow.stages.figures import scale
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    scale(snakemake.input.summary, snakemake.params.spec, snakemake.output)

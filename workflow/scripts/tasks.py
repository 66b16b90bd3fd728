"""Rule tasks: every standard task beside the paper's robot, and their rows of the claims table."""
from pqrep.workflow.stages.tasks import tasks
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    tasks(snakemake.input.summary, snakemake.input.truths, snakemake.params.spec, snakemake.output)

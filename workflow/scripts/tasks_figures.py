"""Rule tasks_figures: the standard tasks' two figures."""
from pqrep.workflow.stages.task_figures import tasks
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    tasks(snakemake.input.summary, snakemake.input.table, snakemake.input.claims, snakemake.output)

"""Rule sweep: a one-parameter family's final metrics against the swept value."""
from pqrep.workflow.stages.figures import sweep
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    sweep(snakemake.input.summary, snakemake.params.spec, snakemake.output.png, snakemake.output.pdf)

"""Rule ablation: a family's comparison figure, the same against compute, and its table."""
from pqrep.workflow.stages.figures import ablation
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    ablation(snakemake.input.summary, snakemake.input.metrics, snakemake.params.spec, snakemake.output)

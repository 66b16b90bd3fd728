"""Rule ground_truth: policy iteration on a variant's task (equation 2 of the paper)."""
from pqrep.workflow.stages.truth import ground_truth
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    ground_truth(snakemake.output.truth, snakemake.params.task, snakemake.params.gamma,
                 snakemake.params.require_positive, snakemake.params.code)

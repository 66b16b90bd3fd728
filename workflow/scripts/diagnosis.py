"""Rule diagnosis: why Q(lambda) learns so few states (claims 2 and 3), as a figure and tables."""
from pqrep.workflow.stages.diagnosis import diagnosis
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    diagnosis(snakemake.input.summary, snakemake.input.truth, snakemake.params.spec, snakemake.output)

"""Rule claims: the claims table, each claim beside what was measured and its verdict."""
from pqrep.workflow.stages.claims import claims
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    claims(snakemake.input.summary, snakemake.params.states, snakemake.params.declared, snakemake.output,
           snakemake.input.tasks, snakemake.input.readings)

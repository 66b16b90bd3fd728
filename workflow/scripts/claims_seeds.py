"""Rule claims_seeds: the paper's claims judged again over more seeds."""
from pqrep.workflow.stages.claims import more_seeds
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    more_seeds(snakemake.input.summary, snakemake.input.claims, snakemake.params.variant, snakemake.params.states,
               snakemake.output)

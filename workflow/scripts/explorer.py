"""Rule explorer: the reading search as one self-contained page."""
from pqrep.workflow.stages.explorer import explorer_page
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    explorer_page(dict(snakemake.input.items()), snakemake.params.plan, snakemake.output.page)

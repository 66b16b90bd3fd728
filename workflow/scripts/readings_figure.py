"""Rule readings_figure: the reading search's specification curves."""
from pqrep.workflow.stages.reading_figures import readings
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    readings(snakemake.input.table, snakemake.params.plan, snakemake.output.png, snakemake.output.pdf)

"""Rule map_figure: one of figure 6's value maps from the ground truth and the runs' snapshots."""
from pqrep.workflow.stages.figures import maps
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    maps(snakemake.input.truth, list(snakemake.input.runs), snakemake.params.spec,
         snakemake.output.png, snakemake.output.pdf)

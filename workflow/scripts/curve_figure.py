"""Rule curve_figure: one of the paper's curve figures (4, 5, 7 to 10) from the paper variant's tables."""
from pqrep.workflow.stages.figures import curves
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    curves(snakemake.input.summary, snakemake.input.metrics, snakemake.params.spec,
           snakemake.output.png, snakemake.output.pdf)

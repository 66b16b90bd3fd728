"""Rule best_reading: the paper's figures from the runs of the reading that holds the most claims."""
from pathlib import Path

from pqrep.workflow.stages.reading_figures import best_reading
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    best_reading(snakemake.input.summary, snakemake.input.metrics, snakemake.input.table, snakemake.params.plan,
                 str(Path(snakemake.output.name).parent))

"""Rule article: the article, the replication report and the README's findings, rendered from the
tables by the templates of workflow/templates/."""
from pathlib import Path

from pqrep.workflow.stages.article import article
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    article(list(snakemake.input.tables), list(snakemake.input.figures), snakemake.params.cfg,
            str(Path(snakemake.scriptdir).parent / "templates"), snakemake.output)

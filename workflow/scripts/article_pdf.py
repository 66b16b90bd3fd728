"""Rule article_pdf: the article printed by headless Chromium."""
from pqrep.workflow.stages.article import article_pdf
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    article_pdf(snakemake.input.markdown, list(snakemake.input.figures), snakemake.output)

"""The article stage: the written replication rendered from the tables
(pqrep.writeup; the templates in workflow/templates/), and the article on
paper (pqrep.printing)."""
from types import SimpleNamespace

from pqrep import printing, writeup


def article(table_paths: list[str], figure_paths: list[str], cfg: dict, templates: str,
            out: SimpleNamespace) -> None:
    """Render article.md (and its HTML, the report's front page, carrying
    its figures), replication.md, readme.md and readme_figures.md (the README's findings and
    its table of figures) and the summary rows they cite into `out.article`,
    `out.html`, `out.replication`, `out.readme`, `out.readme_figures` and `out.cited` from the tables `table_paths`, the figures
    `figure_paths` and the validated config."""
    writeup.write(table_paths, cfg, templates, {"article.md": out.article, "article.html": out.html,
                                                "replication.md": out.replication, "readme.md": out.readme,
                                                "readme_figures.md": out.readme_figures, "cited.csv": out.cited},
                  figure_paths)


def article_pdf(markdown: str, figure_paths: list[str], out: SimpleNamespace) -> None:
    """results/article.pdf: the article typeset for paper, with its figures."""
    printing.pdf(markdown, printing.figure_sources(figure_paths), out.pdf)

# The written replication (docs/article.md, docs/replication.md and the
# README's findings), rendered from the tables by the templates of
# workflow/templates/: the prose is hand-written there, every number comes
# from a table.  `make docs` (pqrep docs) copies them into the repository.
from pqrep import writeup

TEMPLATES = BASE / "workflow" / "templates"
# every figure the rules above draw (the article shows those it names)
DRAWN = sorted(p for p in made_files() if p.endswith(".png") and p.startswith("results/figures/"))


rule article:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        tables=[rules.claims.output.csv, rules.aggregate.output.summary, rules.diagnosis.output.table,
                rules.diagnosis.output.both, rules.diagnosis.output.outside,
                *([rules.claims_seeds.output.csv] if PLAN.more_seeds else []),
                *([rules.readings.output.table, rules.readings.output.summary, rules.readings.output.shares,
                   rules.readings.output.best] if PLAN.reading_plan else []),
                *([rules.tasks.output.table, rules.tasks.output.claims] if PLAN.task_variants else []),
                # the paper's own ablations (config/config.yaml's families), when drawn, and the scale tables
                *expand(rules.ablation.output.table, family=PLAN.paper_ablations),
                *expand(rules.scale.output.table, family=PLAN.scales)],
        figures=DRAWN,
    output:
        article="results/docs/article.md",
        html=report("results/docs/article.html", caption="../report/article.rst", category="Article",
                    labels={"shows": "the replication written out"}),
        replication="results/docs/replication.md",
        readme="results/docs/readme.md",
        readme_figures="results/docs/readme_figures.md",
        cited="results/tables/summary_cited.csv",
        prov="results/provenance/docs/article.md.json",
    params:
        cfg=writeup.template_config(PLAN.cfg),  # the keys the templates read
        code=code("article"),
        templates=writeup.templates_version(TEMPLATES),  # an edited template renders again
    log:
        "logs/article.log",
    benchmark:
        "results/benchmarks/article/article.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("article", "article"), list(input.tables),
                  list(input.figures), params.cfg, str(TEMPLATES), output)


made(rules.article)


rule article_pdf:
    # results/article.pdf: the article printed by headless Chromium (pqrep.printing)
    localrule: True
    input:
        markdown=rules.article.output.article,
        figures=DRAWN,
    output:
        pdf="results/article.pdf",
        prov="results/provenance/article.pdf.json",
    params:
        code=code("article"),
    log:
        "logs/article_pdf.log",
    benchmark:
        "results/benchmarks/article_pdf/article_pdf.tsv"
    run:
        run_stage(rule, input, output, params, wildcards, log, stage("article", "article_pdf"), input.markdown,
                  list(input.figures), output)


made(rules.article_pdf)

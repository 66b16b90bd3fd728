# The written replication (docs/article.md, docs/replication.md and the
# README's findings), rendered from the tables by the templates of
# workflow/templates/: the prose is hand-written there, every number comes
# from a table.  `make docs` (pqrep docs) copies them into the repository.
from pqrep import writeup
from pqrep.workflow.stages.jobs import run_stage

R = PLAN.rules["article"]
TEMPLATES = BASE / "workflow" / "templates"
TEMPLATE_DIR = str(TEMPLATES)
write_article = R.call  # a short run: block (Snakemake lints a long one)


rule article:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        **R.inputs,
    output:
        **record_outputs(R),
    params:
        cfg=writeup.template_config(PLAN.cfg),  # the keys the templates read
        code=R.code,
        templates=writeup.templates_version(TEMPLATES),  # an edited template renders again
    log:
        R.log,
    benchmark:
        R.benchmark
    run:
        run_stage(rule, input, output, params, wildcards, log, write_article, list(input.tables), list(input.figures),
                  params.cfg, TEMPLATE_DIR, output)


R = PLAN.rules["article_pdf"]


rule article_pdf:
    # results/article.pdf: the article printed by headless Chromium (pqrep.printing)
    localrule: True
    input:
        markdown=rules.article.output.article,
        figures=R.inputs["figures"],
    output:
        **record_outputs(R),
    params:
        code=R.code,
    log:
        R.log,
    benchmark:
        R.benchmark
    run:
        run_stage(rule, input, output, params, wildcards, log, PLAN.rules[rule].call, input.markdown,
                  list(input.figures), output)

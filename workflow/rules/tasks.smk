# The learners on standard tasks of the field: every variant whose task is
# not the robot's is set beside the paper's robot in one table, its rows of
# the claims table and two figures.


if PLAN.task_variants:

    rule tasks:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary=expand(rules.variant_tables.output.summary, variant=PLAN.tasks_read),
            truths=expand(rules.ground_truth.output.truth, variant=[PLAN.truth_of[v["variant"]] for v in PLAN.tasks_spec()]),
        output:
            table=report("results/tables/tasks.csv", caption="../report/tasks.rst", category="Study tasks",
                         labels={"shows": "2 every task side by side"}),
            claims="results/tables/tasks_claims.csv",
            md="results/tables/tasks.md",
            prov="results/provenance/tables/tasks.csv.json",
        params:
            spec=PLAN.tasks_spec(),
            code=code("tasks"),
        log:
            "logs/tasks.log",
        benchmark:
            "results/benchmarks/tasks/tasks.tsv"
        conda:
            "../envs/pqrep.yaml"
        script:
            "../scripts/tasks.py"

    made(rules.tasks)


    rule tasks_figures:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary=expand(rules.variant_tables.output.summary, variant=PLAN.tasks_read),
            table=rules.tasks.output.table,
            claims=rules.tasks.output.claims,
        output:
            png=report("results/figures/tasks.png", caption="../report/tasks.rst", category="Study tasks",
                       labels={"shows": "1 return gap against episodes"}),
            pdf="results/figures/tasks.pdf",
            why_png=report("results/figures/tasks_why.png", caption="../report/tasks.rst", category="Study tasks",
                           labels={"shows": "3 where PQ wins and why not"}),
            why_pdf="results/figures/tasks_why.pdf",
            prov="results/provenance/figures/tasks.png.json",
        params:
            code=code("task_figures"),
        log:
            "logs/figures/tasks.log",
        benchmark:
            "results/benchmarks/tasks_figures/tasks_figures.tsv"
        conda:
            "../envs/pqrep.yaml"
        script:
            "../scripts/tasks_figures.py"

    made(rules.tasks_figures)

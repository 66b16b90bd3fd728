# The learners on standard tasks of the field: every variant whose task is
# not the robot's is set beside the paper's robot in one table, its rows of
# the claims table and two figures.
from pqrep.provenance import provenance_path
from pqrep.workflow.stages import lazy
from pqrep.workflow.stages.jobs import run_stage

task_figures_stage = lazy("task_figures")
tasks_stage = lazy("tasks")


if PLAN.task_variants:

    rule tasks:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary="results/tables/summary.csv",
            truths=[PLAN.truth_path(v["variant"]) for v in PLAN.tasks_spec()],
        output:
            table=report("results/tables/tasks.csv", caption="../report/tasks.rst", category="Study tasks",
                         labels={"shows": "2 every task side by side"}),
            claims="results/tables/tasks_claims.csv",
            md="results/tables/tasks.md",
            prov=provenance_path("results/tables/tasks.csv"),
        params:
            spec=PLAN.tasks_spec(),
            code=PLAN.code("tasks"),
        log:
            "logs/tasks.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, tasks_stage.tasks, input.summary,
                      input.truths, params.spec, output)

    rule tasks_figures:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary="results/tables/summary.csv",
            table="results/tables/tasks.csv",
            claims="results/tables/tasks_claims.csv",
        output:
            png=report("results/figures/tasks.png", caption="../report/tasks.rst", category="Study tasks",
                       labels={"shows": "1 return gap against episodes"}),
            pdf="results/figures/tasks.pdf",
            why_png=report("results/figures/tasks_why.png", caption="../report/tasks.rst", category="Study tasks",
                           labels={"shows": "3 where PQ wins and why not"}),
            why_pdf="results/figures/tasks_why.pdf",
            prov=provenance_path("results/figures/tasks.png"),
        params:
            code=PLAN.code("task_figures"),
        log:
            "logs/figures/tasks.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, task_figures_stage.tasks,
                      input.summary, input.table, input.claims, output)

# Issue 17: the learners on standard tasks of the field.  Every variant whose
# task is not the robot's (config/tasks.yaml: one family per task) is set
# beside the paper's robot in one table, its claims rows and two figures.
TASK_VARIANTS = [n for n, v in VARIANTS.items() if v["task"].get("name", "robot") != "robot"]
TASK_TABLES = ["results/tables/tasks_claims.csv"] if TASK_VARIANTS else []
TASKS_OUTPUTS = [f"results/{kind}/{name}" for kind, name in
                 (("tables", "tasks.csv"), ("tables", "tasks_claims.csv"), ("tables", "tasks.md"),
                  ("figures", "tasks.png"), ("figures", "tasks.pdf"), ("figures", "tasks_why.png"),
                  ("figures", "tasks_why.pdf"))] if TASK_VARIANTS else []


rule tasks:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary="results/tables/summary.csv",
        truths=[f"results/ground_truth/{n}.npz" for n in [C.PAPER, *TASK_VARIANTS]],
    output:
        table=report("results/tables/tasks.csv", caption="../report/tasks.rst", category="Tasks",
                     labels={"shows": "2 every task side by side"}),
        claims="results/tables/tasks_claims.csv",
        md="results/tables/tasks.md",
        png=report("results/figures/tasks.png", caption="../report/tasks.rst", category="Tasks",
                   labels={"shows": "1 return gap against episodes"}),
        pdf="results/figures/tasks.pdf",
        why_png=report("results/figures/tasks_why.png", caption="../report/tasks.rst", category="Tasks",
                       labels={"shows": "3 where PQ wins and why not"}),
        why_pdf="results/figures/tasks_why.pdf",
        prov=prov("results/tables/tasks.csv"),
    params:
        spec=tasks_spec,
        code=code("tasks_table.py", "figures.py", "task.py", "gym_tasks.py", "stages.py", "io.py"),
    log:
        "logs/tasks.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.tasks(input.summary, input.truths, params.spec, output)

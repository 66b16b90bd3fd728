# Ablation families declared in the config (ablations: <family>: variants:
# ...): each family gets a comparison figure, the same against compute and a
# table; a family that sweeps one parameter also gets its final metrics
# against the value, and one that changes the resolution its cost against the
# number of states.  In the report, each family sits under its study.
import re
from pqrep.provenance import provenance_path
from pqrep.workflow.stages import lazy
from pqrep.workflow.stages.jobs import run_stage

figures_stage = lazy("figures")


def rule_name(family):
    return re.sub(r"\W", "_", family)

# one rule of each kind per family, so that the report files it under its study


for family in PLAN.drawn:
    study = f"Study {PLAN.families[family].study}"

    rule:
        name:
            f"ablation_{rule_name(family)}"
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary="results/tables/summary.csv",
            metrics="results/tables/metrics.csv",
        output:
            png=report(f"results/figures/ablation_{family}.png", caption="../report/ablation.rst",
                       category=study, subcategory=family,
                       labels={"shows": "1 metrics against episodes"}),
            pdf=f"results/figures/ablation_{family}.pdf",
            table=report(f"results/tables/ablation_{family}.csv", caption="../report/ablation_table.rst",
                         category=study, subcategory=family,
                         labels={"shows": "5 table at the last checkpoint"}),
            compute_png=report(f"results/figures/compute_{family}.png", caption="../report/compute.rst",
                               category=study, subcategory=family,
                               labels={"shows": "2 value error against steps, backups, CPU seconds"}),
            compute_pdf=f"results/figures/compute_{family}.pdf",
            prov=provenance_path(f"results/figures/ablation_{family}.png"),
        params:
            spec=PLAN.ablation_spec(family),
            code=PLAN.code("figures"),
        log:
            f"logs/figures/ablation_{family}.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, figures_stage.ablation,
                      input.summary, input.metrics, params.spec, output)


for family in PLAN.sweeps:
    study = f"Study {PLAN.families[family].study}"

    rule:
        name:
            f"sweep_{rule_name(family)}"
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary="results/tables/summary.csv",
        output:
            png=report(f"results/figures/sweep_{family}.png", caption="../report/sweep.rst",
                       category=study, subcategory=family,
                       labels={"shows": "3 final metrics against the swept value"}),
            pdf=f"results/figures/sweep_{family}.pdf",
            prov=provenance_path(f"results/figures/sweep_{family}.png"),
        params:
            spec=PLAN.sweep_spec(family),
            code=PLAN.code("figures"),
        log:
            f"logs/figures/sweep_{family}.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, figures_stage.sweep, input.summary,
                      params.spec, output.png, output.pdf)


for family in PLAN.scales:
    study = f"Study {PLAN.families[family].study}"

    rule:
        name:
            f"scale_{rule_name(family)}"
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary="results/tables/summary.csv",
        output:
            png=report(f"results/figures/scale_{family}.png", caption="../report/scale.rst",
                       category=study, subcategory=family,
                       labels={"shows": "4 cost against the number of states"}),
            pdf=f"results/figures/scale_{family}.pdf",
            table=report(f"results/tables/scale_{family}.csv", caption="../report/scale_table.rst",
                         category=study, subcategory=family,
                         labels={"shows": "6 scale table"}),
            prov=provenance_path(f"results/figures/scale_{family}.png"),
        params:
            spec=PLAN.scale_spec(family),
            code=PLAN.code("figures"),
        log:
            f"logs/figures/scale_{family}.log",
        run:
            run_stage(rule, input, output, params, wildcards, log, figures_stage.scale, input.summary,
                      params.spec, output)

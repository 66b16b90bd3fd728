"""The reading search's stage: every reading judged on claims 1 to 6 (the
specification curves: stages.figures.readings)."""
from types import SimpleNamespace

import pandas as pd

from pqrep import artefacts
from pqrep.judge import readings as readings_judge
from pqrep.workflow.stages.tables import load_summary


def reading_variants(plan: dict) -> pd.DataFrame:
    """variant, algo and, per run decision, the option its runs were made
    with (empty where the learner ignores the decision: readings with several
    of its options share the runs)."""
    decisions = plan["run_decisions"]
    pairs = list(zip(plan["readings"], plan["assignment"]))
    used = {}
    for reading, chosen in pairs:
        for algo, variant in chosen.items():
            used.setdefault((variant, algo), reading)
    skip = readings_judge.ignored(plan["readings"], plan["assignment"], decisions)
    rows = [{"variant": variant, "algo": algo, **{d: "" if d in skip[algo] else r[d] for d in decisions}}
            for (variant, algo), r in used.items()]
    return pd.DataFrame(rows, columns=["variant", "algo", *decisions])


def readings(summary_path: str, plan: dict, out: SimpleNamespace) -> None:
    """docs/method.md, "Readings": every claim judged under each of its readings (`out.table`), what
    decides them (`out.summary`, `out.md`, `out.shares`) and the run setting
    each learner's runs belong to (`out.variants`).  `plan`: readings, assignment (see
    config.reading_plan), run_decisions, decisions (all, measures last),
    measures (decision -> option -> metric), stated (decision -> the options
    the paper's text states), default (decision -> the default's option)."""
    summary = load_summary(summary_path)
    table = readings_judge.judge(summary, plan["readings"], plan["assignment"], plan["measures"],
                                 plan["run_decisions"], plan["stated"], plan["default"])
    words = {cid: w for cid, _, w, _ in readings_judge.PAPER_CLAIMS}
    brief, shares = readings_judge.summary_table(table, plan["decisions"], words, plan["states"])
    artefacts.save_csv(out.table, table)
    artefacts.save_csv(out.summary, brief)
    artefacts.save_csv(out.shares, shares)
    artefacts.save_text(out.md, readings_judge.markdown(brief))
    artefacts.save_text(out.landing, brief.drop(columns=["the paper claims"]).to_html(index=False, border=0))
    artefacts.save_csv(out.variants, reading_variants(plan))
    artefacts.save_csv(out.best, readings_judge.best_readings(table, plan["readings"], plan["stated"]))

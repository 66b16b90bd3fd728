"""The diagnosis stage: why Q(λ) learns so few states and how far each
learner's values are on the states both learned (claims 2 and 3)."""
from types import SimpleNamespace

import pandas as pd

from pqrep import artefacts
from pqrep.judge.paper import HALF_EPISODE, PAPER_ALGOS, stat
from pqrep.layout import PAPER, RUN_KEYS, TRUTH_KEYS
from pqrep.measure import diagnosis as diag
from pqrep.plots.diagnosis import diagnosis_figure
from pqrep.plots.style import DRAWING, save
from pqrep.workflow.stages.tables import load_summary


def diagnosis(summary_path: str, truth_path: str, spec: dict, out: SimpleNamespace) -> None:
    """`out.table` (diagnosis.csv: episodes, outcomes, visits per learner,
    regime and checkpoint), `out.both` (both_learned.csv), `out.outside`
    (diagnosis_outside.csv: the variants outside the paper's text beside the
    paper's Q(λ)), `out.md` (the three as Markdown), `out.png`, `out.pdf`.
    `spec`: runs ("regime/algo" -> its seeds' run paths), algos, regimes,
    outside (variant names), states."""
    summary = load_summary(summary_path)
    truth = artefacts.load_npz(truth_path, TRUTH_KEYS)
    table = diag.episodes_table(summary, PAPER, spec["regimes"], spec["algos"], spec["states"])
    both = both_table(summary, truth, spec)
    outside = diag.outside_table(summary, spec["outside"], PAPER, "self", "qlambda", HALF_EPISODE, spec["states"])
    artefacts.save_csv(out.table, table)
    artefacts.save_csv(out.both, both)
    artefacts.save_csv(out.outside, outside)
    artefacts.save_text(out.md, markdown(table, both, outside))
    with DRAWING:
        save(diagnosis_figure(table, "How the paper's learners explore: episodes, outcomes, states visited"),
             out.png, out.pdf)


def both_table(summary: pd.DataFrame, truth: dict, spec: dict) -> pd.DataFrame:
    """both_learned.csv: per regime and checkpoint, the errors over the states
    both learners learned, beside each one's own (value_error) and signed error."""
    rows = []
    for regime in spec["regimes"]:
        paths = [spec["runs"].get(f"{regime}/{a}") for a in PAPER_ALGOS]  # PQ's, then Q(λ)'s
        if None in paths:
            continue
        runs = [[artefacts.load_npz(p, RUN_KEYS) for p in seeds] for seeds in paths]
        for row in diag.both_learned(*runs, truth["Q"], truth["terminal"]):
            e = row["episode"]

            def mean(algo, metric, regime=regime, e=e):
                got = stat(summary, regime, algo, metric, e)
                return got[0] if got else float("nan")

            rows.append({"regime": regime, **row, "pq_error": mean("pq", "value_error"),
                         "qlambda_error": mean("qlambda", "value_error"),
                         "pq_signed": mean("pq", "value_error_signed"),
                         "qlambda_signed": mean("qlambda", "value_error_signed")})
    return pd.DataFrame(rows, columns=list(diag.BOTH_COLUMNS))


def _pct(x: float) -> str:
    return "" if pd.isna(x) else f"{100 * x:.1f}%"


def markdown(table: pd.DataFrame, both: pd.DataFrame, outside: pd.DataFrame) -> str:
    """The three tables as Markdown, percentages to one decimal."""
    lines = ["| regime | learner | checkpoint | episodes since the last | mean length (steps) | success | failure | "
             "cut | trace cuts per episode | states visited | states learned |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in table.itertuples():
        lines.append(f"| {r.regime} | {r.algo} | {r.episode:,} | {r.episodes:,} | {r.episode_length:.1f} | "
                     f"{_pct(r.success_share)} | {_pct(r.failure_share)} | {_pct(r.cut_share)} | "
                     f"{r.trace_cuts_per_episode:.2f} | {_pct(r.visited_share)} | {_pct(r.learned_share)} |")
    lines += ["", "| regime | checkpoint | states both learned | PQ's error there | Q(λ)'s error there | "
              "PQ's error (own states) | Q(λ)'s error (own states) | PQ's signed error | Q(λ)'s signed error |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in both.itertuples():
        lines.append(f"| {r.regime} | {r.episode:,} | {_pct(r.both_learned_share)} | {_pct(r.pq_error_both)} | "
                     f"{_pct(r.qlambda_error_both)} | {_pct(r.pq_error)} | {_pct(r.qlambda_error)} | "
                     f"{_pct(r.pq_signed)} | {_pct(r.qlambda_signed)} |")
    lines += ["", "| variant (outside the paper's text) | checkpoint | Q(λ)'s states learned [95% CI] | mean length | "
              "success | failure | states visited |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in outside.itertuples():
        lines.append(f"| {r.variant} | {r.episode:,} | {_pct(r.learned_share)} [{_pct(r.learned_low)}, "
                     f"{_pct(r.learned_high)}] | {r.episode_length:.1f} | {_pct(r.success_share)} | "
                     f"{_pct(r.failure_share)} | {_pct(r.visited_share)} |")
    return "\n".join(lines) + "\n"

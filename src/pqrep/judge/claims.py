"""The claims table: the paper's claims (judge.paper) and those of every
study the config runs (judge.beyond, judge.tasks) beside what was measured,
as CSV, Markdown and HTML."""
from collections.abc import Sequence
from html import escape

import pandas as pd

from pqrep.judge import beyond, paper, statements
from pqrep.judge import tasks as task_judge
from pqrep.judge.verdicts import COLOURS
from pqrep.layout import PAPER

COLUMNS = ("id", "figure", "claim", "episode", "measured", "verdict", "rule", "sentence", "fair")
# every claim's record, by id: the paper's (1-6), beyond it (7-11), the standard tasks' (12, 13),
# the paper's other statements (14-19)
RECORDS = dict(sorted({**paper.CLAIMS, **beyond.CLAIMS, **task_judge.CLAIMS, **statements.CLAIMS}.items()))
CLAIMS = [(c.id, c.figure, c.words, c.judge) for c in RECORDS.values()]
# always judged: they read the paper variant alone, which every config runs
PAPER_IDS = set(paper.CLAIMS) | set(statements.ALWAYS)
# claim id -> what the config tells it to compare ("variant" or "variants")
TOLD = {c.id: c.told for c in RECORDS.values() if c.told}
TASK_IDS = set(task_judge.CLAIMS)  # judged from tasks_claims.csv, not summary.csv


def inputs(summary: pd.DataFrame, declared: dict) -> pd.DataFrame:
    """The rows of the summary the claims read: the paper variant's, those of
    the variants each declared claim compares, and prioritized sweeping
    without its cap (reported beside claim 7).  The claims stage judges these
    rows alone and writes them beside the claims (claims_inputs.csv), so the
    table can be judged again from the published files."""
    names = {PAPER, beyond.UNCAPPED}
    for told in declared.values():
        names |= {told["variant"]} if told.get("variant") else set()
        names |= set(told.get("variants") or [])
    return summary[summary.variant.isin(names)].reset_index(drop=True)


def table(summary: pd.DataFrame, states: int, declared: dict, tasks: pd.DataFrame | None = None,
          readings: pd.DataFrame | None = None) -> pd.DataFrame:
    """The claims table: claims 1 to 6, then each claim the config's studies
    declare.  `declared`: claim id -> what it compares (the config's
    `claims:`, with the family of its variants; see plan.claims); `states`:
    variant -> its number of states (the scale claim needs them); `tasks`:
    tasks_claims.csv when the config runs standard tasks; `readings`:
    readings_summary.csv when it runs a reading search, which adds, for claims
    1 to 6, how many readings each holds under and the reading closest to the
    paper's figure."""
    rows = []
    for cid, figure, words, judge in CLAIMS:
        if cid not in PAPER_IDS and cid not in declared:
            continue
        names = declared.get(cid, {})
        episode, measured, verdict, rule = judge(tasks) if cid in TASK_IDS else judge(summary, states, names)
        record = RECORDS[cid]
        rows.append({"id": cid, "figure": figure.format(**names), "claim": words,
                     "episode": "" if episode is None else int(episode),
                     "measured": measured, "verdict": verdict, "rule": rule,
                     "sentence": _told(record.sentence, names), "fair": _told(record.fair, names)})
    frame = pd.DataFrame(rows, columns=list(COLUMNS))
    if readings is not None:
        by_claim = readings.set_index("claim")
        frame["readings"] = [
            f"holds under {r['holds']} of {r['readings']} ({r['partly']} partly)" if cid in by_claim.index else ""
            for cid in frame.id for r in [by_claim.loc[cid] if cid in by_claim.index else None]]
        frame["closest reading"] = [by_claim.loc[cid, READING_CLOSEST] if cid in by_claim.index else ""
                                    for cid in frame.id]
    return frame


def _told(text: str, names: dict) -> str:
    """A record's text with the variants the config tells it (as its rule)."""
    told = {k: ", ".join(v) if isinstance(v, list) else v for k, v in names.items()}
    return text.format(**told) if "{" in text and names else text


READING_CLOSEST = "the reading closest to the paper's figure"


def markdown(claims: pd.DataFrame) -> str:
    extra = "readings" in claims.columns  # a reading search's counts
    lines = ["| # | figure | the paper claims | episode | we measured (mean [95% CI]) | verdict | rule |"
             + (" readings | closest reading |" if extra else ""),
             "| --- | --- | --- | --- | --- | --- | --- |" + (" --- | --- |" if extra else "")]
    for r in claims.to_dict("records"):
        lines.append(f"| {r['id']} | {r['figure']} | {r['claim']} | {r['episode']} | {r['measured']} | "
                     f"**{r['verdict']}** | {r['rule']} |"
                     + (f" {r['readings']} | {r['closest reading']} |" if extra else ""))
    return "\n".join(lines) + "\n"


def _badge(verdict):
    return (f'<span class="verdict" style="background:{COLOURS.get(verdict, "#57606a")};'
            f'color:#fff;border-radius:4px;padding:1px 6px;white-space:nowrap">{escape(verdict)}</span>')


def html(claims: pd.DataFrame, columns: Sequence[str] = COLUMNS) -> str:
    """The claims as an HTML table (a fragment), each verdict a coloured badge."""
    names = {"id": "#", "figure": "figure", "claim": "the paper claims", "episode": "episode",
             "measured": "we measured (mean [95% CI])", "verdict": "verdict", "rule": "rule",
             "readings": "readings", "closest reading": "the reading closest to the paper",
             "sentence": "the paper's sentence", "fair": "why the rule is fair to it"}
    cell = 'style="border-bottom:1px solid #d0d7de;padding:4px 6px;vertical-align:top;text-align:left"'
    head = "".join(f"<th {cell}>{names[c]}</th>" for c in columns)
    rows = []
    for r in claims.to_dict("records"):
        cells = "".join(f"<td {cell}>{_badge(r[c]) if c == 'verdict' else escape(str(r[c]))}</td>"
                        for c in columns)
        rows.append(f'<tr class="claim" data-verdict="{escape(r["verdict"])}">{cells}</tr>')
    return (f'<table class="claims" style="border-collapse:collapse;font-size:13px">'
            f"<thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>\n")


def html_page(claims: pd.DataFrame, title: str) -> str:
    """A standalone page of the whole table, for the report's Claims category."""
    return (f'<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>{escape(title)}</title></head>'
            f'<body style="font-family:sans-serif;background:#fff;color:#1f2328;margin:16px">'
            f"<h1 style='font-size:18px'>{escape(title)}</h1>{html(claims, tuple(claims.columns))}"
            "</body></html>\n")


SEEDS_COLUMNS = ("id", "claim", "seeds", "verdict", "measured", "paper's seeds", "verdict over them", "changed")


def more_seeds(summary: pd.DataFrame, claims: pd.DataFrame, variant: str, states: dict) -> pd.DataFrame:
    """The claims of PAPER_IDS judged on `variant`'s rows relabelled as the
    paper variant's (its settings are the paper's, its seeds more), beside
    their verdicts in `claims` (the paper's seeds)."""
    rows = summary[summary.variant == variant].assign(variant=paper.PAPER)
    if rows.empty:
        raise ValueError(f"summary.csv has no rows of variant {variant!r} (more_seeds)")
    n = int(rows[rows.metric == "pct_learned"]["n"].max())
    paper_rows = summary[(summary.variant == paper.PAPER) & (summary.metric == "pct_learned")]
    paper_n = int(paper_rows["n"].max()) if len(paper_rows) else ""
    before = claims.set_index("id")
    out = []
    for cid in sorted(PAPER_IDS):
        _, measured, verdict, _ = RECORDS[cid].judge(rows, {paper.PAPER: states.get(variant)}, {})
        was = before.loc[cid, "verdict"] if cid in before.index else ""
        out.append({"id": cid, "claim": RECORDS[cid].words, "seeds": n, "verdict": verdict, "measured": measured,
                    "paper's seeds": paper_n, "verdict over them": was,
                    "changed": bool(was) and was != verdict})
    return pd.DataFrame(out, columns=list(SEEDS_COLUMNS))


def seeds_markdown(table: pd.DataFrame) -> str:
    lines = ["| # | the paper claims | verdict over the paper's seeds | verdict over more seeds | seeds | "
             "measured over them | changed |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in table.to_dict("records"):
        lines.append(f"| {r['id']} | {r['claim']} | {r['verdict over them']} | **{r['verdict']}** | {r['seeds']} | "
                     f"{r['measured']} | {'yes' if r['changed'] else 'no'} |")
    return "\n".join(lines) + "\n"

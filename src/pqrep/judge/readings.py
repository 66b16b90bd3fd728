"""Claims 1 to 6 judged under every reading of a search (docs/method.md, "Readings"), by the
claims table's own functions, and what decides them.

A reading's summary is the rows of the variants its learners read, labelled as
the paper variant's (and its `error` measure put in value_error's place), so
judge.paper judges it exactly as it judges the paper's runs: one code path.
"""
import math

import numpy as np
import pandas as pd

from pqrep.judge import paper
from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED
from pqrep.layout import PAPER

PAPER_CLAIMS = paper.PAPER_CLAIMS
TABLE_COLUMNS = ("reading", "claim", "episode", "statistic", "low", "high", "steps", "measured", "verdict")
# whose experience each claim's statistic is about: (regime, learner) of its steps column
EXPERIENCE = {1: ("self", "pq"), 2: ("self", "qlambda"), 3: ("self", "pq"), 4: ("self", "pq"),
              5: ("directed", "pq"), 6: ("self", "pq")}


def reading_summary(by_setting: dict, chosen: dict, error_metric: str) -> pd.DataFrame:
    """The summary rows one reading's claims read: for each learner the rows of
    the variant `chosen[algo]`, relabelled as the paper's; `error_metric`'s rows
    stand in for value_error."""
    parts = []
    for algo, variant in chosen.items():
        rows = by_setting.get((variant, algo))
        if rows is None:
            continue
        error = rows[rows.metric == error_metric].assign(metric="value_error")
        parts += [rows[rows.metric != "value_error"], error]
    return pd.concat(parts, ignore_index=True).assign(variant=PAPER)


def _mean(s):
    return (s[0], s[1], s[2]) if s else (math.nan, math.nan, math.nan)


def statistic(cid: int, summary: pd.DataFrame, episode: int) -> tuple[float, float, float]:
    """(statistic, low, high): the number claim `cid`'s verdict turns on, with
    its 95% interval: claims 1, 2: the learner's share of learned states; 3, 5:
    PQ's value error; 4: PQ's optimal accuracy less Q(lambda)'s; 6: decreases
    per backup of PQ."""
    if episode is None or episode == "":
        return math.nan, math.nan, math.nan
    if cid in (1, 2):
        return _mean(paper.stat(summary, "self", "pq" if cid == 1 else "qlambda", "pct_learned", episode))
    if cid in (3, 5):
        return _mean(paper.stat(summary, "self" if cid == 3 else "directed", "pq", "value_error", episode))
    if cid == 4:
        pq, ql = (paper.stat(summary, "self", a, "acc_optimal", episode) for a in ("pq", "qlambda"))
        if not pq or not ql:
            return math.nan, math.nan, math.nan
        return pq[0] - ql[0], pq[1] - ql[2], pq[2] - ql[1]
    dec = [paper.stat(summary, r, "pq", "decreases", episode) for r in ("self", "directed")]
    back = [paper.stat(summary, r, "pq", "backups", episode) for r in ("self", "directed")]
    if not all(dec) or not all(back):
        return math.nan, math.nan, math.nan
    return sum(d[0] for d in dec) / sum(b[0] for b in back), math.nan, math.nan


THRESHOLDS = paper.THRESHOLDS  # each claim's, from its own rule


def by_setting(frame: pd.DataFrame) -> dict[tuple[str, str], pd.DataFrame]:
    """(variant, algo) -> its rows: found once for every reading."""
    return {key: rows for key, rows in frame.groupby(["variant", "algo"], sort=False)}


def error_metric(reading: dict, measures: dict) -> str:
    """The metric a reading takes for value_error: its measure decision's
    option, as the config declares it (readings.measures), else value_error."""
    for decision, options in measures.items():
        if decision in reading:
            return options[reading[decision]]
    return "value_error"


def judge(summary: pd.DataFrame, readings: list[dict], assignment: dict, measures: dict) -> pd.DataFrame:
    """One row per (reading, claim): TABLE_COLUMNS, plus the reading's options.
    `measures`: the search's readings.measures (decision -> option -> metric)."""
    by_setting_ = by_setting(summary)
    rows = []
    for k, (reading, chosen) in enumerate(zip(readings, assignment)):
        s = reading_summary(by_setting_, chosen, error_metric(reading, measures))
        for cid, _, _, claim in PAPER_CLAIMS:
            episode, measured, verdict, _ = claim(s, {}, {})
            stat, low, high = statistic(cid, s, episode)
            steps = paper.stat(s, *EXPERIENCE[cid], "steps", episode) if episode else None
            rows.append({**reading, "reading": k, "claim": cid, "episode": episode,
                         "statistic": stat, "low": low, "high": high,
                         "steps": steps[0] if steps else math.nan,
                         "measured": measured, "verdict": verdict})
    return pd.DataFrame(rows, columns=[*readings[0], *TABLE_COLUMNS])


def shares(table: pd.DataFrame, decisions: dict) -> pd.DataFrame:
    """Per claim, decision and option: the share of readings under which the
    claim holds, and the decision's share of the statistic's variance (sum of
    squares of its options' means about the grand mean, over the total: a
    main-effect decomposition of the full factorial)."""
    rows = []
    for cid, t in table.groupby("claim"):
        x = t.statistic.to_numpy(dtype=float)
        ok = ~np.isnan(x)
        total = float(((x[ok] - x[ok].mean()) ** 2).sum()) if ok.any() else 0.0
        for d in decisions:
            for option, g in t.groupby(d, sort=False):
                rows.append({"claim": cid, "decision": d, "option": option, "readings": len(g),
                             "holds": float((g.verdict == HOLDS).mean()),
                             "partly": float((g.verdict == PARTLY).mean())})
            means = t[ok].groupby(d).statistic.agg(["mean", "size"])
            between = float((means["size"] * (means["mean"] - x[ok].mean()) ** 2).sum()) if ok.any() else 0.0
            for r in rows[-t[d].nunique():]:
                r["variance_share"] = between / total if total > 0 else 0.0
    return pd.DataFrame(rows)


def why_none(cid: int, t: pd.DataFrame, states: int) -> str:
    """For a claim that holds under no reading: why, in one measured sentence
    (empty where the config measures no statistic for it)."""
    if t.statistic.isna().all():
        return ""
    if cid == 2:
        steps = float(t.steps.max())
        return (f"by episode {int(t.episode.iloc[0]):,} Q(λ) took at most {steps:,.0f} environment steps "
                f"(mean over seeds) under any reading: even if each step had taught it a new state, it could "
                f"have learned at most {min(steps / states, 1):.0%} of the {states:,} states")
    if cid == 6:
        return (f"under every reading some write lowers a value whose Q* > 0: at least "
                f"{100 * float(t.statistic.min()):.3f}% of PQ's backups")
    return f"its statistic ranges from {float(t.statistic.min()):.3g} to {float(t.statistic.max()):.3g}"


def summary_table(table: pd.DataFrame, decisions: dict, paper_words: dict,
                  states: int) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per claim: readings that hold / partly / do not, the decision that
    matters most (its share of the statistic's variance), the first reading
    under which the claim holds, the reading whose statistic is closest to
    the paper's figure (the middle of THRESHOLDS) and, for a claim that holds
    under none, why (`states`: the task's number of states); and the shares
    (see shares)."""
    sh = shares(table, decisions)
    rows = []
    for cid, t in table.groupby("claim"):
        s = sh[sh.claim == cid]
        top = s.groupby("decision").variance_share.first().sort_values(ascending=False)
        held = t[t.verdict == HOLDS]
        best = held.iloc[0] if len(held) else None
        distance = (t.statistic - np.mean(THRESHOLDS[cid])).abs()
        closest = t.loc[distance.idxmin()] if distance.notna().any() else None
        rows.append({"claim": cid, "the paper claims": paper_words[cid], "readings": len(t),
                     "holds": int((t.verdict == HOLDS).sum()),
                     "partly": int((t.verdict == PARTLY).sum()),
                     "does not hold": int((t.verdict == FAILS).sum()),
                     "not measured": int((t.verdict == UNMEASURED).sum()),
                     "decision that matters most": f"{top.index[0]} ({100 * top.iloc[0]:.0f}% of the variance)"
                     if len(top) else "",
                     "a reading under which it holds":
                     ", ".join(f"{d}={best[d]}" for d in decisions) if len(held) else "",
                     "the reading closest to the paper's figure":
                     ", ".join(f"{d}={closest[d]}" for d in decisions)
                     + f" (statistic {closest.statistic:.3g}, {closest.verdict})" if closest is not None else "",
                     "why it holds under none": "" if len(held) else why_none(cid, t, states)})
    return pd.DataFrame(rows), sh


def markdown(frame: pd.DataFrame) -> str:
    """A table as Markdown, every cell as text."""
    lines = ["| " + " | ".join(frame.columns) + " |", "|" + " --- |" * len(frame.columns)]
    lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in frame.itertuples(index=False)]
    return "\n".join(lines) + "\n"

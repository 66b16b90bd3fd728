"""Claims 1 to 6 judged under every reading of a search (docs/method.md, "Readings"), by the
claims table's own functions, and what decides them.  Each claim is counted
over its own readings: the distinct options of the decisions that change
what it reads (its record's learners and metrics), found from the plan.

A reading's summary is the rows of the variants its learners read, labelled as
the paper variant's (and each measure decision's metric put in the place of
the metric it stands in for: `error` in value_error's, `semi` in
acc_semi's), so judge.paper judges it exactly as it judges the paper's runs:
one code path.
"""
import math

import numpy as np
import pandas as pd

from pqrep.judge import paper
from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED
from pqrep.layout import PAPER

PAPER_CLAIMS = paper.PAPER_CLAIMS
CLAIMS = paper.CLAIMS
TABLE_COLUMNS = ("reading", "claim", "episode", "statistic", "low", "high", "steps", "measured", "verdict",
                 "consistent", "default")
ANY = ""  # a decision a claim does not depend on: its cell in the claim's rows


def reading_summary(by_setting: dict, chosen: dict, metrics: dict[str, str]) -> pd.DataFrame:
    """The summary rows one reading's claims read: for each learner the rows of
    the variant `chosen[algo]`, relabelled as the paper's; `metrics`: the
    metric each measure decision stands in for -> the one the reading takes
    (its rows put in that metric's place)."""
    parts = []
    for algo, variant in chosen.items():
        rows = by_setting.get((variant, algo))
        if rows is None:
            continue
        parts.append(rows[~rows.metric.isin(metrics)])
        parts += [rows[rows.metric == taken].assign(metric=stand_in) for stand_in, taken in metrics.items()]
    return pd.concat(parts, ignore_index=True).assign(variant=PAPER)


def statistic(cid: int, summary: pd.DataFrame, episode: int | None) -> tuple[float, float, float]:
    """(statistic, low, high): the number claim `cid`'s verdict turns on, with
    its 95% interval (its record's `statistic`; NaN where not measured)."""
    if episode is None or episode == "":
        return math.nan, math.nan, math.nan
    return CLAIMS[cid].statistic(summary, episode)


THRESHOLDS = paper.THRESHOLDS  # each claim's, from its record


def by_setting(frame: pd.DataFrame) -> dict[tuple[str, str], pd.DataFrame]:
    """(variant, algo) -> its rows: found once for every reading."""
    return {key: rows for key, rows in frame.groupby(["variant", "algo"], sort=False)}


def stand_in(options: dict) -> str:
    """The metric a measure decision stands in for: its first option's (the
    default reading's), e.g. value_error for `error`."""
    return next(iter(options.values()))


def measured_metrics(reading: dict, measures: dict) -> dict[str, str]:
    """Each measure decision's stand-in metric -> the metric this reading's
    option names (readings.measures)."""
    return {stand_in(options): options[reading[d]] for d, options in measures.items() if d in reading}


def ignored(readings: list[dict], assignment: list[dict], run_decisions: list[str]) -> dict[str, set[str]]:
    """learner -> the run decisions it ignores: readings that differ in such a
    decision alone always share that learner's runs (found from the plan's
    assignment, not kept by hand)."""
    out = {}
    for algo in {a for chosen in assignment for a in chosen}:
        out[algo] = set()
        for d in run_decisions:
            runs = {}
            for reading, chosen in zip(readings, assignment):
                runs.setdefault(tuple(reading[x] for x in reading if x != d), set()).add(chosen.get(algo))
            if all(len(v) == 1 for v in runs.values()):
                out[algo].add(d)
    return out


def depends_on(cid: int, ignores: dict[str, set[str]], run_decisions: list[str], measures: dict) -> list[str]:
    """The decisions that change claim `cid`'s verdict: the run decisions one
    of the learners it reads does not ignore, and the measure decisions when
    it reads the metric they stand in for."""
    claim = CLAIMS[cid]
    out = [d for d in run_decisions if any(d not in ignores.get(a, set(run_decisions)) for a in claim.learners)]
    return out + [d for d, options in measures.items() if stand_in(options) in claim.metrics]


def consistent(reading: dict, stated: dict) -> bool:
    """Takes, for every decision it has, an option the paper's text allows
    (`stated`: decision -> the options its text states; a decision not there
    is open, every option consistent)."""
    return all(o == ANY or d not in stated or o in stated[d] for d, o in reading.items())


def judge(summary: pd.DataFrame, readings: list[dict], assignment: list[dict], measures: dict,
          run_decisions: list[str], stated: dict, default: dict) -> pd.DataFrame:
    """One row per claim and reading of that claim (the distinct options of the
    decisions it depends on; the others are ANY): the options, then
    TABLE_COLUMNS (`reading`: the first full reading with those options).
    Every full reading is judged, and readings that differ only in decisions
    a claim does not depend on must judge it alike (else RuntimeError: the
    dependence would be wrong).  `stated`: decision -> the options the
    paper's text states; `default`: decision -> the default reading's option."""
    by_setting_ = by_setting(summary)
    ignores = ignored(readings, assignment, run_decisions)
    keep = {cid: depends_on(cid, ignores, run_decisions, measures) for cid in CLAIMS}
    rows, seen = [], {}
    for k, (reading, chosen) in enumerate(zip(readings, assignment)):
        s = reading_summary(by_setting_, chosen, measured_metrics(reading, measures))
        for cid, claim in CLAIMS.items():
            episode, measured, verdict, _ = claim.judge(s, {}, {})
            stat, low, high = statistic(cid, s, episode)
            options = {d: (o if d in keep[cid] else ANY) for d, o in reading.items()}
            key = (cid, tuple(options.values()))
            if key in seen:
                if seen[key][1:] != (measured, verdict):
                    raise RuntimeError(f"readings: claim {cid} differs between readings {seen[key][0]} and {k}, "
                                        "which differ only in decisions it is taken not to depend on")
                continue
            seen[key] = (k, measured, verdict)
            steps = paper.stat(s, *claim.experience, "steps", episode) if episode else None
            rows.append({**options, "reading": k, "claim": cid, "episode": episode,
                         "statistic": stat, "low": low, "high": high,
                         "steps": steps[0] if steps else math.nan, "measured": measured, "verdict": verdict,
                         "consistent": consistent(options, stated),
                         "default": all(o in (ANY, default[d]) for d, o in options.items())})
    table = pd.DataFrame(rows, columns=[*readings[0], *TABLE_COLUMNS])
    return table.sort_values(["claim", "reading"], kind="stable").reset_index(drop=True)


def held_by_reading(table: pd.DataFrame, readings: list[dict]) -> pd.Series:
    """Full reading index -> how many claims hold under it (each claim read at
    its own row for that reading's options)."""
    lookups = []
    for _, t in table.groupby("claim"):
        names = claim_decisions(t, list(readings[0]))
        lookups.append((names, {tuple(r[:-1]): r[-1] for r in t[[*names, "verdict"]].itertuples(index=False)}))
    return pd.Series([sum(found.get(tuple(reading[d] for d in names)) == HOLDS for names, found in lookups)
                      for reading in readings], name="holds")


BEST_COLUMNS = ("which", "reading", "name", "holds", "claims", "consistent")


def best_readings(table: pd.DataFrame, readings: list[dict], stated: dict) -> pd.DataFrame:
    """The reading that holds the most of claims 1 to 6 (the first such), and
    the one among those consistent with the paper's text: its index, its
    options in words, how many claims it holds (only `holds` counts) and
    whether it is consistent."""
    held = held_by_reading(table, readings)
    fits = pd.Series([consistent(r, stated) for r in readings])
    rows = []
    for which, pool in (("all readings", held), ("consistent with the text", held[fits])):
        if pool.empty:
            continue
        k = int(pool.idxmax())
        rows.append({"which": which, "reading": k, "name": ", ".join(f"{d} {o}" for d, o in readings[k].items()),
                     "holds": int(held[k]), "claims": len(CLAIMS), "consistent": bool(fits[k])})
    return pd.DataFrame(rows, columns=list(BEST_COLUMNS))


def claim_decisions(t: pd.DataFrame, decisions: list[str]) -> list[str]:
    """The decisions a claim's rows take options of (the others are ANY)."""
    return [d for d in decisions if (t[d].astype(str) != ANY).any()]


def shares(table: pd.DataFrame, decisions: list[str]) -> pd.DataFrame:
    """Per claim, decision it depends on, and option: the share of the
    claim's readings under which it holds, and the decision's share of the
    statistic's variance (sum of squares of its options' means about the
    grand mean, over the total: a main-effect decomposition of the full
    factorial of the claim's decisions)."""
    rows = []
    for cid, t in table.groupby("claim"):
        x = t.statistic.to_numpy(dtype=float)
        ok = ~np.isnan(x)
        total = float(((x[ok] - x[ok].mean()) ** 2).sum()) if ok.any() else 0.0
        for d in claim_decisions(t, decisions):
            for option, g in t.groupby(d, sort=False):
                rows.append({"claim": cid, "decision": d, "option": option, "readings": len(g),
                             "holds": float((g.verdict == HOLDS).mean()),
                             "partly": float((g.verdict == PARTLY).mean())})
            means = t[ok].groupby(d).statistic.agg(["mean", "size"])
            between = float((means["size"] * (means["mean"] - x[ok].mean()) ** 2).sum()) if ok.any() else 0.0
            for r in rows[-t[d].nunique():]:
                r["variance_share"] = between / total if total > 0 else 0.0
    return pd.DataFrame(rows, columns=["claim", "decision", "option", "readings", "holds", "partly",
                                       "variance_share"])


def why_none(cid: int, t: pd.DataFrame, states: int) -> str:
    """For a claim that holds under no reading: what its rule's numbers say
    under the reading that comes nearest, in one measured sentence (empty
    where the config measures no statistic for it)."""
    if t.statistic.isna().all():
        return ""
    claim = CLAIMS[cid]
    lo, hi = float(t.statistic.min()), float(t.statistic.max())
    if cid == 2:
        steps = float(t.steps.max())
        bound = min(steps / states, 1)
        because = ("so too few steps rule it out" if bound < paper.HALF[0] else
                   "so the steps alone do not rule it out")
        return (f"under every reading Q(λ) had learned at most {100 * hi:.1f}% of the states by episode "
                f"{int(t.episode.iloc[0]):,} (the rule asks {paper.percent(paper.HALF[0])}-"
                f"{paper.percent(paper.HALF[1])}); it took at most {steps:,.0f} environment steps (mean over "
                f"seeds), enough to visit at most {bound:.0%} of the {states:,} states, {because}")
    if cid == 6 and lo > 0:
        return (f"under every reading some write lowers a value whose Q* > 0: at least "
                f"{100 * lo:.3f}% of PQ's backups (the rule holds only at none)")
    if cid == 6:  # the statistic counts lowering writes alone: where there are none, an overshoot broke it
        return ("under every reading without a lowering write some write lifts a value whose Q* > 0 above its "
                "optimum (the rule holds only at neither)")
    return (f"its statistic ({claim.statistic_label.replace(chr(10), ' ')}) ranges from {100 * lo:.1f} to "
            f"{100 * hi:.1f} over its readings")


def _options(row: pd.Series, names: list[str]) -> str:
    return ", ".join(f"{d}={row[d]}" for d in names)


def summary_table(table: pd.DataFrame, decisions: list[str], paper_words: dict,
                  states: int) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per claim, over its own readings: the decisions it depends on; readings
    that hold / partly / do not; the verdict under the default reading; the
    readings consistent with the paper's text and how many of them hold; the
    decision that matters most (its share of the statistic's variance); the
    first reading under which the claim holds; the reading whose statistic is
    closest to the middle of its rule's thresholds; and, for a claim that
    holds under none, why (`states`: the task's number of states).  Also the
    shares (see shares)."""
    sh = shares(table, decisions)
    rows = []
    for cid, t in table.groupby("claim"):
        names = claim_decisions(t, decisions)
        s = sh[sh.claim == cid]
        top = s.groupby("decision").variance_share.first().sort_values(ascending=False)
        held = t[t.verdict == HOLDS]
        best = held.iloc[0] if len(held) else None
        distance = (t.statistic - np.mean(THRESHOLDS[cid])).abs()
        closest = t.loc[distance.idxmin()] if distance.notna().any() else None
        default = t[t["default"].astype(bool)]
        text = t[t["consistent"].astype(bool)]
        rows.append({"claim": cid, "the paper claims": paper_words[cid], "decisions": " ".join(names),
                     "readings": len(t),
                     "holds": int((t.verdict == HOLDS).sum()),
                     "partly": int((t.verdict == PARTLY).sum()),
                     "does not hold": int((t.verdict == FAILS).sum()),
                     "not measured": int((t.verdict == UNMEASURED).sum()),
                     "default verdict": default.verdict.iloc[0] if len(default) else "",
                     "consistent readings": len(text),
                     "consistent holds": int((text.verdict == HOLDS).sum()),
                     "consistent partly": int((text.verdict == PARTLY).sum()),
                     "decision that matters most": f"{top.index[0]} ({100 * top.iloc[0]:.0f}% of the variance)"
                     if len(top) else "",
                     "a reading under which it holds": _options(best, names) if best is not None else "",
                     "the reading closest to the paper's figure":
                     _options(closest, names) + f" (statistic {closest.statistic:.3g}, {closest.verdict})"
                     if closest is not None else "",
                     "why it holds under none": "" if len(held) else why_none(cid, t, states)})
    return pd.DataFrame(rows), sh


def markdown(frame: pd.DataFrame) -> str:
    """A table as Markdown, every cell as text."""
    lines = ["| " + " | ".join(frame.columns) + " |", "|" + " --- |" * len(frame.columns)]
    lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in frame.itertuples(index=False)]
    return "\n".join(lines) + "\n"

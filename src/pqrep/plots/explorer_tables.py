"""The rows the reading search's page embeds (pqrep.plots.explorer), from its
four tables: each claim's readings with their learning curves' numbers, the
curves over seeds, and the paper's numbers and this replication's rules the
views draw, kept apart (judge.targets)."""
from __future__ import annotations

import math

import pandas as pd

from pqrep import formats
from pqrep.judge import paper
from pqrep.judge import readings as readings_judge
from pqrep.judge import targets
from pqrep.plots.style import METRIC_TITLES, REGIME_TITLES, learner_label

ALGOS = paper.PAPER_ALGOS  # the learners the claims compare: both drawn in the learning curves
# a claim's learning curves draw what its verdict reads (judge.paper.CLAIMS),
# its decreases and backups as their ratio: decreases per backup
SHARE = "decrease_share"
TITLES = {**METRIC_TITLES, SHARE: "lowering writes per backup"}


def percent(x: float, digits: int = 1) -> str:
    return "" if math.isnan(x) else formats.pct(x, digits)


def stated(stat: float, low: float, high: float, digits: int) -> str:
    """A statistic with its 95% interval, in percent."""
    if math.isnan(stat):
        return "not measured"
    ci = "" if math.isnan(low) else f" [{percent(low, digits)}, {percent(high, digits)}]"
    return percent(stat, digits) + ci


def variant_of(variants: pd.DataFrame, algo: str, reading: dict) -> str:
    """The variant whose runs hold `reading`'s setting for `algo`
    (reading_variants.csv: an empty cell is a decision the learner ignores)."""
    rows = variants[variants.algo == algo]
    for d in rows.columns.drop(["variant", "algo"]):
        rows = rows[(rows[d] == "") | (rows[d] == reading[d])]
    if rows.empty:
        raise ValueError(f"reading_variants.csv: no {algo} variant for {reading}")
    return rows.variant.iloc[0]


def curves_of(cid: int, reading: dict, measures: dict) -> list[tuple[str, str]]:
    """(regime, metric) of each curve claim `cid` reads (`reading`'s measures in the place of the
    metrics they stand in for: its error measure for value_error, its semi-optimal test for acc_semi)."""
    claim = paper.CLAIMS[cid]
    taken = readings_judge.measured_metrics(reading, measures)
    metrics = [SHARE] if {"decreases", "backups"} <= set(claim.metrics) else claim.metrics
    return [(regime, taken.get(m, m)) for regime in claim.regimes for m in metrics]


def readings_data(table: pd.DataFrame, variants: pd.DataFrame, options: dict,
                  measures: dict) -> tuple[pd.DataFrame, dict]:
    """The page's rows of readings.csv, and the learning curves they read:
    (rows, series), series: (variant, algo, regime, metric) -> its number.
    Each row: its options ("" where its claim does not depend on the
    decision), the statistic and its interval in percent, the verdict, whether
    it is consistent with the paper's text and the default reading, its
    learning curves' numbers (" 3 7 ") and its words."""
    first = {d: o[0] for d, o in options.items()}  # the default reading's
    series: dict[tuple, int] = {}
    found: dict[tuple, str] = {}  # (algo, options) -> its variant, looked up once
    rows = []
    for k, r in enumerate(table.to_dict("records")):
        filled = {d: r[d] or first[d] for d in options}  # for the curves, an open cell reads its default
        for algo in ALGOS:
            key = (algo, *filled.values())
            if key not in found:
                found[key] = variant_of(variants, algo, filled)
        wanted = [(found[(algo, *filled.values())], algo, regime, metric)
                  for algo in ALGOS for regime, metric in curves_of(r["claim"], filled, measures)]
        ids = [series.setdefault(s, len(series)) for s in wanted]
        digits = 3 if r["claim"] == 6 else 1
        rows.append({"row": k, "reading": r["reading"], "claim": r["claim"], **{d: r[d] for d in options},
                     "y": 100 * r["statistic"], "low": 100 * r["low"], "high": 100 * r["high"],
                     "verdict": r["verdict"], "episode": r["episode"], "consistent": int(r["consistent"]),
                     "default": int(r["default"]), "series": " " + " ".join(map(str, ids)) + " ",
                     "statistic": stated(r["statistic"], r["low"], r["high"], digits),
                     "name": ", ".join(f"{d} {r[d]}" for d in options if r[d])})
    return pd.DataFrame(rows), series


def curves_data(summary: pd.DataFrame, series: dict) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The learning curves the readings read, over seeds: (curves, names):
    series, episode, mean and interval in percent (decrease_share: the mean
    decreases over the mean backups, without an interval); each series'
    learner and metric in words."""
    keys = ["variant", "algo", "regime", "metric"]
    picked = summary.set_index(keys).sort_index()
    parts, names = [], []
    for (variant, algo, regime, metric), sid in series.items():
        needed = [(variant, algo, regime, m) for m in (("decreases", "backups") if metric == SHARE else (metric,))]
        if not all(key in picked.index for key in needed):
            continue  # a learner that does not count it
        if metric == SHARE:
            dec, back = (picked.loc[key].set_index("episode")["mean"] for key in needed)
            rows = pd.DataFrame({"episode": dec.index, "mean": dec / back, "ci_low": math.nan,
                                 "ci_high": math.nan})
        else:
            rows = picked.loc[(variant, algo, regime, metric), ["episode", "mean", "ci_low", "ci_high"]]
        parts.append(rows.reset_index(drop=True).assign(sid=sid))
        names.append({"sid": sid, "algo": learner_label(algo),
                      "metric": f"{TITLES.get(metric, metric)}, {REGIME_TITLES[regime]}"})
    out = pd.concat(parts, ignore_index=True)
    for c in ("mean", "ci_low", "ci_high"):
        out[c] = 100 * out[c]
    return out[["sid", "episode", "mean", "ci_low", "ci_high"]], pd.DataFrame(names)


def statistic_levels() -> pd.DataFrame:
    """This replication's thresholds on each claim's statistic: claim, level (%), label."""
    return pd.DataFrame([{"claim": cid, "level": 100 * t, "label": f"this replication's threshold, {100 * t:g}%"}
                         for cid, levels in paper.THRESHOLDS.items() for t in levels])


def paper_levels() -> pd.DataFrame:
    """The paper's own number for a claim's statistic, where its words give one
    (judge.targets): claim, low, high (%), label."""
    return pd.DataFrame([{"claim": cid, "low": 100 * t.band[0], "high": 100 * t.band[1], "label": t.label}
                         for cid, t in targets.STATISTIC_TARGETS.items()])


def curve_marks(checkpoints: list[int]) -> pd.DataFrame:
    """The paper's numbers and this replication's rules on each claim's
    learning curves (judge.targets), kept apart: claim, paper (1: the paper's,
    0: a rule's), episode, low, high (%), label."""
    rows = []
    for m in (*targets.TARGETS, *targets.RULES):
        stated_ = isinstance(m, targets.Target)
        episode = m.episode if stated_ else m.read_at(checkpoints)
        if episode is not None:
            rows.append({"claim": m.claim, "paper": int(stated_), "episode": episode, "low": 100 * m.band[0],
                         "high": 100 * m.band[1], "label": m.label if stated_ else m.label(episode)})
    return pd.DataFrame(rows)

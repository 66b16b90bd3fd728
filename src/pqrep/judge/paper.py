"""The paper's claims (docs/method.md, "Claims", 1 to 6), each a function of
summary.csv (the paper variant) that returns the episode it is judged at, the
measured figures and a verdict, decided by the rule written in its row.  The
claims table and the reading search call these same definitions."""
from __future__ import annotations

import math
import threading
import weakref
from typing import TYPE_CHECKING

from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED, Judgement, count
from pqrep.layout import PAPER

if TYPE_CHECKING:
    import pandas as pd

def stat(summary: pd.DataFrame, regime: str, algo: str, metric: str, episode: int,
         variant: str = PAPER) -> tuple[float, float, float, int] | None:
    """(mean, ci_low, ci_high, n) of one summary row, or None."""
    r = _rows(summary).get((variant, regime, algo, metric, episode))
    if r is None or r.n == 0:
        return None
    return float(r.mean), float(r.ci_low), float(r.ci_high), int(r.n)


_LAST = threading.local()  # per thread: the workflow's jobs share a process


def _rows(summary):
    """The first row of `summary` for each (variant, regime, algo, metric,
    episode), found once per table (per thread): a reading search asks
    thousands of times, and a filter of the whole table costs milliseconds."""
    ref, rows = getattr(_LAST, "table", (None, None))
    if ref is None or ref() is not summary:
        rows = {}
        keys = ["variant", "regime", "algo", "metric", "episode", "mean", "ci_low", "ci_high", "n"]
        for r in summary[keys].itertuples(index=False):
            rows.setdefault(tuple(r[:5]), r)
        _LAST.table = (weakref.ref(summary), rows)
    return rows


def checkpoints(summary: pd.DataFrame) -> list[int]:
    return sorted(summary[summary.variant == PAPER].episode.unique())


def first_at_least(summary: pd.DataFrame, episode: int) -> int | None:
    later = [e for e in checkpoints(summary) if e >= episode]
    return later[0] if later else None


def last_at_most(summary: pd.DataFrame, episode: int) -> int | None:
    earlier = [e for e in checkpoints(summary) if e <= episode]
    return earlier[-1] if earlier else None


def pct(s: tuple[float, float, float, int], label: str = "") -> str:
    mean, lo, hi, n = s
    ci = "" if math.isnan(lo) else f" [{100 * lo:.1f}, {100 * hi:.1f}]"
    return f"{label}{100 * mean:.1f}%{ci} (n={n})"


# The numbers the verdicts turn on, each claim's in one place: its rule below
# and the reading search (its specification curves' lines) read them here.
MOST = 0.5  # claim 1: "most states" learned
HALF = (0.35, 0.65)  # claim 2: "only about half the states"; partly within 20-80%
HALF_PARTLY = (0.2, 0.8)
PQ_ERROR = 0.08  # claim 3: PQ's value error "below 8%"
QLAMBDA_ERROR = (0.30, 0.50)  # claim 3: Q(lambda)'s "around 40%"
DIRECTED_ACCURACY, DIRECTED_ERROR = 0.9, 0.2  # claim 5: "high accuracy and low value error"
DECREASE_SHARE = 0.01  # claim 6: partly if lowering writes are fewer than 1% of all backups
THRESHOLDS = {1: [MOST], 2: list(HALF), 3: [PQ_ERROR], 4: [0.0], 5: [DIRECTED_ERROR], 6: [DECREASE_SHARE]}


def claim_1(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = ("holds if PQ's mean share of learned states is >= 50% at the first checkpoint "
            ">= 100 episodes; partly if it is by 4x that many episodes; else does not hold")
    e = first_at_least(summary, 100)
    s = stat(summary, "self", "pq", "pct_learned", e) if e else None
    if s is None:
        return e, "", UNMEASURED, rule
    if s[0] >= MOST:
        return e, pct(s, "PQ "), HOLDS, rule
    later = [x for x in checkpoints(summary) if e < x <= 4 * e]
    reached = [x for x in later if (stat(summary, "self", "pq", "pct_learned", x) or (0,))[0] >= MOST]
    measured = pct(s, "PQ ") + (f"; >= 50% at {reached[0]}" if reached else "")
    return e, measured, PARTLY if reached else FAILS, rule


def claim_2(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = ("holds if Q(lambda)'s mean share of learned states at the first checkpoint >= 1000 "
            "episodes is within 35-65%; partly if within 20-80%; else does not hold")
    e = first_at_least(summary, 1000)
    s = stat(summary, "self", "qlambda", "pct_learned", e) if e else None
    if s is None:
        return e, "", UNMEASURED, rule
    verdict = (HOLDS if HALF[0] <= s[0] <= HALF[1] else PARTLY if HALF_PARTLY[0] <= s[0] <= HALF_PARTLY[1]
               else FAILS)
    return e, pct(s, "Q(lambda) "), verdict, rule


def claim_3(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = ("at the first checkpoint >= 5000 episodes: holds if PQ's mean value error is < 8% "
            "and Q(lambda)'s within 30-50%; partly if one of the two; else does not hold")
    e = first_at_least(summary, 5000)
    pq = stat(summary, "self", "pq", "value_error", e) if e else None
    ql = stat(summary, "self", "qlambda", "value_error", e) if e else None
    if pq is None or ql is None:
        return e, "", UNMEASURED, rule
    ok = [pq[0] < PQ_ERROR, QLAMBDA_ERROR[0] <= ql[0] <= QLAMBDA_ERROR[1]]
    return e, pct(pq, "PQ ") + "; " + pct(ql, "Q(lambda) "), count(ok), rule


def claim_4(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = ("at the last checkpoint: holds if PQ's 95% CI lies above Q(lambda)'s for both the "
            "optimal and the semi-optimal accuracy; partly if for one; else does not hold")
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    parts, ok = [], []
    for metric in ("acc_optimal", "acc_semi"):
        pq = stat(summary, "self", "pq", metric, e) if e else None
        ql = stat(summary, "self", "qlambda", metric, e) if e else None
        if pq is None or ql is None:
            return e, "", UNMEASURED, rule
        ok.append(pq[1] > ql[2])
        parts.append(f"{metric}: " + pct(pq, "PQ ") + " vs " + pct(ql, "Q(lambda) "))
    return e, "; ".join(parts), count(ok), rule


def claim_5(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = ("directed, at the last checkpoint <= 100 episodes: holds if PQ's mean semi-optimal "
            "accuracy is >= 90% and its mean value error <= 20%; partly if one; else does not hold")
    e = last_at_most(summary, 100)
    acc = stat(summary, "directed", "pq", "acc_semi", e) if e else None
    err = stat(summary, "directed", "pq", "value_error", e) if e else None
    if acc is None or err is None:
        return e, "", UNMEASURED, rule
    measured = pct(acc, "semi-optimal accuracy ") + "; " + pct(err, "value error ")
    return e, measured, count([acc[0] >= DIRECTED_ACCURACY, err[0] <= DIRECTED_ERROR]), rule


def claim_6(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = ("at the last checkpoint, both regimes: holds if no write ever lowered a value with "
            "Q* > 0; partly if such writes are < 1% of all backups; else does not hold")
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    dec = [stat(summary, r, "pq", "decreases", e) for r in ("self", "directed")] if e else [None]
    back = [stat(summary, r, "pq", "backups", e) for r in ("self", "directed")] if e else [None]
    dec, back = [d for d in dec if d], [b for b in back if b]
    if not dec or not back:
        return e, "", UNMEASURED, rule
    d, b = sum(x[0] for x in dec), sum(x[0] for x in back)
    measured = f"mean {d:.0f} decreases in {b:.0f} backups ({100 * d / b:.3f}%)"
    return e, measured, HOLDS if d == 0 else PARTLY if d < DECREASE_SHARE * b else FAILS, rule


PAPER_CLAIMS = [
    (1, "fig4", "Self-learning: PQ has learned most states after about 100 episodes", claim_1),
    (2, "fig4", "Self-learning: Q(lambda) has learned only about half the states after 1000 episodes", claim_2),
    (3, "fig5", "Self-learning, 5000 episodes: PQ value error below 8%, Q(lambda) around 40%", claim_3),
    (4, "fig7", "Self-learning: PQ beats Q(lambda) on optimal and on semi-optimal accuracy", claim_4),
    (5, "fig8-10", "Directed: PQ reaches high accuracy and low value error within tens of episodes", claim_5),
    (6, "section 2.2", "PQ's Q values of non-failed actions rise monotonically toward the optimum", claim_6),
]

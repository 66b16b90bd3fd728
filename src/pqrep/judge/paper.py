"""The paper's claims (docs/method.md, "Claims", 1 to 6), each a function of
summary.csv (the paper variant) that returns the episode it is judged at, the
measured figures and a verdict, decided by the rule written in its row.  The
claims table and the reading search call these same definitions."""
from __future__ import annotations

import math
import threading
import weakref
from typing import TYPE_CHECKING

from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED, Claim, Judgement, count
from pqrep.layout import PAPER
from pqrep.measure import aggregate
from pqrep.measure.metric_records import RECORDS as METRIC_RECORDS

if TYPE_CHECKING:
    import pandas as pd

# the paper's two learners: its PQ, and the Q(λ) it compares PQ with.  Here, not in
# pqrep.learners.registry: the learn jobs import that, and their code version would follow it
PAPER_ALGOS = ("pq", "qlambda")


def stat(summary: pd.DataFrame, regime: str, algo: str, metric: str, episode: int,
         variant: str = PAPER, counted: bool = False) -> tuple[float, float, float, int] | None:
    """(mean, ci_low, ci_high, n) of one summary row, or None; with
    `counted`, also None where the row is marked few_learned (a measure over
    learned states where the learner has learned too few to count)."""
    r = _rows(summary).get((variant, regime, algo, metric, episode))
    if r is None or r.n == 0 or (counted and r.few_learned):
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
        keys = ["variant", "regime", "algo", "metric", "episode", "mean", "ci_low", "ci_high", "n", "few_learned"]
        frame = summary.assign(few_learned=_flags(summary))
        for r in frame[keys].itertuples(index=False):
            rows.setdefault(tuple(r[:5]), r)
        _LAST.table = (weakref.ref(summary), rows)
    return rows


def _flags(summary):
    """The few_learned column as booleans (absent or empty: False)."""
    if "few_learned" not in summary:
        return False
    flags = summary.few_learned
    return flags if flags.dtype == bool else flags.astype(str).eq("True")


def checkpoints(summary: pd.DataFrame, variant: str = PAPER) -> list[int]:
    return sorted(summary[summary.variant == variant].episode.unique())


def first_of(episodes: list[int], episode: int) -> int | None:
    """The first of the (sorted) checkpoints at or after `episode`."""
    later = [e for e in episodes if e >= episode]
    return later[0] if later else None


def last_of(episodes: list[int], episode: int) -> int | None:
    """The last of the (sorted) checkpoints at or before `episode`."""
    earlier = [e for e in episodes if e <= episode]
    return earlier[-1] if earlier else None


def first_at_least(summary: pd.DataFrame, episode: int) -> int | None:
    return first_of(checkpoints(summary), episode)


def last_at_most(summary: pd.DataFrame, episode: int) -> int | None:
    return last_of(checkpoints(summary), episode)


def pct(s: tuple[float, float, float, int], label: str = "") -> str:
    mean, lo, hi, n = s
    ci = "" if math.isnan(lo) else f" [{100 * lo:.1f}, {100 * hi:.1f}]"
    return f"{label}{100 * mean:.1f}%{ci} (n={n})"


def percent(x: float) -> str:
    """A threshold as the rules write it: 0.5 -> "50%", 0.01 -> "1%"."""
    return f"{100 * x:g}%"


# The numbers the verdicts turn on, each claim's in one place: its rule's
# prose below is written from them, and the reading search and the figures
# read them from the claim's record.  The episodes are the paper's words
# ("after 100 episodes", "in 1000 episodes", "In 5000 episodes", "in tens of
# learning episodes"); the paper's own numbers are PQ_ERROR (8%) and the 40%
# at the middle of QLAMBDA_ERROR; every other share is this replication's.
MOST_EPISODE, HALF_EPISODE, ERROR_EPISODE, TENS_EPISODE = 100, 1000, 5000, 100
LATER = 4  # claim 1: partly if reached by LATER times the first checkpoint's episodes
MOST = 0.5  # "most states": more than half (claims 1 and 14)
HALF = (0.35, 0.65)  # claim 2: "only half states"; partly within 20-80%
HALF_PARTLY = (0.2, 0.8)
PQ_ERROR = 0.08  # claim 3: PQ's value error "less than 8%" (the paper's number)
QLAMBDA_ERROR = (0.30, 0.50)  # claim 3: Q(λ)'s "around 40%" (the paper's number, a band of ours)
DIRECTED_ACCURACY, DIRECTED_ERROR = 0.9, 0.2  # claim 5: "remarkable accuracies in action prediction and value estimations"
MIN_LEARNED = aggregate.MIN_LEARNED  # claim 4: checkpoints where both learners have learned this share count
DECREASE_SHARE = 0.01  # the reading search's line for claim 6's statistic (lowering writes per backup)


def _mean(s):
    return (s[0], s[1], s[2]) if s else (math.nan, math.nan, math.nan)


def claim_1(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = CLAIMS[1].rule
    e = first_at_least(summary, MOST_EPISODE)
    s = stat(summary, "self", "pq", "pct_learned", e) if e else None
    if s is None:
        return e, "", UNMEASURED, rule
    if s[0] > MOST:
        return e, pct(s, "PQ "), HOLDS, rule
    later = [x for x in checkpoints(summary) if e < x <= LATER * e]
    reached = [x for x in later if (stat(summary, "self", "pq", "pct_learned", x) or (0,))[0] > MOST]
    measured = pct(s, "PQ ") + (f"; more than {percent(MOST)} at {reached[0]:,}" if reached else "")
    return e, measured, PARTLY if reached else FAILS, rule


def statistic_1(summary: pd.DataFrame, episode: int) -> tuple[float, float, float]:
    return _mean(stat(summary, "self", "pq", "pct_learned", episode))


def claim_2(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = CLAIMS[2].rule
    e = first_at_least(summary, HALF_EPISODE)
    s = stat(summary, "self", "qlambda", "pct_learned", e) if e else None
    if s is None:
        return e, "", UNMEASURED, rule
    verdict = (HOLDS if HALF[0] <= s[0] <= HALF[1] else PARTLY if HALF_PARTLY[0] <= s[0] <= HALF_PARTLY[1]
               else FAILS)
    return e, pct(s, "Q(λ) "), verdict, rule


def statistic_2(summary: pd.DataFrame, episode: int) -> tuple[float, float, float]:
    return _mean(stat(summary, "self", "qlambda", "pct_learned", episode))


def claim_3(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = CLAIMS[3].rule
    e = first_at_least(summary, ERROR_EPISODE)
    # both learners measured; a learner's error counted only where it has learned enough
    if not e or not all(stat(summary, "self", a, "value_error", e) for a in ("pq", "qlambda")):
        return e, "", UNMEASURED, rule
    pq, ql = (stat(summary, "self", a, "value_error", e, counted=True) for a in ("pq", "qlambda"))
    if pq is None and ql is None:
        return e, "", UNMEASURED, rule
    parts = [pct(pq, "PQ ") if pq else "PQ not counted (too few states learned)",
             pct(ql, "Q(λ) ") if ql else "Q(λ) not counted (too few states learned)"]
    ok = [bool(pq) and pq[0] < PQ_ERROR, bool(ql) and QLAMBDA_ERROR[0] <= ql[0] <= QLAMBDA_ERROR[1]]
    return e, "; ".join(parts), count(ok), rule


def statistic_3(summary: pd.DataFrame, episode: int) -> tuple[float, float, float]:
    return _mean(stat(summary, "self", "pq", "value_error", episode))


ACCURACIES = {m: METRIC_RECORDS[m].short for m in ("acc_optimal", "acc_semi")}  # claim 4's, in words


def counted_checkpoints(summary: pd.DataFrame, regime: str, algos: tuple[str, ...]) -> list[int]:
    """The checkpoints where every learner of `algos` has learned at least
    MIN_LEARNED of the states (mean over seeds)."""
    return [e for e in checkpoints(summary)
            if all((stat(summary, regime, a, "pct_learned", e) or (0,))[0] >= MIN_LEARNED for a in algos)]


def _leads(summary, e):
    """metric -> (PQ leads: its 95% CI above Q(λ)'s, Q(λ) leads), at episode e."""
    out = {}
    for metric in ACCURACIES:
        pq, ql = (stat(summary, "self", a, metric, e, counted=True) for a in ("pq", "qlambda"))
        if pq is None or ql is None:
            return None
        out[metric] = (pq[1] > ql[2], ql[1] > pq[2], pq, ql)
    return out


def _episodes(xs):
    return ", ".join(f"{x:,}" for x in xs) or "none"


def claim_4(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = CLAIMS[4].rule
    leads = {e: got for e in counted_checkpoints(summary, "self", ("pq", "qlambda"))
             if (got := _leads(summary, e)) is not None}
    if not leads:
        return None, "", UNMEASURED, rule
    last = max(leads)
    both = [e for e, m in leads.items() if all(x[0] for x in m.values())]
    behind = [e for e, m in leads.items() if any(x[1] for x in m.values())]
    # one accuracy (the same one) led by PQ at every counted checkpoint
    some = any(all(m[metric][0] for m in leads.values()) for metric in ACCURACIES)
    verdict = (HOLDS if len(leads) >= 2 and len(both) == len(leads) else
               PARTLY if last in both or some else FAILS)
    at_last = "; ".join(f"{ACCURACIES[k]}: " + pct(v[2], "PQ ") + " vs " + pct(v[3], "Q(λ) ")
                        for k, v in leads[last].items())
    measured = (f"checkpoints counted: {_episodes(leads)}; PQ ahead on both at {_episodes(both)}; "
                f"Q(λ) ahead on one at {_episodes(behind)}; at {last:,}: {at_last}")
    return last, measured, verdict, rule


def statistic_4(summary: pd.DataFrame, episode: int) -> tuple[float, float, float]:
    """PQ's optimal accuracy less Q(λ)'s, with the interval of the difference's ends."""
    pq, ql = (stat(summary, "self", a, "acc_optimal", episode) for a in ("pq", "qlambda"))
    if not pq or not ql:
        return math.nan, math.nan, math.nan
    return pq[0] - ql[0], pq[1] - ql[2], pq[2] - ql[1]


def margin(value: float, bound: float, at_least: bool) -> str:
    """How far a mean is from a rule's bound, in words: 'met, 4.6 points
    above' or 'missed by 68.9 points, 4.4 times the bound'."""
    gap = 100 * (value - bound) if at_least else 100 * (bound - value)
    if gap >= 0:
        return f"met, {gap:.1f} points {'above' if at_least else 'below'}"
    times = f", {value / bound:.1f} times the bound" if not at_least and bound > 0 else ""
    return f"missed by {-gap:.1f} points{times}"


def claim_5(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = CLAIMS[5].rule
    e = last_at_most(summary, TENS_EPISODE)
    acc = stat(summary, "directed", "pq", "acc_semi", e, counted=True) if e else None
    err = stat(summary, "directed", "pq", "value_error", e, counted=True) if e else None
    if acc is None or err is None:
        return e, "", UNMEASURED, rule
    measured = (pct(acc, "accuracy (semi-optimal) ") + f", >= {percent(DIRECTED_ACCURACY)}: "
                + margin(acc[0], DIRECTED_ACCURACY, True) + "; " + pct(err, "value error ")
                + f", <= {percent(DIRECTED_ERROR)}: " + margin(err[0], DIRECTED_ERROR, False))
    return e, measured, count([acc[0] >= DIRECTED_ACCURACY, err[0] <= DIRECTED_ERROR]), rule


def statistic_5(summary: pd.DataFrame, episode: int) -> tuple[float, float, float]:
    return _mean(stat(summary, "directed", "pq", "value_error", episode))


def _summed(summary, episode, metrics, algo="pq", variant=PAPER):
    """Each metric's mean summed over both regimes, or None where one is missing."""
    out = []
    for m in metrics:
        got = [stat(summary, r, algo, m, episode, variant) for r in ("self", "directed")] if episode else [None]
        if not all(got):
            return None
        out.append(sum(x[0] for x in got))
    return out


def claim_6(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = CLAIMS[6].rule
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    got = _summed(summary, e, ("decreases", "overshoots", "backups"))
    if got is None:
        return e, "", UNMEASURED, rule
    d, o, b = got
    measured = (f"mean over seeds, both regimes: {d:,.0f} writes lowered a value with Q* > 0 and {o:,.0f} "
                f"lifted one above its optimum, of {b:,.0f} backups ({100 * d / b:.3f}% and {100 * o / b:.3f}%)")
    return e, measured, count([d == 0, o == 0]), rule


def statistic_6(summary: pd.DataFrame, episode: int) -> tuple[float, float, float]:
    """Lowering writes per backup over both regimes (no interval: a ratio of two means)."""
    got = _summed(summary, episode, ("decreases", "backups"))
    if got is None:
        return math.nan, math.nan, math.nan
    return got[0] / got[1], math.nan, math.nan


CLAIMS = {c.id: c for c in [
    Claim(1, "fig4", "Self-learning: PQ has learned most states after about 100 episodes",
          ("pq",), ("self",), ("pct_learned",), (MOST,), statistic_label="PQ's states learned (%)",
          sentence="\"The statistics in Figure 4 shows the superior efficiency of the PQ-learning method, "
          "where most states were learned after 100 episodes\" (section 3.2)",
          fair=f"'most' is read as more than half ({percent(MOST)}, the word's weakest sense: ours); 100 "
          "episodes is the paper's number, read at the first checkpoint at or after it; partly allows "
          f"{LATER} times those episodes, the paper's order of magnitude",
          rule=f"holds if PQ's mean share of learned states is more than {percent(MOST)} at the first checkpoint "
          f">= {MOST_EPISODE} episodes; partly if it is by {LATER}x that checkpoint's episodes; "
          "else does not hold", judge=claim_1, statistic=statistic_1, experience=("self", "pq")),
    Claim(2, "fig4", "Self-learning: Q(λ) has learned only about half the states after 1000 episodes",
          ("qlambda",), ("self",), ("pct_learned",), HALF, statistic_label="Q(λ)'s states learned (%)",
          sentence="\"... while only half states were learned with Q(λ)-learning in 1000 episodes\" (section 3.2)",
          fair=f"half is the paper's number, read off its figure: a band of {percent(HALF[1] - 0.5)} either "
          f"side holds and of {percent(HALF_PARTLY[1] - 0.5)} partly (ours); 1000 episodes is the paper's, "
          "read at the first checkpoint at or after it",
          rule=f"holds if Q(λ)'s mean share of learned states at the first checkpoint >= {HALF_EPISODE} "
          f"episodes is within {percent(HALF[0])}-{percent(HALF[1])}; partly if within "
          f"{percent(HALF_PARTLY[0])}-{percent(HALF_PARTLY[1])}; else does not hold",
          judge=claim_2, statistic=statistic_2, experience=("self", "qlambda")),
    Claim(3, "fig5", "Self-learning, 5000 episodes: PQ value error below 8%, Q(λ) around 40%",
          PAPER_ALGOS, ("self",), ("value_error",), (PQ_ERROR,), statistic_label="PQ's value error (%)",
          sentence="\"In 5000 episodes, the value functions had almost (less than 8% in error) converged to the "
          "ground truth while the error of Q(λ)-learning was around 40%\" (section 3.2)",
          fair=f"8% and 40% are the paper's numbers; 'around' 40% is a band of {percent(QLAMBDA_ERROR[1] - 0.4)} "
          "either side (ours); the error is the paper's |Q - Q*| / Q* over the learned states, counted only "
          f"where a learner has learned at least {percent(MIN_LEARNED)} of the states (ours)",
          rule=f"at the first checkpoint >= {ERROR_EPISODE} episodes: holds if PQ's mean value error is < "
          f"{percent(PQ_ERROR)} and Q(λ)'s within {percent(QLAMBDA_ERROR[0])}-{percent(QLAMBDA_ERROR[1])}; "
          "partly if one of the two; else does not hold", judge=claim_3, statistic=statistic_3,
          experience=("self", "pq")),
    Claim(4, "fig7", "Self-learning: PQ beats Q(λ) on optimal and on semi-optimal accuracy",
          PAPER_ALGOS, ("self",), ("acc_optimal", "acc_semi", "pct_learned"), (0.0,),
          statistic_label="PQ's optimal accuracy\nless Q(λ)'s (points of %)",
          sentence="\"Although the PQ-learning had to make more predictions (because more states were learned), "
          "it still outperformed the Q(λ)-learning in terms of both accuracies.\" (section 3.2, figure 7)",
          fair="the paper's figure shows the whole learning curve, so every checkpoint is read where both "
          f"learners have learned at least {percent(MIN_LEARNED)} of the states (ours: below it a handful of "
          "states decides an accuracy); 'outperformed' is read as PQ's 95% interval above Q(λ)'s; one "
          "checkpoint alone is at most partly",
          rule=f"at every checkpoint where both learners have learned >= {percent(MIN_LEARNED)} of the states: "
          "holds if PQ's 95% CI lies above Q(λ)'s for both the optimal and the semi-optimal accuracy at every "
          "one of them, and at least two count; partly if at the last of them, or for one of the two "
          "accuracies at every one; else does not hold",
          judge=claim_4, statistic=statistic_4, experience=("self", "pq")),
    Claim(5, "fig8-10", "Directed: PQ reaches high accuracy and low value error within tens of episodes",
          ("pq",), ("directed",), ("acc_semi", "value_error"), (DIRECTED_ERROR,),
          statistic_label="PQ's value error, directed (%)",
          sentence="\"Encouragingly, remarkable accuracies in action prediction and value estimations were "
          "achieved with the PQ-learning in tens of learning episodes.\" (section 3.3)",
          fair="'tens of episodes' is read at the last checkpoint at or before 100; the paper gives no number "
          f"for 'remarkable': {percent(DIRECTED_ACCURACY)} semi-optimal accuracy and a value error of at most "
          f"{percent(DIRECTED_ERROR)} are ours; the two halves (action prediction, value estimation) are "
          "judged apart and both named",
          rule=f"directed, at the last checkpoint <= {TENS_EPISODE} episodes: holds if PQ's mean semi-optimal "
          f"accuracy is >= {percent(DIRECTED_ACCURACY)} and its mean value error <= {percent(DIRECTED_ERROR)}; "
          "partly if one; else does not hold", judge=claim_5, statistic=statistic_5,
          experience=("directed", "pq")),
    Claim(6, "section 2.2", "PQ guarantees that the Q values of non-failed actions rise monotonically toward the optimum",
          ("pq",), ("self", "directed"), ("decreases", "overshoots", "backups"), (DECREASE_SHARE,),
          statistic_label="lowering writes\nper backup (%)",
          sentence="\"According to the analysis of the propagation properties, the PQ-learning method guarantees: "
          "a) The Q values of 'non-failed' actions will increase monotonically toward the optimums\" (section 2.2)",
          fair="a guarantee admits no exception, so one write that lowers a value whose optimum is above 0 breaks "
          "'monotonically', and one that lifts such a value above its optimum breaks 'toward the optimums'; "
          "the paper's hedge ('for most states') is judged apart, as claim 14",
          rule="over the whole run, both regimes: holds if no write lowered a value with Q* > 0 and none lifted "
          "one above its optimum; partly if one of the two; else does not hold",
          judge=claim_6, statistic=statistic_6, experience=("self", "pq")),
]}
# the claims table's and the reading search's view: (id, figure, the paper's words, rule)
PAPER_CLAIMS = [(c.id, c.figure, c.words, c.judge) for c in CLAIMS.values()]
THRESHOLDS = {c.id: list(c.thresholds) for c in CLAIMS.values()}

"""The paper's other testable statements (docs/method.md, "Claims", 14 to
19): its hedge on monotone updates, convergence to the optimum, a teacher
whose correctness is not required, promotions that never exceed the optimum
for a proper beta, failed actions learned and kept, and figure 6's "very good
approximation".  Each quotes its sentence; the numbers the rules turn on are
named below, the paper's apart from this replication's.  Claims 15 to 17 are
told in the config which variants they compare (config/studies/statements.yaml
and config/config.yaml's `claims:`); 14, 18 and 19 read the paper variant."""
from __future__ import annotations

from typing import TYPE_CHECKING

from pqrep.judge.paper import MOST, PAPER_ALGOS, PQ_ERROR, checkpoints, first_at_least, pct, percent, stat
from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED, Claim, Judgement, count
from pqrep.layout import PAPER

if TYPE_CHECKING:
    import pandas as pd

REGIMES = ("self", "directed")
TREND = 4  # claim 15: the value error must fall over the last TREND checkpoints
TEACHER_FACTOR = 2  # claim 16: a mistaken teacher's value error at most twice the correct one's
MAP_ERROR = 0.05  # claim 19: a "very good approximation": at most 5% of the gray range off, on average
MAP_EPISODE = 5120  # claim 19: figure 6(a), "in 5120 learning episodes"


def _last(summary, variant=PAPER):
    e = summary[summary.variant == variant].episode
    return int(e.max()) if len(e) else None


def claim_14(summary: pd.DataFrame, states: dict, names: dict) -> Judgement:
    rule = CLAIMS[14].rule
    e = _last(summary)
    n = states.get(PAPER) if states else None
    parts, ok = [], []
    for regime in REGIMES:
        strayed = stat(summary, regime, "pq", "strayed_states", e) if e else None
        if strayed is None or not n:
            continue
        share = strayed[0] / n
        ok.append(share < 1 - MOST)
        parts.append(f"{regime}: {100 * share:.1f}% of the states had a value with Q* > 0 lowered or lifted "
                     f"above its optimum ({strayed[0]:,.0f} of {n:,})")
    if not ok:
        return e, "", UNMEASURED, rule
    return e, "; ".join(parts), count(ok), rule


def _falling(summary, regime, variant):
    """(the last checkpoint's value error, whether it fell at each of the
    last TREND checkpoints, those checkpoints), or None where one is missing."""
    episodes = checkpoints(summary, variant)[-TREND:]
    errors = [stat(summary, regime, "pq", "value_error", e, variant) for e in episodes]
    if len(episodes) < 2 or not all(errors):
        return None
    means = [x[0] for x in errors]
    return errors[-1], all(b < a for a, b in zip(means, means[1:])), episodes


def claim_15(summary: pd.DataFrame, states: dict, names: dict) -> Judgement:
    v, rule = names["variant"], CLAIMS[15].rule.format(**names)
    parts, ok, falling = [], [], []
    for regime in REGIMES:
        got = _falling(summary, regime, v)
        if got is None:
            continue
        last, falls, episodes = got
        ok.append(falls and last[0] < PQ_ERROR)
        falling.append(falls)
        parts.append(f"{regime}: " + pct(last, f"PQ at {episodes[-1]:,} ")
                     + f", {'falling' if falls else 'not falling'} over {_list(episodes)}")
    if not ok:
        return None, "", UNMEASURED, rule
    verdict = count(ok) if any(ok) else PARTLY if any(falling) else FAILS
    return _last(summary, v), "; ".join(parts), verdict, rule


def _list(episodes):
    return ", ".join(f"{e:,}" for e in episodes)


def claim_16(summary: pd.DataFrame, states: dict, names: dict) -> Judgement:
    rule = CLAIMS[16].rule.format(variants=", ".join(names["variants"]))
    e = _last(summary)
    clean = stat(summary, "directed", "pq", "value_error", e) if e else None
    if clean is None:
        return e, "", UNMEASURED, rule
    parts, ok = [pct(clean, "PQ with the optimal teacher ")], []
    for v in names["variants"]:
        got = stat(summary, "directed", "pq", "value_error", _last(summary, v), v)
        acc = stat(summary, "directed", "pq", "acc_optimal", _last(summary, v), v)
        if got is None:
            continue
        ok.append(got[0] <= TEACHER_FACTOR * clean[0])
        parts.append(pct(got, f"{v} ") + (f", optimal accuracy {100 * acc[0]:.1f}%" if acc else ""))
    if not ok:
        return e, "", UNMEASURED, rule
    return e, "; ".join(parts), count(ok), rule


def claim_17(summary: pd.DataFrame, states: dict, names: dict) -> Judgement:
    variants = [PAPER, *names["variants"]]
    rule = CLAIMS[17].rule.format(variants=", ".join(names["variants"]))
    got = {(v, r, m): stat(summary, r, "pq", m, _last(summary, v), v) if _last(summary, v) else None
           for v in variants for r in REGIMES for m in ("overshoots", "backups")}
    # the βs measured in some regime, and the regimes every one of them runs:
    # each sum is over the same runs
    variants = [v for v in variants if any(got[v, r, "overshoots"] for r in REGIMES)]
    regimes = [r for r in REGIMES if all(got[v, r, m] for v in variants for m in ("overshoots", "backups"))]
    if len(variants) < 2 or not regimes:
        return None, "", UNMEASURED, rule
    rates = {v: tuple(sum(got[v, r, m][0] for r in regimes) for m in ("overshoots", "backups")) for v in variants}
    measured = (f"{' and '.join(regimes)}: " + "; ".join(
        f"{v}: {o:,.0f} overshooting writes ({100 * o / b:.3f}% of {b:,.0f} backups)" for v, (o, b) in rates.items()))
    none = any(o == 0 for o, _ in rates.values())
    return _last(summary), measured, HOLDS if none else FAILS, rule


def claim_18(summary: pd.DataFrame, states: dict, names: dict) -> Judgement:
    rule = CLAIMS[18].rule
    e = _last(summary)
    parts, raised = [], []
    for regime in REGIMES:
        r = stat(summary, regime, "pq", "negatives_raised", e) if e else None
        pos = stat(summary, regime, "pq", "failed_positive", e) if e else None
        neg = stat(summary, regime, "pq", "failed_negative", e) if e else None
        if r is None or pos is None or neg is None:
            continue
        raised.append(r[0] == 0)
        parts.append(f"{regime}: {r[0]:,.0f} writes raised a value below 0; of the failing pairs "
                     f"{100 * neg[0]:.1f}% are learned below 0 and {100 * pos[0]:.1f}% promoted above 0")
    if not parts:
        return e, "", UNMEASURED, rule
    return e, "; ".join(parts), HOLDS if all(raised) else FAILS, rule


def claim_19(summary: pd.DataFrame, states: dict, names: dict) -> Judgement:
    rule = CLAIMS[19].rule
    e = first_at_least(summary, MAP_EPISODE)
    pq = stat(summary, "self", "pq", "map_error", e) if e else None
    ql = stat(summary, "self", "qlambda", "map_error", e) if e else None
    if pq is None or ql is None:
        return e, "", UNMEASURED, rule
    ok = [pq[0] <= MAP_ERROR, pq[2] < ql[1]]
    return e, pct(pq, "PQ ") + "; " + pct(ql, "Q(λ) "), count(ok), rule


CLAIMS = {c.id: c for c in [
    Claim(14, "section 2.2", "PQ's updates move toward the optimums for most states (the paper's hedge)",
          ("pq",), REGIMES, ("strayed_states",), (1 - MOST,),
          sentence="\"since negative value functions are never promoted, the updating introduced by propagations "
          "would be made monotonically toward the optimums for most states, except for the actions with negative "
          "Q values\" (section 2.2)",
          fair=f"'most states' is read as more than half ({percent(MOST)}, as in claim 1: ours); a state strays "
          "once any write lowers one of its values with Q* > 0 or lifts one above its optimum, over the whole run",
          rule=f"at the last checkpoint, in each regime: holds if fewer than {percent(1 - MOST)} of the states "
          "had a value with Q* > 0 lowered or lifted above its optimum; partly in one regime; else does not hold",
          judge=claim_14),
    Claim(15, "ablation_{family}", "PQ converges to the optimum",
          ("pq",), REGIMES, ("value_error",), (PQ_ERROR,), told="variant",
          sentence="\"Second, the learning is guaranteed to converge to the optimum with a much faster converging "
          "speed than the traditional Q and Q(λ)-learning methods.\" (abstract)",
          fair=f"convergence is read off far longer runs (variant {{variant}}): the value error falling over the "
          f"last {TREND} checkpoints (ours) to below {percent(PQ_ERROR)}, the paper's own level for 'almost "
          "converged' (section 3.2)",
          rule=f"variant {{variant}}, at its last checkpoint, in each regime: holds if PQ's mean value error fell "
          f"at each of the last {TREND} checkpoints and is below {percent(PQ_ERROR)}; holds in both regimes, "
          "partly in one or if it only falls; else does not hold", judge=claim_15),
    Claim(16, "ablation_{family}", "The correctness of the teacher is not required",
          ("pq",), ("directed",), ("value_error",), (TEACHER_FACTOR,), told="variants",
          sentence="\"However, the robot learned only from its own experience, which means that the correctness "
          "of the teacher was not required.\" (section 3.3)",
          fair=f"'not required' is read as learning about as well with a mistaken teacher: a value error at most "
          f"{TEACHER_FACTOR} times the one with the optimal teacher (ours, as claim 9's factor), for teachers "
          "wrong at a share of the states and one that knows nothing",
          rule=f"directed, last checkpoint, variants {{variants}}: holds if under every mistaken teacher PQ's mean "
          f"value error is at most {TEACHER_FACTOR} times its error with the optimal teacher; partly under some; "
          "else does not hold", judge=claim_16),
    Claim(17, "ablation_{family}", "With a proper beta, promoted values never exceed their optimums",
          ("pq",), REGIMES, ("overshoots", "backups"), (), told="variants",
          sentence="\"By choosing a proper distance factor β, the promoted Q values are guaranteed not to exceed "
          "the respective optimums.\" (section 2.2)",
          fair="the paper gives no β, so every β run is a candidate (the paper variant's and variants "
          "{variants}); a guarantee admits no exception: a β is proper only with no overshooting write",
          rule="over the whole run, in the regimes every β runs, for PQ at each β (the paper variant's and "
          "{variants}): holds if at some β no write lifted a value with Q* > 0 above its optimum; else does not hold",
          judge=claim_17),
    Claim(18, "section 2.2", "Negative values are never promoted; failed actions are learned and kept",
          ("pq",), REGIMES, ("negatives_raised", "failed_positive", "failed_negative"), (),
          sentence="\"Negative value functions of the neighboring states never receive promotions in propagations.\" "
          "and \"b) the values of 'failed' actions could be learned and maintained thereafter if the "
          "corresponding state-action pair is explicitly experienced in learning.\" (section 2.2)",
          fair="both are guarantees: one write that raises a value below 0 breaks them; the failing pairs "
          "promoted above 0 while they were still 0 are what the paper itself concedes ('the promotions might be "
          "completely wrong'), so they are reported, not judged",
          rule="over the whole run, both regimes: holds if no write raised a value below 0; else does not hold "
          "(the shares of failing pairs learned below 0 and promoted above 0 are reported)", judge=claim_18),
    Claim(19, "fig6a", "Self-learning: PQ's value map is a very good approximation to the ground truth",
          PAPER_ALGOS, ("self",), ("map_error",), (MAP_ERROR,),
          sentence="\"The PQ-learning, as expected, offered a very good approximation to the ground truth.\" "
          "(section 3.2, figure 6(a))",
          fair=f"'very good' has no number in the paper: at most {percent(MAP_ERROR)} of the gray range off on "
          "average (ours), on figure 6's own scale, and closer than Q(λ) (the figure's comparison)",
          rule=f"self, first checkpoint >= {MAP_EPISODE} episodes: holds if PQ's mean map error is <= "
          f"{percent(MAP_ERROR)} and its 95% CI lies below Q(λ)'s; partly if one; else does not hold",
          judge=claim_19),
]}
# told no variant: they read the paper variant alone, and are judged in every config
ALWAYS = tuple(c.id for c in CLAIMS.values() if c.told is None)
NAMES = {c.id: c.told for c in CLAIMS.values() if c.told}

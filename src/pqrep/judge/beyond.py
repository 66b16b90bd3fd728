"""Claims beyond the paper (docs/method.md, "Claims", 7 to 11), judged on the
variants of config/studies/beyond.yaml.  Each claim is told in the config
(`claims:`) which variants it compares, so that renaming a variant keeps its
row measured; the names below are the defaults of that file."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from pqrep.judge.paper import PAPER_ALGOS, checkpoints, pct, stat
from pqrep.layout import PAPER
from pqrep.measure import scale

from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED, Claim, Judgement, count



def claim_7(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    v, rule = names["variant"], CLAIMS[7].rule.format(**names)
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    parts, ok = [], []
    for regime in ("self", "directed"):
        pq = stat(summary, regime, "pq", "value_error", e) if e else None
        ps = stat(summary, regime, "psweep", "value_error", e, v) if e else None
        if pq is None or ps is None:
            continue
        ok.append(pq[2] < ps[1])
        inf = stat(summary, regime, "psweep", "value_error", e, UNCAPPED) if e else None
        beside = "; " + pct(inf, "psweep without its cap ") if inf else ""
        parts.append(f"{regime}: " + pct(pq, "PQ ") + " vs " + pct(ps, "psweep ") + beside)
    if not ok:
        return e, "", UNMEASURED, rule
    return e, "; ".join(parts), count(ok), rule


UNCAPPED = "psweep_inf"  # prioritized sweeping to an empty queue, reported beside claim 7 when run


def curve(summary: pd.DataFrame, regime: str, algo: str, variant: str) -> tuple[np.ndarray, np.ndarray]:
    """(mean backups, mean value error) at every checkpoint of one learner, by backups."""
    rows = {}
    for metric in ("backups", "value_error"):
        r = summary[(summary.variant == variant) & (summary.regime == regime) & (summary.algo == algo)
                    & (summary.metric == metric)].sort_values("episode")
        rows[metric] = r.set_index("episode")["mean"]
    both = pd.concat(rows, axis=1).dropna()
    both = both[both.backups > 0].sort_values("backups")
    return both.backups.to_numpy(dtype=float), both.value_error.to_numpy(dtype=float)


def at_backups(backups: np.ndarray, errors: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The error curve read at other backup counts: linear in log backups
    between its points, NaN outside them."""
    return np.interp(np.log(at), np.log(backups), errors, left=np.nan, right=np.nan)


def claim_8(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    v, rule = names["variant"], CLAIMS[8].rule.format(**names)
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    parts, wins = [], []
    for regime in ("self", "directed"):
        pq_b, pq_e = curve(summary, regime, "pq", PAPER)
        ps_b, ps_e = curve(summary, regime, "psweep", v)
        if len(pq_b) < 2 or len(ps_b) < 2:
            continue
        theirs = at_backups(ps_b, ps_e, pq_b)
        matched = ~np.isnan(theirs)
        if not matched.any():
            if pq_b[0] > ps_b[-1] and ps_e[-1] < pq_e[0]:  # psweep ends with fewer backups and a lower error
                wins.append(0.0)
                parts.append(f"{regime}: no shared backup count; psweep {100 * ps_e[-1]:.1f}% with "
                             f"{ps_b[-1]:,.0f} backups, below PQ's {100 * pq_e[0]:.1f}% with {pq_b[0]:,.0f}")
            else:
                parts.append(f"{regime}: the two curves share no backup count")
            continue
        ahead = int((pq_e[matched] < theirs[matched]).sum())
        wins.append(ahead / int(matched.sum()))
        k = np.flatnonzero(matched)[-1]
        parts.append(f"{regime}: PQ lower at {ahead} of {int(matched.sum())} matched backup counts; at "
                     f"{pq_b[k]:,.0f} backups PQ {100 * pq_e[k]:.1f}% vs psweep {100 * theirs[k]:.1f}%")
    if not wins:
        return e, "; ".join(parts), UNMEASURED, rule
    verdict = HOLDS if all(w == 1 for w in wins) else PARTLY if any(w > 0 for w in wins) else FAILS
    return e, "; ".join(parts), verdict, rule


def claim_9(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    v, rule = names["variant"], CLAIMS[9].rule.format(**names)
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    clean = stat(summary, "directed", "pq", "value_error", e) if e else None
    noisy = stat(summary, "directed", "pq", "value_error", e, v) if e else None
    ql = stat(summary, "directed", "qlambda", "value_error", e, v) if e else None
    if clean is None or noisy is None:
        return e, "", UNMEASURED, rule
    times = f" ({noisy[0] / clean[0]:.1f} times)" if clean[0] > 0 else ""
    measured = pct(clean, "PQ noise-free ") + "; " + pct(noisy, f"PQ in {v} ") + times
    if ql:
        measured += "; " + pct(ql, f"Q(λ) in {v} ")
    verdict = HOLDS if noisy[0] > NOISE_FACTOR * clean[0] else PARTLY if noisy[0] > clean[0] else FAILS
    return e, measured, verdict, rule


def claim_10(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    v, rule = names["variant"], CLAIMS[10].rule.format(**names)
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    parts, ok = [], []
    for regime in ("self", "directed"):
        pq = stat(summary, regime, "pq", "value_error", e, v) if e else None
        ql = stat(summary, regime, "qlambda", "value_error", e, v) if e else None
        clean = stat(summary, regime, "pq", "value_error", e) if e else None
        if pq is None or ql is None:
            continue
        ok.append(pq[2] < ql[1])
        cost = f" (discrete {100 * clean[0]:.1f}%)" if clean else ""
        parts.append(f"{regime}: " + pct(pq, "PQ ") + cost + " vs " + pct(ql, "Q(λ) "))
    if not ok:
        return e, "", UNMEASURED, rule
    return e, "; ".join(parts), count(ok), rule


def claim_11(summary: pd.DataFrame, states: int, names: dict) -> Judgement:
    rule = CLAIMS[11].rule.format(variants=", ".join(names["variants"]))
    # CPU time is not here: its exponent changes from run to run, and a verdict
    # table is bytes for bytes the same on every run (the scale table has it)
    metrics = ("backups", "memory_bytes")
    got = {v: [stat(summary, "directed", "pq", m, _last(summary, v), v) for m in metrics]
           for v in names["variants"] if v in states and _last(summary, v) is not None}
    if len(got) < 2 or any(None in s for s in got.values()):
        return None, "", UNMEASURED, rule
    n = [states[v] for v in got]
    k_backups, k_memory = (scale.exponent(n, [s[i][0] for s in got.values()]) for i in range(2))
    reach = [scale.episodes_to(summary, v, "directed", "pq") for v in got]
    cost = [_backups_at(summary, v, x) for v, x in zip(got, reach)]
    measured = (f"PQ at {', '.join(f'{x:,}' for x in n)} states: backups k = {k_backups:.2f} ("
                + ", ".join(f"{s[0][0]:,.0f}" for s in got.values()) + f"), memory k = {k_memory:.2f} ("
                + ", ".join(f"{s[1][0] / 2**20:.1f} MB" for s in got.values()) + "); 90% learned at episode "
                + ", ".join("never" if math.isnan(x) else f"{x:,.0f}" for x in reach)
                + " (backups by then: " + ", ".join("-" if math.isnan(c) else f"{c:,.0f}" for c in cost) + ")")
    ok = [round(k_backups, 2) <= GROWTH and round(k_memory, 2) <= GROWTH, not any(math.isnan(x) for x in reach)]
    return _last(summary, next(iter(got))), measured, count(ok), rule


def _backups_at(summary, variant, episode):
    if math.isnan(episode):
        return math.nan
    got = stat(summary, "directed", "pq", "backups", int(episode), variant)
    return got[0] if got else math.nan


def _last(summary, variant):
    e = summary[summary.variant == variant].episode
    return int(e.max()) if len(e) else None


NOISE_FACTOR = 2  # claim 9: PQ's value error under slip at most twice its noise-free one
GROWTH = 1  # claim 11: fitted growth exponents k at most 1 (linear in the number of states)

REPLAY = ("\"The 'replay' process, which is similar to the 'experience replay' technique used by Thrun [1] and "
          "Lin [14], does not affect the learning convergence in general.\" (section 2.2)")
CLAIMS = {c.id: c for c in [
    Claim(7, "ablation_{family}", "Beyond the paper: PQ learns values better than prioritized sweeping, per episode",
          ("pq", "psweep"), ("self", "directed"), ("value_error",), (), told="variant", sentence=REPLAY,
          fair="not a claim of the paper's: its temporal propagation replays every remembered experience, as "
          "prioritized sweeping (Moore & Atkeson 1993) does, which the paper does not compare; intervals apart "
          "is the plainest 'better'; prioritized sweeping without its backup cap is reported beside",
          rule="at the last checkpoint, in each regime: PQ's 95% CI of the value error lies below "
          "prioritized sweeping's (variant {variant}); holds in both regimes, partly in one", judge=claim_7),
    Claim(8, "compute_{family}", "Beyond the paper: PQ is better than prioritized sweeping per backup too",
          ("pq", "psweep"), ("self", "directed"), ("value_error", "backups"), (), told="variant", sentence=REPLAY,
          fair="not a claim of the paper's: 'per backup' is read on the error-against-backups curves, each "
          "learner's mean error at the same backup counts (PQ's checkpoints, prioritized sweeping's curve "
          "read between its points, linear in log backups), where the two curves overlap",
          rule="in each regime, at every backup count of PQ's checkpoints that prioritized sweeping's curve "
          "(variant {variant}) also covers: holds if PQ's mean value error is the lower at all of them in both "
          "regimes; partly if at some; else does not hold", judge=claim_8),
    Claim(9, "sweep_{family}", "The paper's named limit: PQ's learning might be noise sensitive",
          PAPER_ALGOS, ("directed",), ("value_error",), (NOISE_FACTOR,), told="variant",
          sentence="\"Secondly, this method does not consider uncertainties in state transitions and rewarding. "
          "Consequently, the learning might be noise sensitive since the influence of the noise would also be "
          "recursively propagated to all related states.\" (section 4)",
          fair=f"a limitation the paper states: it holds when the noise hurts PQ, here when slipping transitions "
          f"(variant {{variant}}) raise its value error more than {NOISE_FACTOR} times (ours); Q(λ) under the same "
          "noise is reported beside",
          rule=f"directed, last checkpoint, variant {{variant}}: the limitation holds if PQ's mean value error is "
          f"more than {NOISE_FACTOR} times its noise-free one; partly if it rises less; does not hold if it "
          "does not rise", judge=claim_9),
    Claim(10, "ablation_{family}", "Beyond the paper: PQ's advantage survives continuous dynamics seen through the grid",
          PAPER_ALGOS, ("self", "directed"), ("value_error",), (), told="variant",
          sentence="\"Learning states were obtained by uniformly partitioning the feature space with a resolution "
          "of 5cm and 1°\" (section 3.1)",
          fair="not a claim of the paper's: its robot moves continuously and sees the grid, while the paper's "
          "ground truth is a table; the same comparison as claim 3's, on intervals",
          rule="continuous dynamics (variant {variant}), last checkpoint: holds if PQ's 95% CI of the "
          "value error lies below Q(λ)'s in both regimes; partly in one; else does not hold", judge=claim_10),
    Claim(11, "scale_{family}", "Beyond the paper: PQ's cost grows no faster than the state space, and it still learns",
          ("pq",), ("directed",), ("backups", "memory_bytes", "pct_learned"), (GROWTH, scale.LEARNED), told="variants",
          sentence="\"This method uses a special action value propagation technique ... to achieve fast learning "
          "convergence in large state spaces.\" (abstract)",
          fair=f"not a claim of the paper's: 'large state spaces' read as finer grids of the same task; linear "
          f"growth (k <= {GROWTH}) is ours; CPU seconds vary between machines and runs, so their exponent is "
          "reported in the scale table and figure, not judged",
          rule=f"variants {{variants}}, directed, last checkpoint: holds if PQ's backups and memory in use grow "
          f"at most linearly with the number of states (fitted exponents k <= {GROWTH}, to two decimals) "
          f"and its mean share of learned states reaches {100 * scale.LEARNED:g}% at every resolution; partly if only "
          "one of the two; else does not hold (CPU seconds: the family's scale figure, not judged, as "
          "they vary between runs)", judge=claim_11),
]}
# the claims table's view: (id, figure, words, judge); what each is told in the config
BEYOND_CLAIMS = [(c.id, c.figure, c.words, c.judge) for c in CLAIMS.values()]
NAMES = {c.id: c.told for c in CLAIMS.values()}

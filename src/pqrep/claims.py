"""The paper's claims (SPEC section 6) beside what we measured, and the
questions beyond the paper (issue 7) judged the same way.

Each claim is a function of summary.csv (the paper variant) that returns the
episode it is judged at, the measured figures and a verdict, decided by the
rule written in its row: "holds", "partly" or "does not hold" ("not measured"
when the config did not run what the claim needs).
"""
import math
import threading
import weakref
from html import escape

import pandas as pd

from pqrep.config import PAPER

HOLDS, PARTLY, FAILS, UNMEASURED = "holds", "partly", "does not hold", "not measured"
BEYOND_FIRST = 7  # claims 7 on judge the families of config/beyond.yaml, not the paper
COLUMNS = ("id", "figure", "claim", "episode", "measured", "verdict", "rule")


def stat(summary, regime, algo, metric, episode, variant=PAPER):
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


def checkpoints(summary):
    return sorted(summary[summary.variant == PAPER].episode.unique())


def first_at_least(summary, episode):
    later = [e for e in checkpoints(summary) if e >= episode]
    return later[0] if later else None


def last_at_most(summary, episode):
    earlier = [e for e in checkpoints(summary) if e <= episode]
    return earlier[-1] if earlier else None


def pct(s, label=""):
    mean, lo, hi, n = s
    ci = "" if math.isnan(lo) else f" [{100 * lo:.1f}, {100 * hi:.1f}]"
    return f"{label}{100 * mean:.1f}%{ci} (n={n})"


def claim_1(summary, states):
    rule = ("holds if PQ's mean share of learned states is >= 50% at the first checkpoint "
            ">= 100 episodes; partly if it is by 4x that many episodes; else does not hold")
    e = first_at_least(summary, 100)
    s = stat(summary, "self", "pq", "pct_learned", e) if e else None
    if s is None:
        return e, "", UNMEASURED, rule
    if s[0] >= 0.5:
        return e, pct(s, "PQ "), HOLDS, rule
    later = [x for x in checkpoints(summary) if e < x <= 4 * e]
    reached = [x for x in later if (stat(summary, "self", "pq", "pct_learned", x) or (0,))[0] >= 0.5]
    measured = pct(s, "PQ ") + (f"; >= 50% at {reached[0]}" if reached else "")
    return e, measured, PARTLY if reached else FAILS, rule


def claim_2(summary, states):
    rule = ("holds if Q(lambda)'s mean share of learned states at the first checkpoint >= 1000 "
            "episodes is within 35-65%; partly if within 20-80%; else does not hold")
    e = first_at_least(summary, 1000)
    s = stat(summary, "self", "qlambda", "pct_learned", e) if e else None
    if s is None:
        return e, "", UNMEASURED, rule
    verdict = HOLDS if 0.35 <= s[0] <= 0.65 else PARTLY if 0.2 <= s[0] <= 0.8 else FAILS
    return e, pct(s, "Q(lambda) "), verdict, rule


def claim_3(summary, states):
    rule = ("at the first checkpoint >= 5000 episodes: holds if PQ's mean value error is < 8% "
            "and Q(lambda)'s within 30-50%; partly if one of the two; else does not hold")
    e = first_at_least(summary, 5000)
    pq = stat(summary, "self", "pq", "value_error", e) if e else None
    ql = stat(summary, "self", "qlambda", "value_error", e) if e else None
    if pq is None or ql is None:
        return e, "", UNMEASURED, rule
    ok = [pq[0] < 0.08, 0.30 <= ql[0] <= 0.50]
    return e, pct(pq, "PQ ") + "; " + pct(ql, "Q(lambda) "), _count(ok), rule


def claim_4(summary, states):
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
    return e, "; ".join(parts), _count(ok), rule


def claim_5(summary, states):
    rule = ("directed, at the last checkpoint <= 100 episodes: holds if PQ's mean semi-optimal "
            "accuracy is >= 90% and its mean value error <= 20%; partly if one; else does not hold")
    e = last_at_most(summary, 100)
    acc = stat(summary, "directed", "pq", "acc_semi", e) if e else None
    err = stat(summary, "directed", "pq", "value_error", e) if e else None
    if acc is None or err is None:
        return e, "", UNMEASURED, rule
    measured = pct(acc, "semi-optimal accuracy ") + "; " + pct(err, "value error ")
    return e, measured, _count([acc[0] >= 0.9, err[0] <= 0.2]), rule


def claim_6(summary, states):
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
    return e, measured, HOLDS if d == 0 else PARTLY if d < 0.01 * b else FAILS, rule


def _count(ok):
    return HOLDS if all(ok) else PARTLY if any(ok) else FAILS


# --- beyond the paper (issue 7): judged on the ablation families' variants ----

def claim_7(summary, states):
    rule = ("at the last checkpoint, in each regime: PQ's 95% CI of the value error lies below "
            "prioritized sweeping's (variant baselines, n = 10); holds in both regimes, partly in one")
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    parts, ok = [], []
    for regime in ("self", "directed"):
        pq = stat(summary, regime, "pq", "value_error", e) if e else None
        ps = stat(summary, regime, "psweep", "value_error", e, "baselines") if e else None
        if pq is None or ps is None:
            continue
        ok.append(pq[2] < ps[1])
        parts.append(f"{regime}: " + pct(pq, "PQ ") + " vs " + pct(ps, "psweep "))
    if not ok:
        return e, "", UNMEASURED, rule
    return e, "; ".join(parts), _count(ok), rule


def claim_8(summary, states):
    rule = ("directed, last checkpoint: holds if PQ has the lower mean value error with no more "
            "backups than prioritized sweeping (n = 10); partly if lower error but more backups; "
            "else does not hold")
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    got = [stat(summary, "directed", "pq", m, e) if e else None for m in ("value_error", "backups")]
    ps = [stat(summary, "directed", "psweep", m, e, "baselines") if e else None
          for m in ("value_error", "backups")]
    if None in got or None in ps:
        return e, "", UNMEASURED, rule
    measured = (f"PQ {100 * got[0][0]:.1f}% with {got[1][0]:.0f} backups; psweep "
                f"{100 * ps[0][0]:.1f}% with {ps[1][0]:.0f} backups")
    lower = got[0][0] < ps[0][0]
    return e, measured, HOLDS if lower and got[1][0] <= ps[1][0] else PARTLY if lower else FAILS, rule


def claim_9(summary, states):
    rule = ("directed, last checkpoint, slip 0.1: holds if PQ's mean value error is at most twice "
            "its noise-free one; partly if it is still below Q(lambda)'s at slip 0.1; else does not hold")
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    clean = stat(summary, "directed", "pq", "value_error", e) if e else None
    noisy = stat(summary, "directed", "pq", "value_error", e, "slip_0.1") if e else None
    ql = stat(summary, "directed", "qlambda", "value_error", e, "slip_0.1") if e else None
    if clean is None or noisy is None:
        return e, "", UNMEASURED, rule
    measured = pct(clean, "PQ noise-free ") + "; " + pct(noisy, "PQ at slip 0.1 ")
    if ql:
        measured += "; " + pct(ql, "Q(lambda) at slip 0.1 ")
    verdict = HOLDS if noisy[0] <= 2 * clean[0] else PARTLY if ql and noisy[0] < ql[0] else FAILS
    return e, measured, verdict, rule


def claim_10(summary, states):
    rule = ("continuous dynamics (variant continuous), last checkpoint: holds if PQ's 95% CI of the "
            "value error lies below Q(lambda)'s in both regimes; partly in one; else does not hold")
    e = checkpoints(summary)[-1] if checkpoints(summary) else None
    parts, ok = [], []
    for regime in ("self", "directed"):
        pq = stat(summary, regime, "pq", "value_error", e, "continuous") if e else None
        ql = stat(summary, regime, "qlambda", "value_error", e, "continuous") if e else None
        clean = stat(summary, regime, "pq", "value_error", e) if e else None
        if pq is None or ql is None:
            continue
        ok.append(pq[2] < ql[1])
        cost = f" (discrete {100 * clean[0]:.1f}%)" if clean else ""
        parts.append(f"{regime}: " + pct(pq, "PQ ") + cost + " vs " + pct(ql, "Q(lambda) "))
    if not ok:
        return e, "", UNMEASURED, rule
    return e, "; ".join(parts), _count(ok), rule


SCALE_VARIANTS = ("scale_x1", "scale_x2", "scale_x4")  # the family scale


def claim_11(summary, states):
    rule = ("family scale, directed, last checkpoint: holds if PQ's backups and memory in use grow "
            "at most linearly with the number of states (fitted exponents k <= 1, to two decimals) "
            "and its mean share of learned states reaches 90% at every resolution; partly if only "
            "one of the two; else does not hold (CPU seconds: figure scale_scale, not judged, as "
            "they vary between runs)")
    from pqrep.scale import episodes_to, exponent
    got = {v: [stat(summary, "directed", "pq", m, _last(summary, v), v) for m in ("backups", "memory_bytes")]
           for v in SCALE_VARIANTS if v in states and _last(summary, v) is not None}
    if len(got) < 2 or any(None in s for s in got.values()):
        return None, "", UNMEASURED, rule
    n = [states[v] for v in got]
    k_backups = exponent(n, [s[0][0] for s in got.values()])
    k_memory = exponent(n, [s[1][0] for s in got.values()])
    reach = [episodes_to(summary, v, "directed", "pq") for v in got]
    measured = (f"PQ at {', '.join(f'{x:,}' for x in n)} states: backups k = {k_backups:.2f} ("
                + ", ".join(f"{s[0][0]:,.0f}" for s in got.values()) + f"), memory k = {k_memory:.2f} ("
                + ", ".join(f"{s[1][0] / 2**20:.1f} MB" for s in got.values()) + "); 90% learned at episode "
                + ", ".join("never" if math.isnan(x) else f"{x:.0f}" for x in reach))
    ok = [round(k_backups, 2) <= 1 and round(k_memory, 2) <= 1, not any(math.isnan(x) for x in reach)]
    return _last(summary, next(iter(got))), measured, _count(ok), rule


def _task_claim(tasks, column, what):
    """Claims 12, 13 from tasks_claims.csv (pqrep.tasks_table.claims)."""
    rule = (f"config/tasks.yaml, every task and regime: PQ wins if its greedy return comes within 5% "
            f"of the optimum in fewer {what} than the best of the other learners (mean over seeds, "
            f"first checkpoint); holds if it wins everywhere, partly somewhere, else does not hold")
    if tasks is None or tasks.empty:
        return None, "", UNMEASURED, rule
    wins = tasks[column].astype(bool)
    column_of = {"per_episode": ("pq_episode", "best_by_episode", "best_episode"),
                 "per_backup": ("pq_backups", "best_by_backups", "best_backups")}[column]

    def when(x):
        return "never" if math.isnan(x) else f"{x:,.0f}"

    parts = [f"{r.task} {r.regime}: PQ {when(getattr(r, column_of[0]))} vs "
             f"{getattr(r, column_of[1])} {when(getattr(r, column_of[2]))}"
             + ("" if w or not isinstance(r.why, str) or not r.why else f" ({r.why})")
             for r, w in zip(tasks.itertuples(), wins)]
    verdict = HOLDS if wins.all() else PARTLY if wins.any() else FAILS
    return None, f"PQ wins {int(wins.sum())} of {len(wins)}: " + "; ".join(parts), verdict, rule


def claim_12(tasks):
    return _task_claim(tasks, "per_episode", "episodes")


def claim_13(tasks):
    return _task_claim(tasks, "per_backup", "backups")


def _last(summary, variant):
    e = summary[summary.variant == variant].episode
    return int(e.max()) if len(e) else None


CLAIMS = [
    (1, "fig4", "Self-learning: PQ has learned most states after about 100 episodes", claim_1),
    (2, "fig4", "Self-learning: Q(lambda) has learned only about half the states after 1000 episodes", claim_2),
    (3, "fig5", "Self-learning, 5000 episodes: PQ value error below 8%, Q(lambda) around 40%", claim_3),
    (4, "fig7", "Self-learning: PQ beats Q(lambda) on optimal and on semi-optimal accuracy", claim_4),
    (5, "fig8-10", "Directed: PQ reaches high accuracy and low value error within tens of episodes", claim_5),
    (6, "section 2.2", "PQ's Q values of non-failed actions rise monotonically toward the optimum", claim_6),
    # beyond the paper (issue 7, config/beyond.yaml): not the paper's claims, but what a reader asks next
    (7, "ablation_baselines", "Beyond the paper: PQ learns values better than prioritized sweeping, per episode", claim_7),
    (8, "compute_baselines", "Beyond the paper: PQ is better than prioritized sweeping per backup too", claim_8),
    (9, "sweep_noise", "Beyond the paper: PQ survives noisy transitions (slip 0.1), the paper's named limit", claim_9),
    (10, "ablation_continuous", "Beyond the paper: PQ's advantage survives continuous dynamics seen through the grid", claim_10),
    (11, "scale_scale", "Beyond the paper: PQ's cost grows no faster than the state space, and it still learns", claim_11),
    # issue 17 (config/tasks.yaml): the abstract's "applicable to most reinforcement learning tasks"
    (12, "tasks", "Beyond the paper: on standard tasks PQ beats the best baseline per episode", claim_12),
    (13, "tasks_why", "Beyond the paper: on standard tasks PQ beats the best baseline per backup", claim_13),
]
TASK_CLAIMS = (12, 13)  # judged from tasks_claims.csv, not summary.csv


def table(summary, states, tasks=None, readings=None):
    """`states`: variant -> its number of states (the scale claim needs them);
    `tasks`: tasks_claims.csv when the config runs standard tasks;
    `readings`: readings_summary.csv when it runs a reading search (SPEC 8),
    which adds, for claims 1 to 6, how many readings each holds under and the
    reading closest to the paper's figure."""
    rows = []
    for cid, figure, words, judge in CLAIMS:
        episode, measured, verdict, rule = judge(tasks) if cid in TASK_CLAIMS else judge(summary, states)
        if verdict == UNMEASURED and cid in TASK_CLAIMS:
            measured = "not run by this config: the tasks are in config/tasks.yaml (make tasks)"
        elif verdict == UNMEASURED and cid >= BEYOND_FIRST:
            measured = "not run by this config: its family is in config/beyond.yaml (make beyond)"
        rows.append({"id": cid, "figure": figure, "claim": words,
                     "episode": "" if episode is None else int(episode),
                     "measured": measured, "verdict": verdict, "rule": rule})
    frame = pd.DataFrame(rows, columns=list(COLUMNS))
    if readings is not None:
        by_claim = readings.set_index("claim")
        frame["readings"] = [
            f"holds under {r['holds']} of {r['readings']} ({r['partly']} partly)" if cid in by_claim.index else ""
            for cid in frame.id for r in [by_claim.loc[cid] if cid in by_claim.index else None]]
        frame["closest reading"] = [by_claim.loc[cid, READING_CLOSEST] if cid in by_claim.index else ""
                                    for cid in frame.id]
    return frame


READING_CLOSEST = "the reading closest to the paper's figure"


def markdown(claims):
    extra = "readings" in claims.columns  # a reading search's counts (SPEC 8)
    lines = ["| # | figure | the paper claims | episode | we measured (mean [95% CI]) | verdict | rule |"
             + (" readings | closest reading |" if extra else ""),
             "| --- | --- | --- | --- | --- | --- | --- |" + (" --- | --- |" if extra else "")]
    for r in claims.to_dict("records"):
        lines.append(f"| {r['id']} | {r['figure']} | {r['claim']} | {r['episode']} | {r['measured']} | "
                     f"**{r['verdict']}** | {r['rule']} |"
                     + (f" {r['readings']} | {r['closest reading']} |" if extra else ""))
    return "\n".join(lines) + "\n"


VERDICT_COLOURS = {HOLDS: "#1a7f37", PARTLY: "#9a6700", FAILS: "#cf222e", UNMEASURED: "#57606a"}


def _badge(verdict):
    return (f'<span class="verdict" style="background:{VERDICT_COLOURS.get(verdict, "#57606a")};'
            f'color:#fff;border-radius:4px;padding:1px 6px;white-space:nowrap">{escape(verdict)}</span>')


def html(claims, columns=COLUMNS):
    """The claims as an HTML table (a fragment), each verdict a coloured badge."""
    names = {"id": "#", "figure": "figure", "claim": "the paper claims", "episode": "episode",
             "measured": "we measured (mean [95% CI])", "verdict": "verdict", "rule": "rule",
             "readings": "readings (SPEC 8)", "closest reading": "the reading closest to the paper"}
    cell = 'style="border-bottom:1px solid #d0d7de;padding:4px 6px;vertical-align:top;text-align:left"'
    head = "".join(f"<th {cell}>{names[c]}</th>" for c in columns)
    rows = []
    for r in claims.to_dict("records"):
        cells = "".join(f"<td {cell}>{_badge(r[c]) if c == 'verdict' else escape(str(r[c]))}</td>"
                        for c in columns)
        rows.append(f'<tr class="claim" data-verdict="{escape(r["verdict"])}">{cells}</tr>')
    return (f'<table class="claims" style="border-collapse:collapse;font-size:13px">'
            f"<thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>\n")


def html_page(claims, title):
    """A standalone page of the whole table, for the report's Claims category."""
    return (f'<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>{escape(title)}</title></head>'
            f'<body style="font-family:sans-serif;background:#fff;color:#1f2328;margin:16px">'
            f"<h1 style='font-size:18px'>{escape(title)}</h1>{html(claims, tuple(claims.columns))}"
            "</body></html>\n")

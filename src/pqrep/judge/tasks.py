"""Is PQ a general method?  The learners side by side on every
task of a config: how soon the greedy policy's return comes within 5% of the
optimum, per episode and per backup, and what in the task explains where PQ
does not beat the best baseline.  All from summary.csv and the ground truths.
"""
import math

import numpy as np
import pandas as pd

from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED, Claim, Judgement

WITHIN = 0.05  # the greedy policy's return within 5% of the optimum
PQ = "pq"
MISLEADING = 0.01  # a share of promotions leading astray above this: little smoothness (the robot: 0.07%)
COLUMNS = ("task", "variant", "states", "actions", "stochastic", "positive_share", "overshoot_share",
           "misleading_share", "assumptions",
           "regime", "algo", "episodes_budget", "episode_within", "return_gap", "return_gap_ci_low",
           "return_gap_ci_high", "backups_within", "backups_ci_low", "backups_ci_high",
           "final_return_gap", "final_ci_low", "final_ci_high")
CLAIM_COLUMNS = ("task", "regime", "pq_episode", "best_by_episode", "best_episode", "per_episode",
                 "pq_backups", "best_by_backups", "best_backups", "per_backup", "why", "assumptions")
ROBOT = "robot (paper)"  # the paper's own task's label in the tables: reported beside the standard tasks


def diagnostics(truth: dict[str, np.ndarray], coords: np.ndarray, beta: float) -> dict:
    """What the paper's assumptions need of a task, from its ground truth:
    the share of non-terminal states with V* > 0 (under assumption 1 only those
    are ever promoted), whether the table is stochastic, and, over the pairs
    (u, n) within reach in one layer with V*(u) > 0, how far the values are
    from PQ's spatial smoothness: `overshoot_share`, the share of (u, n, b)
    with Q*(u, b) > 0 where promoting Q(n, b) to rho Q*(u, b) overshoots
    Q*(n, b); `misleading_share`, the share of (u, n) where such a promotion
    makes an action other than pi*(n) look better than V*(n) (it then leads
    the greedy policy astray).  0: never; 1: always."""
    terminal, Q, V, policy = truth["terminal"], truth["Q"], truth["V"], truth["policy"]
    live = ~terminal
    R = int(math.ceil(1 / beta))
    # at[layer, R + i, R + j]: the state on that cell (-1: none), R cells of border
    layer, i, j = coords.T
    at = np.full((layer.max() + 1, i.max() + 1 + 2 * R, j.max() + 1 + 2 * R), -1, dtype=np.int64)
    at[layer, i + R, j + R] = np.arange(len(coords))
    u = np.flatnonzero(live & (V > 0))
    up = Q[u] > 0  # [u, b]
    over = total = misled = pairs = 0
    for di in range(-R, R + 1):
        for dj in range(-R, R + 1):
            rho = 1 - min(1.0, beta * math.hypot(di, dj))
            if (di, dj) == (0, 0) or rho <= 0:
                continue
            n = at[layer[u], i[u] + R + di, j[u] + R + dj]
            ok = n >= 0
            ok[ok] = live[n[ok]]
            uu, nn, uup = u[ok], n[ok], up[ok]
            promoted = rho * Q[uu]  # [pairs, b]
            total += int(uup.sum())
            over += int((uup & (promoted > Q[nn] + 1e-12)).sum())
            others = np.arange(Q.shape[1])[None, :] != policy[nn][:, None]
            pairs += len(nn)
            misled += int((uup & others & (promoted > V[nn][:, None] + 1e-12)).any(axis=1).sum())
    nan = float("nan")
    stochastic = bool(truth["outcome_prob"].size)
    positive_share = float((V[live] > 0).mean())
    return {"positive_share": positive_share, "stochastic": stochastic,
            "overshoot_share": over / total if total else nan,
            "misleading_share": misled / pairs if pairs else nan,
            "assumptions": bool(negative_only_at_failure(truth) and positive_share == 1 and not stochastic)}


def negative_only_at_failure(truth: dict[str, np.ndarray]) -> bool:
    """The paper's first assumption, "Negative rewards are received only at
    the end of the failed learning episodes": every negative reward of a
    non-terminal state's action ends the episode (an outcome code, or a
    terminal state).  With the second (every V* > 0: positive_share 1) and
    the third, read as deterministic transitions (the paper's conclusion: the
    method "does not consider uncertainties in state transitions"), they
    make the tasks on which the paper's analysis applies."""
    live = ~truth["terminal"]
    if truth["outcome_prob"].size:
        nxt, reward = truth["outcome_next"][live], truth["outcome_reward"][live]
        reward = np.where(truth["outcome_prob"][live] > 0, reward, 0.0)
    else:
        nxt, reward = truth["next"][live], truth["reward"][live]
    ends = (nxt < 0) | truth["terminal"][np.maximum(nxt, 0)]
    return bool(np.all((reward >= 0) | ends))


def _row(summary, variant, regime, algo, metric, episode):
    r = summary[(summary.variant == variant) & (summary.regime == regime) & (summary.algo == algo)
                & (summary.metric == metric) & (summary.episode == episode)]
    return r.iloc[0] if len(r) else None


def table(summary: pd.DataFrame, tasks: dict) -> pd.DataFrame:
    """`tasks`: variant -> (task label, states, actions, diagnostics dict)."""
    rows = []
    for variant, (label, states, actions, diag) in tasks.items():
        mine = summary[summary.variant == variant]
        episodes = sorted(mine.episode.unique())
        for (regime, algo), _ in mine.groupby(["regime", "algo"], sort=False):
            within = None
            for e in episodes:
                r = _row(summary, variant, regime, algo, "return_gap", e)
                if r is not None and r["mean"] <= WITHIN:
                    within = e
                    break
            gap = _row(summary, variant, regime, algo, "return_gap", within) if within else None
            backups = _row(summary, variant, regime, algo, "backups", within) if within else None
            final = _row(summary, variant, regime, algo, "return_gap", episodes[-1])
            nan = float("nan")
            rows.append({
                "task": label, "variant": variant, "states": states, "actions": actions, **diag,
                "regime": regime, "algo": algo, "episodes_budget": int(episodes[-1]),
                "episode_within": within if within is not None else nan,
                **{k: (gap[c] if gap is not None else nan)
                   for k, c in (("return_gap", "mean"), ("return_gap_ci_low", "ci_low"),
                                ("return_gap_ci_high", "ci_high"))},
                **{k: (backups[c] if backups is not None else nan)
                   for k, c in (("backups_within", "mean"), ("backups_ci_low", "ci_low"),
                                ("backups_ci_high", "ci_high"))},
                "final_return_gap": final["mean"], "final_ci_low": final.ci_low,
                "final_ci_high": final.ci_high})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def why(r: pd.Series) -> str:
    """What in the task stands against PQ (or "" when nothing does)."""
    reasons = []
    if r.positive_share == 0:
        reasons.append("every value is negative: nothing is ever promoted (assumption 1 fails)")
    elif r.positive_share < 0.5:
        reasons.append(f"only {100 * r.positive_share:.0f}% of the states have V* > 0")
    if r.stochastic:
        reasons.append("slippery (stochastic) transitions")
    if not math.isnan(r.misleading_share) and r.misleading_share > MISLEADING:
        reasons.append(f"little spatial smoothness: from {100 * r.misleading_share:.0f}% of the "
                       "neighbours in reach a promotion makes a worse action look best")
    return "; ".join(reasons)


def _key(x):
    return math.inf if math.isnan(x) else x


def claims(frame: pd.DataFrame) -> pd.DataFrame:
    """Per task and regime: does PQ's greedy return come within 5% sooner
    than every baseline's, per episode and per backup?  A learner that never
    does counts as infinitely late; a tie is not a win."""
    rows = []
    for (label, regime), g in frame.groupby(["task", "regime"], sort=False):
        if PQ not in set(g.algo) or len(g) < 2:
            continue
        pq = g[g.algo == PQ].iloc[0]
        others = g[g.algo != PQ]
        by_episode = others.loc[others.episode_within.map(_key).idxmin()]
        by_backup = others.loc[others.backups_within.map(_key).idxmin()]
        rows.append({
            "task": label, "regime": regime,
            "pq_episode": pq.episode_within, "best_by_episode": by_episode.algo,
            "best_episode": by_episode.episode_within,
            "per_episode": _key(pq.episode_within) < _key(by_episode.episode_within),
            "pq_backups": pq.backups_within, "best_by_backups": by_backup.algo,
            "best_backups": by_backup.backups_within,
            "per_backup": _key(pq.backups_within) < _key(by_backup.backups_within),
            "why": why(pq), "assumptions": bool(pq.assumptions)})
    return pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))


def _when(x):
    return "never" if math.isnan(x) else f"{x:,.0f}"


def _pct(x):
    """x as a percentage to one decimal; a gap of -1e-16 (rounding) reads 0.0, not -0.0."""
    return f"{round(100 * x, 1) + 0.0:.1f}"


def markdown(frame: pd.DataFrame, verdicts: pd.DataFrame) -> str:
    lines = ["| task | regime | learner | episodes to 5% | return gap there [95% CI] | backups there "
             "[95% CI] | final return gap [95% CI] |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in frame.itertuples():
        there = ("" if math.isnan(r.return_gap) else
                 f"{_pct(r.return_gap)}% [{_pct(r.return_gap_ci_low)}, {_pct(r.return_gap_ci_high)}]")
        backups = ("" if math.isnan(r.backups_within) else
                   f"{r.backups_within:,.0f} [{r.backups_ci_low:,.0f}, {r.backups_ci_high:,.0f}]")
        lines.append(f"| {r.task} | {r.regime} | {r.algo} | {_when(r.episode_within)} | {there} | {backups} "
                     f"| {_pct(r.final_return_gap)}% [{_pct(r.final_ci_low)}, {_pct(r.final_ci_high)}] |")
    lines += ["", "| task | regime | PQ, episodes | best baseline | its episodes | PQ wins per episode "
              "| PQ, backups | best baseline | its backups | PQ wins per backup | what stands against PQ |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in verdicts.itertuples():
        lines.append(f"| {r.task} | {r.regime} | {_when(r.pq_episode)} | {r.best_by_episode} | "
                     f"{_when(r.best_episode)} | {'yes' if r.per_episode else 'no'} | {_when(r.pq_backups)} | "
                     f"{r.best_by_backups} | {_when(r.best_backups)} | {'yes' if r.per_backup else 'no'} | "
                     f"{r.why} |")
    return "\n".join(lines) + "\n"


# --- claims 12 and 13 (docs/method.md, "Claims"): the abstract's "applicable
# to most reinforcement learning tasks", from tasks_claims.csv

def _task_claim(tasks, column, cid):
    """Claims 12, 13 from tasks_claims.csv (see claims above): judged over the
    standard tasks alone; the wins on those that satisfy the paper's three
    assumptions, and on the paper's own robot, are reported beside."""
    rule = CLAIMS[cid].rule
    if tasks is None or tasks.empty:
        return None, "", UNMEASURED, rule
    column_of = {"per_episode": ("pq_episode", "best_by_episode", "best_episode"),
                 "per_backup": ("pq_backups", "best_by_backups", "best_backups")}[column]

    def when(x):
        return "never" if math.isnan(x) else f"{x:,.0f}"

    def case(r):
        won = bool(getattr(r, column))
        return (f"{r.task} {r.regime}: PQ {when(getattr(r, column_of[0]))} vs "
                f"{getattr(r, column_of[1])} {when(getattr(r, column_of[2]))}"
                + ("" if won or not isinstance(r.why, str) or not r.why else f" ({r.why})"))

    standard = tasks[tasks.task != ROBOT]
    robot = tasks[tasks.task == ROBOT]
    held = standard[standard.assumptions.astype(str).eq("True")] if "assumptions" in standard else standard.iloc[:0]
    if standard.empty:
        return None, "", UNMEASURED, rule
    wins = standard[column].astype(bool)
    parts = [f"PQ wins {int(wins.sum())} of {len(wins)} (task, regime) cases of the standard tasks",
             f"{int(held[column].astype(bool).sum())} of {len(held)} of those that satisfy the paper's three "
             "assumptions"]
    if len(robot):
        parts.append(f"on the paper's robot, beside them, {int(robot[column].astype(bool).sum())} of {len(robot)}")
    measured = "; ".join(parts) + ": " + "; ".join(case(r) for r in tasks.itertuples())
    verdict = HOLDS if wins.all() else PARTLY if wins.any() else FAILS
    return None, measured, verdict, rule


def claim_12(tasks: pd.DataFrame) -> Judgement:
    return _task_claim(tasks, "per_episode", 12)


def claim_13(tasks: pd.DataFrame) -> Judgement:
    return _task_claim(tasks, "per_backup", 13)


def _rule(what):
    return (f"every standard task and regime (the paper's robot reported beside, not counted): PQ wins if its "
            f"greedy return comes within {100 * WITHIN:g}% of the optimum in fewer {what} than the best of the "
            "other learners (mean over seeds, first checkpoint); holds if it wins everywhere, partly somewhere, "
            "else does not hold; the same count over the tasks that satisfy the paper's three assumptions is "
            "reported")


GENERAL = ("\"First, this is a general method, which should be applicable to most reinforcement learning "
           "tasks.\" (abstract)")
FAIR = ("the robot is the paper's own task, so generality is read on tasks it did not choose: FrozenLake, "
        "CliffWalking, Taxi and MountainCar; 'applicable' read as faster than the best other learner (ours), "
        "since every learner here learns them eventually; the paper's three assumptions fail on most of them, "
        "so the count over those that keep them is given too")


CLAIMS = {c.id: c for c in [
    Claim(12, "tasks", "Beyond the paper: on standard tasks PQ beats the best baseline per episode",
          (), ("self", "directed"), ("return_gap",), (WITHIN,), _rule("episodes"), claim_12,
          sentence=GENERAL, fair=FAIR),
    Claim(13, "tasks_why", "Beyond the paper: on standard tasks PQ beats the best baseline per backup",
          (), ("self", "directed"), ("return_gap", "backups"), (WITHIN,), _rule("backups"), claim_13,
          sentence=GENERAL, fair=FAIR),
]}
TASK_CLAIMS = [(c.id, c.figure, c.words, c.judge) for c in CLAIMS.values()]

"""The standard tasks' table and claims 12, 13 (judge.tasks) on hand-made
summaries and ground truths: the smoothness diagnostics against a plain loop
over the definition, the table's every column, who wins, what stands against
PQ, and the Markdown and claim texts written out by hand."""
import math

import numpy as np
import pandas as pd
import pytest

from pqrep.judge import tasks as task_judge
from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED
from pqrep.measure.aggregate import SUMMARY_COLUMNS

NAN = float("nan")


# --- diagnostics ----------------------------------------------------------

def diagnostics_by_loop(truth, coords, beta):
    """The docstring's definition, one (u, n) pair at a time."""
    Q, V, policy, live = truth["Q"], truth["V"], truth["policy"], ~truth["terminal"]
    over = total = misled = pairs = 0
    for u in range(len(coords)):
        if not (live[u] and V[u] > 0):
            continue
        for n in range(len(coords)):
            (lu, iu, ju), (ln, i_n, jn) = coords[u], coords[n]
            rho = 1 - min(1.0, beta * math.hypot(i_n - iu, jn - ju))
            if n == u or ln != lu or not live[n] or rho <= 0:
                continue
            pairs += 1
            worse = False
            for b in range(Q.shape[1]):
                if Q[u, b] > 0:
                    total += 1
                    over += rho * Q[u, b] > Q[n, b] + 1e-12
                    worse |= b != policy[n] and rho * Q[u, b] > V[n] + 1e-12
            misled += worse
    positive_share = float(np.mean([V[s] > 0 for s in range(len(V)) if live[s]]))
    stochastic = truth["outcome_prob"].size > 0
    return {"positive_share": positive_share, "stochastic": stochastic,
            "overshoot_share": over / total if total else NAN, "misleading_share": misled / pairs if pairs else NAN,
            "assumptions": negative_only_by_loop(truth) and positive_share == 1 and not stochastic}


def negative_only_by_loop(truth):
    """Assumption 1, one (state, action, outcome) at a time: a negative reward
    of a live state's action (an outcome drawn with probability > 0) ends the
    episode (a negative code, or a terminal state)."""
    terminal = truth["terminal"]
    stochastic = truth["outcome_prob"].size > 0
    for s in np.flatnonzero(~terminal):
        for a in range(truth["Q"].shape[1]):
            outcomes = (zip(truth["outcome_next"][s, a], truth["outcome_reward"][s, a], truth["outcome_prob"][s, a])
                        if stochastic else [(truth["next"][s, a], truth["reward"][s, a], 1.0)])
            for nxt, reward, prob in outcomes:
                if prob > 0 and reward < 0 and not (nxt < 0 or terminal[nxt]):
                    return False
    return True


def truth_of(Q, terminal, stochastic=False, nxt=None, reward=None):
    """A ground truth of Q's shape; by default every action ends the episode
    (next -1) with reward 0; stochastic: two outcomes of probability 0.5 each,
    `nxt` and `reward` (per state, action and outcome) or alike."""
    S, A = Q.shape
    shape = (S, A, 2) if stochastic else (S, A)
    nxt = np.full(shape, -1) if nxt is None else np.asarray(nxt)
    reward = np.zeros(shape) if reward is None else np.asarray(reward, dtype=float)
    empty = np.zeros((0, 0, 0))
    return {"terminal": terminal, "Q": Q, "V": Q.max(axis=1), "policy": Q.argmax(axis=1),
            "next": np.full((S, A), -1) if stochastic else nxt, "reward": np.zeros((S, A)) if stochastic else reward,
            "outcome_next": nxt if stochastic else empty.astype(int), "outcome_reward": reward if stochastic else empty,
            "outcome_prob": np.full((S, A, 2), 0.5) if stochastic else empty}


@pytest.mark.parametrize("beta", [0.3, 0.5, 0.75])
def test_diagnostics_equal_a_plain_loop_on_a_random_two_layer_grid(beta):
    """Two layers of 4 x 5 cells with holes, terminal cells, values of either
    sign and some exactly zero (never promoted, never a pair's source)."""
    rng = np.random.default_rng(7)
    cells = [(layer, i, j) for layer in range(2) for i in range(4) for j in range(5) if rng.random() < 0.8]
    coords = np.array(cells)
    Q = np.round(rng.normal(0.5, 1.0, (len(coords), 3)), 1)
    Q[rng.random(len(coords)) < 0.2] = 0.0
    terminal = rng.random(len(coords)) < 0.15
    # outcomes to random states with rewards of either sign: some negative reward leads on
    nxt = rng.integers(-1, len(coords), (len(coords), 3, 2))
    truth = truth_of(Q, terminal, stochastic=True, nxt=nxt, reward=np.round(rng.normal(0.0, 1.0, nxt.shape), 1))
    got = task_judge.diagnostics(truth, coords, beta)
    expected = diagnostics_by_loop(truth, coords, beta)
    assert got == pytest.approx(expected) and got["stochastic"] is True and got["assumptions"] is False
    assert 0 < got["overshoot_share"] < 1 and 0 < got["misleading_share"] < 1  # neither count trivial


def test_a_promotion_at_the_value_or_within_the_tolerance_leads_nowhere():
    """beta 0.5, two cells side by side: rho 0.5.  Q(0) = (0, 2) promotes
    Q(1, 1) to 1, above Q*(1, 1) = 0.5 (an overshoot) but only equal to
    V*(1) = 1 (not misleading); Q(1) = (1, 0.5) promotes Q(0, 0) to 0.5 > 0:
    2 overshoots of 3.  Then Q*(0, b) = 2t with t = 1 + 1e-12: every promotion
    is exactly the tolerance above its target, so nothing counts."""
    coords = np.array([[0, 0, 0], [0, 0, 1]])
    none = np.zeros(2, dtype=bool)  # no terminal state
    d = task_judge.diagnostics(truth_of(np.array([[0.0, 2.0], [1.0, 0.5]]), none), coords, 0.5)
    assert (d["overshoot_share"], d["misleading_share"]) == (2 / 3, 0.0)
    t = 1.0 + 1e-12
    d = task_judge.diagnostics(truth_of(np.array([[2 * t, 2 * t], [1.0, 1.0]]), none), coords, 0.5)
    assert (d["overshoot_share"], d["misleading_share"]) == (0.0, 0.0)


def test_a_task_with_no_positive_value_has_no_shares():
    """Every V* <= 0 (one exactly 0): nothing is promoted, so neither share is
    defined, and none of the live states counts as positive."""
    Q = np.array([[0.0, -1.0], [-2.0, -1.0], [-1.0, -3.0]])
    d = task_judge.diagnostics(truth_of(Q, np.array([False, False, True])), np.array([[0, 0, 0], [0, 0, 1], [0, 0, 2]]), 0.5)
    assert d["positive_share"] == 0.0 and d["stochastic"] is False
    assert math.isnan(d["overshoot_share"]) and math.isnan(d["misleading_share"])


# --- the paper's three assumptions ---------------------------------------

LIVE3 = np.array([False, False, True])  # states 0 and 1 live, 2 terminal
POSITIVE = np.array([[1.0, 2.0], [3.0, 1.0], [0.0, 0.0]])


@pytest.mark.parametrize("nxt, reward, expected", [
    ([[1, 0], [0, 1], [0, 0]], [[1.0, 0.0], [2.0, 0.0], [0.0, 0.0]], True),  # no negative reward
    ([[-1, 2], [0, 1], [0, 0]], [[-5.0, -5.0], [0.0, 0.0], [0.0, 0.0]], True),  # ends: a code, a terminal state
    ([[1, 0], [0, 1], [0, 0]], [[-5.0, 0.0], [0.0, 0.0], [0.0, 0.0]], False),  # -5 on the way to live state 1
    ([[1, 0], [0, 1], [0, 1]], [[0.0, 0.0], [0.0, 0.0], [-5.0, -5.0]], True),  # a terminal state's: never taken
])
def test_negative_rewards_only_at_failure_deterministic(nxt, reward, expected):
    truth = truth_of(POSITIVE, LIVE3, nxt=np.array(nxt), reward=reward)
    assert task_judge.negative_only_at_failure(truth) is expected
    assert negative_only_by_loop(truth) is expected


@pytest.mark.parametrize("prob, expected", [(0.0, True), (0.25, False)])
def test_negative_rewards_only_at_failure_stochastic(prob, expected):
    """State 0, action 0: one outcome ends (-1, reward -5), the other goes on
    to live state 1 with reward -5 and probability `prob` (0: never drawn)."""
    nxt = np.full((3, 2, 2), -1)
    reward = np.zeros((3, 2, 2))
    nxt[0, 0] = (-1, 1)
    reward[0, 0] = (-5.0, -5.0)
    truth = truth_of(POSITIVE, LIVE3, stochastic=True, nxt=nxt, reward=reward)
    truth["outcome_prob"][0, 0] = (1 - prob, prob)
    assert task_judge.negative_only_at_failure(truth) is expected
    assert negative_only_by_loop(truth) is expected


COORDS3 = np.array([[0, 0, 0], [0, 0, 1], [0, 0, 2]])


@pytest.mark.parametrize("Q, stochastic, reward, expected", [
    (POSITIVE, False, None, True),
    (POSITIVE, True, None, False),  # stochastic: the third assumption fails
    (np.array([[1.0, 2.0], [0.0, -1.0], [0.0, 0.0]]), False, None, False),  # V*(1) = 0: not every V* > 0
    (POSITIVE, False, [[-1.0, 0.0], [0.0, 0.0], [0.0, 0.0]], False),  # -1 on the way (next 1)
])
def test_the_three_assumptions_together(Q, stochastic, reward, expected):
    nxt = None if reward is None else np.array([[1, 0], [0, 1], [0, 0]])
    truth = truth_of(Q, LIVE3, stochastic=stochastic, nxt=nxt, reward=reward)
    assert task_judge.diagnostics(truth, COORDS3, 0.5)["assumptions"] is expected


# --- the table -----------------------------------------------------------

def summary(gaps, backups=None, ci=0.01):
    """gaps[(variant, regime, algo)] = {episode: mean return gap}; backups alike
    (default: 100 per episode); CI = mean -/+ ci (backups: -/+ 10)."""
    rows = []
    for (variant, regime, algo), by_episode in gaps.items():
        for e, g in by_episode.items():
            b = (backups or {}).get((variant, regime, algo), {}).get(e, 100.0 * e)
            for metric, mean, half in (("return_gap", g, ci), ("backups", b, 10.0)):
                rows.append({"variant": variant, "regime": regime, "algo": algo, "episode": e, "metric": metric,
                             "n": 5, "mean": mean, "std": 0.0, "ci_low": mean - half, "ci_high": mean + half})
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))


DIAG = {"positive_share": 0.75, "stochastic": True, "overshoot_share": 0.25, "misleading_share": 0.125,
        "assumptions": False}


def test_the_table_row_of_each_learner_by_hand():
    """Variant a (episodes 10, 20, 40, 80): qlambda's gap first reaches 5%
    (exactly) at 40, PQ's never (the last checkpoint, 80, reads 30%); variant b
    runs to 30 only."""
    s = summary({("a", "self", "qlambda"): {10: 0.5, 20: 0.2, 40: 0.05, 80: 0.0},
                 ("a", "self", "pq"): {10: 0.9, 20: 0.8, 40: 0.6, 80: 0.3},
                 ("b", "self", "pq"): {10: 0.5, 30: 0.04}})
    frame = task_judge.table(s, {"a": ("task a", 12, 4, DIAG), "b": ("task b", 6, 2, DIAG)})
    assert frame.columns.tolist() == list(task_judge.COLUMNS)
    rows = frame.to_dict("records")
    assert [(r["task"], r["algo"]) for r in rows] == [("task a", "qlambda"), ("task a", "pq"), ("task b", "pq")]
    q, pq, b = rows
    assert q == pytest.approx({
        "task": "task a", "variant": "a", "states": 12, "actions": 4, **DIAG, "regime": "self", "algo": "qlambda",
        "episodes_budget": 80, "episode_within": 40, "return_gap": 0.05, "return_gap_ci_low": 0.04,
        "return_gap_ci_high": 0.06, "backups_within": 4000.0, "backups_ci_low": 3990.0, "backups_ci_high": 4010.0,
        "final_return_gap": 0.0, "final_ci_low": -0.01, "final_ci_high": 0.01})
    assert math.isnan(pq["episode_within"]) and math.isnan(pq["return_gap"]) and math.isnan(pq["backups_ci_high"])
    assert (pq["final_return_gap"], pq["final_ci_low"]) == pytest.approx((0.3, 0.29))
    assert (b["episodes_budget"], b["episode_within"], b["backups_within"]) == (30, 30, 3000.0)


def test_the_table_skips_a_checkpoint_a_learner_lacks_and_keeps_nan_where_none_arrives():
    """qlambda has no row at 20 (PQ's within-5% checkpoint); no learner arrives
    in regime directed, whose columns are NaN, not empty."""
    s = summary({("a", "self", "pq"): {10: 0.5, 20: 0.01, 40: 0.0}, ("a", "self", "qlambda"): {10: 0.5, 40: 0.02},
                 ("a", "directed", "pq"): {10: 0.5, 40: 0.4}})
    frame = task_judge.table(s, {"a": ("a", 1, 1, DIAG)})
    assert frame.episode_within.tolist()[:2] == [20, 40]
    never = frame[frame.regime == "directed"].iloc[0]
    assert all(math.isnan(never[c]) for c in ("episode_within", "return_gap", "return_gap_ci_low",
                                               "return_gap_ci_high", "backups_within", "backups_ci_low"))
    assert task_judge.table(s, {}).columns.tolist() == list(task_judge.COLUMNS)
    # a task no learner solves: NaN, not None (markdown and claims read it with isnan)
    nobody = task_judge.table(s[s.regime == "directed"], {"a": ("a", 1, 1, DIAG)})
    assert math.isnan(nobody.episode_within.iloc[0]) and math.isnan(nobody.return_gap.iloc[0])


# --- who wins, and why ----------------------------------------------------

def row(task, algo, episode, backups, regime="self", **diag):
    return {"task": task, "regime": regime, "algo": algo, "episode_within": episode, "backups_within": backups,
            **{"positive_share": 1.0, "stochastic": False, "misleading_share": 0.0, "assumptions": True, **diag}}


def test_claims_pick_the_best_baseline_and_count_a_tie_as_no_win():
    frame = pd.DataFrame([
        row("e", "pq", 10, 10.0, regime="directed"),                                          # PQ alone
        row("b", "pq", 20, 2000.0), row("b", "q", 20, 2000.0), row("b", "dyna_q", 40, 1000.0),  # ties
        row("a", "pq", 40, 500.0), row("a", "q", NAN, NAN), row("a", "dyna_q", NAN, NAN),      # the others never
        row("a", "pq", NAN, NAN, regime="directed"), row("a", "q", NAN, NAN, regime="directed"),  # nobody
        row("c", "q", 10, 10.0), row("c", "dyna_q", 10, 10.0),                                 # no PQ
        row("d", "pq", 10, 10.0)])                                                             # PQ alone
    v = task_judge.claims(frame)
    assert v.columns.tolist() == list(task_judge.CLAIM_COLUMNS)
    assert [(r.task, r.regime) for r in v.itertuples()] == [("b", "self"), ("a", "self"), ("a", "directed")]
    first = v.iloc[0].to_dict()
    assert first == {"task": "b", "regime": "self", "pq_episode": 20, "best_by_episode": "q", "best_episode": 20,
                     "per_episode": False, "pq_backups": 2000.0, "best_by_backups": "dyna_q",
                     "best_backups": 1000.0, "per_backup": False, "why": "", "assumptions": True}
    assert v.per_episode.tolist() == [False, True, False] and v.per_backup.tolist() == [False, True, False]
    assert task_judge.claims(frame[frame.task.isin(["c", "d", "e"])]).columns.tolist() == list(task_judge.CLAIM_COLUMNS)


@pytest.mark.parametrize("diag, expected", [
    ({"positive_share": 0.5}, ""),                                     # half is not "only"
    ({"positive_share": 0.304}, "only 30% of the states have V* > 0"),
    ({"misleading_share": 0.01}, ""),                                  # at the threshold: not above it
    ({"misleading_share": NAN}, ""),
    ({"stochastic": True, "positive_share": 0.0, "misleading_share": 0.204},
     "every value is negative: nothing is ever promoted (assumption 1 fails); slippery (stochastic) transitions; "
     "little spatial smoothness: from 20% of the neighbours in reach a promotion makes a worse action look best"),
])
def test_what_stands_against_pq(diag, expected):
    assert task_judge.why(pd.Series(row("t", "pq", 1, 1, **diag))) == expected


def test_markdown_of_both_tables():
    """Written out by hand: a gap of -1e-16 reads 0.0 (not -0.0), 1.3451%
    reads 1.3 (rounded once, not 1.35 then 1.4), a learner never within 5%
    leaves its cells empty, and a task with nothing against PQ an empty last cell."""
    frame = pd.DataFrame([{"task": "cliff", "regime": "self", "algo": "pq", "episode_within": 1280.0,
                           "return_gap": -1e-16, "return_gap_ci_low": -0.0123, "return_gap_ci_high": 0.013451,
                           "backups_within": 12345.4, "backups_ci_low": 1000.0, "backups_ci_high": 23456.7,
                           "final_return_gap": 0.5, "final_ci_low": 0.25, "final_ci_high": 0.75},
                          {"task": "cliff", "regime": "self", "algo": "q", "episode_within": NAN,
                           "return_gap": NAN, "return_gap_ci_low": NAN, "return_gap_ci_high": NAN,
                           "backups_within": NAN, "backups_ci_low": NAN, "backups_ci_high": NAN,
                           "final_return_gap": 0.1, "final_ci_low": 0.05, "final_ci_high": 0.15}])
    verdicts = pd.DataFrame([{"task": "cliff", "regime": "self", "pq_episode": 1280.0, "best_by_episode": "q",
                              "best_episode": NAN, "per_episode": True, "pq_backups": 12345.4,
                              "best_by_backups": "q", "best_backups": NAN, "per_backup": False, "why": "slippery"},
                             {"task": "taxi", "regime": "directed", "pq_episode": NAN, "best_by_episode": "q",
                              "best_episode": 40.0, "per_episode": False, "pq_backups": 10.0,
                              "best_by_backups": "q", "best_backups": 20.0, "per_backup": True, "why": ""}])
    assert task_judge.markdown(frame, verdicts) == (
        "| task | regime | learner | episodes to 5% | return gap there [95% CI] | backups there [95% CI] "
        "| final return gap [95% CI] |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n"
        "| cliff | self | pq | 1,280 | 0.0% [-1.2, 1.3] | 12,345 [1,000, 23,457] | 50.0% [25.0, 75.0] |\n"
        "| cliff | self | q | never |  |  | 10.0% [5.0, 15.0] |\n"
        "\n"
        "| task | regime | PQ, episodes | best baseline | its episodes | PQ wins per episode | PQ, backups "
        "| best baseline | its backups | PQ wins per backup | what stands against PQ |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
        "| cliff | self | 1,280 | q | never | yes | 12,345 | q | never | no | slippery |\n"
        "| taxi | directed | never | q | 40 | no | 10 | q | 20 | yes |  |\n")


# --- claims 12 and 13 -----------------------------------------------------

VERDICTS = pd.DataFrame([
    {"task": "a", "regime": "self", "pq_episode": 20.0, "best_by_episode": "q", "best_episode": 40.0,
     "per_episode": True, "pq_backups": 2000.0, "best_by_backups": "q", "best_backups": 1500.0,
     "per_backup": False, "why": "slippery (stochastic) transitions", "assumptions": False},
    {"task": "b", "regime": "directed", "pq_episode": NAN, "best_by_episode": "dyna_q", "best_episode": 1280.0,
     "per_episode": False, "pq_backups": NAN, "best_by_backups": "dyna_q", "best_backups": 25000.0,
     "per_backup": False, "why": "only 3% of the states have V* > 0", "assumptions": False},
    {"task": "c", "regime": "self", "pq_episode": 80.0, "best_by_episode": "q", "best_episode": 40.0,
     "per_episode": False, "pq_backups": 100.0, "best_by_backups": "q", "best_backups": 200.0,
     "per_backup": True, "why": NAN, "assumptions": True}])  # nothing against PQ: "" reads back from the CSV as NaN
ROBOT = {"task": task_judge.ROBOT, "regime": "self", "pq_episode": 10.0, "best_by_episode": "q",
         "best_episode": 640.0, "per_episode": True, "pq_backups": 100.0, "best_by_backups": "q",
         "best_backups": 900.0, "per_backup": True, "why": NAN, "assumptions": True}


def test_claims_12_and_13_by_hand():
    """A win names no reason; a loss names the task's, when it has one; the
    count over the tasks that keep the paper's assumptions (c alone) beside."""
    episode, measured, verdict, rule = task_judge.claim_12(VERDICTS)
    assert (episode, verdict, rule) == (None, PARTLY, task_judge.CLAIMS[12].rule)
    assert measured == ("PQ wins 1 of 3 (task, regime) cases of the standard tasks; 0 of 1 of those that satisfy "
                        "the paper's three assumptions: a self: PQ 20 vs q 40; b directed: PQ never vs dyna_q 1,280 "
                        "(only 3% of the states have V* > 0); c self: PQ 80 vs q 40")
    episode, measured, verdict, rule = task_judge.claim_13(VERDICTS)
    assert (episode, verdict, rule) == (None, PARTLY, task_judge.CLAIMS[13].rule)
    assert measured == ("PQ wins 1 of 3 (task, regime) cases of the standard tasks; 1 of 1 of those that satisfy "
                        "the paper's three assumptions: a self: PQ 2,000 vs q 1,500 (slippery (stochastic) "
                        "transitions); b directed: PQ never vs dyna_q 25,000 (only 3% of the states have V* > 0); "
                        "c self: PQ 100 vs q 200")
    assert task_judge.claim_12(VERDICTS.iloc[:1])[2] == HOLDS and task_judge.claim_13(VERDICTS.iloc[:2])[2] == FAILS


def test_the_paper_s_robot_is_reported_beside_the_standard_tasks_not_counted():
    """PQ wins on the robot and loses on every standard task: does not hold;
    with the robot alone, nothing to judge."""
    lost = pd.DataFrame([ROBOT, *VERDICTS.iloc[1:2].to_dict("records")])
    for judge in (task_judge.claim_12, task_judge.claim_13):
        episode, measured, verdict, _ = judge(lost)
        assert verdict == FAILS
        assert measured.startswith("PQ wins 0 of 1 (task, regime) cases of the standard tasks; 0 of 0 of those "
                                   "that satisfy the paper's three assumptions; on the paper's robot, beside them, "
                                   "1 of 1: robot (paper) self: PQ ")
        assert judge(pd.DataFrame([ROBOT]))[:3] == (None, "", UNMEASURED)
    # the robot does not make a standard task's loss a partly, nor its win a holds
    won = pd.DataFrame([{**ROBOT, "per_episode": False}, *VERDICTS.iloc[:1].to_dict("records")])
    assert task_judge.claim_12(won)[2] == HOLDS


def test_a_tasks_table_without_the_assumptions_column_counts_none():
    """tasks_claims.csv written before the column: nothing counted as keeping them."""
    episode, measured, verdict, _ = task_judge.claim_12(VERDICTS.drop(columns="assumptions"))
    assert verdict == PARTLY and "; 0 of 0 of those that satisfy the paper's three assumptions: " in measured


def test_claims_12_and_13_unmeasured_without_tasks_and_their_rules():
    for judge, cid, what in ((task_judge.claim_12, 12, "episodes"), (task_judge.claim_13, 13, "backups")):
        assert judge(None) == judge(VERDICTS.iloc[:0]) == (None, "", UNMEASURED, task_judge.CLAIMS[cid].rule)
        assert task_judge._rule(what) == (
            f"every standard task and regime (the paper's robot reported beside, not counted): PQ wins if its "
            f"greedy return comes within 5% of the optimum in fewer {what} than the best of the other learners "
            "(mean over seeds, first checkpoint); holds if it wins everywhere, partly somewhere, else does not "
            "hold; the same count over the tasks that satisfy the paper's three assumptions is reported")
    assert task_judge.CLAIMS[12].rule != task_judge.CLAIMS[13].rule

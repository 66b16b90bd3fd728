"""judge.readings on hand-made inputs: a reading's summary, the table of
claims 1 to 6 under every reading of a small search, and what the summary
says about each claim (docs/method.md, "Readings").  Every expected number
is worked out by hand from the rows written here and the claims' rules
(judge.paper)."""
import math

import pandas as pd
import pytest

from claim_frames import summary
from pqrep.judge import readings

MEASURES = {"error": {"q": "value_error", "v": "value_error_v"}}


def test_a_reading_summary_is_its_learners_chosen_rows_labelled_as_the_papers():
    """PQ from the paper's runs, Q(λ) from r1's, value_error_v standing in for
    value_error and acc_semi_at_least for acc_semi; a learner whose runs are
    missing adds nothing; the index runs 0, 1, 2, ... over the rows kept."""
    rows = [(v, a, m, mean) for v, a, m, mean in [
        ("paper", "pq", "pct_learned", 0.6), ("paper", "pq", "value_error", 0.1), ("paper", "pq", "value_error_v", 0.3),
        ("paper", "pq", "acc_semi", 0.7), ("paper", "pq", "acc_semi_at_least", 0.75),
        ("paper", "qlambda", "pct_learned", 0.5), ("paper", "qlambda", "value_error", 0.4),
        ("r1", "qlambda", "pct_learned", 0.2), ("r1", "qlambda", "value_error", 0.7),
        ("r1", "qlambda", "value_error_v", 0.8)]]
    frame = pd.DataFrame(rows, columns=["variant", "algo", "metric", "mean"])
    groups = {(v, a): frame[(frame.variant == v) & (frame.algo == a)] for v, a in [("paper", "pq"), ("r1", "qlambda")]}
    chosen = {"pq": "paper", "qlambda": "r1", "dqn": "none"}
    s = readings.reading_summary(groups, chosen, {"value_error": "value_error_v", "acc_semi": "acc_semi_at_least"})
    assert list(s.itertuples(index=False, name=None)) == [
        ("paper", "pq", "pct_learned", 0.6), ("paper", "pq", "value_error_v", 0.3),
        ("paper", "pq", "acc_semi_at_least", 0.75),
        ("paper", "pq", "value_error", 0.3), ("paper", "pq", "acc_semi", 0.75),
        ("paper", "qlambda", "pct_learned", 0.2), ("paper", "qlambda", "value_error_v", 0.8),
        ("paper", "qlambda", "value_error", 0.8)]
    assert s.index.tolist() == list(range(8))
    # no measure decision: every row as it is
    s = readings.reading_summary(groups, {"pq": "paper"}, {})
    assert s.metric.tolist() == ["pct_learned", "value_error", "value_error_v", "acc_semi", "acc_semi_at_least"]


SEMI = {"semi": {"exceeds": "acc_semi", "at_least": "acc_semi_at_least"}}


def test_a_reading_takes_its_measure_options_metric():
    """readings.measures: each decision stands in for its first option's metric;
    error v reads value_error_v, semi at_least acc_semi_at_least; a reading
    without a measure decision reads the metric itself."""
    measures = {**MEASURES, **SEMI}
    assert readings.stand_in(MEASURES["error"]) == "value_error"
    assert readings.stand_in(SEMI["semi"]) == "acc_semi"
    assert readings.measured_metrics({"gamma": "0.9", "error": "v", "semi": "at_least"}, measures) == {
        "value_error": "value_error_v", "acc_semi": "acc_semi_at_least"}
    assert readings.measured_metrics({"gamma": "0.9", "error": "q", "semi": "exceeds"}, measures) == {
        "value_error": "value_error", "acc_semi": "acc_semi"}
    assert readings.measured_metrics({"gamma": "0.9", "semi": "at_least"}, measures) == {
        "acc_semi": "acc_semi_at_least"}
    assert readings.measured_metrics({"gamma": "0.9"}, measures) == {}


def test_a_learner_without_runs_is_taken_to_ignore_every_run_decision():
    """Claim 2 reads Q(λ) alone: with no runs of Q(λ) in the assignment, no
    run decision changes it; claim 3 reads PQ (which ignores the trace here)
    and Q(λ), and value_error, so the error measure too; claim 4 the
    accuracies (the semi measure), claim 5 both."""
    ignores = {"pq": {"trace"}}
    measures = {**MEASURES, **SEMI}
    assert readings.depends_on(2, ignores, ["gamma", "trace"], measures) == []
    assert readings.depends_on(3, ignores, ["gamma", "trace"], measures) == ["gamma", "error"]
    assert readings.depends_on(4, ignores, ["gamma", "trace"], measures) == ["gamma", "semi"]
    assert readings.depends_on(5, ignores, ["gamma", "trace"], measures) == ["gamma", "error", "semi"]
    assert readings.depends_on(6, ignores, ["gamma", "trace"], measures) == ["gamma"]


# A search of two decisions: trace (a run decision Q(λ) reads: r_naive holds its
# naive-trace runs) and error (a measure).  Checkpoints 100 and 1000: claim 1
# reads 100, claim 2 1000, claim 3 has none from 5000 on, claim 4 every
# checkpoint where both learners have learned enough (100 and 1000 with
# watkins' runs, 1000 alone with the naive trace's), claim 6 the last (1000),
# claim 5 the last up to 100.
VALUES = {
    ("self", "pq", "pct_learned"): {100: (0.6, 0.55, 0.65), 1000: (0.9, 0.85, 0.95)},
    ("self", "pq", "steps"): {100: (5000.0, 4000.0, 6000.0), 1000: (50000.0, 40000.0, 60000.0)},
    ("self", "qlambda", "pct_learned"): {100: (0.2, 0.15, 0.25), 1000: (0.5, 0.45, 0.55)},
    ("self", "qlambda", "steps"): {1000: (20000.0, 19000.0, 21000.0)},
    ("self", "pq", "acc_optimal"): {100: (0.7, 0.65, 0.75), 1000: (0.8, 0.75, 0.85)},
    ("self", "pq", "acc_semi"): {100: (0.8, 0.75, 0.85), 1000: (0.9, 0.85, 0.95)},
    ("self", "qlambda", "acc_optimal"): {100: (0.3, 0.25, 0.35), 1000: (0.5, 0.4, 0.6)},
    ("self", "qlambda", "acc_semi"): {100: (0.4, 0.35, 0.45), 1000: (0.6, 0.5, 0.7)},
    ("directed", "pq", "acc_semi"): {100: (0.95, 0.94, 0.96)},
    ("directed", "pq", "value_error"): {100: (0.1, 0.09, 0.11)},
    ("directed", "pq", "value_error_v"): {100: (0.3, 0.29, 0.31)},
    ("directed", "pq", "steps"): {100: (700.0, 600.0, 800.0)},
    ("self", "pq", "decreases"): {1000: (2.0, 1.0, 3.0)},
    ("directed", "pq", "decreases"): {1000: (0.0, 0.0, 0.0)},
    ("self", "pq", "overshoots"): {1000: (0.0, 0.0, 0.0)},
    ("directed", "pq", "overshoots"): {1000: (0.0, 0.0, 0.0)},
    ("self", "pq", "backups"): {1000: (1000.0, 900.0, 1100.0)},
    ("directed", "pq", "backups"): {1000: (3000.0, 2900.0, 3100.0)},
}
NAIVE = {
    ("self", "qlambda", "pct_learned"): {1000: (0.1, 0.05, 0.15)},
    ("self", "qlambda", "steps"): {1000: (30000.0, 29000.0, 31000.0)},
    ("self", "qlambda", "acc_optimal"): {1000: (0.82, 0.8, 0.84)},
    ("self", "qlambda", "acc_semi"): {1000: (0.6, 0.5, 0.7)},
}
FULL = [{"trace": t, "error": e} for t in ("watkins", "naive") for e in ("q", "v")]
ASSIGNMENT = [{"pq": "paper", "qlambda": "paper" if r["trace"] == "watkins" else "r_naive"} for r in FULL]
STATED = {"trace": ["watkins"], "error": ["q"]}
DEFAULT = {"trace": "watkins", "error": "q"}
PQ_60 = "PQ 60.0% [55.0, 65.0] (n=5)"
ACC = ("checkpoints counted: {}; PQ ahead on both at {}; Q(λ) ahead on one at none; at 1,000: optimal: "
       "PQ 80.0% [75.0, 85.0] (n=5) vs Q(λ) {}; semi-optimal: PQ 90.0% [85.0, 95.0] (n=5) vs Q(λ) {}")
DIRECTED = ("accuracy (semi-optimal) 95.0% [94.0, 96.0] (n=5), >= 90%: met, 5.0 points above; "
            "value error {}, <= 20%: {}")
NAN = math.nan
# reading, claim, options, episode, statistic, low, high, steps, measured, verdict, consistent, default
EXPECTED = [
    (0, 1, ("", ""), 100, 0.6, 0.55, 0.65, 5000.0, PQ_60, "holds", True, True),
    (0, 2, ("watkins", ""), 1000, 0.5, 0.45, 0.55, 20000.0, "Q(λ) 50.0% [45.0, 55.0] (n=5)", "holds", True, True),
    (2, 2, ("naive", ""), 1000, 0.1, 0.05, 0.15, 30000.0, "Q(λ) 10.0% [5.0, 15.0] (n=5)", "does not hold",
     False, False),
    *[(k, 3, tuple(FULL[k].values()), None, NAN, NAN, NAN, NAN, "", "not measured", k == 0, k == 0)
      for k in range(4)],
    # optimal accuracy 0.8 - 0.5, [0.75 - 0.6, 0.85 - 0.4]; both CIs apart, at 100 too
    (0, 4, ("watkins", ""), 1000, 0.3, 0.15, 0.45, 50000.0,
     ACC.format("100, 1,000", "100, 1,000", "50.0% [40.0, 60.0] (n=5)", "60.0% [50.0, 70.0] (n=5)"), "holds",
     True, True),
    # 0.8 - 0.82, [0.75 - 0.84, 0.85 - 0.8]: the optimal accuracies' CIs overlap; the semi-optimal
    # led at the one checkpoint counted (naive runs have no Q(λ) rows at 100)
    (2, 4, ("naive", ""), 1000, -0.02, -0.09, 0.05, 50000.0,
     ACC.format("1,000", "none", "82.0% [80.0, 84.0] (n=5)", "60.0% [50.0, 70.0] (n=5)"), "partly", False, False),
    (0, 5, ("", "q"), 100, 0.1, 0.09, 0.11, 700.0,
     DIRECTED.format("10.0% [9.0, 11.0] (n=5)", "met, 10.0 points below"), "holds", True, True),
    (1, 5, ("", "v"), 100, 0.3, 0.29, 0.31, 700.0,
     DIRECTED.format("30.0% [29.0, 31.0] (n=5)", "missed by 10.0 points, 1.5 times the bound"), "partly", False,
     False),
    # 2 + 0 lowering writes in 1000 + 3000 backups, no overshooting one: partly
    (0, 6, ("", ""), 1000, 2 / 4000, NAN, NAN, 50000.0,
     "mean over seeds, both regimes: 2 writes lowered a value with Q* > 0 and 0 lifted one above its optimum, "
     "of 4,000 backups (0.050% and 0.000%)", "partly", True, True),
]


def search_table():
    frame = pd.concat([summary(VALUES), summary(NAIVE).assign(variant="r_naive")], ignore_index=True)
    return readings.judge(frame, FULL, ASSIGNMENT, MEASURES, ["trace"], STATED, DEFAULT)


def test_every_claim_is_judged_once_for_each_of_its_own_readings():
    """Claims 1 and 6 read PQ's runs alone (one reading), 2 and 4 Q(λ)'s too
    (the trace), 5 PQ's directed value error (the measure), 3 both learners'
    errors (all four); each row its first full reading's numbers."""
    t = search_table()
    assert list(t.columns) == ["trace", "error", *readings.TABLE_COLUMNS]
    assert t.index.tolist() == list(range(len(EXPECTED)))
    got = [(r.reading, r.claim, (r.trace, r.error), r.episode, r.statistic, r.low, r.high, r.steps, r.measured,
            r.verdict, r.consistent, r.default) for r in t.itertuples(index=False)]
    for row, want in zip(got, EXPECTED):
        assert row[:3] == want[:3] and row[8:] == want[8:]
        assert (pd.isna(row[3]) and want[3] is None) or row[3] == want[3]
        assert row[4:8] == pytest.approx(want[4:8], abs=1e-12, nan_ok=True)
    assert len(got) == len(EXPECTED)


def test_the_readings_hold_as_many_claims_as_their_rows_say():
    """watkins-q: claims 1, 2, 4 and 5 hold; watkins-v: 5 only partly; naive-q:
    2 fails and 4 is partly; naive-v: claim 1 alone."""
    held = readings.held_by_reading(search_table(), FULL)
    assert held.tolist() == [4, 3, 2, 1] and held.name == "holds"


def test_a_search_of_one_reading():
    """One reading (every decision a single option): each claim judged once,
    the same verdicts as the paper's runs."""
    frame = summary(VALUES)
    t = readings.judge(frame, [{"trace": "watkins"}], [{"pq": "paper", "qlambda": "paper"}], {}, ["trace"],
                       {}, {"trace": "watkins"})
    assert list(t.columns) == ["trace", *readings.TABLE_COLUMNS]
    assert t.verdict.tolist() == ["holds", "holds", "not measured", "holds", "holds", "partly"]
    assert (t.trace == "").all()  # one reading: no learner's runs change with the trace
    assert readings.held_by_reading(t, [{"trace": "watkins"}]).tolist() == [4]


# A readings table by hand: claim 1 over gamma x beta (statistic 0.30 / 0.40 at
# gamma 0.9, 0.65 / 0.75 at 0.99: gamma moves it by 0.35, beta by 0.1), claim 2
# over the trace, claim 6 depending on no decision and not measured.
ROW = {"gamma": "", "beta": "", "trace": "", "low": NAN, "high": NAN, "measured": ""}
TABLE = pd.DataFrame([
    {**ROW, "gamma": "0.9", "beta": "0.2", "claim": 1, "reading": 0, "episode": 100, "statistic": 0.30,
     "steps": 10.0, "verdict": "does not hold", "consistent": True, "default": True},
    {**ROW, "gamma": "0.9", "beta": "0.02", "claim": 1, "reading": 1, "episode": 100, "statistic": 0.40,
     "steps": 10.0, "verdict": "partly", "consistent": True, "default": False},
    {**ROW, "gamma": "0.99", "beta": "0.2", "claim": 1, "reading": 2, "episode": 100, "statistic": 0.65,
     "steps": 10.0, "verdict": "holds", "consistent": True, "default": False},
    {**ROW, "gamma": "0.99", "beta": "0.02", "claim": 1, "reading": 3, "episode": 100, "statistic": 0.75,
     "steps": 10.0, "verdict": "partly", "consistent": False, "default": False},
    {**ROW, "trace": "watkins", "claim": 2, "reading": 0, "episode": 1000, "statistic": 0.25, "steps": 1500.0,
     "verdict": "partly", "consistent": True, "default": True},
    {**ROW, "trace": "naive", "claim": 2, "reading": 4, "episode": 1000, "statistic": 0.22, "steps": 3000.0,
     "verdict": "partly", "consistent": False, "default": False},
    {**ROW, "claim": 6, "reading": 0, "episode": 1000, "statistic": NAN, "steps": 10.0,
     "verdict": "not measured", "consistent": True, "default": True},
])
DECISIONS = ["gamma", "beta", "trace"]
# claim 1's grand mean 0.525; gamma's means 0.35 and 0.70, beta's 0.475 and 0.575:
# sums of squares 4 x 0.175^2 = 0.1225 and 4 x 0.05^2 = 0.01, of 0.1325 in all
GAMMA, BETA = 0.1225 / 0.1325, 0.01 / 0.1325


def test_each_options_share_of_holds_and_of_the_variance():
    """Options in the order the table meets them; claim 2's one decision holds
    all its variance; claim 6 has no decision, so no row."""
    sh = readings.shares(TABLE, DECISIONS)
    assert list(sh.columns) == ["claim", "decision", "option", "readings", "holds", "partly", "variance_share"]
    assert list(sh[["claim", "decision", "option", "readings"]].itertuples(index=False, name=None)) == [
        (1, "gamma", "0.9", 2), (1, "gamma", "0.99", 2), (1, "beta", "0.2", 2), (1, "beta", "0.02", 2),
        (2, "trace", "watkins", 1), (2, "trace", "naive", 1)]
    assert sh.holds.tolist() == [0.0, 0.5, 0.5, 0.0, 0.0, 0.0]
    assert sh.partly.tolist() == [0.5, 0.5, 0.0, 1.0, 1.0, 1.0]
    assert sh.variance_share.tolist() == pytest.approx([GAMMA, GAMMA, BETA, BETA, 1.0, 1.0])


def test_a_statistic_that_no_option_moves_has_no_variance_to_share():
    """The same statistic under both traces (or none measured): every share 0."""
    flat = pd.DataFrame([{**ROW, "trace": t, "claim": c, "statistic": x, "verdict": "partly"}
                         for c, x in ((4, 0.1), (3, NAN)) for t in ("watkins", "naive")])
    sh = readings.shares(flat, DECISIONS)
    assert sh.variance_share.tolist() == [0.0] * 4 and sh.partly.tolist() == [1.0] * 4


def test_a_table_of_claims_without_decisions_has_no_shares():
    sh = readings.shares(TABLE[TABLE.claim == 6], DECISIONS)
    assert sh.empty and list(sh.columns) == ["claim", "decision", "option", "readings", "holds", "partly",
                                             "variance_share"]


WORDS = {1: "most states", 2: "about half", 6: "monotone"}


def test_the_summary_of_each_claim_over_its_own_readings():
    """Counted from TABLE's rows; claim 1's closest reading to its rule's 0.5 is
    0.40 (0.1 off); claim 2 holds under none, and its 3,000 steps could visit
    at most 30% of 10,000 states, below the rule's 35%."""
    brief, _ = readings.summary_table(TABLE, DECISIONS, WORDS, 10_000)
    assert list(brief.columns) == [
        "claim", "the paper claims", "decisions", "readings", "holds", "partly", "does not hold", "not measured",
        "default verdict", "consistent readings", "consistent holds", "consistent partly",
        "decision that matters most", "a reading under which it holds", "the reading closest to the paper's figure",
        "why it holds under none"]
    assert brief.to_dict("records") == [
        {"claim": 1, "the paper claims": "most states", "decisions": "gamma beta", "readings": 4, "holds": 1,
         "partly": 2, "does not hold": 1, "not measured": 0, "default verdict": "does not hold",
         "consistent readings": 3, "consistent holds": 1, "consistent partly": 1,
         "decision that matters most": "gamma (92% of the variance)",
         "a reading under which it holds": "gamma=0.99, beta=0.2",
         "the reading closest to the paper's figure": "gamma=0.9, beta=0.02 (statistic 0.4, partly)",
         "why it holds under none": ""},
        {"claim": 2, "the paper claims": "about half", "decisions": "trace", "readings": 2, "holds": 0,
         "partly": 2, "does not hold": 0, "not measured": 0, "default verdict": "partly",
         "consistent readings": 1, "consistent holds": 0, "consistent partly": 1,
         "decision that matters most": "trace (100% of the variance)", "a reading under which it holds": "",
         "the reading closest to the paper's figure": "trace=watkins (statistic 0.25, partly)",
         "why it holds under none": "under every reading Q(λ) had learned at most 25.0% of the states by episode "
         "1,000 (the rule asks 35%-65%); it took at most 3,000 environment steps (mean over seeds), enough to "
         "visit at most 30% of the 10,000 states, so too few steps rule it out"},
        {"claim": 6, "the paper claims": "monotone", "decisions": "", "readings": 1, "holds": 0, "partly": 0,
         "does not hold": 0, "not measured": 1, "default verdict": "not measured", "consistent readings": 1,
         "consistent holds": 0, "consistent partly": 0, "decision that matters most": "",
         "a reading under which it holds": "", "the reading closest to the paper's figure": "",
         "why it holds under none": ""}]


def test_without_the_default_reading_there_is_no_default_verdict():
    """An exclusion may remove the default reading: no row is the default's."""
    brief, _ = readings.summary_table(TABLE.assign(default=False), DECISIONS, WORDS, 10_000)
    assert brief["default verdict"].tolist() == ["", "", ""]


def claim_rows(cid, stats, steps=0.0, episode=1280):
    return pd.DataFrame([{"claim": cid, "episode": episode, "statistic": x, "steps": steps} for x in stats])


@pytest.mark.parametrize("steps, bound, because", [
    (12_000.0, "100%", "so the steps alone do not rule it out"),  # more steps than states: every state
    (3_500.0, "35%", "so the steps alone do not rule it out"),  # the rule's 35% exactly
    (3_499.0, "35%", "so too few steps rule it out"),
    (5_000.0, "50%", "so the steps alone do not rule it out"),
])
def test_why_claim_2_holds_under_no_reading(steps, bound, because):
    """The steps bound the share of states visited, min(steps / states, 1),
    set against the rule's 35%."""
    why = readings.why_none(2, claim_rows(2, [0.3], steps), 10_000)
    assert why == (f"under every reading Q(λ) had learned at most 30.0% of the states by episode 1,280 (the rule "
                   f"asks 35%-65%); it took at most {steps:,.0f} environment steps (mean over seeds), enough to "
                   f"visit at most {bound} of the 10,000 states, {because}")


def test_why_another_claim_holds_under_no_reading():
    """The range of its statistic, in percent, its label on one line."""
    assert readings.why_none(1, claim_rows(1, [0.4, 0.2]), 10_000) == (
        "its statistic (PQ's states learned (%)) ranges from 20.0 to 40.0 over its readings")
    assert readings.why_none(4, claim_rows(4, [0.1, -0.05]), 10_000) == (
        "its statistic (PQ's optimal accuracy less Q(λ)'s (points of %)) ranges from -5.0 to 10.0 over its "
        "readings")


def test_why_claim_6_holds_under_no_reading():
    """Its statistic counts the lowering writes per backup: above 0 under every
    reading, the fewest are named; 0 under some, an overshooting write broke
    those (the rule asks for neither)."""
    assert readings.why_none(6, claim_rows(6, [0.004, 0.002, NAN]), 10_000) == (
        "under every reading some write lowers a value whose Q* > 0: at least 0.200% of PQ's backups "
        "(the rule holds only at none)")
    assert readings.why_none(6, claim_rows(6, [0.004, 0.0]), 10_000) == (
        "under every reading without a lowering write some write lifts a value whose Q* > 0 above its optimum "
        "(the rule holds only at neither)")


@pytest.mark.parametrize("cid", [1, 2, 6])
def test_a_claim_never_measured_says_nothing_of_why(cid):
    assert readings.why_none(cid, claim_rows(cid, [NAN, NAN]), 10_000) == ""


def test_markdown_writes_every_cell_as_text():
    frame = pd.DataFrame({"claim": [1, 2], "verdict": ["holds", ""], "share": [0.5, 12.0]})
    assert readings.markdown(frame) == ("| claim | verdict | share |\n| --- | --- | --- |\n| 1 | holds | 0.5 |\n"
                                        "| 2 |  | 12.0 |\n")

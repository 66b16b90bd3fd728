"""Each paper claim judged just below, at and just above every threshold it
turns on, and at exactly the checkpoint it is read at: a `>=` made `>` or a
threshold moved changes a verdict here.  The numbers are written out from
the rules of docs/method.md ("The paper's claims, 1 to 6"), never read from
pqrep.judge.paper: a change of one of its constants fails a test."""
import pytest

from claim_frames import above, below, summary
from pqrep.judge import paper
from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED

# the episodes the claims are read at: the paper's "after 100 episodes", "in 1000 episodes",
# "In 5000 episodes", and "in tens of learning episodes" read as at most 100
AFTER_100, AFTER_1000, AFTER_5000, TENS = 100, 1000, 5000, 100
MOST = 0.5  # claim 1: "more than 50% (`> 0.5`: "most" read as more than half)"
LATER = 4  # claim 1: "partly if it is more than 50% at a later checkpoint `x` with `e < x <= 4e`"
LOW, HIGH = 0.35, 0.65  # claim 2: "holds if Q(λ)'s mean `pct_learned` lies in [35%, 65%]"
PARTLY_LOW, PARTLY_HIGH = 0.2, 0.8  # claim 2: "partly if in [20%, 80%]"
PQ_ERROR = 0.08  # claim 3: "PQ's mean `value_error` < 8%"
QL_LOW, QL_HIGH = 0.3, 0.5  # claim 3: "and Q(λ)'s in [30%, 50%]"
MIN = 0.01  # claims 3 to 5: "`MIN_LEARNED = 1%`"
ACC, ERR = 0.9, 0.2  # claim 5: "PQ's mean `acc_semi` >= 90% and its mean `value_error` <= 20%"


def judged(claim, values):
    episode, measured, verdict, rule = claim(summary(values), 10_000, {})
    return episode, verdict


# --- claim 1: PQ's share of learned states > MOST at the first checkpoint >= 100 ---------

@pytest.mark.parametrize("share, expected", [
    (below(MOST), FAILS), (MOST, FAILS), (above(MOST), HOLDS)])
def test_claim_1_at_its_threshold(share, expected):
    """'Most' is more than half: exactly half is not most."""
    # a checkpoint at exactly 100 episodes, and one past 4 x 100 that would hold
    values = {("self", "pq", "pct_learned"): {50: 0.9, AFTER_100: share, 5 * AFTER_100: 1.0}}
    assert judged(paper.claim_1, values) == (AFTER_100, expected)


def test_claim_1_is_read_at_the_first_checkpoint_from_100_on():
    # 99 does not count; read at 101, reached at 102 (within 4 x 101)
    values = {("self", "pq", "pct_learned"): {99: 0.9, 101: 0.2, 102: 0.9}}
    assert judged(paper.claim_1, values) == (101, PARTLY)
    values = {("self", "pq", "pct_learned"): {99: 0.9, 101: 0.2}}
    assert judged(paper.claim_1, values) == (101, FAILS)
    assert judged(paper.claim_1, {("self", "pq", "pct_learned"): {99: 0.9}}) == (None, UNMEASURED)


@pytest.mark.parametrize("later, share, expected", [
    (LATER * AFTER_100, above(MOST), PARTLY),  # reached by 4x the episodes, exactly
    (LATER * AFTER_100, MOST, FAILS),  # half, not more
    (LATER * AFTER_100 + 1, above(MOST), FAILS),  # reached, but past 4x
    (AFTER_100 + 1, above(MOST), PARTLY),
])
def test_claim_1_partly_when_reached_by_four_times_the_episodes(later, share, expected):
    values = {("self", "pq", "pct_learned"): {AFTER_100: below(MOST), later: share}}
    episode, measured, verdict, _ = paper.claim_1(summary(values), 10_000, {})
    assert (episode, verdict) == (AFTER_100, expected)
    assert measured.endswith(f"; more than 50% at {later}") == (expected == PARTLY)


# --- claim 2: Q(λ)'s share within 35-65% (holds) or 20-80% (partly) at >= 1000 ---------


@pytest.mark.parametrize("share, expected", [
    (below(PARTLY_LOW), FAILS), (PARTLY_LOW, PARTLY), (above(PARTLY_LOW), PARTLY),
    (below(LOW), PARTLY), (LOW, HOLDS), (above(LOW), HOLDS),
    (below(HIGH), HOLDS), (HIGH, HOLDS), (above(HIGH), PARTLY),
    (below(PARTLY_HIGH), PARTLY), (PARTLY_HIGH, PARTLY), (above(PARTLY_HIGH), FAILS),
])
def test_claim_2_at_its_thresholds(share, expected):
    values = {("self", "qlambda", "pct_learned"): {AFTER_1000 - 1: 0.5, AFTER_1000: share, 2 * AFTER_1000: 0.5}}
    assert judged(paper.claim_2, values) == (AFTER_1000, expected)


# --- claim 3: PQ's value error < 8% and Q(λ)'s within 30-50% at >= 5000 ----------------

QL_INSIDE = 0.4


@pytest.mark.parametrize("pq, ql, expected", [
    (below(PQ_ERROR), QL_INSIDE, HOLDS), (PQ_ERROR, QL_INSIDE, PARTLY),
    (above(PQ_ERROR), QL_INSIDE, PARTLY),
    (0.0, below(QL_LOW), PARTLY), (0.0, QL_LOW, HOLDS), (0.0, above(QL_LOW), HOLDS),
    (0.0, below(QL_HIGH), HOLDS), (0.0, QL_HIGH, HOLDS), (0.0, above(QL_HIGH), PARTLY),
    (PQ_ERROR, below(QL_LOW), FAILS), (PQ_ERROR, above(QL_HIGH), FAILS),
])
def test_claim_3_at_its_thresholds(pq, ql, expected):
    values = {("self", "pq", "value_error"): {AFTER_5000 - 1: 0.0, AFTER_5000: pq, 2 * AFTER_5000: 0.0},
              ("self", "qlambda", "value_error"): {AFTER_5000 - 1: QL_INSIDE, AFTER_5000: ql,
                                                   2 * AFTER_5000: QL_INSIDE}}
    assert judged(paper.claim_3, values) == (AFTER_5000, expected)


def test_claim_3_needs_both_learners():
    values = {("self", "pq", "value_error"): {AFTER_5000: 0.0}}
    assert judged(paper.claim_3, values) == (AFTER_5000, UNMEASURED)
    assert paper.claim_3(summary(values), 10_000, {})[1] == ""
    assert judged(paper.claim_3, {("self", "pq", "value_error"): {AFTER_5000 - 1: 0.0}})[1] == UNMEASURED


def learned_errors(pq_learned, ql_learned, pq=0.0, ql=QL_INSIDE):
    """Both errors at 5000, each learner with its share of learned states."""
    return {("self", "pq", "value_error"): {AFTER_5000: pq}, ("self", "qlambda", "value_error"): {AFTER_5000: ql},
            ("self", "pq", "pct_learned"): {AFTER_5000: pq_learned},
            ("self", "qlambda", "pct_learned"): {AFTER_5000: ql_learned}}


@pytest.mark.parametrize("pq_learned, ql_learned, expected, text", [
    # PQ has learned 0.5% of the states: its 0% error is not counted, Q(λ)'s 40% is
    (0.005, 0.5, PARTLY, "PQ not counted (too few states learned); Q(λ) 40.0% [39.0, 41.0] (n=5)"),
    (0.5, below(MIN), PARTLY, "PQ 0.0% [-1.0, 1.0] (n=5); Q(λ) not counted (too few states learned)"),
    (MIN, MIN, HOLDS, "PQ 0.0% [-1.0, 1.0] (n=5); Q(λ) 40.0% [39.0, 41.0] (n=5)"),  # 1% exactly counts
    (0.005, 0.005, UNMEASURED, ""),  # neither counted
])
def test_claim_3_counts_an_error_only_where_its_learner_learned_enough(pq_learned, ql_learned, expected, text):
    episode, measured, verdict, _ = paper.claim_3(summary(learned_errors(pq_learned, ql_learned)), 10_000, {})
    assert (episode, measured, verdict) == (AFTER_5000, text, expected)


def test_claim_3_a_learner_not_counted_fails_its_part():
    """Q(λ)'s 90% is outside the band and PQ's error is not counted: neither part holds."""
    values = learned_errors(0.005, 0.5, ql=0.9)
    assert judged(paper.claim_3, values) == (AFTER_5000, FAILS)


# --- claim 4: at every checkpoint where both have learned >= MIN_LEARNED, PQ's interval
# above Q(λ)'s on both accuracies; two such checkpoints at least

LEAD, TIE, BEHIND = 0.6, 0.5, 0.4  # PQ's lower bounds against Q(λ)'s upper bound, 0.5


def accuracies(at, learned=0.5):
    """at[episode] = (PQ's optimal lower bound, its semi-optimal lower bound),
    Q(λ)'s upper bound 0.5 on both; `learned`: both learners' share of learned
    states at every checkpoint, or {episode: share}."""
    values = {}
    for k, metric in enumerate(("acc_optimal", "acc_semi")):
        values[("self", "pq", metric)] = {e: (lows[k] + 0.05, lows[k], lows[k] + 0.1) for e, lows in at.items()}
        values[("self", "qlambda", metric)] = {e: (0.4, 0.3, 0.5) for e in at}
    for algo in ("pq", "qlambda"):
        values[("self", algo, "pct_learned")] = {e: learned.get(e, 0.5) if isinstance(learned, dict) else learned
                                                 for e in at}
    return values


@pytest.mark.parametrize("optimal_low, semi_low, expected", [
    (above(0.5), above(0.5), HOLDS),
    (0.5, above(0.5), PARTLY),  # touching is not above; the semi-optimal accuracy led at both
    (above(0.5), 0.5, PARTLY),  # the optimal accuracy led at both
    (0.5, 0.5, FAILS),  # led on both at 100 alone, neither at the last
    (below(0.5), below(0.5), FAILS),
])
def test_claim_4_at_its_threshold(optimal_low, semi_low, expected):
    # THRESHOLDS[4]: the gap between PQ's lower bound and Q(λ)'s upper bound must exceed 0
    assert paper.THRESHOLDS[4] == [0.0]
    values = accuracies({100: (LEAD, LEAD), 200: (optimal_low, semi_low)})
    assert judged(paper.claim_4, values) == (200, expected)


@pytest.mark.parametrize("at, expected", [
    ({100: (BEHIND, BEHIND), 200: (LEAD, LEAD)}, PARTLY),  # led on both at the last only
    ({100: (LEAD, TIE), 200: (TIE, LEAD)}, FAILS),  # each accuracy led once: neither at every one
    ({100: (LEAD, BEHIND), 200: (LEAD, TIE)}, PARTLY),  # the optimal accuracy led at every one
    ({100: (LEAD, LEAD), 200: (LEAD, LEAD), 400: (LEAD, LEAD)}, HOLDS),
    ({100: (LEAD, LEAD), 200: (BEHIND, LEAD), 400: (LEAD, LEAD)}, PARTLY),  # the last on both, not every one
])
def test_claim_4_over_the_learning_curve(at, expected):
    assert judged(paper.claim_4, accuracies(at)) == (max(at), expected)


@pytest.mark.parametrize("learned, expected", [
    (MIN, HOLDS),  # 1% exactly: 100 counts, two checkpoints led on both
    (below(MIN), PARTLY),  # 100 not counted: 200 alone, at most partly
])
def test_claim_4_counts_a_checkpoint_where_both_learned_min_learned(learned, expected):
    values = accuracies({100: (LEAD, LEAD), 200: (LEAD, LEAD)}, learned={100: learned})
    assert judged(paper.claim_4, values) == (200, expected)


def test_claim_4_a_checkpoint_below_min_learned_is_not_counted_whatever_it_shows():
    """At 100 Q(λ) has learned 0.5% and leads on both: not counted, so PQ's
    lead at 200 and 400 holds; at 100 with PQ at 0.5% and Q(λ) at 50% alike."""
    for learner in ("qlambda", "pq"):
        values = accuracies({100: (BEHIND, BEHIND), 200: (LEAD, LEAD), 400: (LEAD, LEAD)})
        values[("self", "qlambda", "acc_optimal")][100] = values[("self", "qlambda", "acc_semi")][100] = \
            (0.9, 0.85, 0.95)
        values[("self", learner, "pct_learned")][100] = 0.005
        episode, measured, verdict, _ = paper.claim_4(summary(values), 10_000, {})
        assert (episode, verdict) == (400, HOLDS)
        assert measured.startswith("checkpoints counted: 200, 400; PQ ahead on both at 200, 400; "
                                   "Q(λ) ahead on one at none; at 400: ")


def test_claim_4_unmeasured_without_a_counted_checkpoint():
    values = accuracies({100: (LEAD, LEAD), 200: (LEAD, LEAD)}, learned=below(MIN))
    assert judged(paper.claim_4, values) == (None, UNMEASURED)
    values = accuracies({100: (LEAD, LEAD)})
    del values[("self", "qlambda", "pct_learned")]  # Q(λ)'s learned share not measured: nothing counts
    assert judged(paper.claim_4, values) == (None, UNMEASURED)


# --- claim 5: directed, last checkpoint <= 100: accuracy >= 90%, error <= 20% ---------


@pytest.mark.parametrize("acc, err, expected", [
    (ACC, ERR, HOLDS), (above(ACC), below(ERR), HOLDS), (below(ACC), ERR, PARTLY),
    (ACC, above(ERR), PARTLY), (below(ACC), above(ERR), FAILS),
])
def test_claim_5_at_its_thresholds(acc, err, expected):
    values = {("directed", "pq", "acc_semi"): {TENS - 1: 0.0, TENS: acc, TENS + 1: 1.0},
              ("directed", "pq", "value_error"): {TENS - 1: 1.0, TENS: err, TENS + 1: 0.0}}
    assert judged(paper.claim_5, values) == (TENS, expected)


def test_claim_5_unmeasured_where_pq_learned_too_few():
    values = {("directed", "pq", "acc_semi"): {TENS: 1.0}, ("directed", "pq", "value_error"): {TENS: 0.0},
              ("directed", "pq", "pct_learned"): {TENS: below(MIN)}}
    assert judged(paper.claim_5, values) == (TENS, UNMEASURED)
    values[("directed", "pq", "pct_learned")] = {TENS: MIN}
    assert judged(paper.claim_5, values) == (TENS, HOLDS)


@pytest.mark.parametrize("value, bound, at_least, words", [
    (0.946, 0.9, True, "met, 4.6 points above"),
    (0.9, 0.9, True, "met, 0.0 points above"),
    (0.5, 0.9, True, "missed by 40.0 points"),  # a floor: no ratio
    (0.1, 0.2, False, "met, 10.0 points below"),
    (0.889, 0.2, False, "missed by 68.9 points, 4.4 times the bound"),
    (0.3, 0.0, False, "missed by 30.0 points"),  # no ratio to a bound of 0
])
def test_margin_says_how_far_a_mean_is_from_its_bound(value, bound, at_least, words):
    assert paper.margin(value, bound, at_least) == words


def test_claim_5_reads_the_last_checkpoint_up_to_100():
    values = {("directed", "pq", "acc_semi"): {TENS - 1: 1.0, TENS + 1: 0.0},
              ("directed", "pq", "value_error"): {TENS - 1: 0.0, TENS + 1: 1.0}}
    assert judged(paper.claim_5, values) == (TENS - 1, HOLDS)
    only_later = {k: {TENS + 1: v[TENS + 1]} for k, v in values.items()}
    assert judged(paper.claim_5, only_later)[1] == UNMEASURED


# --- claim 6: no lowering write and no overshooting write, both regimes summed -------

@pytest.mark.parametrize("decreases, overshoots, expected", [
    ((0.0, 0.0), (0.0, 0.0), HOLDS),
    ((0.0, 0.0), (0.0, 0.2), PARTLY),  # one overshoot in five seeds, directed
    ((0.2, 0.0), (0.0, 0.0), PARTLY),  # one lowering write in five seeds, self
    ((0.2, 3.0), (1.0, 0.0), FAILS),
])
def test_claim_6_holds_only_without_either_write(decreases, overshoots, expected):
    values = {}
    for k, regime in enumerate(("self", "directed")):
        values[(regime, "pq", "decreases")] = {100: 5.0, 200: decreases[k]}  # 100 is not the last checkpoint
        values[(regime, "pq", "overshoots")] = {100: 5.0, 200: overshoots[k]}
        values[(regime, "pq", "backups")] = {100: 1e5, 200: 5e4}
    assert judged(paper.claim_6, values) == (200, expected)


def test_claim_6_measured_text():
    values = {(r, "pq", m): {200: v} for r in ("self", "directed")
              for m, v in (("decreases", 3.0), ("overshoots", 1.0), ("backups", 2e4))}
    assert paper.claim_6(summary(values), 10_000, {})[1] == (
        "mean over seeds, both regimes: 6 writes lowered a value with Q* > 0 and 2 lifted one above its optimum, "
        "of 40,000 backups (0.015% and 0.005%)")


# --- the checkpoints a claim is read at ----------------------------------------------

def test_first_at_least_and_last_at_most_take_the_checkpoint_itself():
    s = summary({("self", "pq", "pct_learned"): {10: 0.1, 100: 0.2, 1000: 0.3}})
    assert [paper.first_at_least(s, e) for e in (1, 10, 11, 100, 1000, 1001)] == [10, 10, 100, 100, 1000, None]
    assert [paper.last_at_most(s, e) for e in (9, 10, 99, 100, 1000, 5000)] == [None, 10, 10, 100, 1000, 1000]
    assert paper.checkpoints(s) == [10, 100, 1000]


def test_pct_shows_the_mean_its_interval_and_n():
    assert paper.pct((0.5, 0.4, 0.6, 5), "PQ ") == "PQ 50.0% [40.0, 60.0] (n=5)"
    assert paper.pct((0.12345, float("nan"), float("nan"), 1)) == "12.3% (n=1)"


def test_stat_is_none_without_runs():
    s = summary({("self", "pq", "pct_learned"): {10: 0.1}}, n=0)
    assert paper.stat(s, "self", "pq", "pct_learned", 10) is None
    s = summary({("self", "pq", "pct_learned"): {10: (0.1, 0.05, 0.2)}}, n=3)
    assert paper.stat(s, "self", "pq", "pct_learned", 10) == (0.1, 0.05, 0.2, 3)
    assert paper.stat(s, "self", "pq", "pct_learned", 20) is None
    assert paper.stat(s, "directed", "pq", "pct_learned", 10) is None


# --- what a verdict reports, and its rule ---------------------------------------------

def test_claim_1_counts_only_checkpoints_where_pq_was_measured():
    # 200 is a checkpoint (Q(λ) has a row there) but PQ has none: not "reached"
    values = {("self", "pq", "pct_learned"): {AFTER_100: 0.2},
              ("self", "qlambda", "pct_learned"): {AFTER_100: 0.1, 2 * AFTER_100: 0.1}}
    assert judged(paper.claim_1, values) == (AFTER_100, FAILS)


@pytest.mark.parametrize("missing", [("self", "pq", "acc_semi"), ("self", "qlambda", "acc_optimal")])
def test_claim_4_unmeasured_without_one_learner(missing):
    values = {k: v for k, v in accuracies({100: (LEAD, LEAD), 200: (LEAD, LEAD)}).items() if k != missing}
    assert judged(paper.claim_4, values) == (None, UNMEASURED)


@pytest.mark.parametrize("kept", [("decreases", "backups"), ("overshoots", "backups"), ("decreases", "overshoots")])
def test_claim_6_unmeasured_without_one_of_its_counters(kept):
    values = {(r, "pq", m): {200: 5.0} for r in ("self", "directed") for m in kept}
    assert judged(paper.claim_6, values) == (200, UNMEASURED)


MEASURED = {
    1: ({("self", "pq", "pct_learned"): {AFTER_100: (0.3, 0.25, 0.35), 300: (0.6, 0.5, 0.7)}},
        "PQ 30.0% [25.0, 35.0] (n=5); more than 50% at 300"),
    2: ({("self", "qlambda", "pct_learned"): {AFTER_1000: (0.45, 0.4, 0.5)}},
        "Q(λ) 45.0% [40.0, 50.0] (n=5)"),
    3: ({("self", "pq", "value_error"): {AFTER_5000: (0.05, 0.04, 0.06)},
         ("self", "qlambda", "value_error"): {AFTER_5000: (0.4, 0.35, 0.45)}},
        "PQ 5.0% [4.0, 6.0] (n=5); Q(λ) 40.0% [35.0, 45.0] (n=5)"),
    # at 100 PQ leads on the optimal accuracy alone, Q(λ) on the semi-optimal; at 200 PQ on both
    4: ({**accuracies({100: (LEAD, BEHIND), 200: (LEAD, LEAD)}),
         ("self", "qlambda", "acc_semi"): {100: (0.8, 0.75, 0.85), 200: (0.4, 0.3, 0.5)}},
        "checkpoints counted: 100, 200; PQ ahead on both at 200; Q(λ) ahead on one at 100; at 200: "
        "optimal: PQ 65.0% [60.0, 70.0] (n=5) vs Q(λ) 40.0% [30.0, 50.0] (n=5); "
        "semi-optimal: PQ 65.0% [60.0, 70.0] (n=5) vs Q(λ) 40.0% [30.0, 50.0] (n=5)"),
    5: ({("directed", "pq", "acc_semi"): {TENS: (0.95, 0.9, 1.0)},
         ("directed", "pq", "value_error"): {TENS: (0.3, 0.25, 0.35)}},
        "accuracy (semi-optimal) 95.0% [90.0, 100.0] (n=5), >= 90%: met, 5.0 points above; "
        "value error 30.0% [25.0, 35.0] (n=5), <= 20%: missed by 10.0 points, 1.5 times the bound"),
    # the backups' mean, not their interval: 100 lowering writes in 1,000 backups is 10%
    6: ({("self", "pq", "decreases"): {200: 40.0}, ("directed", "pq", "decreases"): {200: 60.0},
         ("self", "pq", "overshoots"): {200: 0.0}, ("directed", "pq", "overshoots"): {200: 0.0},
         ("self", "pq", "backups"): {200: (400.0, 1.0, 900.0)},
         ("directed", "pq", "backups"): {200: (600.0, 2.0, 999.0)}},
        "mean over seeds, both regimes: 100 writes lowered a value with Q* > 0 and 0 lifted one above its "
        "optimum, of 1,000 backups (10.000% and 0.000%)"),
}


@pytest.mark.parametrize("cid", sorted(MEASURED))
def test_what_each_claim_reports(cid):
    values, text = MEASURED[cid]
    claim = dict((c[0], c[3]) for c in paper.PAPER_CLAIMS)[cid]
    assert claim(summary(values), 10_000, {})[1] == text


# the numbers each rule's prose must state, as docs/method.md's rules give them
STATED = {1: ["more than 50%", ">= 100 episodes", "4x"],
          2: ["35%-65%", "20%-80%", ">= 1000 episodes"],
          3: ["< 8%", "30%-50%", ">= 5000 episodes"],
          4: ["95% CI lies above", ">= 1% of the states", "at least two count"],
          5: [">= 90%", "<= 20%", "<= 100 episodes"],
          6: ["no write lowered a value with Q* > 0", "none lifted one above its optimum", "partly if one of the two"]}


def test_each_claim_s_thresholds_in_its_record():
    """What the reading search and the figures read from a claim's record
    (docs/method.md, "Readings": "the mean of the claim's thresholds ...: 50%
    for claims 1 and 2, 8% for 3, 0 for 4, 20% for 5, 1% for 6")."""
    assert paper.THRESHOLDS == {1: [0.5], 2: [0.35, 0.65], 3: [0.08], 4: [0.0], 5: [0.2], 6: [0.01]}


def test_percent():
    assert [paper.percent(x) for x in (0.5, 0.01, 0.35, 0.08, 0.3)] == ["50%", "1%", "35%", "8%", "30%"]


@pytest.mark.parametrize("cid", sorted(STATED))
def test_each_rule_states_its_thresholds(cid):
    rule = paper.CLAIMS[cid].rule
    assert all(number in rule for number in STATED[cid]), rule
    assert rule.endswith("else does not hold")
    claim = paper.CLAIMS[cid].judge
    for values in ({}, MEASURED[cid][0]):  # the record's rule, measured or not
        assert claim(summary(values), 10_000, {})[3] == rule


def test_a_summary_judged_in_another_thread():
    """The rows of a summary are found once per thread: a fresh thread finds
    them itself and judges alike."""
    import threading
    values, text = MEASURED[3]
    s = summary(values)
    assert paper.claim_3(s, 10_000, {})[1] == text
    got = []
    worker = threading.Thread(target=lambda: got.append(paper.claim_3(s, 10_000, {})[1]))
    worker.start()
    worker.join()
    assert got == [text]


@pytest.mark.parametrize("cid", sorted(paper.CLAIMS))
def test_an_unmeasured_claim_reports_nothing(cid):
    # no rows at all, and the rows of another learner alone
    for values in ({}, {("self", "psweep", "pct_learned"): {AFTER_5000: 0.5}}):
        episode, measured, verdict, _ = paper.CLAIMS[cid].judge(summary(values), 10_000, {})
        assert (measured, verdict) == ("", UNMEASURED)


def test_claim_1_not_reached_reports_its_share_alone():
    values = {("self", "pq", "pct_learned"): {AFTER_100: (0.2, 0.1, 0.3), 2 * AFTER_100: (0.3, 0.2, 0.4)}}
    assert paper.claim_1(summary(values), 10_000, {})[1:3] == ("PQ 20.0% [10.0, 30.0] (n=5)", FAILS)

"""Claims 14 to 19 (judge.statements), the paper's other statements, on
hand-made summaries: each at the edges of its rule (holds, partly, does not
hold) and not measured where its counters or variants are absent, with the
measured text written out by hand."""
import pytest

from claim_frames import above, summary
from pqrep.judge import statements
from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED

STATES = {"paper": 1000}


def judged(cid, values, names=None, states=STATES):
    return getattr(statements, f"claim_{cid}")(summary(values), states, names or {})


# --- claim 14: fewer than half the states strayed, in each regime -------------------

def strayed(self_count, directed_count):
    """Strayed states at the last checkpoint, 800; at 400 every state strayed (not read)."""
    values = {}
    for regime, n in (("self", self_count), ("directed", directed_count)):
        if n is not None:
            values[(regime, "pq", "strayed_states")] = {400: 1000.0, 800: n}
    return values


@pytest.mark.parametrize("self_count, directed_count, expected", [
    (100.0, 499.0, HOLDS),  # 49.9%: most states kept to the optimums
    (100.0, 500.0, PARTLY),  # half exactly: not most
    (600.0, 500.0, FAILS),
    (499.0, None, HOLDS),  # one regime measured: it alone decides
])
def test_claim_14_most_states_at_the_last_checkpoint(self_count, directed_count, expected):
    episode, _, verdict, _ = judged(14, strayed(self_count, directed_count))
    assert (episode, verdict) == (800, expected)


def test_claim_14_measured_text():
    assert judged(14, strayed(100.0, 499.0))[1] == (
        "self: 10.0% of the states had a value with Q* > 0 lowered or lifted above its optimum (100 of 1,000); "
        "directed: 49.9% of the states had a value with Q* > 0 lowered or lifted above its optimum (499 of 1,000)")


def test_claim_14_unmeasured_without_its_counter_or_the_states():
    assert judged(14, strayed(None, None)) == (None, "", UNMEASURED, statements.CLAIMS[14].rule)
    other = {("self", "pq", "backups"): {800: 5.0}}  # a checkpoint, but no strayed_states
    assert judged(14, other)[:3] == (800, "", UNMEASURED)
    assert judged(14, strayed(100.0, 100.0), states={})[2] == UNMEASURED


# --- claim 15: the value error falls at each of the last 4 checkpoints, to below 8% --

LONG = {"variant": "long"}
FALLING = {50: 0.01, 100: 0.5, 200: 0.3, 400: 0.1, 800: 0.05}  # 50 is not among the last four


def errors(self_errors, directed_errors=None, variant="long"):
    values = {(variant, "self", "pq", "value_error"): self_errors}
    if directed_errors is not None:
        values[(variant, "directed", "pq", "value_error")] = directed_errors
    return values


@pytest.mark.parametrize("directed, expected", [
    (FALLING, HOLDS),
    ({**FALLING, 800: 0.08}, PARTLY),  # falls, but to 8%, not below: one regime holds
    ({**FALLING, 400: 0.3}, PARTLY),  # level from 200 to 400: not falling at each
])
def test_claim_15_in_each_regime(directed, expected):
    episode, _, verdict, _ = judged(15, errors(FALLING, directed), LONG)
    assert (episode, verdict) == (800, expected)


@pytest.mark.parametrize("series, expected", [
    ({**FALLING, 800: 0.08}, PARTLY),  # falls in both regimes, below 8% in neither
    ({**FALLING, 200: 0.5}, FAILS),  # low, but level once in both
])
def test_claim_15_partly_if_it_only_falls(series, expected):
    assert judged(15, errors(series, series), LONG)[2] == expected


def test_claim_15_measured_text_and_rule():
    episode, measured, verdict, rule = judged(15, errors(FALLING, {**FALLING, 400: 0.3}), LONG)
    assert measured == ("self: PQ at 800 5.0% [4.0, 6.0] (n=5), falling over 100, 200, 400, 800; "
                        "directed: PQ at 800 5.0% [4.0, 6.0] (n=5), not falling over 100, 200, 400, 800")
    assert rule.startswith("variant long, at its last checkpoint, in each regime: holds if PQ's mean value error "
                           "fell at each of the last 4 checkpoints and is below 8%")


def test_claim_15_unmeasured():
    """One checkpoint; the paper variant's rows only; a missing error among the last four."""
    assert judged(15, errors({800: 0.05}), LONG)[:3] == (None, "", UNMEASURED)
    assert judged(15, errors(FALLING, variant="paper"), LONG)[:3] == (None, "", UNMEASURED)
    gap = errors(FALLING, {100: 0.5, 400: 0.1, 800: 0.05})  # directed: no row at 200, but 200 is a checkpoint
    episode, measured, verdict, _ = judged(15, gap, LONG)
    assert verdict == HOLDS and measured.startswith("self: ") and "directed" not in measured


# --- claim 16: under each mistaken teacher at most twice the optimal teacher's error --

TEACHERS = {"variants": ["wrong_0.1", "blind"]}


def teachers(clean, wrong, blind):
    values = {("directed", "pq", "value_error"): {800: clean}}
    for v, err in (("wrong_0.1", wrong), ("blind", blind)):
        if err is not None:
            values[(v, "directed", "pq", "value_error")] = {400: 0.9, 800: err}
            values[(v, "directed", "pq", "acc_optimal")] = {800: 0.8}
    return values


@pytest.mark.parametrize("wrong, blind, expected", [
    (0.2, 0.15, HOLDS),  # twice exactly is at most twice
    (0.2, above(0.2), PARTLY),
    (0.3, 0.9, FAILS),
    (0.9, None, FAILS),  # a teacher without runs is left out
])
def test_claim_16_at_twice_the_optimal_teacher_s_error(wrong, blind, expected):
    assert judged(16, teachers(0.1, wrong, blind), TEACHERS)[2] == expected


def test_claim_16_measured_text_and_rule():
    episode, measured, verdict, rule = judged(16, teachers(0.1, 0.2, 0.15), TEACHERS)
    assert (episode, verdict) == (800, HOLDS)
    assert measured == ("PQ with the optimal teacher 10.0% [9.0, 11.0] (n=5); wrong_0.1 20.0% [19.0, 21.0] (n=5), "
                        "optimal accuracy 80.0%; blind 15.0% [14.0, 16.0] (n=5), optimal accuracy 80.0%")
    assert rule.startswith("directed, last checkpoint, variants wrong_0.1, blind: holds if under every mistaken")


def test_claim_16_unmeasured():
    assert judged(16, teachers(0.1, None, None), TEACHERS)[:3] == (800, "", UNMEASURED)
    no_clean = {k: v for k, v in teachers(0.1, 0.2, 0.2).items() if k[0] != "directed"}
    assert judged(16, no_clean, TEACHERS)[:3] == (None, "", UNMEASURED)


# --- claim 17: some beta with no overshooting write --------------------------------

BETAS = {"variants": ["beta_0.1", "beta_0.5"]}


def overshoots(by_variant):
    """by_variant[v] = (self overshoots, directed overshoots), 50,000 backups in each regime."""
    values = {}
    for v, counts in by_variant.items():
        for regime, o in zip(("self", "directed"), counts):
            if o is not None:
                values[(v, regime, "pq", "overshoots")] = {800: o}
                values[(v, regime, "pq", "backups")] = {800: 5e4}
    return values


@pytest.mark.parametrize("by_variant, expected", [
    ({"paper": (1.0, 2.0), "beta_0.1": (0.0, 0.0), "beta_0.5": (9.0, 9.0)}, HOLDS),
    ({"paper": (0.0, 0.0), "beta_0.5": (9.0, 9.0)}, HOLDS),  # the paper variant's beta counts too
    ({"paper": (1.0, 2.0), "beta_0.1": (0.0, 0.2), "beta_0.5": (9.0, 9.0)}, FAILS),  # one in five seeds
    # 0.1 not measured directed: the βs compared over self-learning alone, where 0.1 has none
    ({"paper": (1.0, 2.0), "beta_0.1": (0.0, None), "beta_0.5": (9.0, 9.0)}, HOLDS),
    ({"paper": (1.0, 2.0), "beta_0.1": (None, 0.0), "beta_0.5": (9.0, 9.0)}, HOLDS),
    ({"paper": (1.0, 2.0), "beta_0.1": (0.5, None), "beta_0.5": (9.0, 9.0)}, FAILS),
])
def test_claim_17_a_proper_beta_never_overshoots(by_variant, expected):
    assert judged(17, overshoots(by_variant), BETAS)[2] == expected


def test_claim_17_measured_text_and_unmeasured():
    episode, measured, verdict, rule = judged(17, overshoots({"paper": (1.0, 2.0), "beta_0.1": (0.0, 0.0)}), BETAS)
    assert (episode, verdict) == (800, HOLDS)
    assert measured == ("self and directed: paper: 3 overshooting writes (0.003% of 100,000 backups); "
                        "beta_0.1: 0 overshooting writes (0.000% of 100,000 backups)")
    assert "(the paper variant's and beta_0.1, beta_0.5)" in rule
    # one beta measured: nothing to compare
    assert judged(17, overshoots({"beta_0.1": (0.0, 0.0)}), BETAS)[:3] == (None, "", UNMEASURED)
    # two betas measured directed only: compared over the regime they both run
    episode, measured, verdict, _ = judged(17, overshoots({"paper": (0.0, 0.0), "beta_0.1": (None, 0.0)}), BETAS)
    assert (episode, verdict) == (800, HOLDS)
    assert measured == ("directed: paper: 0 overshooting writes (0.000% of 50,000 backups); "
                        "beta_0.1: 0 overshooting writes (0.000% of 50,000 backups)")


# --- claim 18: no write raised a value below 0 ---------------------------------------

def failed(raised, regimes=("self", "directed")):
    values = {}
    for regime, r in zip(regimes, raised):
        values[(regime, "pq", "negatives_raised")] = {800: r}
        values[(regime, "pq", "failed_negative")] = {800: 0.9}
        values[(regime, "pq", "failed_positive")] = {800: 0.05}
    return values


@pytest.mark.parametrize("raised, regimes, expected", [
    ((0.0, 0.0), ("self", "directed"), HOLDS),
    ((0.0, 0.2), ("self", "directed"), FAILS),  # one write in five seeds
    ((0.0,), ("directed",), HOLDS),
    ((3.0,), ("self",), FAILS),
])
def test_claim_18_negative_values_never_promoted(raised, regimes, expected):
    assert judged(18, failed(raised, regimes))[:3:2] == (800, expected)


def test_claim_18_measured_text_and_unmeasured():
    assert judged(18, failed((0.0, 2.0)))[1] == (
        "self: 0 writes raised a value below 0; of the failing pairs 90.0% are learned below 0 and 5.0% promoted "
        "above 0; directed: 2 writes raised a value below 0; of the failing pairs 90.0% are learned below 0 and "
        "5.0% promoted above 0")
    for missing in ("negatives_raised", "failed_positive", "failed_negative"):
        values = {k: v for k, v in failed((0.0, 0.0)).items() if k[2] != missing}
        assert judged(18, values)[:3] == (800, "", UNMEASURED)


# --- claim 19: PQ's map error at most 5% and its interval below Q(λ)'s --------------

def maps(pq, ql, episode=5120):
    values = {("self", "pq", "map_error"): {2560: (0.0, 0.0, 0.0), episode: pq, 10240: (0.0, 0.0, 0.0)}}
    if ql is not None:
        values[("self", "qlambda", "map_error")] = {2560: (0.9, 0.9, 0.9), episode: ql, 10240: (0.9, 0.9, 0.9)}
    return values


QL_MAP = (0.2, 0.15, 0.25)


@pytest.mark.parametrize("pq, ql, expected", [
    ((0.03, 0.02, 0.04), QL_MAP, HOLDS),
    ((0.05, 0.04, 0.06), QL_MAP, HOLDS),  # 5% exactly is at most 5%
    ((above(0.05), 0.04, 0.06), QL_MAP, PARTLY),
    ((0.03, 0.02, 0.15), QL_MAP, PARTLY),  # touching Q(λ)'s interval: not below it
    ((0.3, 0.25, 0.35), QL_MAP, FAILS),
])
def test_claim_19_at_its_thresholds(pq, ql, expected):
    episode, measured, verdict, _ = judged(19, maps(pq, ql))
    assert (episode, verdict) == (5120, expected)


def test_claim_19_reads_the_first_checkpoint_from_5120_and_needs_both():
    episode, measured, verdict, _ = judged(19, maps((0.03, 0.02, 0.04), QL_MAP, episode=6000))
    assert (episode, verdict) == (6000, HOLDS)
    assert measured == "PQ 3.0% [2.0, 4.0] (n=5); Q(λ) 20.0% [15.0, 25.0] (n=5)"
    assert judged(19, maps((0.03, 0.02, 0.04), None))[:3] == (5120, "", UNMEASURED)
    early = {("self", a, "map_error"): {5000: 0.01} for a in ("pq", "qlambda")}
    assert judged(19, early)[:3] == (None, "", UNMEASURED)


# --- the records ----------------------------------------------------------------------

@pytest.mark.parametrize("cid", sorted(statements.CLAIMS))
def test_each_rule_ends_on_its_verdicts_and_reads_what_its_record_says(cid):
    c = statements.CLAIMS[cid]
    assert c.id == cid and c.judge.__name__ == f"claim_{cid}"
    assert "else does not hold" in c.rule
    assert c.told == {15: "variant", 16: "variants", 17: "variants"}.get(cid)
    assert (cid in statements.ALWAYS) == (c.told is None)
    # the numbers its rule states, as judge.paper.percent writes them
    stated = {14: ["50%"], 15: ["4 checkpoints", "8%"], 16: ["2 times"], 17: [], 18: [], 19: ["5%", "5120"]}[cid]
    assert all(x in c.rule for x in stated), c.rule

"""Claims 7 to 11 (judge.beyond) on hand-made summaries whose intervals are
not centred on their means: each comparison of a rule is tried where the mean,
the lower or the upper bound would give another verdict, and the measured text
is read in full."""
import pandas as pd
import pytest

from pqrep.judge import beyond
from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED
from pqrep.measure.aggregate import SUMMARY_COLUMNS

LAST = 5120
NAMES = {7: {"variant": "baselines"}, 8: {"variant": "baselines"}, 9: {"variant": "slip_0.1"},
         10: {"variant": "continuous"}, 11: {"variants": ["scale_x1", "scale_x2", "scale_x4"]}}
STATES = {"scale_x1": 10_000, "scale_x2": 40_000, "scale_x4": 160_000}


def frame(*rows, episode=LAST):
    """rows: (variant, regime, algo, metric, mean, ci_low, ci_high), n = 5, at `episode`
    (a row may add its own episode as an eighth field)."""
    out = []
    for variant, regime, algo, metric, mean, low, high, *at in rows:
        out.append({"variant": variant, "regime": regime, "algo": algo, "episode": at[0] if at else episode,
                    "metric": metric, "n": 5, "mean": mean, "std": 0.0, "ci_low": low, "ci_high": high})
    return pd.DataFrame(out, columns=list(SUMMARY_COLUMNS))


def judge(cid, summary):
    return getattr(beyond, f"claim_{cid}")(summary, STATES, NAMES[cid])


@pytest.mark.parametrize("cid", [7, 8, 9, 10, 11])
def test_an_empty_summary_leaves_each_claim_unmeasured_under_its_own_rule(cid):
    """Nothing to read: no episode, no text, and the rule of the claim's own
    record, naming the variant the config told it."""
    episode, measured, verdict, rule = judge(cid, frame())
    assert (episode, measured, verdict) == (None, "", UNMEASURED)
    told = ", ".join(NAMES[cid]["variants"]) if cid == 11 else NAMES[cid]["variant"]
    assert rule == beyond.CLAIMS[cid].rule.format(**{beyond.NAMES[cid]: told})
    assert told in rule


def touching_then_below(pq_variant, other_variant, other):
    """self: PQ's 12% upper bound touches the other learner's 12% lower bound
    (not below; its upper bound, 40%, would say below); directed: 20% < 25%."""
    return [(pq_variant, "self", "pq", "value_error", 0.10, 0.08, 0.12),
            (other_variant, "self", other, "value_error", 0.30, 0.12, 0.40),
            (pq_variant, "directed", "pq", "value_error", 0.10, 0.05, 0.20),
            (other_variant, "directed", other, "value_error", 0.30, 0.25, 0.35)]


def test_claim_7_needs_pq_s_upper_bound_strictly_below_psweep_s_lower_bound():
    summary = frame(*touching_then_below("paper", "baselines", "psweep"))
    episode, measured, verdict, _ = judge(7, summary)
    assert (episode, verdict) == (LAST, PARTLY)
    assert measured == ("self: PQ 10.0% [8.0, 12.0] (n=5) vs psweep 30.0% [12.0, 40.0] (n=5); "
                        "directed: PQ 10.0% [5.0, 20.0] (n=5) vs psweep 30.0% [25.0, 35.0] (n=5)")


def test_claim_7_judges_the_one_regime_measured():
    """No self-play rows: the directed regime alone decides (below: holds)."""
    summary = frame(("paper", "directed", "pq", "value_error", 0.10, 0.05, 0.20),
                    ("baselines", "directed", "psweep", "value_error", 0.30, 0.25, 0.35))
    assert judge(7, summary)[1:3] == ("directed: PQ 10.0% [5.0, 20.0] (n=5) vs psweep 30.0% [25.0, 35.0] (n=5)",
                                      HOLDS)


def claim_8(pq_error, pq_backups, ps_error, ps_backups):
    return judge(8, frame(("paper", "directed", "pq", "value_error", *pq_error),
                          ("paper", "directed", "pq", "backups", *pq_backups),
                          ("baselines", "directed", "psweep", "value_error", *ps_error),
                          ("baselines", "directed", "psweep", "backups", *ps_backups)))


@pytest.mark.parametrize("pq_error, pq_backups, ps_error, ps_backups, expected", [
    # the means decide: 25% < 30% though psweep's lower bound is 20%; equal backups are "no more"
    ((0.25, 0.24, 0.26), (1000.0, 900.0, 1100.0), (0.30, 0.20, 0.40), (1000.0, 500.0, 1500.0), HOLDS),
    # 35% is not below 30%, though PQ's lower bound (10%) is
    ((0.35, 0.10, 0.60), (1000.0, 900.0, 1100.0), (0.30, 0.05, 0.55), (1000.0, 900.0, 1100.0), FAILS),
    # lower error, 1,200 backups against 1,000 (PQ's lower bound, 800, would be fewer)
    ((0.25, 0.24, 0.26), (1200.0, 800.0, 1600.0), (0.30, 0.29, 0.31), (1000.0, 900.0, 1100.0), PARTLY),
    # equal mean errors: not lower
    ((0.30, 0.29, 0.31), (100.0, 90.0, 110.0), (0.30, 0.29, 0.31), (1000.0, 900.0, 1100.0), FAILS),
])
def test_claim_8_compares_the_means(pq_error, pq_backups, ps_error, ps_backups, expected):
    assert claim_8(pq_error, pq_backups, ps_error, ps_backups)[2] == expected


def test_claim_8_measured_text_and_a_missing_baseline():
    _, measured, _, _ = claim_8((0.25, 0.20, 0.30), (1234.0, 1000.0, 1500.0),
                                (0.30, 0.10, 0.50), (5678.0, 5000.0, 6000.0))
    assert measured == "PQ 25.0% with 1,234 backups; psweep 30.0% with 5,678 backups"
    # PQ measured, prioritized sweeping not: not measured
    summary = frame(("paper", "directed", "pq", "value_error", 0.25, 0.20, 0.30),
                    ("paper", "directed", "pq", "backups", 1234.0, 1000.0, 1500.0))
    assert judge(8, summary)[1:3] == ("", UNMEASURED)


def claim_9(clean, noisy, ql=None):
    rows = [("paper", "directed", "pq", "value_error", *clean), ("slip_0.1", "directed", "pq", "value_error", *noisy)]
    if ql:
        rows.append(("slip_0.1", "directed", "qlambda", "value_error", *ql))
    return judge(9, frame(*rows))


@pytest.mark.parametrize("clean, noisy, ql, expected", [
    ((0.1, 0.01, 0.19), (0.2, 0.19, 0.21), None, HOLDS),                  # 20% is twice 10%: at most twice
    ((0.1, 0.09, 0.11), (0.5, 0.1, 0.9), (0.6, 0.45, 0.75), PARTLY),      # 50% > 20%, but below Q(λ)'s 60%
    ((0.1, 0.09, 0.11), (0.5, 0.1, 0.9), (0.4, 0.3, 0.5), FAILS),         # 50% > 20% and above Q(λ)'s 40%
    ((0.1, 0.09, 0.11), (0.5, 0.49, 0.51), (0.5, 0.3, 0.7), FAILS),       # level with Q(λ): not below
    ((0.1, 0.09, 0.11), (0.5, 0.49, 0.51), None, FAILS),                  # no Q(λ) to be below
])
def test_claim_9_compares_the_means(clean, noisy, ql, expected):
    assert claim_9(clean, noisy, ql)[2] == expected


def test_claim_9_measured_text_with_and_without_q_lambda():
    assert claim_9((0.1, 0.05, 0.15), (0.3, 0.2, 0.4))[1] == \
        "PQ noise-free 10.0% [5.0, 15.0] (n=5); PQ in slip_0.1 30.0% [20.0, 40.0] (n=5)"
    assert claim_9((0.1, 0.05, 0.15), (0.3, 0.2, 0.4), (0.6, 0.5, 0.7))[1] == (
        "PQ noise-free 10.0% [5.0, 15.0] (n=5); PQ in slip_0.1 30.0% [20.0, 40.0] (n=5); "
        "Q(λ) in slip_0.1 60.0% [50.0, 70.0] (n=5)")


def test_claim_10_reads_the_bounds_and_the_discrete_cost():
    """As claim 7's case, against Q(λ) in the continuous variant; the noise-free
    PQ's self-play row (5%) shown beside it, none in the directed regime."""
    summary = frame(("paper", "self", "pq", "value_error", 0.05, 0.04, 0.06),
                    *touching_then_below("continuous", "continuous", "qlambda"))
    episode, measured, verdict, _ = judge(10, summary)
    assert (episode, verdict) == (LAST, PARTLY)
    assert measured == ("self: PQ 10.0% [8.0, 12.0] (n=5) (discrete 5.0%) vs Q(λ) 30.0% [12.0, 40.0] (n=5); "
                        "directed: PQ 10.0% [5.0, 20.0] (n=5) vs Q(λ) 30.0% [25.0, 35.0] (n=5)")


def test_claim_10_skips_a_regime_without_both_learners():
    """PQ without Q(λ) in the directed regime and no continuous self-play rows:
    nothing to compare; with Q(λ) added, the directed regime alone decides."""
    only_pq = frame(("paper", "self", "pq", "value_error", 0.05, 0.04, 0.06),
                    ("continuous", "directed", "pq", "value_error", 0.10, 0.05, 0.20))
    assert judge(10, only_pq)[1:3] == ("", UNMEASURED)
    directed = frame(("paper", "self", "pq", "value_error", 0.05, 0.04, 0.06),
                     ("continuous", "directed", "pq", "value_error", 0.10, 0.05, 0.20),
                     ("continuous", "directed", "qlambda", "value_error", 0.30, 0.25, 0.35))
    assert judge(10, directed)[1:3] == ("directed: PQ 10.0% [5.0, 20.0] (n=5) vs Q(λ) 30.0% [25.0, 35.0] (n=5)",
                                        HOLDS)


def scale_summary(backups, memory, learned=(0.95, 0.95, 0.95)):
    """Claim 11's rows: per variant backups and memory as (mean, ci_low, ci_high),
    the share of learned states at episodes 2560 and 5120 (reached at 5120)."""
    rows = []
    for v, b, m, share in zip(STATES, backups, memory, learned):
        rows += [(v, "directed", "pq", "backups", *b), (v, "directed", "pq", "memory_bytes", *m),
                 (v, "directed", "pq", "pct_learned", 0.5, 0.4, 0.6, 2560),
                 (v, "directed", "pq", "pct_learned", share, share - 0.01, share + 0.01)]
    return frame(*rows)


MB = 2.0**20


def test_claim_11_fits_the_means_and_names_the_episodes():
    """Backups 1,000 / 2,000 / 4,000 over 1x, 4x, 16x the states: k = 0.5 (the
    lower bounds, 10 each, would give 0); memory 1, 4, 16 MB: k = 1; 90%
    learned at 5120 for two resolutions, never for the third."""
    summary = scale_summary([(1000.0, 10.0, 2000.0), (2000.0, 10.0, 3000.0), (4000.0, 10.0, 5000.0)],
                            [(MB, 1.0, 2 * MB), (4 * MB, 1.0, 5 * MB), (16 * MB, 1.0, 17 * MB)],
                            learned=(0.95, 0.95, 0.5))
    episode, measured, verdict, rule = judge(11, summary)
    assert (episode, verdict) == (LAST, PARTLY)
    assert measured == ("PQ at 10,000, 40,000, 160,000 states: backups k = 0.50 (1,000, 2,000, 4,000), "
                        "memory k = 1.00 (1.0 MB, 4.0 MB, 16.0 MB); 90% learned at episode 5120, 5120, never")
    assert rule.startswith("variants scale_x1, scale_x2, scale_x4, directed, last checkpoint: ")


def growth(k):
    """(mean, ci_low, ci_high) rows growing as states**k over 1x, 4x, 16x."""
    return [(1000.0 * 4**(k * i), 1.0, 2000.0 * 4**(k * i)) for i in range(3)]


@pytest.mark.parametrize("k_backups, k_memory, expected", [
    (1.0, 0.5, HOLDS), (0.5, 1.0, HOLDS),        # k = 1 is at most linear
    (1.004, 0.5, HOLDS), (0.5, 1.004, HOLDS),    # 1.004 is 1.00 to two decimals
    (1.4, 0.5, PARTLY), (0.5, 1.4, PARTLY),      # 1.40 > 1 (a whole number would read 1)
    (1.006, 0.5, PARTLY),                        # 1.006 reads 1.01
])
def test_claim_11_reads_the_exponents_to_two_decimals(k_backups, k_memory, expected):
    summary = scale_summary(growth(k_backups), growth(k_memory))
    assert judge(11, summary)[2] == expected
    assert f"backups k = {k_backups:.2f}" in judge(11, summary)[1]


def test_claim_11_needs_two_resolutions():
    one = frame(("scale_x1", "directed", "pq", "backups", 1.0, 0.5, 1.5),
                ("scale_x1", "directed", "pq", "memory_bytes", MB, MB, MB))
    assert judge(11, one)[:3] == (None, "", UNMEASURED)

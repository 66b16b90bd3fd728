"""Claims 7 to 11 (judge.beyond) on hand-made summaries whose intervals are
not centred on their means: each comparison of a rule is tried where the mean,
the lower or the upper bound would give another verdict, and the measured text
is read in full."""
import numpy as np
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


def test_claim_7_reports_psweep_without_its_cap_beside():
    summary = frame(*touching_then_below("paper", "baselines", "psweep"),
                    ("psweep_inf", "self", "psweep", "value_error", 0.05, 0.04, 0.06))
    assert judge(7, summary)[1:3] == (
        "self: PQ 10.0% [8.0, 12.0] (n=5) vs psweep 30.0% [12.0, 40.0] (n=5); psweep without its cap 5.0% "
        "[4.0, 6.0] (n=5); directed: PQ 10.0% [5.0, 20.0] (n=5) vs psweep 30.0% [25.0, 35.0] (n=5)", PARTLY)


EPISODES = (100, 200, 400)


def curves(pq, ps, regime="directed"):
    """pq, ps: [(backups, value error)] at EPISODES, PQ's in the paper variant,
    prioritized sweeping's in baselines (intervals -/+ 0.01: never read)."""
    rows = []
    for variant, algo, points in (("paper", "pq", pq), ("baselines", "psweep", ps)):
        for e, (b, err) in zip(EPISODES, points):
            rows += [(variant, regime, algo, "backups", b, b - 1, b + 1, e),
                     (variant, regime, algo, "value_error", err, err - 0.01, err + 0.01, e)]
    return rows


# PQ's curve: 1,000, 2,000, 4,000 backups; prioritized sweeping's read between
# 500, 2,000 and 8,000, linear in log backups: 1,000 and 4,000 are halfway
PQ = [(1000.0, 0.55), (2000.0, 0.4), (4000.0, 0.1)]
PS = [(500.0, 0.6), (2000.0, 0.4), (8000.0, 0.2)]  # read at PQ's: 0.5, 0.4 (its own point), 0.3


def test_a_curve_is_read_between_its_points_linear_in_log_backups():
    b, e = np.array([500.0, 2000.0, 8000.0]), np.array([0.6, 0.4, 0.2])
    got = beyond.at_backups(b, e, np.array([250.0, 500.0, 1000.0, 2000.0, 4000.0, 8000.0, 8001.0]))
    assert got[1:-1] == pytest.approx([0.6, 0.5, 0.4, 0.3, 0.2])
    assert np.isnan(got[0]) and np.isnan(got[-1])  # outside the curve: nothing to compare


def test_a_curve_is_each_checkpoint_s_mean_backups_and_error_by_backups():
    """Sorted by backups; a checkpoint without an error, or with no backups, left out."""
    rows = [("paper", "self", "pq", "backups", b, 0.0, 0.0, e) for e, b in ((100, 300.0), (200, 200.0),
                                                                             (400, 0.0), (800, 900.0))]
    rows += [("paper", "self", "pq", "value_error", err, 0.0, 0.0, e) for e, err in ((100, 0.3), (200, 0.5),
                                                                                      (400, 0.9))]
    b, e = beyond.curve(frame(*rows), "self", "pq", "paper")
    assert b.tolist() == [200.0, 300.0] and e.tolist() == [0.5, 0.3]


@pytest.mark.parametrize("pq, expected", [
    ([(1000.0, 0.49), (2000.0, 0.39), (4000.0, 0.29)], HOLDS),  # lower at all three
    (PQ, PARTLY),  # above at 1,000, level at 2,000 (not lower), lower at 4,000
    ([(1000.0, 0.55), (2000.0, 0.4), (4000.0, 0.35)], FAILS),  # above or level everywhere
    ([(100.0, 0.1), (1000.0, 0.6), (2000.0, 0.5)], FAILS),  # 100 is before psweep's curve: not counted
])
def test_claim_8_compares_the_errors_at_matched_backups(pq, expected):
    assert judge(8, frame(*curves(pq, PS)))[2] == expected


def test_claim_8_measured_text_and_both_regimes():
    _, measured, verdict, _ = judge(8, frame(*curves(PQ, PS)))
    assert measured == ("directed: PQ lower at 1 of 3 matched backup counts; at 4,000 backups PQ 10.0% vs "
                        "psweep 30.0%")
    # self-learning lower everywhere, directed partly: partly
    both = frame(*curves(PQ, PS), *curves([(1000.0, 0.1), (2000.0, 0.1), (4000.0, 0.1)], PS, "self"))
    _, measured, verdict, _ = judge(8, both)
    assert verdict == PARTLY and measured == (
        "self: PQ lower at 3 of 3 matched backup counts; at 4,000 backups PQ 10.0% vs psweep 30.0%; "
        "directed: PQ lower at 1 of 3 matched backup counts; at 4,000 backups PQ 10.0% vs psweep 30.0%")


def test_claim_8_without_a_shared_backup_count():
    """Prioritized sweeping done with fewer backups than PQ's first checkpoint
    and a lower error than PQ's there: a loss; done with more than PQ's last,
    no comparison (not measured, saying why)."""
    early = [(100.0, 0.3), (150.0, 0.2), (200.0, 0.05)]
    assert judge(8, frame(*curves(PQ, early)))[1:3] == (
        "directed: no shared backup count; psweep 5.0% with 200 backups, below PQ's 55.0% with 1,000", FAILS)
    higher = [(100.0, 0.9), (150.0, 0.8), (200.0, 0.7)]  # fewer backups, but a higher error
    assert judge(8, frame(*curves(PQ, higher)))[1:3] == (
        "directed: the two curves share no backup count", UNMEASURED)
    late = [(5000.0, 0.9), (6000.0, 0.8), (8000.0, 0.7)]
    assert judge(8, frame(*curves(PQ, late)))[1:3] == ("directed: the two curves share no backup count",
                                                         UNMEASURED)


def test_claim_8_needs_two_points_on_each_curve():
    one = [r for r in curves(PQ, PS) if r[2] == "pq" or r[7] == 100]  # psweep at 100 alone
    assert judge(8, frame(*one))[1:3] == ("", UNMEASURED)
    # PQ measured, prioritized sweeping not: not measured
    assert judge(8, frame(*[r for r in curves(PQ, PS) if r[2] == "pq"]))[1:3] == ("", UNMEASURED)


def claim_9(clean, noisy, ql=None):
    rows = [("paper", "directed", "pq", "value_error", *clean), ("slip_0.1", "directed", "pq", "value_error", *noisy)]
    if ql:
        rows.append(("slip_0.1", "directed", "qlambda", "value_error", *ql))
    return judge(9, frame(*rows))


@pytest.mark.parametrize("noisy, expected", [
    ((0.25, 0.0, 0.5), HOLDS),    # 2.5 times the noise-free 10%: the limitation holds
    ((0.2, 0.19, 0.21), PARTLY),  # exactly twice: more, but not more than twice
    ((0.11, 0.0, 0.9), PARTLY),   # the mean rises, the intervals overlap: the means decide
    ((0.1, 0.0, 0.9), FAILS),     # no rise
    ((0.05, 0.04, 0.06), FAILS),  # lower under noise
])
def test_claim_9_the_paper_s_limitation_at_its_factor(noisy, expected):
    assert claim_9((0.1, 0.09, 0.11), noisy, (0.6, 0.5, 0.7))[2] == expected
    assert claim_9((0.1, 0.09, 0.11), noisy)[2] == expected  # Q(λ) is reported, never judged


def test_claim_9_measured_text_with_and_without_q_lambda():
    assert claim_9((0.1, 0.05, 0.15), (0.3, 0.2, 0.4))[1] == \
        "PQ noise-free 10.0% [5.0, 15.0] (n=5); PQ in slip_0.1 30.0% [20.0, 40.0] (n=5) (3.0 times)"
    assert claim_9((0.1, 0.05, 0.15), (0.3, 0.2, 0.4), (0.6, 0.5, 0.7))[1] == (
        "PQ noise-free 10.0% [5.0, 15.0] (n=5); PQ in slip_0.1 30.0% [20.0, 40.0] (n=5) (3.0 times); "
        "Q(λ) in slip_0.1 60.0% [50.0, 70.0] (n=5)")
    # no ratio to a noise-free error of 0; any rise is more than twice 0
    assert claim_9((0.0, 0.0, 0.0), (0.3, 0.2, 0.4))[1:3] == (
        "PQ noise-free 0.0% [0.0, 0.0] (n=5); PQ in slip_0.1 30.0% [20.0, 40.0] (n=5)", HOLDS)
    assert claim_9((0.1, 0.05, 0.15), (0.3, 0.2, 0.4))[3].startswith(
        "directed, last checkpoint, variant slip_0.1: the limitation holds if PQ's mean value error is more than "
        "2 times its noise-free one")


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


def scale_summary(backups, memory, learned=(0.95, 0.95, 0.95), cpu=(1.0, 4.0, 16.0)):
    """Claim 11's rows: per variant backups, memory and CPU seconds as (mean,
    ci_low, ci_high), the share of learned states at episodes 2560 and 5120
    (reached at 5120), backups 10 at 2560."""
    rows = []
    for v, b, m, share, c in zip(STATES, backups, memory, learned, cpu):
        rows += [(v, "directed", "pq", "backups", *b), (v, "directed", "pq", "memory_bytes", *m),
                 (v, "directed", "pq", "cpu_seconds", c, c, c),
                 (v, "directed", "pq", "backups", 10.0, 10.0, 10.0, 2560),
                 (v, "directed", "pq", "pct_learned", 0.5, 0.4, 0.6, 2560),
                 (v, "directed", "pq", "pct_learned", share, share - 0.01, share + 0.01)]
    return frame(*rows)


MB = 2.0**20


def test_claim_11_fits_the_means_and_names_the_episodes():
    """Backups 1,000 / 2,000 / 4,000 over 1x, 4x, 16x the states: k = 0.5 (the
    lower bounds, 10 each, would give 0); memory 1, 4, 16 MB: k = 1; CPU time
    is not part of the verdict's text (it differs from run to run); 90% learned at 5120 for two resolutions, never
    for the third."""
    summary = scale_summary([(1000.0, 10.0, 2000.0), (2000.0, 10.0, 3000.0), (4000.0, 10.0, 5000.0)],
                            [(MB, 1.0, 2 * MB), (4 * MB, 1.0, 5 * MB), (16 * MB, 1.0, 17 * MB)],
                            learned=(0.95, 0.95, 0.5), cpu=(1.0, 2.0, 8.0))
    episode, measured, verdict, rule = judge(11, summary)
    assert (episode, verdict) == (LAST, PARTLY)
    assert measured == ("PQ at 10,000, 40,000, 160,000 states: backups k = 0.50 (1,000, 2,000, 4,000), "
                        "memory k = 1.00 (1.0 MB, 4.0 MB, 16.0 MB); 90% learned at "
                        "episode 5,120, 5,120, never (backups by then: 1,000, 2,000, -)")
    assert rule.startswith("variants scale_x1, scale_x2, scale_x4, directed, last checkpoint: ")


def test_claim_11_reports_the_backups_when_90_percent_were_learned():
    """Reached at 2560 (its backups there, 10) for the first resolution."""
    summary = scale_summary(growth(0.5), growth(0.5), learned=(0.95, 0.95, 0.95))
    summary.loc[(summary.variant == "scale_x1") & (summary.metric == "pct_learned") & (summary.episode == 2560),
                "mean"] = 0.9
    measured = judge(11, summary)[1]
    assert measured.endswith("; 90% learned at episode 2,560, 5,120, 5,120 (backups by then: 10, 2,000, 4,000)")


def test_claim_11_judges_without_cpu_seconds():
    summary = scale_summary(growth(0.5), growth(0.5))
    summary = summary[summary.metric != "cpu_seconds"]
    episode, measured, verdict, _ = judge(11, summary)
    assert verdict == HOLDS and "CPU" not in measured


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

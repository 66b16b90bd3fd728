"""What a figure draws of the paper's numbers and of this replication's rules
(judge.targets.marks), as plain values: the expected marks are written out
from the paper's words (section 3) and the rules of docs/method.md ("The
paper's claims, 1 to 6"), never read from judge.paper."""
import pytest

from pqrep.judge import targets

BOTH = ["pq", "qlambda"]
# the paper's words, on figure 4: "most states were learned after 100 episodes
# while only half states were learned with Q(λ)-learning in 1000 episodes"
# "most" has no number in the paper: more than half is this replication's reading, labelled so
MOST = {"kind": "paper", "learner": "pq", "metric": "pct_learned", "episode": 100, "band": [0.5, 1.0],
        "label": "the paper: PQ, 'most states' after 100 episodes (more than 50%: this replication's reading "
                 "of 'most')"}
HALF = {"kind": "paper", "learner": "qlambda", "metric": "pct_learned", "episode": 1000, "band": [0.5, 0.5],
        "label": "the paper: Q(λ), half the states in 1,000 episodes"}


def rule(learner, metric, episode, band, words, claim):
    return {"kind": "rule", "learner": learner, "metric": metric, "episode": episode, "band": list(band),
            "label": f"this replication's rule (claim {claim}): {words} at {episode:,} episodes"}


def test_figure_4_gets_the_paper_s_two_numbers_and_claims_1_and_2_at_the_checkpoints_they_read():
    """Claims 1 and 2 read the first checkpoint at or after 100 and 1,000
    episodes: 160 and 1,280 here (a doubling schedule from 10)."""
    checkpoints = [10, 20, 40, 80, 160, 320, 640, 1280]
    assert targets.marks("fig4", "self", BOTH, ["pct_learned"], checkpoints) == [
        MOST, HALF,
        rule("pq", "pct_learned", 160, (0.5, 1.0), "PQ > 50%", 1),
        rule("qlambda", "pct_learned", 1280, (0.35, 0.65), "Q(λ) within 35% to 65%", 2)]


def test_figure_5_gets_8_and_40_percent_at_5000_episodes_and_claim_3_s_two_parts():
    """"less than 8% in error ... the error of Q(λ)-learning was around 40%"."""
    checkpoints = [5000, 10, 100]  # in any order; 5,000 itself is the first at or after 5,000
    assert targets.marks("fig5", "self", BOTH, ["value_error"], checkpoints) == [
        {"kind": "paper", "learner": "pq", "metric": "value_error", "episode": 5000, "band": [0.0, 0.08],
         "label": "the paper: PQ, less than 8% in 5,000 episodes"},
        {"kind": "paper", "learner": "qlambda", "metric": "value_error", "episode": 5000, "band": [0.4, 0.4],
         "label": "the paper: Q(λ), around 40% in 5,000 episodes"},
        rule("pq", "value_error", 5000, (0.0, 0.08), "PQ < 8%", 3),
        rule("qlambda", "value_error", 5000, (0.3, 0.5), "Q(λ) within 30% to 50%", 3)]


@pytest.mark.parametrize("checkpoints, episode", [
    ([10, 20, 40, 80, 160], 80), ([10, 100, 160], 100), ([160, 80, 10], 80), ([10], 10)])
def test_claim_5_is_marked_at_the_last_checkpoint_at_or_before_100_episodes(checkpoints, episode):
    """"in tens of learning episodes": the last checkpoint at or before 100,
    whatever order the checkpoints come in; the paper gives no number here."""
    assert targets.marks("fig9", "directed", BOTH, ["value_error"], checkpoints) == [
        rule("pq", "value_error", episode, (0.0, 0.2), "PQ ≤ 20%", 5)]
    assert targets.marks("fig10", "directed", BOTH, ["acc_semi"], checkpoints) == [
        rule("pq", "acc_semi", episode, (0.9, 1.0), "PQ's semi-optimal accuracy ≥ 90%", 5)]


def test_claim_1_and_2_are_read_at_the_first_checkpoint_in_any_order():
    assert [m["episode"] for m in targets.marks("fig4", "self", BOTH, ["pct_learned"], [1280, 160, 10, 1000, 100])] \
        == [100, 1000, 100, 1000]


@pytest.mark.parametrize("checkpoints, drawn", [
    ([10, 99], []),  # neither the paper's 100 episodes nor a checkpoint at or after them
    ([10, 100], [MOST["label"], "this replication's rule (claim 1): PQ > 50% at 100 episodes"]),
    ([10, 999], [MOST["label"], "this replication's rule (claim 1): PQ > 50% at 999 episodes"]),
    ([], []),
])
def test_a_number_is_drawn_only_where_the_runs_reach_its_episode(checkpoints, drawn):
    assert [m["label"] for m in targets.marks("fig4", "self", BOTH, ["pct_learned"], checkpoints)] == drawn


def test_claim_5_draws_nothing_before_the_first_checkpoint_after_100():
    assert targets.marks("fig9", "directed", BOTH, ["value_error"], [160, 320]) == []


@pytest.mark.parametrize("figure, regime, algos, metrics", [
    ("fig4", "directed", BOTH, ["pct_learned"]),  # figure 4 is self-learning
    ("fig5", "self", BOTH, ["pct_learned"]),  # figure 5 draws the value error
    ("fig7", "self", BOTH, ["pct_learned", "value_error"]),  # no number of the paper, no rule
    ("fig9", "self", BOTH, ["value_error"]),
    ("fig4", "self", ["pq_nopropagation"], ["pct_learned"]),
])
def test_nothing_is_drawn_where_figure_regime_learner_or_metric_differ(figure, regime, algos, metrics):
    assert targets.marks(figure, regime, algos, metrics, [10, 100, 1000, 5000]) == []


def test_only_the_learners_drawn_get_their_marks():
    marks = targets.marks("fig4", "self", ["qlambda"], ["pct_learned"], [100, 1000])
    assert [(m["kind"], m["learner"]) for m in marks] == [("paper", "qlambda"), ("rule", "qlambda")]

"""What the paper's text states on its figures, each where and when it states
it, and the marks of this replication's rules (judge.paper) on the same
figures, kept apart: a figure draws the paper's number only on the regime,
learner, metric and episode its words name, labelled "the paper: ...", and
a rule's threshold only at the checkpoint the rule reads, labelled "this
replication's rule".

The paper states numbers for self-learning alone (section 3, on figures 4
and 5).  Of directed learning (figures 8 to 10) it says only "remarkable
accuracies in action prediction and value estimations were achieved with
the PQ-learning in tens of learning episodes": words, no number, so
figures 8 to 10 draw no number of the paper.
"""
from __future__ import annotations

from dataclasses import dataclass

from pqrep.judge import paper


@dataclass(frozen=True)
class Target:
    """A number the paper's text gives for a curve of one of its figures."""
    claim: int
    figure: str
    regime: str
    learner: str
    metric: str
    episode: int  # the number of episodes the words name ("after 100", "in 1000", "In 5000")
    band: tuple[float, float]  # the value (low == high) or band the words give, as a share
    label: str  # "the paper: ..."
    words: str  # the paper's words


# section 3: "most states were learned after 100 episodes while only half
# states were learned with Q(λ)-learning in 1000 episodes" (figure 4) and "In
# 5000 episodes, the value functions had almost (less than 8% in error)
# converged to the ground truth while the error of Q(λ)-learning was around
# 40%" (figure 5).  These are the paper's numbers, kept apart from the rules'
# thresholds (judge.paper) even where they agree.  "Most" has no number in
# the paper: its band, more than half, is this replication's reading, and
# is labelled so.
TARGETS = (
    Target(1, "fig4", "self", "pq", "pct_learned", 100, (paper.MOST, 1.0),
           f"the paper: PQ, 'most states' after 100 episodes (more than {paper.percent(paper.MOST)}: "
           "this replication's reading of 'most')", "most states were learned after 100 episodes"),
    Target(2, "fig4", "self", "qlambda", "pct_learned", 1000, (0.5, 0.5),
           "the paper: Q(λ), half the states in 1,000 episodes",
           "only half states were learned with Q(λ)-learning in 1000 episodes"),
    Target(3, "fig5", "self", "pq", "value_error", 5000, (0.0, 0.08),
           "the paper: PQ, less than 8% in 5,000 episodes", "less than 8% in error"),
    Target(3, "fig5", "self", "qlambda", "value_error", 5000, (0.4, 0.4),
           "the paper: Q(λ), around 40% in 5,000 episodes", "the error of Q(λ)-learning was around 40%"),
)
# the paper's number for the statistic each claim is ranked by in the reading
# search (judge.readings.statistic): claims 1 and 2 the learner's learned
# share, claim 3 PQ's value error; the other claims' statistics have none
STATISTIC_TARGETS = {1: TARGETS[0], 2: TARGETS[1], 3: TARGETS[2]}


@dataclass(frozen=True)
class RuleMark:
    """Where one of this replication's rules reads a curve: the band in which
    the curve's mean makes the rule's part hold, at the checkpoint it is read."""
    claim: int
    figure: str
    regime: str
    learner: str
    metric: str
    at: tuple[str, int]  # ("first", n): the first checkpoint >= n; ("last", n): the last <= n
    band: tuple[float, float]  # where the part holds, as a share
    holds: str  # the band in words, e.g. ">= 50%"

    def read_at(self, checkpoints: list[int]) -> int | None:
        """The checkpoint the rule reads, as its claim reads it."""
        kind, n = self.at
        return (paper.first_of if kind == "first" else paper.last_of)(sorted(checkpoints), n)

    def label(self, episode: int) -> str:
        return f"this replication's rule (claim {self.claim}): {self.holds} at {episode:,} episodes"


# judge.paper's claims 1, 2, 3 and 5 with the episodes and thresholds they read (claim 4
# compares two intervals and claim 6 counts writes: no level on a figure)
RULES = (
    RuleMark(1, "fig4", "self", "pq", "pct_learned", ("first", paper.MOST_EPISODE), (paper.MOST, 1.0),
             f"PQ > {paper.percent(paper.MOST)}"),
    RuleMark(2, "fig4", "self", "qlambda", "pct_learned", ("first", paper.HALF_EPISODE), paper.HALF,
             f"Q(λ) within {paper.percent(paper.HALF[0])} to {paper.percent(paper.HALF[1])}"),
    RuleMark(3, "fig5", "self", "pq", "value_error", ("first", paper.ERROR_EPISODE), (0.0, paper.PQ_ERROR),
             f"PQ < {paper.percent(paper.PQ_ERROR)}"),
    RuleMark(3, "fig5", "self", "qlambda", "value_error", ("first", paper.ERROR_EPISODE), paper.QLAMBDA_ERROR,
             f"Q(λ) within {paper.percent(paper.QLAMBDA_ERROR[0])} to {paper.percent(paper.QLAMBDA_ERROR[1])}"),
    RuleMark(5, "fig9", "directed", "pq", "value_error", ("last", paper.TENS_EPISODE), (0.0, paper.DIRECTED_ERROR),
             f"PQ ≤ {paper.percent(paper.DIRECTED_ERROR)}"),
    RuleMark(5, "fig10", "directed", "pq", "acc_semi", ("last", paper.TENS_EPISODE), (paper.DIRECTED_ACCURACY, 1.0),
             f"PQ's semi-optimal accuracy ≥ {paper.percent(paper.DIRECTED_ACCURACY)}"),
)


def marks(figure: str, regime: str, algos: list[str], metrics: list[str], checkpoints: list[int]) -> list[dict]:
    """What `figure` draws of the paper's numbers and of this replication's
    rules on its curves (`regime`, `algos`, `metrics`), at its `checkpoints`:
    the paper's where the runs reach the episode its words name, a rule's
    where a checkpoint it reads exists.  Plain values (a rule's params, so
    that the figures' code never imports the claims'): kind ("paper" or
    "rule"), learner, metric, episode, band [low, high] (shares), label."""
    drawn = [m for m in (*TARGETS, *RULES) if m.figure == figure and m.regime == regime
             and m.learner in algos and m.metric in metrics]
    out = []
    for m in drawn:
        if isinstance(m, Target):
            if checkpoints and m.episode <= max(checkpoints):
                out.append({"kind": "paper", "learner": m.learner, "metric": m.metric, "episode": m.episode,
                            "band": list(m.band), "label": m.label})
        elif (episode := m.read_at(checkpoints)) is not None:
            out.append({"kind": "rule", "learner": m.learner, "metric": m.metric, "episode": episode,
                        "band": list(m.band), "label": m.label(episode)})
    return out

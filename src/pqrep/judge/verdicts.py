"""The four verdicts a claim can get, and the colour each is shown in (the
claims table's badges, the specification curves' points), and the record
a claim is declared by."""
from collections.abc import Callable
from dataclasses import dataclass

HOLDS, PARTLY, FAILS, UNMEASURED = "holds", "partly", "does not hold", "not measured"
VERDICTS = (HOLDS, PARTLY, FAILS, UNMEASURED)
# what a claim's rule returns: (the episode it was read at, what was measured, the verdict, the rule)
Judgement = tuple[int | float | None, str, str, str]
COLOURS = {HOLDS: "#1a7f37", PARTLY: "#9a6700", FAILS: "#cf222e", UNMEASURED: "#57606a"}


def count(ok: list[bool]) -> str:
    """holds if every part holds, partly if some, else does not hold."""
    return HOLDS if all(ok) else PARTLY if any(ok) else FAILS


@dataclass(frozen=True)
class Claim:
    """One claim in one place: what it reads, the numbers its rule turns on,
    its rule, and (claims 1 to 6) the statistic the reading search ranks it by.

    `sentence` is the paper's sentence the claim judges, quoted with where it
    stands; `fair` says in a line why each of the rule's numbers is fair to
    it (which are the paper's and which this replication's).

    `learners`, `regimes` and `metrics` are what its verdict reads (the
    reading search counts a claim's readings over the decisions that change
    them); `thresholds` are this replication's rule's numbers (drawn as the
    rule's lines, never as the paper's); `rule` its prose, written from the
    thresholds (with `{variant}` or `{variants}` where the config names what
    it compares: `told`); `judge(summary, states, names)` (claims 12 and 13:
    `judge(tasks)`) the verdict; `statistic(summary, episode)` gives
    (statistic, low, high), labelled `statistic_label`; `experience` the
    (regime, learner) whose steps bound what could be learned."""
    id: int
    figure: str
    words: str
    learners: tuple[str, ...]
    regimes: tuple[str, ...]
    metrics: tuple[str, ...]
    thresholds: tuple[float, ...]
    rule: str
    judge: Callable[..., Judgement]
    statistic_label: str = ""
    statistic: Callable[..., tuple[float, float, float]] | None = None
    experience: tuple[str, str] | None = None
    told: str | None = None
    sentence: str = ""
    fair: str = ""

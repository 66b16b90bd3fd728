"""The four verdicts a claim can get, and the colour each is shown in (the
claims table's badges, the specification curves' points)."""

HOLDS, PARTLY, FAILS, UNMEASURED = "holds", "partly", "does not hold", "not measured"
VERDICTS = (HOLDS, PARTLY, FAILS, UNMEASURED)
# what a claim's rule returns: (the episode it was read at, what was measured, the verdict, the rule)
Judgement = tuple[int | float | None, str, str, str]
COLOURS = {HOLDS: "#1a7f37", PARTLY: "#9a6700", FAILS: "#cf222e", UNMEASURED: "#57606a"}


def count(ok: list[bool]) -> str:
    """holds if every part holds, partly if some, else does not hold."""
    return HOLDS if all(ok) else PARTLY if any(ok) else FAILS

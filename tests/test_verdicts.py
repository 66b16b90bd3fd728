"""A claim's verdict from its parts (judge.verdicts.count), every case of
its docstring written out: holds if every part holds, partly if some, else
does not hold."""
import pytest

from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, count


@pytest.mark.parametrize("ok, expected", [
    ([True], HOLDS), ([True, True, True], HOLDS),
    ([True, False], PARTLY), ([False, True], PARTLY), ([False, False, True], PARTLY),
    ([False], FAILS), ([False, False], FAILS),
])
def test_a_claim_holds_when_every_part_holds_partly_when_some_do(ok, expected):
    assert count(ok) == expected


def test_the_verdicts_read_as_the_claims_table_writes_them():
    """The words on the claims table's badges (docs/method.md's verdicts)."""
    assert (count([True]), count([True, False]), count([False])) == ("holds", "partly", "does not hold")

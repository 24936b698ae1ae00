import pytest

from kpdyn import InvalidInputError, Outcome
from kpdyn.outcome import NOT_COMPUTED


def test_stored_codes_never_change():
    # results files written by earlier versions hold these integers
    assert {o.value: o.code for o in Outcome} == {"evader": 0, "undecided": 1, "pursuers": 2}
    assert NOT_COMPUTED == -1


def test_from_code_inverts_code():
    for o in Outcome:
        assert Outcome.from_code(o.code) is o
    with pytest.raises(InvalidInputError, match="outcome code"):
        Outcome.from_code(NOT_COMPUTED)

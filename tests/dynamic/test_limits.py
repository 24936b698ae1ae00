import pytest

from kpdyn import InvalidInputError
from kpdyn.dynamic import Limits
from kpdyn.dynamic.limits import require_motion, unsupported_motion


def test_require_motion_names_the_refused_field_and_value():
    plain = Limits(2.0)
    assert require_motion(plain, jerk=False, box=False, what="x") is plain
    assert unsupported_motion(Limits(2.0, 5.0, "box"), jerk=True, box=True, what="x") is None
    with pytest.raises(InvalidInputError, match=r"^the simulator .*limits\.max_jerk must be None, got 5\.0$"):
        require_motion(Limits(2.0, 5.0), jerk=False, box=True, what="the simulator")
    with pytest.raises(InvalidInputError, match=r"^the simulator .*limits\.norm must be 'euclidean', got 'box'$"):
        require_motion(Limits(2.0, norm="box"), jerk=True, box=False, what="the simulator")

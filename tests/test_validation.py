import pytest

import kpdyn
from kpdyn import InvalidInputError
from kpdyn.dynamic import Limits
from kpdyn.validation import require_game, require_limits


def test_require_game_and_limits_return_the_value_or_name_the_type():
    game, limits = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.6), Limits(1.0)
    assert require_game(game) is game and require_limits(limits) is limits
    assert require_limits(None, optional=True) is None
    with pytest.raises(InvalidInputError, match=r"^game must be a kpdyn\.Game, got int$"):
        require_game(3)
    with pytest.raises(InvalidInputError, match=r"^start must be the game, got str$"):
        require_game("g", "start", what="the game")
    with pytest.raises(InvalidInputError, match=r"^limits must be a kpdyn\.dynamic\.Limits, got NoneType$"):
        require_limits(None)
    with pytest.raises(InvalidInputError, match=r"^limits must be a kpdyn\.dynamic\.Limits or None, got float$"):
        require_limits(1.0, optional=True)

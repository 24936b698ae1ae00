"""kpdyn: certified solutions of keep-away pursuit-evasion games."""

from .errors import InvalidInputError, KpdynError
from .game import Game
from .kinematic import check_strategy, critical_speed, solve
from .layout import Layout, regular_polygon

__version__ = "0.1.0"

__all__ = ["Game", "Layout", "regular_polygon", "solve", "critical_speed", "check_strategy", "KpdynError",
           "InvalidInputError", "__version__"]

"""kpdyn: certified solutions of keep-away pursuit-evasion games."""

from .errors import InvalidInputError, KpdynError
from .game import Game
from .kinematic import check_strategy
from .layout import Layout, regular_polygon
from .persistence import load, save
from .verdicts import critical_speed, solve

__version__ = "0.2.0"

__all__ = ["Game", "Layout", "regular_polygon", "solve", "critical_speed", "check_strategy", "save", "load",
           "KpdynError", "InvalidInputError", "__version__"]

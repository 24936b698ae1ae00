"""kpdyn: certified solutions of keep-away pursuit-evasion games."""

from .dynamic.limits import Limits
from .errors import InvalidInputError, KpdynError
from .game import Game
from .kinematic import check_strategy
from .kinematic.critical import SpeedBracket
from .kinematic.solve import Solution
from .layout import Layout, regular_polygon
from .outcome import Outcome
from .persistence import load, save
from .verdicts import critical_speed, solve

__version__ = "0.2.0"

__all__ = ["Game", "Layout", "regular_polygon", "solve", "critical_speed", "Solution", "SpeedBracket", "Outcome",
           "Limits", "check_strategy", "save", "load", "KpdynError", "InvalidInputError", "__version__"]

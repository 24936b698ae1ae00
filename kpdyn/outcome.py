"""`Outcome`: who wins a game, as a verdict reports it."""

from __future__ import annotations

import enum

__all__ = ["Outcome"]


class Outcome(str, enum.Enum):
    """The verdict of a solve. A `str` enum: `Outcome.PURSUERS == "pursuers"`, and it prints as
    its value, so code comparing outcomes with strings keeps working."""

    PURSUERS = "pursuers"  # a checked strategy with a hub: the pursuers win from every start
    EVADER = "evader"  # an evader certificate
    UNDECIDED = "undecided"  # neither certified

    def __str__(self) -> str:
        return self.value

    __format__ = str.__format__

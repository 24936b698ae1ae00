"""`Outcome`: who wins a game, as a verdict reports it, and its integer code in stored results."""

from __future__ import annotations

import enum

from .errors import InvalidInputError

__all__ = ["Outcome", "NOT_COMPUTED"]

# The integer a results file (netCDF) stores for a cell without a verdict; `Outcome.code` gives the
# others. Stored files depend on these numbers: never renumber them.
NOT_COMPUTED = -1


class Outcome(str, enum.Enum):
    """The verdict of a solve. A `str` enum: `Outcome.PURSUERS == "pursuers"`, and it prints as
    its value, so code comparing outcomes with strings keeps working.

    `code` is the integer a study's results file stores (`Outcome.from_code` reads it back):
    evader 0, undecided 1, pursuers 2, ordered by how far the speed ratio has to rise to get there;
    `NOT_COMPUTED` (-1) marks a cell without a verdict.
    """

    PURSUERS = "pursuers"  # a checked strategy with a hub: the pursuers win from every start
    EVADER = "evader"  # an evader certificate
    UNDECIDED = "undecided"  # neither certified

    def __str__(self) -> str:
        return self.value

    __format__ = str.__format__

    @property
    def code(self) -> int:
        """The integer stored for this outcome in a results file."""
        return _CODES[self]

    @classmethod
    def from_code(cls, code: int) -> Outcome:
        """The outcome stored as `code` (not `NOT_COMPUTED`, which has none)."""
        for outcome, c in _CODES.items():
            if c == code:
                return outcome
        raise InvalidInputError(f"outcome code must be one of {sorted(_CODES.values())}, got {code!r}")


_CODES = {Outcome.EVADER: 0, Outcome.UNDECIDED: 1, Outcome.PURSUERS: 2}

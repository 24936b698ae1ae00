"""Event-driven play of keep-away games: certified strategies against evader policies.

`simulate(game, strategy, evader, start_anchor=...)` returns a `Timeline` (events, verdict,
`state_at(t)` at any time). Evaders: `RandomEvader`, `GreedyEvader`, `AdversarialEvader`.
"""

from .evaders import AdversarialEvader, Departure, Evader, GreedyEvader, RandomEvader, RestView
from .play import simulate
from .timeline import Event, EventKind, Timeline

__all__ = ["simulate", "Timeline", "Event", "EventKind", "Evader", "RandomEvader", "GreedyEvader",
           "AdversarialEvader", "Departure", "RestView"]

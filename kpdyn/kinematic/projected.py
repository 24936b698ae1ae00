"""Synthesis targets projected onto blocking sets (`solve(..., projected=True)`).

The formation catalogue holds a few blocking formations per lane partition. Just above the angular
bound, the blocking sets are thin slivers where neighbouring cones overlap, and the formation a
response needs is the one nearest to where the pursuers are, not the catalogue's. So: sample
configurations at an anchor `s` close to blocking every lane there (`blocking.level_samples`),
and for every lane `s -> t` that is free and whose blocking set at `t` is within the pursuers'
reach during the pass (with `spare` left), take the nearest blocking configuration at `t`
(`BlockingSets.nearest`, inscribed polygons, moved off the boundary). Those that block every lane at
some anchor by the exact margins become extra close-in targets. They are proposals only: the
strategy grown from them is certified by `checker.check_strategy` like any other.
"""

from __future__ import annotations

import numpy as np

from ..game import Game
from .blocking import BlockingSets, level_samples
from .regions import lane_set, margins

__all__ = ["projected_targets", "LEVEL", "SPARE", "SAMPLES", "CAP"]

LEVEL = 1e-3  # how close to blocking the samples are, fraction of the layout diameter
SPARE = 5e-3  # reach a response must leave over, fraction of the diameter
SAMPLES = 1500  # samples per anchor
CAP = 60  # at most this many targets per anchor sampled
SEGMENTS = 256  # sides of the inscribed polygon of each circle


def projected_targets(game: Game, anchors=None, *, seed: int = 0) -> list[np.ndarray]:
    """Extra close-in targets `(m, 2)` for the synthesis, from samples at `anchors` (default all).

    Deterministic for a given `seed`. Cost: `SAMPLES` configurations x 30 bisection steps x the
    polygons of the blocking sets, per anchor sampled.
    """
    layout, m = game.layout, game.pursuers
    rng = np.random.default_rng(seed)
    sets = [BlockingSets(game, s, inner=True, segments=SEGMENTS) for s in range(layout.n)]
    lanes = lane_set(game)
    source = np.array([lane.source for lane in layout.lanes])
    low, high = layout.anchors.min(axis=0), layout.anchors.max(axis=0)
    out = []
    for s in range(layout.n) if anchors is None else anchors:
        x = level_samples(sets[s], LEVEL * layout.scale, SAMPLES, rng, low, high)
        best = margins(lanes, x).max(axis=1)  # (N, L)
        found = [np.zeros((0, m, 2))]
        for i, lane in enumerate(layout.lanes):
            if lane.source == s:
                reach = game.speed_ratio * lane.length - SPARE * layout.scale
                answered = (best[:, i] < 0) & (sets[lane.target](x) < reach)
                found.append(sets[lane.target].nearest(x[answered]))
        y = np.concatenate(found)
        held = margins(lanes, y).max(axis=1) > 0.0  # (K, L): some pursuer strictly inside
        blocks = np.zeros(len(y), dtype=bool)
        for t in range(layout.n):
            blocks |= held[:, source == t].all(axis=1)
        y = y[blocks]
        if len(y) > CAP:
            y = y[rng.choice(len(y), CAP, replace=False)]
        out += list(y)
    return out

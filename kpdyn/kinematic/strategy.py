"""A pursuer strategy as plain data: ranked nodes with fixed pursuer labels (MODEL.md section 2)."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

__all__ = ["StrategyNode", "Strategy", "export_strategy"]


@dataclass(frozen=True, eq=False)
class StrategyNode:
    """Evader resting at `anchor`, pursuer `j` at `positions[j]` (distance units).

    `rank` 0 closes in; otherwise the pursuers walk straight to node `reposition` while the evader
    rests, and a pass to anchor `t` is answered by walking straight to node `responses[t]`.
    """

    anchor: int
    positions: np.ndarray
    rank: int
    reposition: int | None
    responses: MappingProxyType


@dataclass(frozen=True, eq=False)
class Strategy:
    """A finite ranked strategy; `hub` `(m, 2)` is a node configuration at every anchor, or None."""

    nodes: tuple[StrategyNode, ...]
    hub: np.ndarray | None

    @property
    def anchors_covered(self) -> tuple[int, ...]:
        """Anchors at which the strategy has at least one node."""
        return tuple(sorted({node.anchor for node in self.nodes}))


def export_strategy(synthesis, roots, hub=None) -> Strategy:
    """Relabel the part of a synthesis reachable from `roots` into fixed-label nodes.

    `roots` are `(node id, labels)`: exported pursuer `j` is the node's pursuer `labels[j]`;
    every edge's permutation is applied so that pursuer `j` keeps its label along edges.
    """
    nodes = synthesis.nodes
    index: dict[tuple, int] = {}
    order: list[tuple[int, tuple]] = []

    def visit(i: int, labels: tuple) -> int:
        key = (i, labels)
        if key not in index:
            index[key] = len(order)
            order.append(key)
        return index[key]

    for r, labels in roots:
        visit(r, tuple(int(v) for v in labels))
    out, done = [], 0
    while done < len(order):
        i, labels = order[done]
        node = nodes[i]
        lab = np.array(labels)
        rep = None
        if node.reposition is not None:
            j, perm = node.reposition
            rep = visit(j, tuple(int(v) for v in perm[lab]))
        responses = {t: visit(j, tuple(int(v) for v in perm[lab])) for t, (j, perm) in node.responses.items()}
        positions = node.positions[lab].copy()
        positions.setflags(write=False)
        out.append(StrategyNode(node.anchor, positions, node.rank, rep, MappingProxyType(responses)))
        done += 1
    if hub is not None:
        hub = np.array(hub, float)
        hub.setflags(write=False)
    return Strategy(tuple(out), hub)

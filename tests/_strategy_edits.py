"""Edits of solved strategies for the checker tests: name a node, replace one, find one."""

import dataclasses


def where(strategy, i):
    """How the checkers name node `i` in their messages."""
    node = strategy.nodes[i]
    return f"node {i} (anchor {node.anchor}, rank {node.rank})"


def replace_node(strategy, i, **changes):
    """`strategy` with node `i` changed (frozen dataclasses: a new strategy)."""
    nodes = list(strategy.nodes)
    nodes[i] = dataclasses.replace(nodes[i], **changes)
    return dataclasses.replace(strategy, nodes=tuple(nodes))


def first(strategy, pred):
    """Index of the first node satisfying `pred`."""
    return next(i for i, node in enumerate(strategy.nodes) if pred(node))

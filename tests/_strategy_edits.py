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


def drop_a_response(strategy):
    """`(broken, i, s, t, responses)`: the first node with responses loses its answer to lane
    `s -> t`; `responses` is the node's remaining map (a dict, to edit further)."""
    i = first(strategy, lambda nd: nd.responses)
    s = strategy.nodes[i].anchor
    responses = dict(strategy.nodes[i].responses)
    t = next(iter(responses))
    del responses[t]
    return replace_node(strategy, i, responses=responses), i, s, t, responses

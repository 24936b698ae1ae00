"""Answering nodes for more pursuers than permutations can be enumerated: threshold and matching."""

import itertools
from types import SimpleNamespace

import numpy as np

from kpdyn.kinematic.synthesis import ENUMERATED, _permutations, _Synthesiser


def test_matching_finds_exactly_the_answers_enumeration_finds():
    """m = 7 (5040 permutations, brute force): a candidate answers iff some permutation puts every
    pursuer within reach, and the permutation returned does, with the least largest move."""
    m = ENUMERATED + 1
    rng = np.random.default_rng(3)
    perms = np.array(list(itertools.permutations(range(m))))
    this = SimpleNamespace(perms=_permutations(m), _perm_rows={tuple(range(m)): 0})
    cost = rng.uniform(0.0, 1.0, size=(40, m, m))
    best = cost[:, np.arange(m), perms].max(axis=2).min(axis=1)  # (Q,) brute-force bottleneck
    reach = np.quantile(best, 0.5) * np.ones(40)
    qi, rows = _Synthesiser._matched(this, cost, reach)
    assert set(qi.tolist()) == set(np.flatnonzero(best <= reach).tolist())
    assert 0 < len(qi) < 40
    for q, row in zip(qi, rows):
        p = this.perms[row]
        assert sorted(p.tolist()) == list(range(m))
        assert cost[q, np.arange(m), p].max() == best[q]
    assert len(this.perms) == len({tuple(p) for p in this.perms}) > 1  # the table grew, without repeats

"""Bottleneck transitions between pursuer configurations.

Pursuers are identical points in the plane moving from a configuration
``x`` (m, 2) to a configuration ``y`` (m, 2); each pursuer takes one target.
The transition cost is the largest single move (bottleneck assignment).
``bottleneck_assignment`` solves it exactly (threshold binary search plus
bipartite matching); ``greedy_assignment``/``greedy_bottleneck`` reproduce
the source paper's greedy (Algorithm 2) as a baseline, which can be worse.
"""
import itertools

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_bipartite_matching

from kpdyn.errors import InvalidInputError  # a ValueError subclass

from ._assignment_kernels import MAX_DP_PURSUERS, bottleneck_batch_dp, bottleneck_values_dp

__all__ = [
    "distance_matrix",
    "bottleneck_assignment",
    "bottleneck_transition",
    "bottleneck_values",
    "bottleneck_kernel",
    "bottleneck_batch",
    "greedy_assignment",
    "greedy_bottleneck",
]


def _check_points(p, name):
    p = np.asarray(p, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise InvalidInputError(f"{name} must be an (m, 2) array, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise InvalidInputError(f"{name} must be finite (no NaN or inf)")
    return p


def _check_cost(cost):
    c = np.asarray(cost, dtype=float)
    if c.ndim != 2 or c.shape[0] != c.shape[1]:
        raise InvalidInputError(f"cost must be a square (m, m) array, got shape {c.shape}")
    if np.isnan(c).any() or np.isneginf(c).any():
        raise InvalidInputError("cost must not contain NaN or -inf")
    return c


def _perfect(mask):
    """True iff the bipartite graph given by the boolean (m, m) mask has a perfect matching."""
    match = maximum_bipartite_matching(csr_matrix(mask.astype(np.int8)), perm_type="column")
    return bool((match >= 0).all())


_PERMS = {}


def _permutations(m):
    """Every permutation of range(m) as rows of an (m!, m) array, memoised."""
    perms = _PERMS.get(m)
    if perms is None:
        perms = _PERMS[m] = np.array(list(itertools.permutations(range(m))), dtype=np.intp)
    return perms


def _enumerated(c):
    """Bottleneck assignment of a small (m <= 5) finite matrix by enumerating permutations."""
    m = c.shape[0]
    perms = _permutations(m)
    picked = c[np.arange(m), perms]  # (m!, m)
    worst = picked.max(axis=1)
    best = worst.min()
    tied = np.flatnonzero(worst == best)
    k = tied[np.argmin(picked[tied].sum(axis=1))]
    return perms[k].copy(), float(best)


def distance_matrix(starts, targets):
    """Euclidean distances ``d[i, k] = |starts[i] - targets[k]|`` (length units), shape (m, m)."""
    s = _check_points(starts, "starts")
    t = _check_points(targets, "targets")
    if s.shape != t.shape:
        raise InvalidInputError(
            f"targets must have the shape of starts {s.shape}, got shape {t.shape}")
    diff = s[:, None, :] - t[None, :, :]
    return np.hypot(diff[..., 0], diff[..., 1])


def bottleneck_assignment(cost):
    """Exact bottleneck assignment.

    ``cost`` is (m, m), rows = pursuers, columns = targets (+inf allowed).
    Returns ``(perm, value)`` with ``perm[i]`` the column of row ``i`` and
    ``value = max_i cost[i, perm[i]]`` minimal over all permutations; among
    optimal permutations the sum of costs is minimised.  If no finite
    assignment exists, ``value`` is inf and ``perm`` is some permutation.
    """
    c = _check_cost(cost)
    m = c.shape[0]
    if m == 0:
        return np.zeros(0, dtype=np.intp), 0.0
    if m <= 5 and np.isfinite(c).all():
        return _enumerated(c)
    vals = np.unique(c[np.isfinite(c)])
    if vals.size == 0 or not _perfect(c <= vals[-1]):
        return np.arange(m, dtype=np.intp), float("inf")
    lo, hi = 0, vals.size - 1          # invariant: vals[hi] is feasible
    while lo < hi:
        mid = (lo + hi) // 2
        if _perfect(c <= vals[mid]):
            hi = mid
        else:
            lo = mid + 1
    t = vals[hi]
    rows, cols = linear_sum_assignment(np.where(c <= t, c, np.inf))
    perm = np.empty(m, dtype=np.intp)
    perm[rows] = cols
    return perm, float(c[np.arange(m), perm].max())


def bottleneck_kernel(starts, targets):
    """`bottleneck_transition` without input checks, for hot loops on valid (m, 2) arrays."""
    diff = starts[:, None, :] - targets[None, :, :]
    c = np.hypot(diff[..., 0], diff[..., 1])
    if len(c) <= 5:
        return _enumerated(c)
    if len(c) <= MAX_DP_PURSUERS:
        perms, values = bottleneck_batch_dp(starts[None], targets[None])
        return perms[0], float(values[0])
    return bottleneck_assignment(c)


def bottleneck_values(starts, targets):
    """Bottleneck values from one configuration `starts (m, 2)` to many `targets (W, m, 2)`: `(W,)`.

    A compiled dynamic programme over subsets up to `MAX_DP_PURSUERS` (the same entries compared as
    in `bottleneck_kernel`, so the same value to the bit; 2x faster than enumerating permutations
    at m = 5), else one assignment per target.
    """
    m = len(starts)
    if 0 < m <= MAX_DP_PURSUERS:
        return bottleneck_values_dp(starts, targets)
    return np.array([bottleneck_kernel(starts, t)[1] for t in targets])


def bottleneck_batch(starts, targets):
    """`bottleneck_kernel` for many pairs: `starts, targets (B, m, 2)` -> `(perms (B, m), values (B,))`.

    Vectorised enumeration for `m <= 5`, with the kernel's tie rule (least sum among the optimal
    permutations); a compiled dynamic programme over subsets up to `MAX_DP_PURSUERS`, with the same
    tie rule; else one assignment per pair.
    """
    B, m = starts.shape[:2]
    if 5 < m <= MAX_DP_PURSUERS:
        return bottleneck_batch_dp(starts, targets)
    if m > 5:
        out = [bottleneck_kernel(a, b) for a, b in zip(starts, targets)]
        return (np.array([p for p, _ in out], dtype=np.intp).reshape(B, m),
                np.array([v for _, v in out], dtype=float))
    perms = _permutations(m)
    diff = starts[:, :, None, :] - targets[:, None, :, :]  # (B, m, m, 2)
    c = np.hypot(diff[..., 0], diff[..., 1])
    picked = c[:, np.arange(m), perms]  # (B, m!, m)
    worst = picked.max(axis=2)
    best = worst.min(axis=1)
    sums = np.where(worst == best[:, None], picked.sum(axis=2), np.inf)
    k = np.argmin(sums, axis=1)
    return perms[k], best


def bottleneck_transition(starts, targets):
    """Exact bottleneck transition between (m, 2) configurations; value in length units."""
    return bottleneck_assignment(distance_matrix(starts, targets))


def greedy_assignment(cost, threshold):
    """Paper's greedy (Algorithm 2) at ``threshold`` (cost units).

    Repeatedly picks the unassigned row with the fewest remaining targets of
    cost <= threshold (ties: lowest index) and gives it its cheapest one
    (ties: lowest column).  Returns ``perm`` or None if some row is left out.
    """
    c = _check_cost(cost)
    if np.isnan(threshold):
        raise InvalidInputError(f"threshold must not be NaN, got {threshold}")
    m = c.shape[0]
    avail = c <= threshold
    perm = np.full(m, -1, dtype=np.intp)
    for _ in range(m):
        sizes = avail.sum(axis=1)      # assigned rows have size 0
        cand = np.flatnonzero(sizes > 0)
        if cand.size == 0:
            break
        a = cand[np.argmin(sizes[cand])]
        ks = np.flatnonzero(avail[a])
        k = ks[np.argmin(c[a, ks])]
        perm[a] = k
        avail[a, :] = False
        avail[:, k] = False
    return perm if (perm >= 0).all() else None


def greedy_bottleneck(cost):
    """Greedy baseline: smallest distinct cost value at which ``greedy_assignment``
    succeeds; returns ``(perm, achieved max cost)``, or ``(perm, inf)`` if never."""
    c = _check_cost(cost)
    m = c.shape[0]
    if m == 0:
        return np.zeros(0, dtype=np.intp), 0.0
    for t in np.unique(c):
        perm = greedy_assignment(c, t)
        if perm is not None:
            return perm, float(c[np.arange(m), perm].max())
    return np.arange(m, dtype=np.intp), float("inf")

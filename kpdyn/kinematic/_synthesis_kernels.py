"""Compiled kernels of the synthesis: which pool nodes answer which start nodes, and how far a
line search gets on those answers."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["answering_pairs", "best_answers"]


@njit(cache=True)
def _scan(ys, upto, zs, reach, y, z, exact, b, j, bi, ji, pi):
    """Write the pairs of `answering_pairs` from pair `(b, j)` on (`j = -1`: from `upto[b]`) while
    `bi`, `ji`, `pi` have room for every permutation of one more pair; returns `(count, b, j)`, the
    pair to resume from (`b = B` when done)."""
    B, K = ys.shape
    N = zs.shape[0]
    m = y.shape[1]
    cap = bi.shape[0]
    fact = np.ones(m, np.int64)  # fact[i] = (m - 1 - i)!: lexicographic rank weights
    for i in range(m - 2, -1, -1):
        fact[i] = fact[i + 1] * (m - 1 - i)
    most = fact[0] * m if exact else 1  # answers one pair can give
    ok = np.empty((m, m), np.bool_)
    used = np.zeros(m, np.bool_)
    choice = np.empty(m, np.int64)
    size = 0
    while b < B:
        if j < 0:
            j = upto[b]
        while j < N:
            if size + most > cap:
                return size, b, j
            rj = reach[j]
            near = True
            for k in range(K):
                if abs(ys[b, k] - zs[j, k]) > rj:
                    near = False
                    break
            if near and not exact:
                bi[size], ji[size], pi[size] = b, j, -1
                size += 1
            elif near:
                r2 = rj * rj
                for i in range(m):
                    for k in range(m):
                        gx = y[b, i, 0] - z[j, k, 0]
                        gy = y[b, i, 1] - z[j, k, 1]
                        ok[i, k] = gx * gx + gy * gy <= r2
                # depth-first over assignments in lexicographic order: the rows of
                # itertools.permutations(range(m)), each emitted as its rank
                i = 0
                choice[0] = -1
                while i >= 0:
                    k = choice[i] + 1
                    if choice[i] >= 0:
                        used[choice[i]] = False
                    while k < m and (used[k] or not ok[i, k]):
                        k += 1
                    if k == m:
                        choice[i] = -1
                        i -= 1
                        continue
                    choice[i] = k
                    used[k] = True
                    if i < m - 1:
                        i += 1
                        choice[i] = -1
                        continue
                    rank = 0
                    for t in range(m):
                        smaller = choice[t]
                        for u in range(t):
                            if choice[u] < choice[t]:
                                smaller -= 1
                        rank += smaller * fact[t]
                    bi[size], ji[size], pi[size] = b, j, rank
                    size += 1
            j += 1
        b += 1
        j = -1
    return size, b, j


def answering_pairs(ys, upto, zs, reach, y, z, exact, chunk=1 << 20):
    """Pairs `(b, j, p)`: pool node `j >= upto[b]` answers start node `b` under permutation `p`.

    `ys (B, K)`, `zs (N, K)`: sorted projections of start and pool nodes; the pre-filter keeps `j`
    if every `|ys[b, k] - zs[j, k]| <= reach[j]`. With `exact`, a kept pair is emitted once per
    permutation `p` (as its row in `itertools.permutations(range(m))`) with
    `|y[b, i] - z[j, p(i)]|^2 <= reach[j]^2` for every pursuer `i` (`y (B, m, 2)`, `z (N, m, 2)`);
    without, once with `p = -1`. Ordered by `b`, then `j`, then `p`. Written `chunk` at a time.
    """
    parts, b, j = [], 0, -1
    most = math.factorial(y.shape[1]) if exact else 1
    while b < len(ys):
        bi, ji, pi = (np.empty(max(chunk, most), np.int64) for _ in range(3))
        size, b, j = _scan(ys, upto, zs, reach, y, z, exact, b, j, bi, ji, pi)
        parts.append((bi[:size], ji[:size], pi[:size]))
    if not parts:
        return tuple(np.zeros(0, np.int64) for _ in range(3))
    return tuple(np.concatenate([part[i] for part in parts]) for i in range(3))


@njit(cache=True)
def best_answers(bi, ni, pi, y, d, z, perms, reach, lane_of, need, steps, best):
    """Per (search, lane), the answer that keeps answering furthest along the move.

    Answer `f` (search `bi[f]`, pool node `ni[f]` under permutation row `pi[f]`) answers the
    point `y + lam d` of search `b` while every pursuer is within `reach` of its answering point;
    its value is the least exit `lam` over the pursuers (`inf` for one that does not move). Only
    lanes where `need[b, l]` count. Fills `steps (B, L)` (left as they are where no answer counts)
    and `best (B, L)` (the first answer of the largest value).
    """
    m = y.shape[1]
    for f in range(bi.shape[0]):
        b, j = bi[f], ni[f]
        lane = lane_of[j]
        if not need[b, lane]:
            continue
        r2 = reach[j] * reach[j]
        value = math.inf
        for i in range(m):
            k = perms[pi[f], i]
            ex = y[b, i, 0] - z[j, k, 0]
            ey = y[b, i, 1] - z[j, k, 1]
            dx, dy = d[b, i, 0], d[b, i, 1]
            a = dx * dx + dy * dy
            if a > 0:
                c = (ex * ex + ey * ey) - r2
                b2 = 2.0 * (ex * dx + ey * dy)
                root = (-b2 + math.sqrt(max(b2 * b2 - 4.0 * a * c, 0.0))) / (2.0 * a)
                value = min(value, root)
        if best[b, lane] < 0 or value > steps[b, lane]:
            steps[b, lane] = value
            best[b, lane] = f

"""Compiled kernels of the dynamic safe-set checker (written apart from the solver's kernels)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["clear_unsafe_ends", "sampled_free", "set_distances"]


@njit(cache=True)
def _envelope(f, queries, out):
    """`out[q] = min_k (queries[q] - k)^2 + f[k]` over the finite `f[k]` (inf if none), by the
    lower envelope of the parabolas (Felzenszwalb and Huttenlocher); `queries` increasing."""
    n = f.shape[0]
    sites = np.empty(n, np.int64)
    bounds = np.empty(n + 1)
    m = -1
    for k in range(n):
        if not np.isfinite(f[k]):
            continue
        while m >= 0:
            s = sites[m]
            cross = ((f[k] + k * k) - (f[s] + s * s)) / (2.0 * (k - s))
            if cross <= bounds[m]:
                m -= 1
            else:
                break
        m += 1
        sites[m] = k
        if m == 0:
            bounds[m] = -np.inf
        else:
            s = sites[m - 1]
            bounds[m] = ((f[k] + k * k) - (f[s] + s * s)) / (2.0 * (k - s))
    if m < 0:
        out[:] = np.inf
        return
    bounds[m + 1] = np.inf
    seg = 0
    for q in range(queries.shape[0]):
        x = queries[q]
        while bounds[seg + 1] < x:
            seg += 1
        s = sites[seg]
        out[q] = (x - s) * (x - s) + f[s]


@njit(cache=True)
def set_distances(unsafe):
    """Set distance (cells) from each closed cell to the nearest closed unsafe cell, exactly:
    cells at offset `(di, dj)` are `|(max(|di|-1,0), max(|dj|-1,0))|` apart; inf if none is
    unsafe. Linear in the cells: a row pass gives the gap along rows, then per column the
    gap function `g(d) = max(|d|-1, 0)` splits into `min(E(i-1), E(i), E(i+1))` of the squared
    transform `E(x) = min_k (x-k)^2 + f(k)`, since every `k` below, at or above `i` is counted
    exactly in one of them and over-counted in the others."""
    nx, ny = unsafe.shape
    across = np.empty((nx, ny))
    for i in range(nx):
        last = -1
        for j in range(ny):
            if unsafe[i, j]:
                last = j
            across[i, j] = np.inf if last < 0 else max(j - last - 1, 0)
        last = -1
        for j in range(ny - 1, -1, -1):
            if unsafe[i, j]:
                last = j
            if last >= 0:
                across[i, j] = min(across[i, j], max(last - j - 1, 0))
    queries = np.arange(-1, nx + 1).astype(np.float64)
    f = np.empty(nx)
    e = np.empty(nx + 2)
    out = np.empty((nx, ny))
    for j in range(ny):
        for i in range(nx):
            f[i] = across[i, j] * across[i, j]
        _envelope(f, queries, e)
        for i in range(nx):
            out[i, j] = np.sqrt(min(e[i], e[i + 1], e[i + 2]))
    return out


@njit(cache=True)
def clear_unsafe_ends(dist, capped, starts, offsets, limits, pairs, out):
    """For each velocity pair `k` (source cell `pairs[k]`), set `out[i, j, p, q]` False where no
    end set is known safe: not `capped[i, j]`, and for every disc `d` in `starts[k]:starts[k+1]`
    some cell of the 2x2 block with corner `(i, j) + offsets[d]` of `dist` has distance
    `<= limits[d]` (cells)."""
    nx, ny = capped.shape
    for k in range(pairs.shape[0]):
        p, q = pairs[k, 0], pairs[k, 1]
        for i in range(nx):
            for j in range(ny):
                if not out[i, j, p, q] or capped[i, j]:
                    continue
                safe = False
                for d in range(starts[k], starts[k + 1]):
                    i0, j0 = i + offsets[d, 0], j + offsets[d, 1]
                    if (dist[i0, j0] > limits[d] and dist[i0 + 1, j0] > limits[d]
                            and dist[i0, j0 + 1] > limits[d] and dist[i0 + 1, j0 + 1] > limits[d]):
                        safe = True
                        break
                if not safe:
                    out[i, j, p, q] = False


@njit(cache=True)
def sampled_free(c, w, ball0, ball_v, T, samples, half_x, half_w, a, v, ve, r, eps):
    """For states with position-cell centres `c (K, 2)` and velocity-cell centres `w (K, 2)`:
    whether at every time `tau = i T / samples` the ball `ball0 + tau ball_v` is farther than
    `r + lip T / (2 samples) + eps` from both reach sets, the position square (half side
    `half_x`) grown by `v tau`, and the square of half side `half_x + tau half_w` about `c + w tau`
    grown by `a tau^2 / 2`; `lip = ve + max(|w| + sqrt(2) half_w + a T, v)`."""
    out = np.ones(c.shape[0], np.bool_)
    delta = T / samples
    for k in range(c.shape[0]):
        lip = ve + max(math.hypot(w[k, 0], w[k, 1]) + math.sqrt(2.0) * half_w + a * T, v)
        need = r + 0.5 * lip * delta + eps
        for i in range(samples + 1):
            tau = i * delta
            bx = ball0[0] + tau * ball_v[0] - c[k, 0]
            by = ball0[1] + tau * ball_v[1] - c[k, 1]
            capped = math.hypot(max(abs(bx) - half_x, 0.0), max(abs(by) - half_x, 0.0)) - v * tau
            side = half_x + tau * half_w
            mx, my = bx - tau * w[k, 0], by - tau * w[k, 1]
            drift = math.hypot(max(abs(mx) - side, 0.0), max(abs(my) - side, 0.0)) - 0.5 * a * tau * tau
            if max(capped, drift) <= need:
                out[k] = False
                break
    return out

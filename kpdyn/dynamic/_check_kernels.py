"""Compiled kernel of the dynamic safe-set checker (written apart from the solver's kernels)."""

from __future__ import annotations

from numba import njit

__all__ = ["clear_unsafe_ends"]


@njit(cache=True)
def clear_unsafe_ends(dist, capped, offsets, limits, out):
    """Set `out[i, j]` False where no end set is known safe: not `capped[i, j]`, and for every
    disc `d` some cell of the 2x2 block with corner `(i, j) + offsets[d]` of `dist` has distance
    `<= limits[d]` (cells)."""
    nx, ny = out.shape
    for i in range(nx):
        for j in range(ny):
            if not out[i, j] or capped[i, j]:
                continue
            safe = False
            for d in range(offsets.shape[0]):
                i0, j0 = i + offsets[d, 0], j + offsets[d, 1]
                if (dist[i0, j0] > limits[d] and dist[i0 + 1, j0] > limits[d]
                        and dist[i0, j0 + 1] > limits[d] and dist[i0 + 1, j0 + 1] > limits[d]):
                    safe = True
                    break
            if not safe:
                out[i, j] = False

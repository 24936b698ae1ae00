"""The source paper's theorems as bounds (regular polygons, circumradius 1).

These cross-check the solver; the solver never uses them as shortcuts.
"""

from __future__ import annotations

import math

__all__ = ["guards_suffice", "one_pursuer_critical_speed", "corollary_evader_bound", "PAPER_LEMMA_SPEEDS",
           "paper_lemma_formula"]

#: Paper, section 6: speeds its strategy needs for (n, m) = (7, 3), (9, 4), (11, 5).
PAPER_LEMMA_SPEEDS = {(7, 3): 0.323, (9, 4): 0.262, (11, 5): 0.223}


def guards_suffice(n: int, m: int) -> bool:
    """Theorem 2: with `m >= n - 1` the pursuers win at every speed."""
    return m >= n - 1


def one_pursuer_critical_speed(n: int) -> float:
    """Theorem 4 with the corollary: one pursuer on a regular n-gon, `k* = cos(pi / n)`."""
    return math.cos(math.pi / n)


def corollary_evader_bound(n: int, m: int) -> float:
    """Corollary: the evader wins if `k < sin((ceil((n-1)/m) - 1) pi / (2n))`."""
    return math.sin((math.ceil((n - 1) / m) - 1) * math.pi / (2 * n))


def paper_lemma_formula(n: int) -> float:
    """The lemma's condition read literally, solved for the least `k` on a 1e-4 grid.

    Paper: `alpha = pi/2 - 2pi/n`, `gamma = pi/n - asin(k) >= 0`, `c = l / (2 sin(pi/2n))` and
    `c k_p / (l k) <= 1/tan(alpha) + 1/tan(gamma)`; taking the ratio `v_p/v_c` on the left as
    `1/k` gives 0.291, 0.252, 0.219 for n = 7, 9, 11, not the paper's 0.323, 0.262, 0.223: the
    printed numbers do not follow from the printed formula. NaN if no `k` in (0, 1) satisfies it.
    """
    alpha = math.pi / 2 - 2 * math.pi / n

    def ok(k: float) -> bool:
        gamma = math.pi / n - math.asin(k)
        if gamma <= 0:
            return False
        return 1.0 / (2 * math.sin(math.pi / (2 * n))) / k <= 1 / math.tan(alpha) + 1 / math.tan(gamma)

    grid = [i / 10000 for i in range(1, 10000)]
    hits = [k for k in grid if ok(k)]
    return hits[0] if hits else float("nan")

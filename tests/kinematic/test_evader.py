import itertools
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

import kpdyn
from kpdyn.kinematic.bounds import corollary_evader_bound, one_pursuer_critical_speed
from kpdyn.kinematic.evader import cover_width, evader_certificate, evader_speed_bound


def brute_cover_width(angles, arcs):
    a = np.sort(np.mod(angles, 2 * np.pi))
    n = len(a)
    if arcs >= n:
        return 0.0
    best = np.inf
    for cuts in itertools.combinations(range(n), arcs):  # arcs start at the chosen points
        width = 0.0
        for i, c in enumerate(cuts):
            nxt = cuts[(i + 1) % arcs]
            last = (nxt - 1) % n
            width = max(width, (a[last] - a[c]) % (2 * np.pi))
        best = min(best, width)
    return best


@given(st.lists(st.floats(0, 2 * np.pi - 1e-6), min_size=1, max_size=7, unique=True), st.integers(1, 4))
def test_cover_width_matches_brute_force(angles, arcs):
    assert cover_width(angles, arcs) == pytest.approx(brute_cover_width(np.array(angles), arcs), abs=1e-12)


@pytest.mark.parametrize("n", range(3, 11))
@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_angular_bound_is_the_corollary_on_regular_polygons(n, m):
    bound = evader_speed_bound(kpdyn.regular_polygon(n), m).speed_bound
    assert bound == pytest.approx(corollary_evader_bound(n, m), abs=1e-12)
    if m == 1:
        assert bound == pytest.approx(one_pursuer_critical_speed(n), abs=1e-12)


def test_certificate_only_below_the_bound():
    k0 = corollary_evader_bound(5, 2)
    assert evader_certificate(kpdyn.Game(kpdyn.regular_polygon(5), 2, k0 - 1e-6)) is not None
    assert evader_certificate(kpdyn.Game(kpdyn.regular_polygon(5), 2, k0)) is None
    assert evader_certificate(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.1, capture_radius=0.01)) is None


def test_collinear_layout_has_no_certificate():
    # a pursuer on the middle anchor blocks every pass: no angular argument can help the evader
    layout = kpdyn.Layout([[0, 0], [1, 0], [2, 0]])
    assert evader_speed_bound(layout, 1).speed_bound == 0.0


def test_evader_keeps_to_a_subset():
    far = np.vstack([kpdyn.regular_polygon(5).anchors, [[30.0, 0.0]]])
    cert = evader_speed_bound(kpdyn.Layout(far), 1)
    assert cert.anchors == (0, 1, 2, 3, 4)
    assert cert.speed_bound == pytest.approx(math.cos(math.pi / 5), abs=1e-12)


def test_paper_lemma_formula_does_not_give_the_printed_numbers():
    from kpdyn.kinematic.bounds import PAPER_LEMMA_SPEEDS, paper_lemma_formula

    for n, m in PAPER_LEMMA_SPEEDS:
        literal = paper_lemma_formula(n)
        assert corollary_evader_bound(n, m) < literal < PAPER_LEMMA_SPEEDS[(n, m)]

import math
import time

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic.bounds import PAPER_LEMMA_SPEEDS, corollary_evader_bound
from kpdyn.kinematic.critical import _Prober
from kpdyn.kinematic.solve import solve


def check_bracket(b, n, m):
    assert b.low <= b.high
    assert b.high >= corollary_evader_bound(n, m) - 1e-12  # no pursuer win below the corollary
    sol = b.high_solution
    assert sol.outcome == "pursuers" and sol.strategy.hub is not None
    assert kpdyn.check_strategy(sol.game, sol.strategy).ok


@pytest.mark.parametrize("n", [*range(3, 8), *(pytest.param(n, marks=pytest.mark.slow) for n in range(8, 11))])
def test_one_pursuer_bracket_is_tight(n):
    """n = 8..10 take 40-60 s each (slow suite)."""
    b = kpdyn.critical_speed(kpdyn.regular_polygon(n), 1, tol=1e-3)
    check_bracket(b, n, 1)
    assert b.low == pytest.approx(math.cos(math.pi / n), abs=1e-12)
    assert math.cos(math.pi / n) <= b.high <= math.cos(math.pi / n) + 0.005


@pytest.mark.parametrize("n, m", [(6, 2), (6, 3), (7, 2)])
def test_brackets_close_on_the_corollary(n, m):
    b = kpdyn.critical_speed(kpdyn.regular_polygon(n), m, tol=1e-3)
    check_bracket(b, n, m)
    assert b.high <= corollary_evader_bound(n, m) + 1e-3


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_irregular_layouts_have_ordered_brackets(seed):
    rng = np.random.default_rng(seed)
    while True:
        pts = rng.uniform(-1, 1, (4, 2))
        d = np.linalg.norm(pts[:, None] - pts[None], axis=-1) + np.eye(4)
        if d.min() > 0.3:
            break
    b = kpdyn.critical_speed(kpdyn.Layout(pts), 1, tol=0.02)
    assert b.low <= b.high
    if math.isfinite(b.high):
        assert kpdyn.check_strategy(b.high_solution.game, b.high_solution.strategy).ok


@pytest.mark.slow
@pytest.mark.parametrize("seed,m", [(101, 1), (103, 1), (203, 2), (103, 2), (104, 2)])
def test_random_layouts_of_issue_13_close_within_its_width(seed, m):
    """Issue 13's target width 0.05 on its random layouts (benchmarks/bench_random_layouts.py),
    the high a checked hub strategy; 10-30 s each. Before the grid strategy these were 0.41, 0.46,
    0.30, 0.53 and 0.13 wide; the last two, with two pursuers, need the moving guard (0.065 and
    0.087 wide with a guard that stands still)."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
    from bench_random_layouts import anchors_of, random_layout
    b = kpdyn.critical_speed(random_layout(seed, anchors_of(seed)), m, tol=1e-3)
    assert b.high - b.low <= 0.05
    assert kpdyn.check_strategy(b.high_solution.game, b.high_solution.strategy).ok


def test_paper_method_is_certified_too():
    sol = kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 4, 0.05), method="paper")
    assert sol.outcome == "pursuers" and kpdyn.check_strategy(sol.game, sol.strategy).ok


@pytest.mark.slow
def test_octagon_three_pursuers_closes_on_the_corollary():
    b = kpdyn.critical_speed(kpdyn.regular_polygon(8), 3, tol=1e-3)
    check_bracket(b, 8, 3)
    assert b.high <= corollary_evader_bound(8, 3) + 1e-3


@pytest.mark.slow
def test_heptagon_three_pursuers_win_below_the_papers_lemma_speed():
    """The paper's chain of formations gives 0.323 for (7, 3); kpdyn certifies a hub strategy
    at a lower speed, which a simulated adversarial evader cannot escape either."""
    from kpdyn.simulate import AdversarialEvader, simulate

    b = kpdyn.critical_speed(kpdyn.regular_polygon(7), 3, tol=1e-3)
    check_bracket(b, 7, 3)
    assert b.high < PAPER_LEMMA_SPEEDS[(7, 3)]
    sol = b.high_solution
    for start in range(7):
        timeline = simulate(sol.game, sol.strategy, AdversarialEvader(depth=3, departure_samples=4), start_anchor=start)
        assert timeline.captured


class _Verdict:
    def __init__(self, outcome):
        self.outcome = outcome


def test_scan_finds_a_win_below_a_failed_probe():
    """A non-monotone oracle (wins on [0.37, 0.40] and from 0.47): bisection alone ends near 0.47;
    the scan below the last failure finds the lower window and bisects it to within tol."""
    def oracle(game, **_):
        k = game.speed_ratio
        return _Verdict("pursuers" if 0.37 <= k <= 0.40 or k >= 0.47 else "undecided")

    layout = kpdyn.regular_polygon(7)
    low = kpdyn.critical_speed(layout, 3, solver=oracle, scan=0).low
    plain = kpdyn.critical_speed(layout, 3, solver=oracle, scan=0, tol=1e-3)
    assert 0.47 <= plain.high <= 0.471
    scanned = kpdyn.critical_speed(layout, 3, solver=oracle, scan=4, tol=1e-3)
    assert 0.37 <= scanned.high <= 0.371
    assert scanned.low == low and len(scanned.probes) > len(plain.probes)
    with pytest.raises(kpdyn.InvalidInputError, match="scan"):
        kpdyn.critical_speed(layout, 3, solver=oracle, scan=-1)


def test_workers_decide_probes_at_once_and_certify_the_same_way():
    """Two worker processes: the same evader bound, a high within the serial one's tol (the probes
    differ), a checked strategy, within tol of a failure (or the low), every probe recorded."""
    lay = kpdyn.regular_polygon(6)
    serial = kpdyn.critical_speed(lay, 2, tol=2e-3, scan=2)
    par = kpdyn.critical_speed(lay, 2, tol=2e-3, scan=2, workers=2)
    check_bracket(par, 6, 2)
    assert par.low == serial.low and abs(par.high - serial.high) <= 2e-3
    below = [k for k, outcome, _ in par.probes if outcome != "pursuers" and k < par.high]
    assert par.high - max(below, default=par.low) <= 2e-3
    assert len(par.probes) >= len(serial.probes)
    with pytest.raises(kpdyn.InvalidInputError, match="workers"):
        kpdyn.critical_speed(lay, 1, workers=0)


def _slow_above_0_9(game, **options):
    """A stand-in pursuer solver for worker processes: the real one, two minutes late above k = 0.9."""
    if game.speed_ratio > 0.9:
        time.sleep(120)
    return solve(game, **options)


def test_workers_stop_probes_above_a_win_instead_of_waiting_for_them():
    prober = _Prober(kpdyn.Game(kpdyn.regular_polygon(5), 1, 1.0), _slow_above_0_9, "general", {}, None)
    with prober.pool(2):
        start = time.perf_counter()
        first = prober.many([0.85, 0.95])  # one pentagon pursuer wins from cos(pi/5) = 0.809 on
        assert time.perf_counter() - start < 60
        assert [s.outcome for s in first] == ["pursuers"] and [k for k, _, _ in prober.probes] == [0.85]
        again = prober.many([0.7, 0.86])  # fresh processes after the stop: both decided, in order
        assert [s.outcome for s in again] == ["undecided", "pursuers"]
    assert prober._pool is None


def test_full_synthesis_reaches_every_probe():
    """`symmetric=False` goes through `critical_speed` to every probe's solve (and is checked up front)."""
    full = kpdyn.critical_speed(kpdyn.regular_polygon(5), 2, tol=0.01, symmetric=False)
    assert full.high_solution is not None and not full.high_solution.stats["symmetric synthesis"]
    fast = kpdyn.critical_speed(kpdyn.regular_polygon(5), 2, tol=0.01)
    assert fast.high_solution.stats["symmetric synthesis"]
    with pytest.raises(kpdyn.InvalidInputError, match="symmetric must be True or False"):
        kpdyn.critical_speed(kpdyn.regular_polygon(5), 2, symmetric=1)

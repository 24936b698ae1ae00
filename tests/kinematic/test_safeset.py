"""Grid safe-set certificates: each step against brute force, closed forms, the checker, soundness."""

import dataclasses
import itertools
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy import ndimage

import kpdyn
from kpdyn.errors import InvalidInputError
from kpdyn.kinematic.grid import cell_grid
from kpdyn.kinematic.regions import lane_margin
from kpdyn.kinematic.safeset import _reach_safe, safe_set
from kpdyn.kinematic.cell_gap import cell_hull_gap
from kpdyn.kinematic.safeset_check import cell_hull_distance, check_safe_set, hull_distance, reach_erosion

coord = st.floats(-2, 2)


@given(coord, coord, coord, coord, st.floats(0, 1), st.floats(0, 2), coord, coord)
def test_hull_distance_matches_interpolated_discs(ax, ay, bx, by, ra, rb, qx, qy):
    # conv(D(a, ra) U D(b, rb)) is the union of the discs D((1-l) a + l b, (1-l) ra + l rb)
    a, b, q = np.array([ax, ay]), np.array([bx, by]), np.array([qx, qy])
    lam = np.linspace(0, 1, 20001)[:, None]
    sampled = np.max([0.0, np.min(np.linalg.norm(q - ((1 - lam) * a + lam * b), axis=1) - ((1 - lam[:, 0]) * ra
                                                                                            + lam[:, 0] * rb))])
    lipschitz = np.linalg.norm(b - a) + abs(rb - ra)
    assert abs(float(hull_distance(q, a, ra, b, rb)) - sampled) <= lipschitz / 20000 + 1e-12


def _sampled_cell_distance(c, half, a, ra, b, rb, k=41):
    """Brute force: the least hull distance over a k x k lattice on each square, and its
    Lipschitz slack (the lattice's half spacing diagonal): the true distance is in
    `[sampled - slack, sampled]`."""
    u = np.linspace(-half, half, k)
    pts = c[:, None, None, :] + np.stack(np.meshgrid(u, u, indexing="ij"), -1)[None]
    return hull_distance(pts, a, ra, b, rb).reshape(len(c), -1).min(1), half / (k - 1) * math.sqrt(2)


@pytest.mark.parametrize("seed", range(12))
def test_cell_hull_distance_and_gap_against_sampled_squares(seed):
    """The checker's exact square-to-hull distance lies in the sampled bracket; the solver's
    separating-direction gap (written apart) never exceeds it and equals it where they are apart."""
    rng = np.random.default_rng(400 + seed)
    for _ in range(25):
        a, b = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
        ra = 0.0 if rng.random() < 0.4 else rng.uniform(0, 0.3)
        rb = rng.uniform(0, 0.8) if rng.random() < 0.8 else ra + rng.uniform(0, 0.1)
        if rng.random() < 0.15:
            b = a + rng.uniform(-0.05, 0.05, 2)  # nearly nested discs
        half = rng.uniform(0.01, 0.3)
        c = rng.uniform(-2, 2, (40, 2))
        exact = cell_hull_distance(c, half, a, ra, b, rb)
        gap = cell_hull_gap(c, half, a, ra, b, rb)
        sampled, slack = _sampled_cell_distance(c, half, a, ra, b, rb)
        assert (exact <= sampled + 1e-12).all() and (exact >= sampled - slack - 1e-12).all()
        assert (gap <= exact + 1e-12).all()
        apart = exact > 1e-12
        assert np.allclose(gap[apart], exact[apart], rtol=0, atol=1e-12)


def test_cell_hull_distance_sees_crossing_edges():
    """A thin tangent quadrilateral crossing a square with no vertex of either inside the other
    (a plus sign): the polygons meet, so the distance is 0 though every vertex distance is not."""
    a, b = np.array([-1.0, 0.0]), np.array([1.0, 0.0])
    assert cell_hull_distance(np.array([[0.0, 0.0]]), 0.2, a, 0.01, b, 0.01)[0] == 0.0
    assert cell_hull_gap(np.array([[0.0, 0.0]]), 0.2, a, 0.01, b, 0.01)[0] <= 0.0
    assert cell_hull_distance(np.array([[0.0, 0.5]]), 0.2, a, 0.01, b, 0.01)[0] == pytest.approx(0.29)


def _set_distance(i, j, i2, j2):
    """Distance between the closed unit cells (i, j) and (i2, j2) (exact)."""
    return math.hypot(max(abs(i - i2) - 1, 0), max(abs(j - j2) - 1, 0))


def _brute_reach(safe, R):
    nx, ny = safe.shape
    out = np.ones(safe.shape, bool)
    for i, j, i2, j2 in itertools.product(range(nx), range(ny), range(nx), range(ny)):
        if not safe[i2, j2] and _set_distance(i, j, i2, j2) <= R:
            out[i, j] = False
    return out


def _brute_reach_pairs(safe, R):
    nx, ny = safe.shape[:2]
    near = {(i, j): [(i2, j2) for i2 in range(nx) for j2 in range(ny) if _set_distance(i, j, i2, j2) <= R]
            for i in range(nx) for j in range(ny)}
    out = np.ones(safe.shape, bool)
    for c1, c2 in itertools.product(near, near):
        out[c1 + c2] = all(safe[a + b] for a in near[c1] for b in near[c2])
    return out


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("R", [0.0, 0.7, 1.0, 1.5, 2.3])
def test_reach_tests_match_enumeration_one_pursuer(seed, R):
    safe = np.random.default_rng(seed).random((7, 6)) > 0.12
    expected = _brute_reach(safe, R)
    assert np.array_equal(reach_erosion(safe, R, (0, 1)), expected)       # the checker
    assert np.array_equal(_reach_safe(~safe, [R], 1)[R], expected)        # the solver


@pytest.mark.parametrize("R", [0.0, 1.2, 2.0])
def test_reach_tests_match_enumeration_two_pursuers(R):
    safe = np.random.default_rng(5).random((4, 3, 4, 3)) > 0.03
    expected = _brute_reach_pairs(safe, R)
    checker = reach_erosion(reach_erosion(safe, R, (0, 1)), R, (2, 3))
    assert np.array_equal(checker, expected)
    assert np.array_equal(_reach_safe(~safe, [R], 2)[R], expected)


def _naive_safe_set(game, h):
    """The fixed point written out state by state: explicit neighbours, explicit reach, BFS."""
    grid = cell_grid(game.layout, h)
    cells = [(i, j) for i in range(grid.shape[0]) for j in range(grid.shape[1])]
    states = list(itertools.product(cells, repeat=game.pursuers))
    centres = grid.centres()
    p, n, eps = game.layout.anchors, game.layout.n, 1e-9 * game.layout.scale
    lanes = game.layout.lanes
    free = {}
    for lane in lanes:  # the checker's exact square-to-hull distance (the solver uses duality)
        p_s, p_t = p[lane.source], p[lane.target]
        gap = cell_hull_distance(centres, 0.5 * h, p_s, game.capture_radius, p_t,
                                 game.capture_radius + game.speed_ratio * lane.length)
        free[lane.source, lane.target] = {c for c in cells if gap[c] > eps}
    dist = {s: grid.distance_to_point(p[s]) for s in range(n)}
    capture = {s: {x for x in states if any(dist[s][c] <= game.capture_radius + eps for c in x)} for s in range(n)}

    def near(c, R):
        return [d for d in cells if _set_distance(*c, *d) * h <= R]

    def neighbours(x):
        return itertools.product(*[[d for d in cells if max(abs(d[0] - c[0]), abs(d[1] - c[1])) <= 1] for c in x])

    safe = {s: set(states) - capture[s] for s in range(n)}
    while True:
        changed = False
        for s in range(n):
            good = set()
            for lane in game.layout.lanes_from(s):
                R = game.speed_ratio * lane.length + eps
                for x in states:
                    if all(c in free[s, lane.target] for c in x) and all(
                            y in safe[lane.target] for y in itertools.product(*[near(c, R) for c in x])):
                        good.add(x)
            good -= capture[s]
            reached, frontier = set(capture[s]), list(capture[s])
            while frontier:
                for y in neighbours(frontier.pop()):
                    if y not in good and y not in reached:
                        reached.add(y)
                        frontier.append(y)
            new = (set(states) - reached) | good
            if safe[s] - new:
                safe[s] &= new
                changed = True
        if not changed:
            return grid, safe


@pytest.mark.parametrize("m, h, k, r", [(1, 0.2, 0.3, 0.0), (1, 0.15, 0.35, 0.05), (2, 0.45, 0.2, 0.05)])
def test_fixed_point_matches_the_naive_one(m, h, k, r):
    game = kpdyn.Game(kpdyn.regular_polygon(3), m, k, capture_radius=r)
    grid, naive = _naive_safe_set(game, h)
    result = safe_set(game, h=h)
    got = result.certificate.safe if result.success else np.zeros((3,) + grid.shape * m, bool)
    for s in range(3):
        expected = np.zeros(grid.shape * m, bool)
        for x in naive[s]:
            expected[sum(x, ())] = True
        assert np.array_equal(got[s], expected)


def test_free_cells_lie_outside_their_regions():
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.55, capture_radius=0.05)
    from kpdyn.kinematic.safeset import _Geometry

    grid = cell_grid(game.layout, 0.03)
    geo = _Geometry(game, grid, 1e-9)
    rng = np.random.default_rng(0)
    offsets = rng.random((40, 2)) * grid.h
    corners = np.array(grid.origin) + grid.h * np.stack(np.meshgrid(np.arange(grid.shape[0]), np.arange(grid.shape[1]),
                                                                    indexing="ij"), -1)
    for index, lane in enumerate(game.layout.lanes):
        pts = corners[geo.free[index]][:, None, :] + offsets[None, :, :]
        assert (lane_margin(game, lane, pts) < 0).all()


@pytest.mark.parametrize("n", [3, 4])
def test_one_pursuer_grid_bound_is_below_and_near_cos_pi_over_n(n):
    k_star = math.cos(math.pi / n)
    game = kpdyn.Game(kpdyn.regular_polygon(n), 1, k_star - 0.005)
    below = safe_set(game, h=0.005)
    assert below.success and check_safe_set(game, below.certificate).ok
    above = safe_set(kpdyn.Game(kpdyn.regular_polygon(n), 1, k_star + 0.01), h=0.005)
    assert not above.success and above.certificate is None


@pytest.mark.parametrize("n, m, k, r", [(4, 1, 0.75, 0.05), (3, 1, 0.6, 0.0), (5, 2, 0.35, 0.05)])
def test_no_grid_certificate_where_the_pursuers_win(n, m, k, r):
    game = kpdyn.Game(kpdyn.regular_polygon(n), m, k, capture_radius=r)
    assert kpdyn.solve(game, evader="none").outcome == "pursuers"
    assert not safe_set(game, h=0.01 if m == 1 else 0.06).success


def _certificate(n=4, k=0.59, r=0.05, h=0.01):
    game = kpdyn.Game(kpdyn.regular_polygon(n), 1, k, capture_radius=r)
    return game, safe_set(game, h=h).certificate


def test_checker_accepts_the_solver_and_holds_at_lower_speed_and_radius():
    game, cert = _certificate()
    assert check_safe_set(game, cert).ok
    assert check_safe_set(game.with_speed(0.4), cert).ok
    assert check_safe_set(kpdyn.Game(game.layout, 1, 0.59, capture_radius=0.02), cert).ok
    assert not check_safe_set(game.with_speed(0.7), cert).ok


@pytest.mark.parametrize("how", ["wait", "pass"])
def test_checker_rejects_one_unsafe_state_marked_safe(how):
    game, cert = _certificate(h=0.02)
    for s in range(game.layout.n):
        border = np.argwhere(ndimage.maximum_filter(cert.safe[s], size=3) & ~cert.safe[s])
        for idx in border[:: max(1, len(border) // 6)]:
            safe, action = cert.safe.copy(), cert.action.copy()
            safe[(s, *idx)] = True
            action[(s, *idx)] = -1 if how == "wait" else (s + 1) % game.layout.n
            bad = dataclasses.replace(cert, safe=safe, action=action)
            assert not check_safe_set(game, bad).ok


def test_checker_rejects_wrong_shapes_and_pursuer_counts():
    game, cert = _certificate()
    assert not check_safe_set(kpdyn.Game(game.layout, 2, 0.59, capture_radius=0.05), cert).ok
    assert not check_safe_set(game, dataclasses.replace(cert, safe=cert.safe[:, 1:])).ok


def test_evader_strategy_survives_a_chasing_pursuer():
    """Play the certificate's strategy in continuous time (small steps) against a pursuer that
    runs at full speed towards the ball (resting or flying): never caught, every state safe."""
    game, cert = _certificate(k=0.58, h=0.01)
    p, grid = game.layout.anchors.tolist(), cert.grid
    (x0, y0), (x1, y1) = game.layout.anchors.min(0), game.layout.anchors.max(0)
    dt, vp, r = 4e-3, game.pursuer_speed, game.capture_radius
    rng = np.random.default_rng(1)
    noise = rng.standard_normal((200000, 2)) * 0.05

    def cell(x, y):  # the cell of the pursuer projected onto the anchors' bounding box
        i = int((min(max(x, x0), x1) - grid.origin[0]) // grid.h)
        j = int((min(max(y, y0), y1) - grid.origin[1]) // grid.h)
        return min(max(i, 0), grid.shape[0] - 1), min(max(j, 0), grid.shape[1] - 1)

    def chase(z, goal, jitter):
        dx, dy = goal[0] - z[0] + jitter[0], goal[1] - z[1] + jitter[1]
        d = math.hypot(dx, dy)
        step = min(vp * dt, d)
        return (z[0] + dx / d * step, z[1] + dy / d * step) if d > 0 else z

    s, z, passes, steps = 0, (0.4, -0.3), 0, 0
    while steps < 150000 and passes < 40:
        assert cert.safe[(s, *cell(*z))]
        t = int(cert.action[(s, *cell(*z))])
        if t < 0:
            z = chase(z, p[s], noise[steps % len(noise)])
            steps += 1
            assert math.dist(z, p[s]) > r
            continue
        T = game.pass_time(s, t)
        for i in range(1, int(T / dt) + 2):
            f = min(i * dt / T, 1.0)
            ball = (p[s][0] + f * (p[t][0] - p[s][0]), p[s][1] + f * (p[t][1] - p[s][1]))
            z = chase(z, ball, (0.0, 0.0))
            assert math.dist(z, ball) > r
            steps += 1
        s, passes = t, passes + 1
    assert passes >= 10


@pytest.mark.parametrize("h", [0, -0.1, math.nan, math.inf, "0.1"])
def test_bad_cell_sizes_are_refused(h):
    with pytest.raises(InvalidInputError, match="h must be"):
        safe_set(kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.5), h=h)


def test_grid_limits_are_refused_up_front():
    with pytest.raises(InvalidInputError, match="pursuers must be <= 2"):
        safe_set(kpdyn.Game(kpdyn.regular_polygon(6), 3, 0.2), h=0.1)
    with pytest.raises(InvalidInputError, match="GiB"):
        safe_set(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.2), h=0.005)
    with pytest.raises(InvalidInputError, match="max_iterations"):
        safe_set(kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.5), h=0.1, max_iterations=0)


def test_a_capped_iteration_gives_no_certificate():
    result = safe_set(kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.69, capture_radius=0.05), h=0.01, max_iterations=1)
    assert not result.success and result.certificate is None and "max_iterations" in result.message


@pytest.mark.slow
@pytest.mark.parametrize("n, h", [(5, 0.002), (6, 0.003), (7, 0.002)])
def test_grid_alone_reaches_cos_pi_over_n_at_fine_cells(n, h):
    from kpdyn.kinematic.evader_verdict import grid_speed_bound

    k_star = math.cos(math.pi / n)
    low, cert, _ = grid_speed_bound(kpdyn.regular_polygon(n), 1, low=0.0, high=1.0, tol=1e-3, h=h)
    assert cert is not None and k_star - 0.005 <= low <= k_star
    assert check_safe_set(kpdyn.Game(kpdyn.regular_polygon(n), 1, low), cert).ok


@pytest.mark.slow
def test_two_pursuer_pentagon_grid_alone_certifies_0_28_at_h_0_035():
    """Issue target: the grid certificate alone (r = 0, h = 0.035) proves the evader's win
    against two pursuers on the pentagon at k = 0.28, below the angular bound 0.3090, and the
    checker accepts it; with the circumscribed-disc free test the grid stopped at 0.2773."""
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.28)
    result = safe_set(game, h=0.035)
    assert result.success
    assert check_safe_set(game, result.certificate).ok

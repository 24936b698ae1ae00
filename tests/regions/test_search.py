"""The search logic of the boundary trace against a synthetic oracle: a game whose pursuer
boundary p(a) and evader boundary e(a) are known closed forms, so every row can be compared with
the truth and every probe counted."""

import math

import numpy as np
import pytest

from kpdyn.layout import regular_polygon
from kpdyn.regions import RegionsProblem, trace_regions
from kpdyn.regions import trace as trace_module

KIN_LOW, KIN_HIGH = 0.6, 0.62


def pursuer_boundary(a):  # falls from 2.4 (none up to k_max = 2) to the kinematic 0.62
    return KIN_HIGH + 1.8 / a ** 0.75 if math.isfinite(a) else KIN_HIGH


def evader_boundary(a):  # the dynamic grid proves more at small a, nothing above a = 4
    return max(KIN_LOW, 1.3 - 0.5 * math.log2(1 + a)) if math.isfinite(a) else KIN_LOW


class Win:
    def __init__(self, k, a):
        self.k, self.a, self.kind = k, a, "synthetic"


class Oracle(trace_module._Tracer):
    """Certifies exactly what the closed forms say; re-checks follow the monotone rules."""

    def pursuer_probe(self, k, a):
        won = k >= pursuer_boundary(a)
        self._record(a, k, "pursuers", won, 0.0)
        return Win(k, a) if won else None

    def evader_probe(self, k, a):
        won = k <= evader_boundary(a)
        self._record(a, k, "evader", won, 0.0)
        return Win(k, a) if won else None

    def uses_dynamic_evader(self, a):
        return math.isfinite(a)

    def strategy_holds(self, sol, k, a):
        return sol is not None and k >= sol.k and a >= sol.a

    def certificate_holds(self, cert, k, a):
        return cert is not None and k <= cert.k and a <= cert.a


@pytest.fixture
def oracle(monkeypatch):
    monkeypatch.setattr(trace_module, "_Tracer", Oracle)
    monkeypatch.setattr(trace_module, "_kinematic_row", lambda p: trace_module.RegionRow(
        math.inf, KIN_HIGH, Win(KIN_HIGH, math.inf), "probe", KIN_HIGH - 0.005, KIN_LOW, Win(KIN_LOW, math.inf),
        "kinematic", math.nan))
    return RegionsProblem(regular_polygon(4), 1, capture_radius=0.05, tol=0.01)


def test_rows_match_the_truth_within_tol(oracle):
    trace = trace_regions(oracle, (0.25, 1000.0), rows=5, width=0.05, max_rows=30, min_ratio=1.05)
    assert len(trace.rows) > 5
    for row in trace.rows:
        p, e = pursuer_boundary(row.acceleration), evader_boundary(row.acceleration)
        if p > 2.0:
            assert math.isinf(row.high)
        else:  # the least certified win is the truth or at most tol above it
            assert p - 1e-12 <= row.high <= p + 0.01 + 1e-9, row
        assert e - 0.01 - 1e-9 <= row.low <= e + 1e-12, row
    assert np.all(np.diff(np.minimum(trace.k_high, 1e9)) <= 0) and np.all(np.diff(trace.k_low) <= 0)
    assert trace.kinematic.high == KIN_HIGH


def test_refinement_goes_where_the_boundaries_move(oracle):
    trace = trace_regions(oracle, (0.25, 1000.0), rows=3, width=0.05, max_rows=12, min_ratio=1.05)
    a = trace.accelerations
    gaps = np.log(a[1:] / a[:-1])
    jumps = np.abs(np.diff(np.minimum(trace.k_high, 2.0)))
    # the rows crowd where k_high falls fast (small a), not in the flat tail
    assert gaps[np.argmax(jumps)] < gaps.max()
    assert a[np.argmin(gaps)] < 10


def test_a_row_between_two_reuses_its_neighbours(oracle):
    trace = trace_regions(oracle, (1.0, 100.0), rows=2, width=10.0, max_rows=2)
    assert len(trace.rows) == 2
    more = trace_regions(oracle, (1.0, 100.0), rows=2, width=0.05, max_rows=3, min_ratio=1.05)
    mid = [r for r in more.rows if 1.0 < r.acceleration < 100.0]
    assert len(mid) == 1
    probes = [p for p in more.probes if p.acceleration == mid[0].acceleration and p.side == "pursuers"]
    # bisected between the neighbours' boundaries: about log2(width / tol) probes, not a scan
    span = pursuer_boundary(1.0) - pursuer_boundary(100.0)
    assert len(probes) <= math.ceil(math.log2(span / 0.01)) + 1


def test_budget_is_respected(oracle):
    trace = trace_regions(oracle, (0.25, 1000.0), rows=3, width=1e-3, max_rows=40, min_ratio=1.01, budget=1e-9)
    assert len(trace.rows) == 3 and "budget" in trace.stopped


def test_a_carried_row_reports_its_own_failures_below(oracle, monkeypatch):
    """A row whose search missed a win found with less acceleration gets that win, and its
    `high_failed` is its largest failed probe below the carried boundary."""
    real = Oracle.pursuer_probe

    def blind_at_large_a(self, k, a):  # the synthesis misses every win below 0.7 at a >= 500
        if a >= 500 and k < 0.7:
            self._record(a, k, "pursuers", False, 0.0)
            return None
        return real(self, k, a)

    monkeypatch.setattr(Oracle, "pursuer_probe", blind_at_large_a)
    trace = trace_regions(oracle, (10.0, 1000.0), rows=3, width=10.0, max_rows=3)
    top = trace.rows[-1]
    assert top.acceleration == 1000.0 and top.high < 0.7 and top.high_source.startswith("carried from")
    own = [p.k for p in trace.probes if p.acceleration == 1000.0 and not p.won and p.k < top.high]
    assert (math.isnan(top.high_failed) and not own) or top.high_failed == max(own)

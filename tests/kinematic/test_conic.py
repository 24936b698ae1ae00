import clarabel
import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic import conic
from kpdyn.kinematic.regions import lane_set, margins


@pytest.fixture
def lanes():
    return lane_set(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.6, capture_radius=0.05))


def test_solved_point_beats_every_lane_start(lanes):
    x, margin = conic.best_common_point(lanes, [0, 1])
    assert margin == pytest.approx(margins(lanes, x)[[0, 1]].min(), abs=0.0)
    for start in lanes.starts[[0, 1]]:
        assert margin >= margins(lanes, start)[[0, 1]].min()


class _Unsolved:
    """A Clarabel result that stopped early, with a tempting but meaningless primal."""

    def __init__(self, status):
        self.status = status
        self.x = [123.0, -45.0] + [0.0] * 8


@pytest.mark.parametrize("status", [clarabel.SolverStatus.MaxIterations, clarabel.SolverStatus.NumericalError,
                                    clarabel.SolverStatus.InsufficientProgress, clarabel.SolverStatus.PrimalInfeasible])
def test_an_unsolved_cone_program_gives_the_fallback_point_not_its_primal(lanes, status, monkeypatch):
    class Solver:
        def __init__(self, *args):
            pass

        def solve(self):
            return _Unsolved(status)

    monkeypatch.setattr(clarabel, "DefaultSolver", Solver)
    x, margin = conic.best_common_point(lanes, [0, 1])
    assert np.array_equal(x, lanes.starts[0])  # the same answer as a non-finite solution
    assert margin == margins(lanes, lanes.starts[0])[[0, 1]].min()


def test_a_reduced_accuracy_solve_keeps_its_point(lanes, monkeypatch):
    class Solver:
        def __init__(self, *args):
            pass

        def solve(self):
            return _Unsolved(clarabel.SolverStatus.AlmostSolved)

    monkeypatch.setattr(clarabel, "DefaultSolver", Solver)
    x, margin = conic.best_common_point(lanes, [0, 1])
    assert x.tolist() == [123.0, -45.0] and margin == margins(lanes, x)[[0, 1]].min()

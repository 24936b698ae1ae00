"""The top-level API: explicit keywords, the Outcome enum, short reprs, progress reporters."""

import copy
import inspect
import io
import pickle

import numpy as np
import pytest

import kpdyn
from kpdyn import Outcome
from kpdyn.dynamic.curve import SpeedCurve
from kpdyn.progress import StderrProgress


@pytest.fixture(scope="module")
def solution():
    return kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.5))


def test_top_level_exports():
    for name in ("Solution", "SpeedBracket", "Limits", "Outcome", "solve", "critical_speed"):
        assert name in kpdyn.__all__ and hasattr(kpdyn, name)
    assert kpdyn.Limits is kpdyn.dynamic.Limits


@pytest.mark.parametrize("fn, names", [
    (kpdyn.solve, {"limits", "method", "tol", "max_rounds", "evader", "h", "progress", "cruise_ladder"}),
    (kpdyn.critical_speed, {"limits", "tol", "evader_speed", "capture_radius", "method", "k_max", "scan",
                            "progress", "evader", "h", "max_rounds", "cruise_ladder"}),
    (kpdyn.dynamic.critical_speed, {"tol", "k_max", "progress", "cruise_ladder", "known_low"}),
])
def test_signatures_spell_out_the_keywords(fn, names):
    params = inspect.signature(fn).parameters
    assert names <= set(params)
    assert not any(p.kind is p.VAR_KEYWORD for p in params.values())


def test_outcome_is_an_enum_equal_to_its_string(solution):
    assert solution.outcome is Outcome.PURSUERS and solution.outcome == "pursuers"
    assert f"{solution.outcome}" == "pursuers" and str(solution.outcome) == "pursuers"
    twin = pickle.loads(pickle.dumps(solution))
    assert twin.outcome is Outcome.PURSUERS and copy.deepcopy(solution).outcome is Outcome.PURSUERS


def test_saved_outcome_round_trips(solution, tmp_path):
    path = kpdyn.save(solution, tmp_path / "s.json")
    assert '"outcome": "pursuers"' in path.read_text()
    assert kpdyn.load(path).outcome is Outcome.PURSUERS


def test_short_reprs(solution):
    text = repr(solution)
    assert text == "Solution(outcome='pursuers', k=0.5, m=2, layout='regular:5', method='general')"
    b = kpdyn.critical_speed(kpdyn.regular_polygon(3), 1, tol=0.01)
    assert "\n" not in repr(b) and repr(b).startswith("SpeedBracket(low=0.5, high=") and len(repr(b)) < 200
    assert str(b).startswith("critical speed ratio k* in [0.500000,")
    acc = np.array([10.0, 100.0])
    curve = SpeedCurve(acc, acc, np.array([0.3, 0.3]), np.array([0.4, 0.35]), np.array([False, True]), (b, b), b, 0.31)
    assert str(curve) == curve.table() and len(str(curve).splitlines()) == 4
    assert "\n" not in repr(curve) and len(repr(curve)) < 200


def test_critical_speed_progress_callable_and_default():
    seen = []
    b = kpdyn.critical_speed(kpdyn.regular_polygon(3), 1, tol=0.01, progress=lambda k, sol: seen.append((k, sol)))
    assert [k for k, _ in seen] == [k for k, _, _ in b.probes if _ is not None][-len(seen):]
    assert all(isinstance(sol, kpdyn.Solution) for _, sol in seen)


def test_the_default_reporter_waits_then_writes_one_line_per_call():
    out = io.StringIO()
    quiet = StderrProgress(delay=60, stream=out)
    quiet("formations", 0.5)
    assert out.getvalue() == ""
    loud = StderrProgress(delay=0, stream=out)
    loud("formations", 0.5)
    loud(0.25, kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(4), 3, 0.05)))
    lines = out.getvalue().splitlines()
    assert len(lines) == 2 and lines[0].endswith("formations: 0.50 s") and lines[1].endswith("k = 0.250000: pursuers")


def test_cli_prints_progress_after_the_delay(monkeypatch, capsys):
    from kpdyn.cli import main

    monkeypatch.setattr("kpdyn.progress.DELAY", 0.0)
    assert main(["solve", "--layout", "regular:5", "--pursuers", "2", "--speed", "0.5"]) == 0
    err = capsys.readouterr().err
    assert "formations:" in err and "synthesis round 1" in err and "check:" in err

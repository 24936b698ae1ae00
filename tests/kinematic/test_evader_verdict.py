"""Evader verdicts in solve, critical_speed, the dynamic layer, files and the CLI."""

import copy
import json
import pickle

import numpy as np
import pytest

import kpdyn
from kpdyn.cli import main
from kpdyn.dynamic import Limits
from kpdyn.errors import InvalidInputError
from kpdyn.kinematic.safeset_check import check_safe_set

SQUARE = kpdyn.regular_polygon(4)


def test_solve_certifies_an_evader_win_with_a_capture_radius():
    game = kpdyn.Game(SQUARE, 1, 0.55, capture_radius=0.05)
    sol = kpdyn.solve(game)
    assert sol.outcome == "evader" and sol.evader_certificate.kind == "safe set"
    assert sol.evader_certificate.anchors == (0, 1, 2, 3)
    assert check_safe_set(game, sol.evader_certificate).ok
    assert kpdyn.solve(game, evader="angular").outcome == "undecided"
    assert kpdyn.solve(game, evader="none").outcome == "undecided"
    for copied in (pickle.loads(pickle.dumps(sol)), copy.deepcopy(sol)):
        assert np.array_equal(copied.evader_certificate.safe, sol.evader_certificate.safe)


def test_an_evader_certificate_never_meets_a_pursuer_win():
    for k in (0.56, 0.6, 0.62, 0.65, 0.7):
        game = kpdyn.Game(SQUARE, 1, k, capture_radius=0.05)
        pursuer = kpdyn.solve(game, evader="none").outcome == "pursuers"
        evader = kpdyn.solve(game, evader="grid").outcome == "evader"
        assert not (pursuer and evader), k


@pytest.mark.parametrize("n, r, low_at_least", [(3, 0.05, 0.39), (4, 0.05, 0.59), (4, 0.02, 0.65)])
def test_one_pursuer_brackets_with_a_capture_radius_are_narrow(n, r, low_at_least):
    b = kpdyn.critical_speed(kpdyn.regular_polygon(n), 1, capture_radius=r)
    assert b.low_certificate.kind == "safe set" and b.low >= low_at_least
    assert b.low <= b.high and b.width <= 0.03
    game = kpdyn.Game(kpdyn.regular_polygon(n), 1, b.low, capture_radius=r)
    assert check_safe_set(game, b.low_certificate).ok


def test_dynamic_verdicts_reuse_the_kinematic_evader_certificate():
    game = kpdyn.Game(SQUARE, 1, 0.55, capture_radius=0.05)
    sol = kpdyn.solve(game, limits=Limits(1.0))
    assert sol.outcome == "evader" and sol.evader_certificate.kind == "safe set"


def test_the_cruise_ladder_never_turns_a_slower_evader_win_into_a_verdict():
    # k = 0.63 has no grid certificate of its own, but 0.9 * 0.63 and lower do: a dynamic solve
    # at k = 0.63 must not report the slower cruise game's evader win
    game = kpdyn.Game(SQUARE, 1, 0.63, capture_radius=0.05)
    assert kpdyn.solve(game, evader="grid").outcome != "evader"
    assert kpdyn.solve(game.with_speed(0.63 * 0.9), evader="grid").outcome == "evader"
    assert kpdyn.solve(game, limits=Limits(0.5)).outcome != "evader"


def test_unknown_evader_method_is_refused():
    with pytest.raises(InvalidInputError, match="evader must be one of"):
        kpdyn.solve(kpdyn.Game(SQUARE, 1, 0.5), evader="grids")


def test_saved_grid_certificate_checks_and_a_tampered_one_fails(tmp_path, capsys):
    path = tmp_path / "s.json"
    assert main(["solve", "--layout", "regular:4", "--pursuers", "1", "--speed", "0.55", "--capture-radius",
                 "0.05", "--evader", "grid", "--save", str(path)]) == 0
    assert "verdict: evader" in capsys.readouterr().out
    assert main(["check", str(path)]) == 0
    assert "grid safe set re-checked" in capsys.readouterr().out
    sol = kpdyn.load(path)
    cert = sol.evader_certificate
    safe = cert.safe.copy()
    safe[0][~safe[0]] = True  # every unsafe state at anchor 0 claimed safe
    import dataclasses

    kpdyn.save(dataclasses.replace(sol, evader_certificate=dataclasses.replace(cert, safe=safe)), path)
    assert main(["check", str(path)]) == 1
    assert "FAILED" in capsys.readouterr().out
    data = json.loads(path.read_text())
    assert data["evader_certificate"]["kind"] == "safe set"


@pytest.mark.parametrize("value", ["0", "-0.1", "nan", "inf"])
def test_bad_cell_size_on_the_command_line_exits_2(value, capsys):
    code = main(["solve", "--layout", "regular:4", "--pursuers", "1", "--speed", "0.55", "--capture-radius",
                 "0.05", "--evader", "grid", "--cell-size", value])
    err = capsys.readouterr().err
    assert code == 2 and "--cell-size" in err and len(err.strip().splitlines()) == 1


def test_three_pursuers_on_the_grid_is_a_one_line_error(capsys):
    code = main(["solve", "--layout", "regular:6", "--pursuers", "3", "--speed", "0.1", "--evader", "grid"])
    err = capsys.readouterr().err
    assert code == 2 and "pursuers must be <= 2" in err

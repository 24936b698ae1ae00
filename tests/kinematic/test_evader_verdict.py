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
    # k = 0.61 lies inside the kinematic bracket [0.6084, 0.6114]: no grid certificate of its own,
    # but 0.9 * 0.61 has one. At a = 1000 the dynamic grid is not tried (a L / v_e^2 > 20) and the
    # ladder's slower cruise games must not lend their evader win to this game
    game = kpdyn.Game(SQUARE, 1, 0.61, capture_radius=0.05)
    assert kpdyn.solve(game, evader="grid").outcome != "evader"
    assert kpdyn.solve(game.with_speed(0.61 * 0.9), evader="grid").outcome == "evader"
    sol = kpdyn.solve(game, limits=Limits(1000.0), cruise_ladder=(1.0, 0.9))
    assert sol.outcome != "evader"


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


def test_an_evader_that_may_not_wait():
    with pytest.raises(InvalidInputError, match="evader_waits"):
        kpdyn.Game(SQUARE, 1, 0.5, evader_waits="no")
    waits = kpdyn.critical_speed(SQUARE, 1, capture_radius=0.05, tol=2e-3)
    hurried = kpdyn.critical_speed(SQUARE, 1, capture_radius=0.05, tol=2e-3, evader_waits=False)
    cert = hurried.low_certificate
    assert cert.kind == "safe set" and not cert.evader_waits and (cert.action[cert.safe] >= 0).all()
    assert hurried.low <= waits.low + 2e-3 and hurried.low <= hurried.high
    game = kpdyn.Game(SQUARE, 1, hurried.low, capture_radius=0.05, evader_waits=False)
    assert check_safe_set(game, cert).ok
    # a certificate in which the evader waits proves nothing about an evader that may not
    assert not check_safe_set(kpdyn.Game(SQUARE, 1, 0.5, capture_radius=0.05, evader_waits=False),
                              waits.low_certificate).ok
    # a strategy that beats a waiting evader beats one that may not wait
    sol = kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35))
    assert kpdyn.check_strategy(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35, evader_waits=False), sol.strategy).ok


def test_no_wait_round_trips_through_a_file(tmp_path):
    game = kpdyn.Game(SQUARE, 1, 0.45, capture_radius=0.05, evader_waits=False)
    sol = kpdyn.solve(game)
    assert sol.outcome == "evader"
    path = kpdyn.save(sol, tmp_path / "s.json")
    assert kpdyn.load(path).game.evader_waits is False
    assert main(["check", str(path)]) == 0


def test_grid_sweeps_are_reported_as_progress():
    seen = []
    sol = kpdyn.solve(kpdyn.Game(SQUARE, 1, 0.55, capture_radius=0.05), progress=lambda what, s: seen.append(what))
    assert sol.outcome == "evader"
    assert any(str(what).startswith("grid certificate sweep 1 (") for what in seen)

"""What a new user trips over (issue 12): one-line `InvalidInputError`s naming field and value."""

import math
import subprocess
import sys

import numpy as np
import pytest

import kpdyn
from kpdyn import InvalidInputError
from kpdyn.cli import main
from kpdyn.dynamic import Limits, verify
from kpdyn.kinematic import critical_speed
from kpdyn.kinematic import solve as kinematic_solve

P = kpdyn.regular_polygon(4)


@pytest.fixture(scope="module")
def game():
    return kpdyn.Game(P, 1, 0.75)


@pytest.mark.parametrize("tol", [0, -1e-3, math.nan, math.inf, 1, 1.5, "1e-9", True])
def test_solve_rejects_a_bad_tol(game, tol):
    with pytest.raises(InvalidInputError, match=r"^tol must be a number"):
        kinematic_solve(game, tol=tol)


@pytest.mark.parametrize("rounds", [0, -3, 2.5, True, "4"])
def test_solve_rejects_a_bad_max_rounds(game, rounds):
    with pytest.raises(InvalidInputError, match=r"^max_rounds must be an integer >= 1, got"):
        kinematic_solve(game, max_rounds=rounds)


def test_solve_accepts_numpy_numbers(game):
    assert kinematic_solve(game, tol=np.float64(1e-9), max_rounds=np.int64(4)).outcome == "pursuers"


@pytest.mark.parametrize("tol", [1, 2.0, 0, -1, math.nan, math.inf])
def test_critical_speed_rejects_a_bad_tol(tol):
    with pytest.raises(InvalidInputError, match=r"^tol must be a number in \(0, 1\)"):
        critical_speed(P, 1, tol=tol)


@pytest.mark.parametrize("make, field", [
    (lambda: kpdyn.Game(P, 1, "0.5"), "pursuer_speed"),
    (lambda: kpdyn.Game(P, 1, 0.5, "1"), "evader_speed"),
    (lambda: kpdyn.Game(P, 1, 0.5, capture_radius="0.1"), "capture_radius"),
    (lambda: kpdyn.Game(P, 1, True), "pursuer_speed"),
    (lambda: Limits("10"), "max_acceleration"),
    (lambda: Limits(10, "5"), "max_jerk"),
    (lambda: kpdyn.regular_polygon(5, "1"), "radius"),
])
def test_strings_and_booleans_are_not_numbers(make, field):
    with pytest.raises(InvalidInputError, match=rf"^{field} must be a number, got"):
        make()


def test_numbers_of_any_numeric_type_are_accepted():
    g = kpdyn.Game(P, np.int64(2), np.float32(0.5), 1, np.float64(0.1))
    assert type(g.pursuers) is int and g.pursuers == 2
    assert type(g.pursuer_speed) is float and g.capture_radius == pytest.approx(0.1)
    assert Limits(np.int32(10)).max_acceleration == 10.0
    assert kpdyn.regular_polygon(np.int32(5)).n == 5


@pytest.mark.parametrize("pursuers", [True, 2.0, 1.5, "2", np.float64(2), 0, np.int64(-1)])
def test_counts_must_be_integers(pursuers):
    with pytest.raises(InvalidInputError, match=r"^pursuers must be an integer >= 1, got"):
        kpdyn.Game(P, pursuers, 0.5)


@pytest.mark.parametrize("strategy", [None, "strategy", object()])
def test_verify_names_a_missing_strategy(game, strategy):
    with pytest.raises(InvalidInputError, match=r"^strategy must be a kpdyn Strategy"):
        verify(game, Limits(10.0), strategy)


def test_verify_accepts_a_solution_strategy(game):
    assert verify(game, Limits(1e4), kpdyn.solve(game).strategy).edges is not None


def _cli(*args):
    res = subprocess.run([sys.executable, "-m", "kpdyn.cli", *args], capture_output=True, text=True)
    return res.returncode, res.stdout, res.stderr


SQUARE = ["--layout", "regular:4", "--pursuers", "1"]


@pytest.mark.parametrize("args, message", [
    (["verify", *SQUARE, "--speed", "0.75", "--max-acceleration", "3", "--slack", "-1"],
     "--slack must be a number in (0, 1), got -1.0"),
    (["verify", *SQUARE, "--speed", "0.75", "--max-acceleration", "3", "--slack", "0"],
     "--slack must be a number in (0, 1), got 0.0"),
    (["verify", *SQUARE, "--speed", "0.75", "--max-acceleration", "3", "--slack", "nan"],
     "--slack must be a number in (0, 1), got nan"),
    (["solve", *SQUARE, "--speed", "-1"], "--speed must be finite and > 0, got -1.0"),
    (["solve", "--layout", "regular:4", "--pursuers", "0", "--speed", "1"],
     "--pursuers must be an integer >= 1, got 0"),
    (["solve", *SQUARE, "--speed", "1", "--capture-radius", "-1"], "--capture-radius must be finite and >= 0"),
    (["solve", *SQUARE, "--speed", "1", "--evader-speed", "0"], "--evader-speed must be finite and > 0"),
    (["critical-speed", *SQUARE, "--tol", "1"], "--tol must be a number in (0, 1), got 1.0"),
    (["critical-speed", *SQUARE, "--scan", "-1"], "--scan must be an integer >= 0, got -1"),
    (["solve", "--layout", "pentagon", "--pursuers", "1", "--speed", "0.5"],
     "use regular:N (e.g. regular:5) or a file of 'x y' lines"),
])
def test_cli_names_the_flag_in_one_line(args, message):
    code, out, err = _cli(*args)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and message in lines[0], err
    assert "Traceback" not in err


def test_cli_verify_exits_1_when_an_edge_fails(capsys):
    args = [*SQUARE, "--speed", "0.75", "--capture-radius", "0.02"]
    assert main(["verify", *args, "--max-acceleration", "2"]) == 1
    assert "first failure:" in capsys.readouterr().out
    assert main(["verify", *args, "--max-acceleration", "1e4"]) == 0


def test_cli_version():
    code, out, _ = _cli("--version")
    assert code == 0 and out.strip() == f"kpdyn {kpdyn.__version__}" == "kpdyn 0.2.0"

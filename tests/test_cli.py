import subprocess
import sys

import pytest

from kpdyn.cli import main


def run(*args):
    return subprocess.run([sys.executable, "-m", "kpdyn.cli", *args], capture_output=True, text=True)


def test_solve_prints_verdict(capsys):
    assert main(["solve", "--layout", "regular:4", "--pursuers", "3", "--speed", "0.05"]) == 0
    out = capsys.readouterr().out
    assert "verdict: pursuers" in out and "time:" in out


def test_full_synthesis_searches_every_anchor(capsys):
    args = ["solve", "--layout", "regular:5", "--pursuers", "2", "--speed", "0.32"]
    assert main(args) == 0 and main([*args, "--full-synthesis"]) == 0
    default, full = capsys.readouterr().out.split("verdict:")[1:]
    assert "pursuers" in default and "pursuers" in full


def test_critical_speed_prints_bracket(capsys):
    assert main(["critical-speed", "--layout", "regular:3", "--pursuers", "1", "--tol", "0.01"]) == 0
    out = capsys.readouterr().out
    assert "critical speed ratio k* in [0.500000," in out


@pytest.mark.parametrize("args, needle", [
    (["solve", "--layout", "regular:1", "--pursuers", "1", "--speed", "1"], "n must be"),
    (["solve", "--layout", "regular:4", "--pursuers", "0", "--speed", "1"], "pursuers"),
    (["solve", "--layout", "regular:4", "--pursuers", "1", "--speed", "-1"], "--speed"),
    (["solve", "--layout", "regular:4", "--pursuers", "1", "--speed", "nan"], "--speed"),
    (["solve", "--layout", "regular:4", "--pursuers", "1", "--speed", "1", "--capture-radius", "-1"],
     "--capture-radius"),
    (["solve", "--layout", "/nonexistent.txt", "--pursuers", "1", "--speed", "1"], "cannot read"),
    (["solve", "--layout", "regular:4", "--pursuers", "x", "--speed", "1"], "invalid int"),
    (["solve", "--layout", "regular:5", "--pursuers", "2", "--speed", "0.4", "--max-acceleration", "50",
      "--full-synthesis"], "--full-synthesis applies to the kinematic game only"),
    (["critical-speed", "--layout", "regular:5", "--pursuers", "2", "--max-acceleration", "50",
      "--projected-targets"], "--projected-targets applies to the kinematic game only"),
])
def test_bad_input_exits_2_with_one_line(args, needle):
    res = run(*args)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in res.stderr


@pytest.mark.parametrize("text, needle", [("0 0\n1 1 1\n", ":2:"), ("0 0\n0 0\n", "coincide"),
                                          ("0 0\n", "at least 2"), ("0 0\nnan 1\n", "not finite")])
def test_malformed_points_file(tmp_path, text, needle):
    f = tmp_path / "pts.txt"
    f.write_text(text)
    res = run("solve", "--layout", str(f), "--pursuers", "1", "--speed", "0.5")
    assert res.returncode == 2 and needle in res.stderr and "Traceback" not in res.stderr


def test_points_file_solves(tmp_path):
    f = tmp_path / "square.txt"
    f.write_text("# a square\n1 0\n0 1\n-1 0\n0 -1\n")
    res = run("solve", "--layout", str(f), "--pursuers", "3", "--speed", "0.05")
    assert res.returncode == 0 and "verdict: pursuers" in res.stdout


def test_dynamic_solve_and_verify(capsys):
    args = ["--layout", "regular:4", "--pursuers", "1", "--speed", "0.75", "--capture-radius", "0.02"]
    assert main(["solve", *args, "--max-acceleration", "1e4"]) == 0
    out = capsys.readouterr().out
    assert "max acceleration 10000" in out and "verdict: pursuers" in out
    assert main(["verify", *args, "--max-acceleration", "1e4"]) == 0
    assert "every edge and hold passes" in capsys.readouterr().out
    assert main(["verify", *args, "--max-acceleration", "2"]) == 1
    assert "first failure:" in capsys.readouterr().out


@pytest.mark.parametrize("args, needle", [
    (["solve", "--layout", "regular:4", "--pursuers", "1", "--speed", "1", "--max-acceleration", "-3"],
     "--max-acceleration"),
    (["verify", "--layout", "regular:4", "--pursuers", "1", "--speed", "0.8", "--max-acceleration", "3",
      "--max-jerk", "0"], "--max-jerk"),
    (["curve", "--layout", "regular:4", "--pursuers", "1", "--accelerations", "3,x"], "accelerations"),
    (["curve", "--layout", "regular:4", "--pursuers", "1", "--accelerations", "3,-1"], "accelerations"),
])
def test_dynamic_bad_input_exits_2(args, needle):
    res = run(*args)
    assert res.returncode == 2 and needle in res.stderr and "Traceback" not in res.stderr

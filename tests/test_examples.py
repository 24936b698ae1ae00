import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_reproduce_brackets_runs(capsys):
    load("01_reproduce_brackets").main(["--cases", "3:1,4:3", "--tol", "0.01"])
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 3 and out[1].split()[:2] == ["3", "1"]


def test_pentagon_strategy_example(capsys):
    sol = load("02_pentagon_strategy").main(["--speed", "0.32"])
    out = capsys.readouterr().out
    assert sol.outcome == "pursuers" and "independent check: ok=True" in out


def test_dynamic_speed_curve_example(capsys, tmp_path):
    out = tmp_path / "curve.png"
    curve = load("03_dynamic_speed_curve").main(["--n", "4", "--m", "1", "--accelerations", "50,1e4",
                                                  "--tol", "0.005", "--out", str(out)])
    assert out.stat().st_size > 1000
    assert curve.high[1] <= curve.high[0]  # never increases with acceleration
    assert "kinematic" in capsys.readouterr().out

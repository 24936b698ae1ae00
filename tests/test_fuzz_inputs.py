"""Bad inputs across the API and the CLI (issue 12): each one an `InvalidInputError` (API), or exit
code 2 with exactly one line on stderr and no traceback (CLI). Seeded, so the cases are fixed."""

import math
import random

import numpy as np
import pytest

import kpdyn
from kpdyn import InvalidInputError, Limits
from kpdyn.cli import main

P = kpdyn.regular_polygon(4)
GAME = kpdyn.Game(P, 1, 0.75)
BAD_REALS = [math.nan, math.inf, -math.inf, -1.0, "0.5", None, True, [1.0], 10 ** 400, np.array([1.0, 2.0])]
BAD_POSITIVE = BAD_REALS + [0, 0.0, -1e-300]
BAD_COUNTS = [0, -1, 1.5, "2", True, None, math.nan, np.float64(2.0)]
BAD_FRACTIONS = [0, 1, 1.5, -1e-3, math.nan, math.inf, "1e-3", None, True]


def _api_cases():
    cases = []
    for v in [None, "regular:5", 5, P.anchors]:
        cases.append(("Game.layout", lambda v=v: kpdyn.Game(v, 1, 0.5)))
    for v in BAD_COUNTS:
        cases.append(("Game.pursuers", lambda v=v: kpdyn.Game(P, v, 0.5)))
    for field in ("pursuer_speed", "evader_speed"):
        for v in BAD_POSITIVE:
            kw = {"pursuer_speed": 0.5, field: v}
            cases.append((f"Game.{field}", lambda kw=kw: kpdyn.Game(P, 1, **kw)))
    for v in BAD_REALS:
        cases.append(("Game.capture_radius", lambda v=v: kpdyn.Game(P, 1, 0.5, capture_radius=v)))
    for v in [[], [[0, 0]], [[0, 0], [0, 0]], [[0, math.nan], [1, 1]], [[0, math.inf], [1, 1]], "abc", None,
              [[1, 2, 3]], np.zeros((3, 3)), [[0, 0], [1e308, 1e308]], [["a", "b"], [1, 2]], np.zeros((1001, 2))]:
        cases.append(("Layout.anchors", lambda v=v: kpdyn.Layout(v)))
    for v in [0, 1, -5, 2.5, "5", True, None, 10 ** 9, math.nan]:
        cases.append(("regular_polygon.n", lambda v=v: kpdyn.regular_polygon(v)))
    for v in BAD_POSITIVE:
        cases.append(("regular_polygon.radius", lambda v=v: kpdyn.regular_polygon(5, v)))
    for limits in (None, Limits(10.0)):
        g = GAME if limits is None else kpdyn.Game(P, 1, 0.75, capture_radius=0.05)
        bad = {"tol": BAD_FRACTIONS, "max_rounds": BAD_COUNTS, "method": ["Paper", 1, None],
               "evader": ["grid2", None, 1], "h": [0, -1, math.nan, math.inf, "0.1"], "progress": ["yes", 5]}
        for key, values in bad.items():
            for v in values:
                cases.append((f"solve.{key}", lambda g=g, key=key, v=v, limits=limits:
                               kpdyn.solve(g, limits=limits, **{key: v})))
        for v in [None, P, "game"]:
            cases.append(("solve.game", lambda v=v, limits=limits: kpdyn.solve(v, limits=limits)))
        cases.append(("solve.pursuers", lambda limits=limits: kpdyn.solve(kpdyn.Game(P, 10 ** 9, 0.5), limits=limits)))
    for v in ["10", 10]:
        cases.append(("solve.limits", lambda v=v: kpdyn.solve(GAME, limits=v)))
    for v in [[], [0], [1.5], ["a"], 5, [math.nan]]:
        cases.append(("solve.cruise_ladder", lambda v=v: kpdyn.solve(GAME, limits=Limits(10.0), cruise_ladder=v)))
    cases.append(("solve.cruise_ladder", lambda: kpdyn.solve(GAME, cruise_ladder=[0.9])))
    for limits in (None, Limits(10.0)):
        bad = {"tol": BAD_FRACTIONS, "k_max": [0, -1, math.nan, math.inf, "2"], "scan": [-1, 1.5, "4"],
               "method": ["x"], "evader": ["x"], "h": [0, math.nan], "evader_speed": [0, math.nan, "1"],
               "capture_radius": [-1, math.nan], "max_rounds": [0, "4"], "progress": ["yes"]}
        for key, values in bad.items():
            for v in values:
                cases.append((f"critical_speed.{key}", lambda key=key, v=v, limits=limits:
                               kpdyn.critical_speed(P, 1, limits=limits, **{key: v})))
        for v in BAD_COUNTS + [10 ** 9]:
            cases.append(("critical_speed.pursuers", lambda v=v, limits=limits: kpdyn.critical_speed(P, v, limits=limits)))
        for v in [None, "regular:4", GAME]:
            cases.append(("critical_speed.layout", lambda v=v, limits=limits: kpdyn.critical_speed(v, 1, limits=limits)))
    for v in BAD_POSITIVE:
        cases.append(("Limits.max_acceleration", lambda v=v: Limits(v)))
    for v in [0, -1, math.nan, "1", math.inf]:
        cases.append(("Limits.max_jerk", lambda v=v: Limits(10.0, v)))
    for v in ["l2", None, 1]:
        cases.append(("Limits.norm", lambda v=v: Limits(10.0, norm=v)))
    return cases


MALFORMED = [b"", b"{", b"[]", b"null", b'{"version": 99}', b'{"format": "kpdyn", "version": 1}', b"\x00\xff\xfe",
             b'{"kind": "solution"}', b"0 0\n1 1\n", b'"text"', b'{"format": "kpdyn-certificate"}']
POINTS = ["", "0 0\n", "0 0\n0 0\n", "a b\n1 1\n", "0 0 0\n1 1\n", "0 nan\n1 1\n", "0 inf\n1 1\n", "1e400 0\n0 0\n",
          "0 0\n1e308 1e308\n", "".join(f"{i} 0\n" for i in range(1001)), "0 0\n1 x\n", "0,0,0\n"]


@pytest.mark.parametrize("what, call", _api_cases(), ids=lambda c: c if isinstance(c, str) else "")
def test_api_bad_input_is_an_invalid_input_error(what, call):
    with pytest.raises(InvalidInputError) as info:
        call()
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("i", range(len(MALFORMED)))
def test_load_of_a_malformed_file(tmp_path, i):
    f = tmp_path / "cert.json"
    f.write_bytes(MALFORMED[i])
    with pytest.raises(InvalidInputError):
        kpdyn.load(f)


def test_load_of_a_missing_file_or_a_folder(tmp_path):
    for path in (tmp_path / "absent.json", tmp_path):
        with pytest.raises(InvalidInputError):
            kpdyn.load(path)


def _cli_cases(tmp):
    base = ["solve", "--layout", "regular:4", "--pursuers", "1", "--speed", "0.75"]
    numbers = ["nan", "inf", "-inf", "-1", "abc", "1e400", "", "0x"]
    cases = []
    for flag in ("--speed", "--evader-speed"):
        for v in numbers + ["0"]:
            args = list(base)
            if flag in args:
                args[args.index(flag) + 1] = v
            else:
                args += [flag, v]
            cases.append(args)
    for v in ["0", "-1", "1.5", "abc", "1000000000", "99999999999999999999", ""]:
        cases.append(base[:3] + ["--pursuers", v, "--speed", "0.75"])
    for v in ["-1", "nan", "inf", "x"]:
        cases.append(base + ["--capture-radius", v])
    for v in ["0", "-1", "nan", "inf"]:
        cases.append(base + ["--cell-size", v])
    for v in ["0", "-1", "nan", "inf", "abc"]:
        cases.append(base + ["--max-acceleration", v])
    for v in ["regular:0", "regular:x", "regular:", "regular:1e9", "regular:-3", "regular:100000", "pentagon",
              str(tmp / "absent.txt"), str(tmp)]:
        cases.append(["solve", "--layout", v, "--pursuers", "1", "--speed", "0.75"])
    for i, text in enumerate(POINTS):
        f = tmp / f"points{i}.txt"
        f.write_text(text)
        cases.append(["solve", "--layout", str(f), "--pursuers", "1", "--speed", "0.75"])
    binary = tmp / "binary.txt"
    binary.write_bytes(b"\x00\xff\xfe\n\x80")
    cases.append(["solve", "--layout", str(binary), "--pursuers", "1", "--speed", "0.75"])
    cases += [base + ["--method", "Paper"], base + ["--evader", "x"], base + ["--bogus"], ["solve"], [],
              ["nonsense"]]
    crit = ["critical-speed", "--layout", "regular:4", "--pursuers", "1"]
    for v in ["0", "1", "-1", "nan", "inf", "x"]:
        cases.append(crit + ["--tol", v])
    for v in ["-1", "x", "1.5"]:
        cases.append(crit + ["--scan", v])
    cases.append(["critical-speed", "--layout", "regular:4", "--pursuers", "30"])
    ver = ["verify", "--layout", "regular:4", "--pursuers", "1", "--speed", "0.75", "--max-acceleration", "10"]
    for v in ["-1", "0", "nan", "2"]:
        cases.append(ver + ["--slack", v])
    for v in ["-1", "0", "nan"]:
        cases.append(ver + ["--max-jerk", v])
    cases.append(ver[:-2] + ["--max-acceleration", "-1"])
    curve = ["curve", "--layout", "regular:4", "--pursuers", "1"]
    for v in ["", "a,b", "1,-1", "nan", "inf", "0"]:
        cases.append(curve + ["--accelerations", v])
    cases.append(curve + ["--accelerations", "10", "--tol", "0"])
    for i, data in enumerate(MALFORMED):
        f = tmp / f"cert{i}.json"
        f.write_bytes(data)
        cases.append(["check", str(f)])
    cases += [["check", str(tmp / "absent.json")], ["check", str(tmp)]]
    return cases


def test_cli_bad_input_exits_2_with_one_line(tmp_path, capsys):
    cases = _cli_cases(tmp_path)
    random.Random(12).shuffle(cases)  # order-independent
    failures = []
    for args in cases:
        try:
            code = main(args)
        except SystemExit as exc:  # argparse's own errors
            code = exc.code
        except Exception as exc:  # noqa: BLE001 - a traceback is what this test looks for
            failures.append((args, f"raised {type(exc).__name__}: {exc}"))
            continue
        err = capsys.readouterr().err
        lines = err.strip().splitlines()
        if code != 2 or len(lines) != 1 or "Traceback" in err:
            failures.append((args, code, err))
    assert not failures, failures
    assert len(cases) >= 100


def test_at_least_200_bad_inputs(tmp_path):
    assert len(_api_cases()) + len(MALFORMED) + 2 + len(_cli_cases(tmp_path)) >= 200

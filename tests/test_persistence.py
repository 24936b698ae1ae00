"""Result objects pickle and deep-copy; certificates save, load and re-check (issue 12)."""

import copy
import dataclasses
import pickle

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic import Limits, critical_speed_curve, verify
from kpdyn.simulate import RandomEvader, simulate


@pytest.fixture(scope="module")
def square():
    return kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.75))


@pytest.fixture(scope="module")
def undecided():
    return kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35))


@pytest.fixture(scope="module")
def evader():
    return kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 1, 0.5))


@pytest.fixture(scope="module")
def dynamic():
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.75, capture_radius=0.02)
    return kpdyn.solve(game, limits=Limits(1e4))


def _results(square, undecided, evader, dynamic):
    bracket = kpdyn.critical_speed(kpdyn.regular_polygon(4), 1, tol=1e-2)
    curve = critical_speed_curve(kpdyn.regular_polygon(4), 1, [1e4], tol=1e-2)
    timeline = simulate(square.game, square.strategy, RandomEvader(seed=1), start_anchor=0, max_passes=5)
    dyn_timeline = simulate(dynamic.game, dynamic.strategy, RandomEvader(seed=1), start_anchor=0, max_passes=5,
                            limits=dynamic.limits)
    return {"solution": square, "undecided": undecided, "evader solution": evader, "dynamic solution": dynamic,
            "strategy": square.strategy, "node": square.strategy.nodes[0], "check report": square.check,
            "evader certificate": evader.evader_certificate, "speed bracket": bracket,
            "limits": Limits(3.0, 2.0, "box"), "verify report": verify(square.game, Limits(10.0), square.strategy),
            "dynamic check report": dynamic.check, "speed curve": curve, "timeline": timeline,
            "dynamic timeline": dyn_timeline, "layout": square.game.layout, "game": square.game}


@pytest.fixture(scope="module")
def results(square, undecided, evader, dynamic):
    return _results(square, undecided, evader, dynamic)


@pytest.mark.parametrize("copier", [lambda x: pickle.loads(pickle.dumps(x)), copy.deepcopy],
                         ids=["pickle", "deepcopy"])
def test_every_result_object_copies(results, copier):
    for name, obj in results.items():
        twin = copier(obj)
        assert type(twin) is type(obj), name


@pytest.mark.parametrize("copier", [lambda x: pickle.loads(pickle.dumps(x)), copy.deepcopy],
                         ids=["pickle", "deepcopy"])
def test_copied_strategy_stays_read_only_and_checks(square, copier):
    twin = copier(square)
    node = twin.strategy.nodes[0]
    assert not node.positions.flags.writeable and not twin.strategy.hub.flags.writeable
    assert not twin.game.layout.anchors.flags.writeable
    with pytest.raises(TypeError):
        node.responses[0] = 1
    assert dict(node.responses) == dict(square.strategy.nodes[0].responses)
    assert kpdyn.check_strategy(twin.game, twin.strategy).ok


def test_copied_timeline_samples_the_same(results):
    tl = results["timeline"]
    twin = pickle.loads(pickle.dumps(tl))
    times = np.linspace(0, tl.end_time, 7)
    for a, b in zip(tl.sample(times), twin.sample(times)):
        np.testing.assert_array_equal(a, b)


def test_responses_accept_any_mapping_and_stay_read_only():
    from types import MappingProxyType

    from kpdyn.kinematic.strategy import Responses, StrategyNode

    node = StrategyNode(0, [[0.0, 0.0]], 1, 0, MappingProxyType({1: 2}))
    assert isinstance(node.responses, Responses) and node.responses == {1: 2}
    with pytest.raises(AttributeError):
        node.responses._items = {}


# --- save / load / check ---------------------------------------------------------------------------

import json  # noqa: E402

from kpdyn.cli import main  # noqa: E402
from kpdyn.errors import CertificateFileError  # noqa: E402
from kpdyn.persistence import (decode_array, decode_bits, encode_array, encode_bits, loads, read,  # noqa: E402
                               register_certificate)
from kpdyn.recheck import Check, recheck, register_check  # noqa: E402


@pytest.fixture(scope="module")
def pentagon_two():
    return kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35))


@pytest.fixture(scope="module")
def partial():
    """Undecided, with a checked strategy that wins from its own nodes (no hub; formations only, as
    the moving-guard grid strategy wins here in one round)."""
    return kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(6), 2, 0.52), max_rounds=1, method="formations")


@pytest.fixture(scope="module")
def cruising():
    """A dynamic win of the game at k = 0.9 whose strategy was certified at the cruise speed 0.81:
    the check must run at 0.81, the speed cap the strategy records."""
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.9, capture_radius=0.02)
    sol = kpdyn.solve(game.with_speed(0.81), limits=Limits(50.0))
    assert sol.outcome == "pursuers"
    return dataclasses.replace(sol, game=game, stats={**sol.stats, "cruise speed": 0.81})


def _same_strategy(a, b):
    assert len(a.nodes) == len(b.nodes) and (a.hub is None) == (b.hub is None)
    for x, y in zip(a.nodes, b.nodes):
        assert (x.anchor, x.rank, x.reposition) == (y.anchor, y.rank, y.reposition)
        assert dict(x.responses) == dict(y.responses)
        np.testing.assert_array_equal(x.positions, y.positions)
    if a.hub is not None:
        np.testing.assert_array_equal(a.hub, b.hub)


def _same_solution(a, b):
    assert (a.outcome, a.method, a.message) == (b.outcome, b.method, b.message)
    np.testing.assert_array_equal(a.game.layout.anchors, b.game.layout.anchors)
    assert a.game.layout.name == b.game.layout.name
    assert (a.game.pursuers, a.game.pursuer_speed, a.game.evader_speed, a.game.capture_radius) == \
        (b.game.pursuers, b.game.pursuer_speed, b.game.evader_speed, b.game.capture_radius)
    assert a.limits == b.limits and a.evader_certificate == b.evader_certificate and a.check == b.check
    assert a.stats == b.stats
    if a.strategy is None:
        assert b.strategy is None
    else:
        _same_strategy(a.strategy, b.strategy)


def _check_cli(path, capsys):
    code = main(["check", str(path)])
    return code, capsys.readouterr()


@pytest.mark.parametrize("name", ["pentagon_two", "undecided_empty", "partial", "evader", "dynamic", "cruising"])
def test_solution_round_trip_and_check(name, request, tmp_path, capsys):
    sol = request.getfixturevalue(name) if name != "undecided_empty" else \
        kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(6), 2, 0.5))
    path = kpdyn.save(sol, tmp_path / "s.json")
    back = kpdyn.load(path)
    _same_solution(sol, back)
    assert json.loads(sol.to_json()) == json.loads(path.read_text())
    assert back.wins_from == sol.wins_from and back.node_anchors == sol.node_anchors and back.success == sol.success
    code, out = _check_cli(path, capsys)
    assert code == 0, out.out
    lines = out.out.strip().splitlines()
    assert lines[-1] == "verified" and all(": ok: " in line for line in lines[1:-1])


def test_the_kinds_of_solution_saved(pentagon_two, evader, partial, dynamic):
    assert pentagon_two.outcome == "pursuers" and pentagon_two.strategy.hub is not None
    assert evader.outcome == "evader" and partial.outcome == "undecided" and partial.node_anchors
    assert partial.wins_from == () and pentagon_two.wins_from == tuple(range(5))  # a hub: every start
    assert dynamic.outcome == "pursuers" and dynamic.limits is not None


def test_dynamic_check_runs_at_the_cruise_speed(cruising, tmp_path, capsys):
    assert cruising.stats["cruise speed"] == pytest.approx(0.81)
    assert cruising.strategy.caps.speed == pytest.approx(0.81) and cruising.strategy.caps.acceleration == 50.0
    path = kpdyn.save(cruising, tmp_path / "c.json")
    data = json.loads(path.read_text())
    assert data["cruise_speed"] == pytest.approx(0.81) and data["strategy"]["caps"]["speed"] == pytest.approx(0.81)
    code, out = _check_cli(path, capsys)
    assert code == 0 and "the pursuers cap themselves at speed 0.81" in out.out
    data["strategy"]["caps"]["speed"] = 0.95  # faster than the game allows
    path.write_text(json.dumps(data))
    code, out = _check_cli(path, capsys)
    assert code == 1 and "faster than the pursuer speed 0.9" in out.out and out.out.strip().endswith("NOT verified")


def test_old_files_without_caps_use_the_cruise_speed(cruising, tmp_path, capsys):
    path = kpdyn.save(cruising, tmp_path / "c.json")
    data = json.loads(path.read_text())
    del data["strategy"]["caps"]
    path.write_text(json.dumps(data))
    assert kpdyn.load(path).strategy.caps.speed == pytest.approx(0.81)
    code, out = _check_cli(path, capsys)
    assert code == 0, out.out


def _tamper(path, change):
    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data))


def _move_a_node(data):
    node = next(nd for nd in data["strategy"]["nodes"] if nd["responses"])
    node["positions"][0] = [p + 0.3 for p in node["positions"][0]]


@pytest.mark.parametrize("name, change, needle", [
    ("pentagon_two", _move_a_node, "strategy: FAILED"),
    ("dynamic", lambda d: d["strategy"]["nodes"][0]["positions"].__setitem__(0, [0.5, 0.5]), "strategy: FAILED"),
    ("pentagon_two", lambda d: d["strategy"].__setitem__("hub", None), "hub: FAILED"),
    ("pentagon_two", lambda d: d["game"].__setitem__("pursuer_speed", 0.3), "FAILED"),
    ("evader", lambda d: d["evader_certificate"]["data"].__setitem__("speed_bound", 0.95),
     "stored certificate: FAILED"),
    ("evader", lambda d: d["game"].__setitem__("pursuer_speed", 0.85), "evader certificate: FAILED"),
    ("evader", lambda d: d.__setitem__("evader_certificate", None), "evader certificate: FAILED"),
])
def test_a_tampered_file_fails_check(name, change, needle, request, tmp_path, capsys):
    path = kpdyn.save(request.getfixturevalue(name), tmp_path / "t.json")
    _tamper(path, change)
    code, out = _check_cli(path, capsys)
    assert code == 1 and needle in out.out and out.out.strip().endswith("NOT verified"), out.out


def test_cli_solve_save_then_check(tmp_path, capsys):
    path = tmp_path / "s.json"
    assert main(["solve", "--layout", "regular:5", "--pursuers", "2", "--speed", "0.35", "--save", str(path)]) == 0
    assert f"saved: {path}" in capsys.readouterr().out
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "strategy: ok:" in out and "kinematic game" in out


def test_strategy_and_certificate_files(pentagon_two, evader, dynamic, tmp_path, capsys):
    path = kpdyn.save(pentagon_two.strategy, tmp_path / "st.json", game=pentagon_two.game)
    _same_strategy(pentagon_two.strategy, kpdyn.load(path))
    assert read(path).kind == "strategy" and _check_cli(path, capsys)[0] == 0
    path = kpdyn.save(dynamic.strategy, tmp_path / "dy.json", game=dynamic.game, limits=dynamic.limits)
    assert read(path).limits == dynamic.limits and _check_cli(path, capsys)[0] == 0
    path = kpdyn.save(evader.evader_certificate, tmp_path / "ev.json", game=evader.game)
    assert kpdyn.load(path) == evader.evader_certificate and _check_cli(path, capsys)[0] == 0
    with pytest.raises(kpdyn.InvalidInputError, match="game must be the kpdyn.Game"):
        kpdyn.save(pentagon_two.strategy, tmp_path / "x.json")
    with pytest.raises(kpdyn.InvalidInputError, match="no registered kind"):
        kpdyn.save(object(), tmp_path / "x.json", game=evader.game)


def _field(*keys):
    def change(data):
        target = data
        for k in keys[:-2]:
            target = target[k]
        target[keys[-2]] = keys[-1]
    return change


@pytest.mark.parametrize("change, needle", [
    (_field("format", "zip"), "format must be 'kpdyn-certificate'"),
    (_field("version", 2), "version must be 1"),
    (lambda d: d.pop("version"), "version is missing"),
    (_field("kind", "bracket"), "kind must be one of"),
    (lambda d: d.pop("game"), "game is missing"),
    (lambda d: d["game"].pop("pursuers"), "game: pursuers is missing"),
    (_field("game", "pursuers", 0), "game: pursuers must be an integer >= 1, got 0"),
    (_field("game", "pursuers", "2"), "game: pursuers must be an integer, got '2'"),
    (_field("game", "pursuer_speed", "0.35"), "game: pursuer_speed must be a number, got '0.35'"),
    (_field("game", "anchors", [[0, 0]]), "game: anchors must hold at least 2 points"),
    (_field("limits", {"max_acceleration": -1, "max_jerk": None, "norm": "euclidean"}),
     "limits: max_acceleration must be finite and > 0"),
    (_field("outcome", "draw"), "outcome must be one of"),
    (_field("strategy", "nodes", 0, "positions", [[1, 2, 3]]), "strategy.nodes[0]: positions must be a list of [x, y]"),
    (_field("strategy", "nodes", 0, "positions", [[1, 2]]), "strategy.nodes[0]: positions must have shape (2, 2)"),
    (_field("game", "anchors", [[0, 0], [1]]), "game: anchors must be a list of [x, y] number pairs"),
    (_field("timings", {"check": "fast"}), "timings must map names to seconds"),
    (_field("strategy", "nodes", 1, "anchor", 9), "strategy.nodes[1]: anchor must be in [0, 5), got 9"),
    (lambda d: d["strategy"]["nodes"][2].pop("rank"), "strategy.nodes[2]: rank is missing"),
    (_field("strategy", "nodes", 0, "responses", {"x": 1}), "strategy.nodes[0]: responses must map target anchors"),
    (_field("strategy", "hub", "here"), "strategy: hub must be a list or null"),
    (_field("evader_certificate", {"kind": "grid", "data": {}}), "evader_certificate: kind 'grid' is not a registered"),
    (_field("cruise_speed", 5.0), "cruise_speed must be in (0, pursuer_speed"),
])
def test_malformed_file_names_file_and_field(pentagon_two, tmp_path, capsys, change, needle):
    path = kpdyn.save(pentagon_two, tmp_path / "bad.json")
    _tamper(path, change)
    with pytest.raises(CertificateFileError) as err:
        kpdyn.load(path)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and needle in message and "\n" not in message
    code, out = _check_cli(path, capsys)
    assert code == 2 and needle in out.err and len(out.err.strip().splitlines()) == 1


@pytest.mark.parametrize("text, needle", [("{", r"not JSON \(line 1"), ("[1, 2]", "must be a JSON object"),
                                          ("", "not JSON")])
def test_not_a_certificate(tmp_path, text, needle):
    path = tmp_path / "x.json"
    path.write_text(text)
    with pytest.raises(CertificateFileError, match=needle):
        kpdyn.load(path)


def test_missing_file_exits_2(tmp_path, capsys):
    code, out = _check_cli(tmp_path / "none.json", capsys)
    assert code == 2 and "cannot read certificate file" in out.err


# --- the evader-certificate extension point --------------------------------------------------------

class _GridCertificate:
    """A stand-in for a grid safe-set certificate: a boolean safe set and a float value grid."""

    def __init__(self, safe, values):
        self.safe, self.values = safe, values


def test_a_new_certificate_kind_registers_without_editing_persistence(evader, tmp_path, capsys):
    rng = np.random.default_rng(0)
    cert = _GridCertificate(rng.random((5, 7, 3)) > 0.5, rng.random((4, 3)).astype(np.float32))
    register_certificate("test-grid", _GridCertificate,
                         lambda c: {"safe": encode_bits(c.safe), "values": encode_array(c.values)},
                         lambda d: _GridCertificate(decode_bits(d["safe"]), decode_array(d["values"])))
    register_check("test-grid", lambda game, c: [Check("grid", bool(c.safe.any()), "some cell is safe")])
    path = kpdyn.save(cert, tmp_path / "g.json", game=evader.game)
    back = kpdyn.load(path)
    np.testing.assert_array_equal(back.safe, cert.safe)
    np.testing.assert_array_equal(back.values, cert.values)
    assert back.values.dtype == np.float32 and not back.safe.flags.writeable
    assert recheck(read(path)).ok and _check_cli(path, capsys)[0] == 0
    _tamper(path, lambda d: d["evader_certificate"]["data"]["safe"].__setitem__("shape", [5, 7, 4]))
    with pytest.raises(CertificateFileError, match=r"evader_certificate.data: bits holds 14 bytes, shape \[5, 7, 4\]"):
        kpdyn.load(path)
    path = kpdyn.save(cert, tmp_path / "g.json", game=evader.game)
    _tamper(path, lambda d: d["evader_certificate"]["data"].pop("values"))
    with pytest.raises(CertificateFileError, match="evader_certificate.data: values is missing"):
        kpdyn.load(path)


@pytest.mark.parametrize("a", [np.arange(6, dtype=">i4").reshape(2, 3), np.zeros((0, 2)), np.array(True),
                               np.linspace(0, 1, 5, dtype=np.float64)])
def test_array_codecs_round_trip(a):
    back = decode_array(json.loads(json.dumps(encode_array(a))))
    assert back.shape == a.shape and back.dtype.kind == a.dtype.kind
    np.testing.assert_array_equal(back, a)


def test_loads_is_strict_json(square):
    text = square.to_json()
    assert "NaN" not in text and "Infinity" not in text
    assert loads(text).value.outcome == "pursuers"


def test_box_and_jerk_limits_are_rechecked(dynamic, tmp_path, capsys):
    # a box bound allows every Euclidean motion: the strategy holds
    path = kpdyn.save(dynamic.strategy, tmp_path / "box.json", game=dynamic.game, limits=Limits(1e4, norm="box"))
    code, out = _check_cli(path, capsys)
    assert code == 0, out.out
    # a double-integrator strategy switches acceleration at once: no jerk bound allows it
    path = kpdyn.save(dynamic.strategy, tmp_path / "jerk.json", game=dynamic.game, limits=Limits(1e4, max_jerk=1e6))
    code, out = _check_cli(path, capsys)
    assert code == 1 and "needs jerk without bound" in out.out
    with pytest.raises(kpdyn.InvalidInputError, match="limits must be a kpdyn.dynamic.Limits or None"):
        kpdyn.save(dynamic.strategy, tmp_path / "x.json", game=dynamic.game, limits=1e4)


def test_a_jerk_limited_solution_keeps_its_jerk_cap_on_disk(tmp_path, capsys):
    """The jerk cap is part of the certificate: lost on disk, `kpdyn check` would refuse the strategy."""
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 1.3, capture_radius=0.05)
    sol = kpdyn.solve(game, limits=Limits(5.0, max_jerk=50.0), evader="none")
    assert sol.outcome == "pursuers" and sol.strategy.caps.jerk == 50.0
    path = kpdyn.save(sol, tmp_path / "jerk.json")
    assert kpdyn.load(path).strategy.caps == sol.strategy.caps
    code, out = _check_cli(path, capsys)
    assert code == 0, out.out

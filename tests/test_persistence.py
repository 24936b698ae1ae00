"""Result objects pickle and deep-copy; certificates save, load and re-check (issue 12)."""

import copy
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

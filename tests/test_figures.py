"""kpdyn.plotting.figures and kpdyn.animation: every figure draws what it says, on Agg."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import kpdyn
from kpdyn.animation import animate
from kpdyn.kinematic.formations import cut_lanes, formation_for_lanes
from kpdyn.plotting import (formation_regions, plot_formation, plot_layout, plot_regions, plot_strategy,
                            plot_timeline, plot_transition)
from kpdyn.plotting.figures import _clip
from kpdyn.simulate import GreedyEvader, simulate

matplotlib = pytest.importorskip("matplotlib")
from matplotlib.figure import Figure  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def pentagon():
    game = kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.35)
    return game, kpdyn.solve(game).strategy


def gids(fig, gid):
    ax = fig.axes[0]
    return [a for a in list(ax.patches) + list(ax.lines) + list(ax.collections) if a.get_gid() == gid]


def test_layout_numbers_anchors_and_draws_lanes(pentagon):
    game, _ = pentagon
    fig = plot_layout(game.layout)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    assert sorted(t.get_text() for t in ax.texts) == ["0", "1", "2", "3", "4"]
    (lanes,) = gids(fig, "lanes")
    assert len(lanes.get_segments()) == 10  # each unordered pair once
    assert len(plot_layout(game, lanes=False).axes[0].collections) == 0


def test_regions_one_polygon_per_lane(pentagon):
    game, _ = pentagon
    assert len(gids(plot_regions(game), "region")) == 20
    lanes = game.layout.lanes_from(3)
    fig = plot_regions(game, lanes)
    polys = gids(fig, "region")
    assert len(polys) == 4
    for poly, lane in zip(polys, lanes):  # the polygon holds the lane's source and target
        path = poly.get_path().transformed(poly.get_patch_transform())
        assert path.contains_point(game.layout.anchors[lane.target])


def test_formation_draws_one_circle_per_pursuer(pentagon):
    game, strategy = pentagon
    three = kpdyn.Game(kpdyn.regular_polygon(7), 3, 0.3)
    f = formation_for_lanes(three, cut_lanes(three, {0, 1, 2}))
    for g, formation, m in [(game, strategy.hub, 2), (three, f, 3)]:
        fig = plot_formation(g, formation)
        assert isinstance(fig, Figure)
        circles = gids(fig, "pursuer")
        assert len(circles) == m
        assert np.allclose(sorted(tuple(c.center) for c in circles), sorted(map(tuple, np.asarray(
            formation.positions if hasattr(formation, "positions") else formation))))
    assert len(gids(plot_formation(three, f), "group")) >= 1


def test_formation_regions_contain_blocking_points():
    game = kpdyn.Game(kpdyn.regular_polygon(4), 1, 0.8)
    from kpdyn.kinematic.formations import single_anchor_lanes

    f = formation_for_lanes(game, single_anchor_lanes(game, 0))
    (poly,) = formation_regions(game, f)
    assert len(poly) >= 3
    from matplotlib.path import Path as MplPath

    assert MplPath(poly).contains_point(game.layout.anchors[0] * 0.9)  # near the apex, inside every cone
    assert not MplPath(poly).contains_point(-game.layout.anchors[0])


def test_clip_of_two_squares():
    a = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    out = _clip(a, a + 1.0)
    x, y = out[:, 0], out[:, 1]
    area = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    assert area == pytest.approx(1.0)
    assert len(_clip(a, a + 5.0)) == 0


def test_transition_arrows_and_shape_check(pentagon):
    game, strategy = pentagon
    start = next(nd for nd in strategy.nodes if nd.reposition is not None)
    target = strategy.nodes[start.reposition].positions
    fig = plot_transition(start.positions, target)
    moved = int((np.hypot(*(target - start.positions).T) > 0).sum())
    assert len(gids(fig, "transition")) == moved >= 1
    assert len(gids(fig, "start")) == len(gids(fig, "target")) == 2
    with pytest.raises(kpdyn.InvalidInputError):
        plot_transition(start.positions, target[:1])


def test_strategy_arrows_at_an_anchor(pentagon):
    game, strategy = pentagon
    fig = plot_strategy(game, strategy, anchor=0)
    nodes = [nd for nd in strategy.nodes if nd.anchor == 0]
    assert len(gids(fig, "node")) == len(nodes)
    assert len(gids(fig, "reposition")) >= len(nodes)
    assert len(gids(fig, "hub")) == 2
    assert len(gids(plot_strategy(game, strategy), "node")) == len(strategy.nodes)


def test_timeline_paths_and_capture(pentagon):
    game, strategy = pentagon
    tl = simulate(game, strategy, GreedyEvader(), start_anchor=2)
    fig = plot_timeline(tl)
    paths = gids(fig, "path")
    assert len(paths) == game.pursuers + 1
    assert len(gids(fig, "capture")) == 1
    times = np.linspace(0, tl.end_time, 50)
    assert len(gids(plot_timeline(tl, times), "path")[0].get_xdata()) == 50


def test_animation_writes_a_gif(pentagon, tmp_path):
    game, strategy = pentagon
    tl = simulate(game, strategy, GreedyEvader(), start_anchor=2)
    out = animate(game, tl, tmp_path / "game.gif", fps=5, max_frames=8, dpi=40)
    assert out.stat().st_size > 1000
    from PIL import Image

    with Image.open(out) as im:
        assert im.n_frames >= 2
    with pytest.raises(kpdyn.InvalidInputError, match="gif"):
        animate(game, tl, tmp_path / "game.avi")


def test_paper_figures_example_writes_pngs(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("ex04", ROOT / "examples" / "04_paper_figures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    names = module.main(["--out", str(tmp_path), "--cases", "regular:5"])
    assert names == ["figure1.png", "formations_regular5_2.png"]
    assert all((tmp_path / n).stat().st_size > 10_000 for n in names)
    out = capsys.readouterr().out
    assert "hub [[-0.588, -0.191], [0.588, -0.191]]" in out and "[[-0.656, 0.076], [0.656, 0.076]]" in out


def test_strategy_title_legend_and_ball(pentagon):
    game, strategy = pentagon
    fig = plot_strategy(game, strategy, anchor=0)
    ax = fig.axes[0]
    assert "regular:5, m = 2, k = v_p/v_e = 0.35, r = 0" in ax.get_title()
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "hub" in texts and "anchor" in texts and "ball (resting at anchor 0)" in texts
    (ball,) = gids(fig, "ball")
    (anchors,) = gids(fig, "anchors")
    assert ball.get_marker() != anchors.get_marker()  # the ball is never drawn like an anchor
    assert not gids(plot_strategy(game, strategy), "ball")  # every anchor: no single resting ball


def test_formation_names_its_pursuers_in_the_legend(pentagon):
    game, _ = pentagon
    f = formation_for_lanes(game, cut_lanes(game, {2, 3}))
    fig = plot_formation(game, f, legend="hub")
    assert "hub" in [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


def test_animation_frames_carry_title_and_legend(pentagon, tmp_path, monkeypatch):
    from matplotlib.animation import FuncAnimation

    game, strategy = pentagon
    tl = simulate(game, strategy, GreedyEvader(), start_anchor=2)
    seen = []
    original = FuncAnimation.save

    def save(self, *args, **kwargs):
        seen.append(self._fig)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(FuncAnimation, "save", save)
    animate(game, tl, tmp_path / "game.gif", fps=5, max_frames=4, dpi=40)
    ax = seen[0].axes[0]
    assert "m = 2" in ax.get_title() and "k = v_p/v_e = 0.35" in ax.get_title()
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[:3] == ["ball", "pursuer 0", "pursuer 1"] and "anchor" in texts
    ball = next(line for line in ax.lines if line.get_label() == "ball")
    assert ball.get_marker() == "*"

"""Animations of simulated games: `animate(game, timeline, path)` writes a GIF (or an MP4).

matplotlib (and pillow, which it ships with) are imported only inside `animate`.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from .errors import InvalidInputError, KpdynError

__all__ = ["animate"]


def animate(game, timeline, path, fps: int = 20, *, speed: float = 1.0, max_frames: int = 600, dpi: int = 80,
            trail: float = 1.5) -> Path:
    """Write `timeline` (a `kpdyn.simulate.Timeline` of `game`) as an animation to `path`.

    `.gif` uses pillow (matplotlib's `PillowWriter`); `.mp4` needs `ffmpeg` on the PATH. `speed`
    is game time units per second of video; at most `max_frames` frames are drawn (the time step
    grows if the game is longer). Pursuers are coloured circles (radius at least the capture
    radius), the ball a red star (anchors are black dots), each with a trail of the last `trail`
    time units; the title states layout, m, k, r and the time, the legend names every mark.
    Returns the path.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise InvalidInputError(f"path must end in .gif or .mp4, got {str(path)!r}")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise KpdynError(f"cannot write {str(path)!r}: MP4 needs ffmpeg on the PATH, and none was found "
                         f"(write a .gif instead, or install ffmpeg)")
    for name, value in (("fps", fps), ("max_frames", max_frames), ("dpi", dpi)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise InvalidInputError(f"{name} must be an integer >= 1, got {value!r}")
    if not (np.isfinite(speed) and speed > 0):
        raise InvalidInputError(f"speed must be finite and > 0, got {speed!r}")

    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle

    from .plotting.figures import _BALL, _pursuer_radius, game_title, plot_layout

    end = timeline.end_time
    count = int(min(max_frames, max(2, np.ceil(end / speed * fps) + 1)))
    times = np.linspace(0.0, end, count)
    ball, pursuers = timeline.sample(times)
    fig = Figure(figsize=(6.6, 5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    plot_layout(game.layout, ax)
    rad = _pursuer_radius(game)
    circles = [ax.add_patch(Circle(pursuers[0, j], rad, fc=f"C{j % 10}", ec="k", zorder=7))
               for j in range(game.pursuers)]
    trails = [ax.plot([], [], "-", color=f"C{j % 10}", lw=1)[0] for j in range(game.pursuers)]
    (ball_dot,) = ax.plot(*ball[0], zorder=8, label="ball", **_BALL)
    (ball_trail,) = ax.plot([], [], "-", color="tab:red", lw=1)
    for j in range(game.pursuers):
        ax.plot([], [], "o", color=f"C{j % 10}", mec="k", ms=8, label=f"pursuer {j}")
    ax.plot([], [], "o", color="k", ms=5, label="anchor")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, frameon=False)
    fig.subplots_adjust(left=0.08, right=0.76, top=0.88, bottom=0.08)
    head = game_title(game)
    title = ax.set_title(head, fontsize=8)
    dt = times[1] - times[0] if count > 1 else 1.0
    keep = max(1, int(round(trail / dt)))

    def draw(i):
        lo = max(0, i - keep)
        for j, c in enumerate(circles):
            c.center = pursuers[i, j]
            trails[j].set_data(pursuers[lo:i + 1, j, 0], pursuers[lo:i + 1, j, 1])
        ball_dot.set_data([ball[i, 0]], [ball[i, 1]])
        ball_trail.set_data(ball[lo:i + 1, 0], ball[lo:i + 1, 1])
        done = i == count - 1
        title.set_text(f"{head}\nt = {times[i]:.2f}" + (f"   {timeline.summary()}" if done else ""))
        if done and timeline.captured:
            ball_dot.set_color("gold")
        return circles + trails + [ball_dot, ball_trail, title]

    movie = FuncAnimation(fig, draw, frames=count, interval=1000 / fps, blit=False)
    writer = PillowWriter(fps=fps) if suffix == ".gif" else FFMpegWriter(fps=fps)
    movie.save(str(path), writer=writer, dpi=dpi)
    return path

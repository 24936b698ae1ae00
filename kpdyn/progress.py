"""Progress reports of long runs: `solve(..., progress=...)` and `critical_speed(..., progress=...)`.

A `progress` argument is None/False (silent), a callable, or True for `StderrProgress`, which
writes one line per phase or probe to stderr once the run has taken `delay` seconds (short runs
stay silent). `solve` calls `progress(phase, seconds)` as each phase ends (and after each
synthesis round); `critical_speed` calls `progress(k, solution)` after each probe.
"""

from __future__ import annotations

import sys
import time

from .errors import InvalidInputError

__all__ = ["StderrProgress", "reporter", "sweeps"]

DELAY = 3.0  # seconds of silence before the default reporter starts writing


class StderrProgress:
    """Lines `kpdyn: [12.3 s] synthesis round 2: 0.81 s` on stderr, after `delay` seconds."""

    def __init__(self, delay: float | None = None, stream=None):
        self.delay = DELAY if delay is None else delay
        self.stream, self.start = stream, time.perf_counter()

    def __call__(self, what, value) -> None:
        elapsed = time.perf_counter() - self.start
        if elapsed < self.delay:
            return
        if isinstance(what, str):  # a phase of solve, and its seconds
            text = f"{what}: {value:.2f} s"
        else:  # a probe of critical_speed, and its solution
            text = f"probe k = {what:.6f}: {getattr(value, 'outcome', value)}"
        print(f"kpdyn: [{elapsed:.1f} s] {text}", file=self.stream or sys.stderr, flush=True)


def sweeps(report, name: str):
    """A `progress(sweep, changed)` for a grid safe set that reports each sweep to `report` as
    the phase `"<name> sweep i (n states unsafe)"` with the seconds since the grid started."""
    if report is None:
        return None
    start = time.perf_counter()

    def progress(sweep, changed):
        report(f"{name} sweep {sweep} ({changed:,} states found unsafe)", time.perf_counter() - start)

    return progress


def reporter(progress):
    """The callable for a `progress` argument: None, a callable, or a `StderrProgress` for True."""
    if progress is None or progress is False:
        return None
    if progress is True:
        return StderrProgress()
    if not callable(progress):
        raise InvalidInputError(f"progress must be None, True or a callable, got {progress!r}")
    return progress

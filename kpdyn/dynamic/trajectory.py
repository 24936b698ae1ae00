"""Sampled multi-pursuer trajectories returned by the move planners."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Trajectory"]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Pursuer states on a time grid.

    `times (N,)` (time units), `positions`, `velocities`, `accelerations` `(N, m, 2)`;
    `duration` (time units); `success` only if every bound was re-checked and holds; `message`
    says why not otherwise; `method` names the planner.
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    duration: float
    success: bool
    message: str
    method: str = ""
    evaluator: object = None  # exact state t -> (positions, velocities) when the planner has one

    def at_time(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Positions and velocities `(m, 2)` at time `t`, clamped to `[0, duration]`.

        Exact from the planner's own evaluator when it has one (Ruckig); otherwise exact between
        grid points for piecewise-constant acceleration (collocation): a second-order Taylor
        step from the last grid point at or before `t`.
        """
        t = float(np.clip(t, self.times[0], self.times[-1]))
        if self.evaluator is not None:
            return self.evaluator(t)
        i = int(np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 1))
        h = t - self.times[i]
        if i == len(self.times) - 1:
            return self.positions[i].copy(), self.velocities[i].copy()
        acc = self.accelerations[i]
        x = self.positions[i] + h * self.velocities[i] + 0.5 * h * h * acc
        return x, self.velocities[i] + h * acc

    @classmethod
    def failed(cls, m: int, message: str, method: str) -> "Trajectory":
        """An empty trajectory with `success=False`."""
        z = np.zeros((0, m, 2))
        return cls(np.zeros(0), z, z.copy(), z.copy(), float("nan"), False, message, method)

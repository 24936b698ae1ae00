"""Named numerical tolerances, each with the one meaning it has wherever it is used.

Constants, never mutated: a public function that takes a tolerance has it as a keyword argument
whose documented default is one of these. Lengths are made relative by the layout's scale (its
diameter) and speeds, accelerations and durations by the bound they are compared with, so every
value below is a pure number.
"""

from __future__ import annotations

__all__ = ["ROUND_OFF", "GEOMETRY_EPS", "CHECK_TOL", "MARGIN_TOL", "SAFE_SET_TOL", "ANGLE_TOL", "SAMPLE_TOL", "COUNT_EPS"]

# Relative round-off of double arithmetic, a few thousand ulps: a computed value may exceed the
# bound it was built to respect by this fraction (`x <= bound * (1 + ROUND_OFF)`), two computations
# of one quantity agree to it, and a near-integer is nudged by it before `floor`.
ROUND_OFF = 1e-12

# Degenerate geometry: a distance below this fraction of the scale (an area below its square)
# counts as zero, e.g. coincident anchors or a flat polygon. Far below any certified margin.
GEOMETRY_EPS = 1e-12

# Default slack of the independent strategy checkers, a fraction of the layout diameter: the slack
# a blocking pursuer must have. Far below `MARGIN_TOL`, so that what the search certifies re-checks
# with room to spare.
CHECK_TOL = 1e-12

# Default certified blocking margin of the search side (solve, formations, safe sets), a fraction
# of the layout diameter: the least margin that counts as blocking a lane.
MARGIN_TOL = 1e-9

# Default pursuer-favourable slack of every test of a safe-set (evader) certificate and of its
# checker, a fraction of the layout diameter: the evader must win against pursuers this much better.
SAFE_SET_TOL = 1e-9

# Default angular slack (radians) of the evader's angular certificate.
ANGLE_TOL = 1e-9

# Slack on sampled or simulated trajectories: a sample may overshoot a speed or acceleration bound
# by this fraction, and a move may end this fraction of the scale (or of the speed) off its target.
SAMPLE_TOL = 1e-9

# Slack subtracted before rounding a ratio up to a count (cells of a grid), so that a ratio that
# is an integer up to round-off does not gain a cell.
COUNT_EPS = 1e-9

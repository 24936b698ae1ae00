"""Acceleration-bounded pursuers (docs/model.md section 5): limits, motion profiles, interception,
Ruckig and collocation moves, verification of kinematic strategies, dynamic verdicts."""

from .checker import check_strategy
from .close_in import CloseInRing, close_in_ring
from .curve import SpeedCurve, critical_speed_curve
from .interception import inner_lanes, lane_margin_from_rest, moving_lane_margins
from .limits import Limits
from .moves import plan_transition, transition_time
from .robustness import achieved_tolerances
from .profiles import reach_distance, rest_to_rest_distance, rest_to_rest_time, stopping_distance, stopping_time
from .solve import critical_speed, solve
from .trajectory import Trajectory
from .verify import VerifyReport, verify

__all__ = ["Limits", "Trajectory", "rest_to_rest_time", "rest_to_rest_distance", "reach_distance",
           "stopping_time", "stopping_distance", "lane_margin_from_rest", "moving_lane_margins", "inner_lanes",
           "plan_transition", "transition_time", "verify", "VerifyReport", "check_strategy", "solve",
           "critical_speed", "critical_speed_curve", "SpeedCurve", "achieved_tolerances", "close_in_ring",
           "CloseInRing"]

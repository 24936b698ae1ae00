"""The kinematic keep-away game: regions, formations, transitions, certified verdicts."""

from .checker import CheckReport, check_strategy
from .critical import SpeedBracket, critical_speed
from .evader import EvaderCertificate, evader_certificate, evader_speed_bound
from .formations import Formation, formation_for_lanes
from .regions import blocked_lanes, lane_margin, region_polygon
from .solve import Solution, solve
from .strategy import Strategy, StrategyNode
from .transitions import bottleneck_assignment, bottleneck_transition, greedy_bottleneck

__all__ = ["CheckReport", "check_strategy", "SpeedBracket", "critical_speed", "EvaderCertificate",
           "evader_certificate", "evader_speed_bound", "Formation", "formation_for_lanes", "blocked_lanes",
           "lane_margin", "region_polygon", "Solution", "solve", "Strategy", "StrategyNode",
           "bottleneck_assignment", "bottleneck_transition", "greedy_bottleneck"]

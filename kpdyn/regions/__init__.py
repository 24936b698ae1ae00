"""Kinematic and dynamic win regions: the boundaries `k_low(a)` and `k_high(a)` traced over the
acceleration axis (`trace`), their dataset and certificate files (`dataset`)."""

from .trace import Probe, RegionRow, RegionsProblem, WinRegions, trace_regions

__all__ = ["Probe", "RegionRow", "RegionsProblem", "WinRegions", "trace_regions"]

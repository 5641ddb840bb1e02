"""Kept for scripts written before the reorganization of loads/: the same names from
:mod:`loads.analyses.ground_wind`."""

from loads.analyses.ground_wind import (
    GroundWindLoads,
    analyse,
    ground_wind_loads,
    resultant_vs_speed,
)

__all__ = ["GroundWindLoads", "analyse", "ground_wind_loads", "resultant_vs_speed"]

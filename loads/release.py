"""Kept for scripts written before the reorganization of loads/: the same names from
:mod:`loads.analyses.release`."""

from loads.analyses.release import (
    LaunchStudy,
    launch_in_wind,
    launch_release,
)

__all__ = ["LaunchStudy", "launch_in_wind", "launch_release"]

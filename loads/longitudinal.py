"""Kept for scripts written before the reorganization of loads/: the same names from
:mod:`loads.vehicle.longitudinal`."""

from loads.vehicle.longitudinal import (
    LongitudinalModel,
    longitudinal_model,
)

__all__ = ["LongitudinalModel", "longitudinal_model"]

"""Design loads: load events enveloped along the vehicle with their governing event, the
equivalent axial line loads of the shell bays, and margins of safety.

* :mod:`loads.design.envelope` - load events and their envelope;
* :mod:`loads.design.line_loads` - line loads from P, M and the ullage pressure, and
  margins against line-load allowables;
* :mod:`loads.design.spec` - the events, factors and allowables a vehicle declares;
* :mod:`loads.design.loads` - :func:`design_loads`, all of it for one vehicle.
"""

from typing import Any

from loads.design.envelope import DesignEnvelope, Governing, LoadEvent, envelope
from loads.design.line_loads import (
    ULTIMATE_FACTOR,
    YIELD_FACTOR,
    LineLoads,
    line_loads,
    margin_of_safety,
)
from loads.design.spec import Allowables, DesignSpec, EventSpec

__all__ = [
    "Allowables",
    "DesignLoads",
    "DesignSpec",
    "EventSpec",
    "design_loads",
    "ULTIMATE_FACTOR",
    "YIELD_FACTOR",
    "DesignEnvelope",
    "Governing",
    "LineLoads",
    "LoadEvent",
    "envelope",
    "line_loads",
    "margin_of_safety",
]


def __getattr__(name: str) -> Any:
    # design_loads needs loads.vehicle, which needs loads.design.spec: imported on use
    if name in ("design_loads", "DesignLoads"):
        from loads.design import loads as _loads  # noqa: PLC0415

        return getattr(_loads, name)
    raise AttributeError(name)

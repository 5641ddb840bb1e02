"""Design loads: load events enveloped along the vehicle with their governing event, the
equivalent axial line loads of the shell bays, and margins of safety.

* :mod:`loads.design.envelope` - load events and their envelope;
* :mod:`loads.design.line_loads` - line loads from P, M and the ullage pressure, and
  margins against line-load allowables.
"""

from loads.design.envelope import DesignEnvelope, Governing, LoadEvent, envelope
from loads.design.line_loads import (
    ULTIMATE_FACTOR,
    YIELD_FACTOR,
    LineLoads,
    line_loads,
    margin_of_safety,
)

__all__ = [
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

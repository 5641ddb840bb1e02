"""A point of the trajectory where an in-flight analysis is made.

Units: the vehicle's (time in s; velocity and density in its length and mass units).
"""

from __future__ import annotations

from dataclasses import dataclass

from fem import checks
from fem.errors import InputError


@dataclass(frozen=True)
class FlightCondition:
    """Flight ``time`` from lift-off (s), ``velocity`` and air ``density`` there; the
    ``name`` labels it in tables (``"max q"``)."""

    time: float
    velocity: float
    density: float
    name: str = ""

    def __post_init__(self) -> None:
        checks.non_negative("time", self.time)
        checks.positive("velocity", self.velocity)
        checks.positive("density", self.density)
        if not isinstance(self.name, str):
            raise InputError("name", self.name, "must be text")

    @property
    def dynamic_pressure(self) -> float:
        """``q = rho V^2 / 2``."""
        return 0.5 * self.density * self.velocity**2

    def label(self) -> str:
        head = f"{self.name}, " if self.name else ""
        return f"{head}t = {self.time:g} s"

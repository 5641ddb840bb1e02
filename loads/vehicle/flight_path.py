"""The vehicle's flight path: its ``[trajectory]`` (a table, or a computed ascent) and
the flight conditions the in-flight analyses run at.

A ``[[flight_condition]]`` names a time (or the trajectory's maximum dynamic pressure,
``at = "max q"``) and takes the velocity and density the file gives, or else those of the
trajectory at that time. A vehicle with a trajectory and no ``[[flight_condition]]``
gets one: maximum dynamic pressure. Nothing assumes a time.

Units: the vehicle's.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from fem import checks
from fem.errors import MISSING, InputError
from loads.environment.atmosphere import atmosphere
from loads.environment.flight_condition import FlightCondition
from loads.environment.trajectory import Drag, Trajectory, ascent
from loads.environment.trajectory import Phase as AscentPhase
from loads.vehicle.model import Vehicle, item_label

#: Output interval of a computed ascent when ``[trajectory] dt`` is not given: fine
#: enough for max q (the dense output is exact between samples anyway).
DEFAULT_DT = 0.1


@dataclass(frozen=True)
class ConditionInput:
    """A ``[[flight_condition]]`` as written: a ``time`` or an event ``at``, and the
    velocity and density when the file gives them."""

    name: str = ""
    time: float | None = None
    at: str | None = None
    velocity: float | None = None
    density: float | None = None

    def __post_init__(self) -> None:
        if (self.time is None) == (self.at is None):
            raise InputError("time", MISSING if self.time is None else self.time,
                             "give a time or an event (at = \"max q\"), one of the two")
        if self.time is not None:
            checks.non_negative("time", self.time)
        if self.at is not None:
            checks.choice("at", self.at, ("max q",))
        for k in ("velocity", "density"):
            if getattr(self, k) is not None:
                checks.positive(k, getattr(self, k))


def with_conditions(vehicle: Vehicle, inputs: tuple[ConditionInput, ...]) -> Vehicle:
    """``vehicle`` with its flight conditions resolved from ``inputs`` (and from its
    trajectory where they leave something out)."""
    if not inputs and vehicle.trajectory is None:
        return vehicle
    if not inputs:
        inputs = (ConditionInput("max q", at="max q"),)
    conditions = []
    for i, c in enumerate(inputs):
        where = item_label("flight_condition", i, c.name)
        if c.at is None and c.velocity is not None and c.density is not None:
            assert c.time is not None
            conditions.append(FlightCondition(c.time, c.velocity, c.density, c.name))
            continue
        if vehicle.trajectory is None:
            missing = "velocity" if c.velocity is None else "density"
            raise InputError(f"{where} {missing if c.at is None else 'at'}",
                             MISSING if c.at is None else c.at,
                             "needs a [trajectory] to take it from")
        path = trajectory(vehicle)
        time = path.max_q()[0] if c.at == "max q" else c.time
        assert time is not None
        if not path.time[0] <= time <= path.time[-1]:
            raise InputError(f"{where} time", time, f"lies outside the trajectory "
                             f"({path.time[0]:g} to {path.time[-1]:g})")
        at = path.condition(time, c.name)
        conditions.append(FlightCondition(
            time, c.velocity if c.velocity is not None else at.velocity,
            c.density if c.density is not None else at.density, c.name))
    return replace(vehicle, flight_conditions=tuple(conditions))


def trajectory(vehicle: Vehicle) -> Trajectory:
    """The vehicle's flight path: its ``[trajectory]`` table, or the ascent computed
    from its stages (see :func:`ascent_phases`)."""
    if vehicle.trajectory is None:
        raise InputError("trajectory", MISSING, "the vehicle has no [trajectory] table")
    return _trajectory(vehicle)


@lru_cache(maxsize=16)
def _trajectory(vehicle: Vehicle) -> Trajectory:
    # cached: a vehicle is immutable and the report asks several times
    spec = vehicle.trajectory
    assert spec is not None
    u = vehicle.units
    if spec.given:
        return Trajectory.from_table(
            u, time=spec.time, velocity=spec.velocity,
            altitude=spec.altitude or None, density=spec.density or None,
            mach=spec.mach or None)
    area = spec.reference_area or float(np.pi * vehicle.table.diameter.max() ** 2 / 4)
    drag = Drag(area, spec.drag_cd, spec.drag_mach) if spec.drag_mach else Drag(
        area, spec.drag_coefficient)
    launch = spec.launch()
    last = max(s.burnout for s in vehicle.stages)
    end = spec.end_time or 1.1 * last
    path = ascent(ascent_phases(vehicle), vehicle.configuration("flight", 0.0).mass, drag,
                  launch, u, end_time=end, dt=spec.dt or DEFAULT_DT * u.factor("time"),
                  gravity=vehicle.g)
    if path.time[-1] < min(end, last) * (1 - 1e-9):
        raise InputError("[trajectory]", f"impact at {path.time[-1]:.4g} s",
                         f"the computed ascent falls back to the ground before the last "
                         f"burnout ({last:g} s): change launch_angle, pitch_over_angle or "
                         "pitch_over_time")
    return path


def ascent_phases(vehicle: Vehicle) -> tuple[AscentPhase, ...]:
    """The stages as the point-mass ascent sees them: ignition, burn time, thrust,
    propellant burnt, and the mass dropped at separation (the stack aft of the next
    stage's, propellant left included)."""
    out = []
    for s in vehicle.stages:
        burnt = sum(p.propellant_mass for p in vehicle.tanks if p.stage == s.number) + sum(
            p.propellant_mass for p in vehicle.motors if p.stage == s.number)
        sep = vehicle.separation(s)
        dropped = 0.0
        if np.isfinite(sep):
            # just before and at the separation: the stack of this stage, then the next's
            before = vehicle.configuration("flight", sep * (1 - 1e-12)).mass
            dropped = before - vehicle.configuration("flight", sep).mass
        out.append(AscentPhase(ignition=s.ignition, burn_time=s.burn_time, thrust=s.thrust,
                               propellant_mass=burnt, dropped_mass=dropped,
                               separation=float(sep) if np.isfinite(sep) else None))
    return tuple(out)


__all__ = ["ConditionInput", "atmosphere", "trajectory", "with_conditions"]

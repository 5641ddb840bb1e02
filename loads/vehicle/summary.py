"""Mass properties of a vehicle per stage and per body, for ``missile-dynamics check``
and for checking a model against measured data (seed 000's Table 1).

A *body* is the part of a stick model between two joints (or an end and a joint): the
payload and the burned-out motor of a two-body rocket. Its mass properties are exact
integrals of the station table (piecewise-constant ``rhoA``, ``rhoI``), of the line
masses on it (solid grains, distributed liquid: uniform mass and rotary inertia per
length over their span, clipped to the body) plus the point and slosh masses on it; an
item exactly at a joint belongs to the forward body (as in the stick model, where items
at a joint act on the forward section), so a body is ``(x_fwd, x_aft]``, the first one
``[x_fwd, x_aft]``. Bodies and stacks are taken at any flight time (propellant burnt,
stages dropped as :meth:`Vehicle.configuration` has them).

Units: the vehicle's (mass, length, mass length^2); CG from the nose tip, inertia
about the part's own CG.

Example
-------
>>> from loads.vehicle import default_vehicle
>>> v = default_vehicle()
>>> [round(b.properties.mass) for b in body_properties(v, time=200.0)]
[17872]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from beams.model import StickModel
from beams.properties import MassProperties
from loads.vehicle.model import Vehicle


@dataclass(frozen=True)
class PartProperties:
    """Mass properties of one part: ``label``, its span ``x_fwd`` to ``x_aft`` and
    :class:`~beams.properties.MassProperties` (CG from the nose, inertia about the CG)."""

    label: str
    x_fwd: float
    x_aft: float
    properties: MassProperties

    def inertia_about(self, x: float) -> float:
        """Pitch inertia about station ``x`` (parallel axes: ``I_cg + m (cg - x)^2``),
        e.g. about the CG of the assembly the part belongs to."""
        p = self.properties
        return p.pitch_inertia + p.mass * (p.cg - x) ** 2


def _integrals(x0: np.ndarray, x1: np.ndarray, mu: np.ndarray, rot: np.ndarray,
               x_fwd: float, x_aft: float) -> tuple[float, float, float]:
    """Zeroth, first and second moments (about x = 0) of uniform mass per length ``mu``
    with rotary inertia per length ``rot`` on the spans ``[x0, x1]``, clipped to
    ``[x_fwd, x_aft]``."""
    a, b = np.clip(x0, x_fwd, x_aft), np.clip(x1, x_fwd, x_aft)
    return (float(np.sum(mu * (b - a))), float(np.sum(mu * (b**2 - a**2) / 2)),
            float(np.sum(mu * (b**3 - a**3) / 3 + rot * (b - a))))


def segment_properties(model: StickModel, x_fwd: float, x_aft: float,
                       closed_fwd: bool = False) -> MassProperties:
    """Exact mass, CG and pitch inertia about the CG of the model between two stations:
    bays and line masses by their integrals over the span; point and slosh masses at
    ``x_aft`` count, those at ``x_fwd`` only if ``closed_fwd`` (the nose)."""
    st = np.asarray(model.stations, float)
    m0, m1, m2 = _integrals(st[:-1], st[1:], np.asarray(model.rhoA, float),
                            np.asarray(model.rhoI, float), x_fwd, x_aft)
    lines = model.line_masses
    if lines:
        l0, l1, l2 = _integrals(np.array([m.x0 for m in lines]),
                                np.array([m.x1 for m in lines]),
                                np.array([m.mass_per_length for m in lines]),
                                np.array([m.rotary_per_length for m in lines]), x_fwd, x_aft)
        m0, m1, m2 = m0 + l0, m1 + l1, m2 + l2

    def inside(x: float) -> bool:
        return x_fwd < x <= x_aft or (closed_fwd and x == x_fwd)

    for p in model.masses:
        if inside(p.x):
            m0, m1, m2 = m0 + p.mass, m1 + p.mass * p.x, m2 + p.mass * p.x**2 + p.inertia
    for s in model.slosh:
        if inside(s.x):
            m0, m1, m2 = m0 + s.mass, m1 + s.mass * s.x, m2 + s.mass * s.x**2
    cg = m1 / m0 if m0 > 0 else float("nan")
    return MassProperties(m0, cg, m2 - m0 * cg**2 if m0 > 0 else 0.0)


def _flight_model(vehicle: Vehicle, time: float | None) -> StickModel:
    t = vehicle.stages[0].ignition if time is None else time
    return vehicle.configuration("flight", t).model


def stage_properties(vehicle: Vehicle) -> list[PartProperties]:
    """Each stage's flying stack at its ignition (tanks and motors full)."""
    out = []
    for s in vehicle.stages:
        model = vehicle.configuration("flight", s.ignition).model
        out.append(PartProperties(f"stage {s.number} stack at ignition ({s.ignition:g} s)",
                                  float(model.stations[0]), float(model.stations[-1]),
                                  model.mass_properties()))
    return out


def stack_properties(vehicle: Vehicle, time: float | None = None) -> PartProperties:
    """The whole stack flying at ``time`` (s from lift-off; None: the first ignition),
    with the propellant left then."""
    model = _flight_model(vehicle, time)
    x0, x1 = float(model.stations[0]), float(model.stations[-1])
    t = vehicle.stages[0].ignition if time is None else time
    return PartProperties(f"stack at {t:g} s", x0, x1,
                          segment_properties(model, x0, x1, closed_fwd=True))


def body_properties(vehicle: Vehicle, time: float | None = None) -> list[PartProperties]:
    """Each body of the stack flying at ``time`` (s from lift-off; None: the first
    ignition, i.e. lift-off) between the joints on it (none: one body), with the
    propellant left then."""
    model = _flight_model(vehicle, time)
    x0, x1 = float(model.stations[0]), float(model.stations[-1])
    cuts = sorted({j.x for j in model.joints})
    edges = [x0, *cuts, x1]
    return [PartProperties(f"body {k + 1}", a, b,
                           segment_properties(model, a, b, closed_fwd=k == 0))
            for k, (a, b) in enumerate(zip(edges, edges[1:]))]

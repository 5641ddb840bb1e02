"""Mass properties of a vehicle per stage and per body, for ``missile-dynamics check``.

A *body* is the part of a stick model between two joints (or an end and a joint): the
payload and the burned-out motor of a two-body rocket. Its mass properties are exact
integrals of the station table (piecewise-constant ``rhoA``, ``rhoI``) plus the point
and slosh masses on it; an item exactly at a joint belongs to the forward body (as in
the stick model, where items at a joint act on the forward section), so a body is
``(x_fwd, x_aft]``, the first one ``[x_fwd, x_aft]``.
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


def segment_properties(model: StickModel, x_fwd: float, x_aft: float,
                       closed_fwd: bool = False) -> MassProperties:
    """Exact mass, CG and pitch inertia about the CG of the model between two stations:
    point and slosh masses at ``x_aft`` count, those at ``x_fwd`` only if ``closed_fwd``
    (the nose)."""
    st = np.asarray(model.stations, float)
    a = np.clip(st[:-1], x_fwd, x_aft)
    b = np.clip(st[1:], x_fwd, x_aft)
    rhoA, rhoI = np.asarray(model.rhoA, float), np.asarray(model.rhoI, float)
    m0 = float(np.sum(rhoA * (b - a)))
    m1 = float(np.sum(rhoA * (b**2 - a**2) / 2))
    m2 = float(np.sum(rhoA * (b**3 - a**3) / 3 + rhoI * (b - a)))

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


def stage_properties(vehicle: Vehicle) -> list[PartProperties]:
    """Each stage's flying stack at its ignition (tanks full)."""
    out = []
    for s in vehicle.stages:
        model = vehicle.configuration("flight", s.ignition).model
        out.append(PartProperties(f"stage {s.number} stack at ignition ({s.ignition:g} s)",
                                  float(model.stations[0]), float(model.stations[-1]),
                                  model.mass_properties()))
    return out


def body_properties(vehicle: Vehicle) -> list[PartProperties]:
    """Each body of the lift-off stack between its joints (none: one body)."""
    model = vehicle.configuration("flight", vehicle.stages[0].ignition).model
    x0, x1 = float(model.stations[0]), float(model.stations[-1])
    cuts = sorted({j.x for j in vehicle.joints})
    edges = [x0, *cuts, x1]
    return [PartProperties(f"body {k + 1}", a, b,
                           segment_properties(model, a, b, closed_fwd=k == 0))
            for k, (a, b) in enumerate(zip(edges, edges[1:]))]

"""The longitudinal spring-mass analog of a vehicle file, at lift-off on its launcher.

Built from the same station table, point masses and tanks as the lateral stick model,
so that both describe one missile:

* structural nodes at every bay boundary, point-mass station, engine gimbal and tank
  free surface (stations within 1e-4 of the length of one another are one node); the
  structure between two nodes is a spring ``1 / sum(l_i / EA_i)`` over the bays it
  spans, and its mass ``sum(rhoA_i l_i)`` goes half to each end;
* each tank is model A of the appendix (:func:`spring_mass.tanks.simple_cylinder`): its
  wetted wall (free surface to bottom) is replaced by the model's three springs, with
  the wall stiffness ``K = EA/h`` of the station table, and its liquid is one node at the
  liquid CG; a point mass inside a wetted length goes to its two ends by the lever
  rule (mass and CG kept); a gimbal or launcher there is an error;
* the launcher spring ``K_0`` (``[launcher] axial``) under the node at the launcher
  station, the thrust on the node at the stage-1 gimbal;
* dashpots between neighbouring structural nodes, calibrated so that the first launcher
  modes get the ``[longitudinal] damping`` ratios (refined by complex modes), or with
  ``damping_model = "modal"`` classical modal damping at those ratios (exact; for the
  chains whose dashpots cannot reach them);
* solid grains: their mass goes to the nodes like the structure's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fem.compare import summary_repr
from fem.errors import InputError
from loads.vehicle import Vehicle
from spring_mass.chain import Chain
from spring_mass.damping import (
    DashpotCalibration,
    ModalDampingCalibration,
    calibrate_dashpots,
    calibrate_modal_damping,
)
from spring_mass.tanks import simple_cylinder
from spring_mass.thrust import ThrustCurve


@dataclass(frozen=True)
class LongitudinalModel:
    """The chain of a vehicle at lift-off, its dashpot calibration and thrust curve."""

    chain: Chain
    calibration: DashpotCalibration | ModalDampingCalibration | None
    thrust: ThrustCurve

    __repr__ = summary_repr  # one line, not the arrays


def longitudinal_model(vehicle: Vehicle, damped: bool = True) -> LongitudinalModel:
    """Spring-mass analog of ``vehicle`` on its launcher at lift-off (full tanks)."""
    lon, launcher = vehicle.longitudinal, vehicle.launcher
    if lon is None:
        raise InputError("longitudinal", None, "the vehicle file has no [longitudinal] table")
    if launcher is None or launcher.axial <= 0:
        raise InputError("launcher.axial", None if launcher is None else launcher.axial,
                         "the longitudinal model needs the launcher's axial stiffness > 0")
    axial = [s for s in launcher.supports if s.axial > 0]
    if len(axial) > 1:
        raise InputError("[[launcher.support]] axial", [s.axial for s in axial],
                         "the longitudinal model takes the axial spring at one support: "
                         "give the axial stiffness on one support only")
    stage = vehicle.stage_at(0.0)
    tb = vehicle.table
    aft = stage.aft_station
    full = vehicle.propellant(0.0)
    tanks = [t for t in vehicle.tanks if full.get(t.name, 0.0) > 0]
    motor_ends = [x for m in vehicle.motors if m.name in full for x in (m.fwd, m.aft)]
    wet = [(t.bottom - full[t.name] / (t.density * np.pi * t.radius**2), t.bottom) for t in tanks]

    for top, bottom in wet:
        for label, x in (("stage gimbal", stage.gimbal), ("launcher x", launcher.x)):
            if top < x < bottom:
                raise InputError(label, x, f"lies inside a wetted tank wall ({top:.4g} to "
                                 f"{bottom:.4g}), which the tank model replaces by one spring")
    length = tb.stations[-1] - tb.stations[0]
    fixed = np.concatenate([tb.stations[tb.stations <= aft], [stage.gimbal, launcher.x]])
    free = np.array([m.x for m in vehicle.masses if m.x <= aft] + [s for p in wet for s in p]
                    + motor_ends)
    nodes = _merge(fixed, free, MERGE * length)
    wet = [(nodes[_nearest(nodes, top)], nodes[_nearest(nodes, bottom)]) for top, bottom in wet]
    for top, bottom in wet:  # no structural node inside a wetted length
        nodes = nodes[(nodes <= top) | (nodes >= bottom)]

    # solid grains: their mass goes to the nodes like the structure's (the bonded grain's
    # own axial stiffness is left out: the case carries the load)
    grains = [(m.fwd, m.aft, m.propellant_mass / m.length) for m in vehicle.motors
              if m.name in full]
    mass = np.zeros(len(nodes))
    springs: list[tuple[int, int, float, str]] = []
    for i in range(len(nodes) - 1):
        a, b = nodes[i], nodes[i + 1]
        m_seg, compliance = _segment(tb, a, b, grains)
        mass[i] += 0.5 * m_seg
        mass[i + 1] += 0.5 * m_seg
        if not any(np.isclose(a, top) and np.isclose(b, bottom) for top, bottom in wet):
            springs.append((i, i + 1, 1.0 / compliance, f"{a:.3f}-{b:.3f}"))
    for m in vehicle.masses:
        if m.x > aft:
            continue
        inside = [(top, bottom) for top, bottom in wet if top < m.x < bottom]
        if inside:  # lever rule onto the wetted length's two ends: mass and CG kept
            top, bottom = inside[0]
            share = (m.x - top) / (bottom - top)
            mass[_nearest(nodes, top)] += m.mass * (1 - share)
            mass[_nearest(nodes, bottom)] += m.mass * share
        else:
            mass[_nearest(nodes, m.x)] += m.mass

    names = [f"n{i} x={x:.3f}" for i, x in enumerate(nodes)]
    stations_out = list(nodes)
    for t, (top, bottom) in zip(tanks, wet):
        i_top, i_bot = _nearest(nodes, top), _nearest(nodes, bottom)
        h = bottom - top
        _, compliance = _segment(tb, top, bottom)
        # Model A with the wall stiffness of the station table: K = EA/h = 2 pi R t E / h.
        thickness = h / compliance / (2 * np.pi * t.radius * lon.E)
        springs_t = simple_cylinder(radius=t.radius, thickness=thickness, height=h, E=lon.E,
                                    nu=lon.nu, density=t.density)
        j = len(mass)
        mass = np.append(mass, springs_t.propellant_mass)
        names.append(t.name)
        stations_out.append(bottom - h / 2)
        springs += [(i_top, i_bot, springs_t.k_top_base, f"{t.name} wall"),
                    (i_top, j, springs_t.k_top_prop, f"{t.name} top-liquid"),
                    (j, i_bot, springs_t.k_prop_base, f"{t.name} liquid-bottom")]

    chain = Chain.build(
        nodes=[(nm, float(x), float(mk)) for nm, x, mk in zip(names, stations_out, mass)],
        springs=[(names[f], names[a], k, label) for f, a, k, label in springs],
        base=names[_nearest(nodes, launcher.x)],
        launcher_stiffness=launcher.axial,
        thrust_node=names[_nearest(nodes, stage.gimbal)],
        gravity=vehicle.g,
        name=vehicle.name,
    )
    curve = ThrustCurve.raised_cosine(stage.thrust, lon.rise_time)
    if not damped or not lon.damping:
        return LongitudinalModel(chain, None, curve)
    structural = [(i, i + 1) for i in range(len(nodes) - 1)]
    cal: DashpotCalibration | ModalDampingCalibration
    if lon.damping_model == "modal":
        cal = calibrate_modal_damping(chain, lon.damping)
    else:
        cal = calibrate_dashpots(chain, structural, lon.damping, refine=6)
    return LongitudinalModel(cal.chain, cal, curve)


def _segment(tb, a: float, b: float, grains: Sequence[tuple[float, float, float]] = ()
             ) -> tuple[float, float]:
    """Mass and axial compliance (length/force) of the structure, and the mass of the
    ``grains`` (fwd, aft, mass per length), between stations a < b."""
    edges = np.clip(tb.stations, a, b)
    lengths = np.diff(edges)
    grain = sum(mu * max(0.0, min(b, x1) - max(a, x0)) for x0, x1, mu in grains)
    return float(np.sum(tb.rhoA * lengths)) + grain, float(np.sum(lengths / tb.EA))


# Stations closer than this fraction of the vehicle length are one node (3 mm on 30 m):
# a sliver spring between them would only add a kHz mode that no load needs.
MERGE = 1e-4


def _merge(fixed: np.ndarray, free: np.ndarray, tol: float) -> np.ndarray:
    """Sorted node stations: every fixed station (bay boundaries, gimbal, launcher), and
    each free one (point masses, tank free surfaces and bottoms) unless it lies within
    ``tol`` of a node already taken."""
    nodes = sorted(set(np.asarray(fixed, float).tolist()))
    for x in sorted(np.asarray(free, float).tolist()):
        if min(abs(x - n) for n in nodes) > tol:
            nodes.append(x)
            nodes.sort()
    return np.array(nodes)


def _nearest(nodes: np.ndarray, x: float) -> int:
    return int(np.argmin(np.abs(nodes - x)))

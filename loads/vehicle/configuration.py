"""The lateral stick model of a vehicle at one analysis condition.

On the launcher (at lift-off): the first stage's stack with full tanks and motors, the
launcher supports as springs to ground, and gravity as a fixed-direction axial load. In
flight at time ``t``: the stack flying then (see :meth:`Vehicle.phase`), the propellant
remaining, free-free, and the thrust as a follower force at the stage's thrust station
(none while coasting: the modes are then at zero axial acceleration).

Liquid: each tank's liquid is a slosh spring-mass (first mode of the flat-bottom
cylinder at the current axial acceleration, :mod:`beams.slosh`) plus the non-sloshing
part, distributed along the wetted length or lumped (``Vehicle.liquid``). While coasting
the liquid has no restoring acceleration, so no slosh analog: it is modelled frozen at
its last fill level, with the capped tank's mass, CG and pitch inertia (the slosh masses
locked), since where it floats in zero g is not known.

Solid motors: each grain is a line mass over its remaining length (mass and rotary
inertia per length of the hollow cylinder, :meth:`Motor.grain`).

Units: the vehicle's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, get_args

import numpy as np

from beams import StickModel
from beams.liquid import distributed_liquid
from beams.matrices import ModelMatrices, model_matrices
from beams.modes import Modes
from beams.slosh import cylindrical_tank_slosh
from fem import checks
from fem.compare import summary_repr
from fem.errors import InputError
from loads.options import Config, ModesOptions

if TYPE_CHECKING:
    from loads.vehicle.model import Stage, Tank, Vehicle

CONFIGS: tuple[str, ...] = get_args(Config)
# A tank holding less than this fraction of its loaded propellant (the last seconds before
# burnout) gets no slosh analog: its liquid is a point mass at the tank bottom. The
# analog's masses would sit a fraction of a millimetre from the bottom station with a
# spring below the round-off of the assembled stiffness, and its mode carries no load.
MIN_SLOSH_FILL = 1e-4
# A slosh mass closer to its tank bottom than this fraction of the tank length is
# attached at the bottom: the sliver element between would be ill-conditioned (an
# Euler-Bernoulli beam's eigen-solve fails on it) for a lever arm that carries nothing.
SLOSH_SNAP = 1e-3


@dataclass(frozen=True)
class Configuration:
    """One analysis condition of the vehicle.

    Attributes
    ----------
    label : e.g. ``"flight t=60 s"``
    config : ``"launcher"`` or ``"flight"``
    time : s from lift-off
    model : the lateral stick model (supports included on the launcher)
    axial_acceleration : gravity on the launcher, thrust / mass in flight
    thrust_station : axial reaction station (launcher support or engine gimbal)
    mass : total mass
    slosh_frequency : uncoupled slosh frequency of each tank's analog (Hz), by name
    """

    label: str
    config: str
    time: float
    model: StickModel
    axial_acceleration: float
    thrust_station: float
    mass: float
    slosh_frequency: dict[str, float] = field(default_factory=dict)

    __repr__ = summary_repr  # one line, not the arrays

    def modes(self, n: int = ModesOptions().n_modes, stations=(), kinds=None) -> Modes:
        """The rigid-body modes (first, not counted: two in flight, none on the launcher)
        and the lowest ``n`` elastic modes of this configuration (of ``kinds``, e.g.
        ``("bending",)``), axial load included; ``stations`` adds mesh nodes (as
        :meth:`beams.StickModel.modes`)."""
        return self.model.modes(n, axial_acceleration=self.axial_acceleration,
                                thrust_station=self.thrust_station, stations=stations,
                                kinds=kinds)

    def matrices(self) -> ModelMatrices:
        """M, K (the axial load's geometric stiffness and the follower thrust included)
        and the DOF map that :meth:`modes` solves, on the same mesh
        (:func:`beams.matrices.model_matrices`)."""
        return model_matrices(self.model, self.axial_acceleration, self.thrust_station)


def configuration(vehicle: Vehicle, config: str = "flight", time: float = 0.0
                  ) -> Configuration:
    """The stick model and axial condition of ``vehicle`` on the ``"launcher"`` or in
    ``"flight"`` at ``time`` s."""
    checks.choice("config", config, CONFIGS)
    time = checks.non_negative("time", time)
    launcher = vehicle.launcher
    if config == "launcher":
        if launcher is None:
            raise InputError("launcher", None, "the vehicle has no [launcher] table")
        if time != 0.0:
            raise InputError("time", time, "the launcher configuration is at lift-off (0 s)")
    phase = vehicle.phase(time)
    stage = phase.stage
    propellant = vehicle.propellant(time)
    accel = _acceleration(vehicle, config, phase.thrust, stage, propellant)
    model, slosh_f = _stick(vehicle, stage.aft_station, propellant, accel, time)
    mass = model.mass_properties().mass
    if launcher is not None and config == "launcher":
        for sup in launcher.supports:
            if sup.lateral > 0 or sup.rotational > 0:
                model = model.add_spring(sup.x, sup.lateral, sup.rotational)
        accel, station, label = vehicle.g, launcher.x, "launcher (lift-off)"
    else:
        accel, station = phase.thrust / mass, stage.gimbal
        label = f"flight t={time:g} s" + ("" if phase.burning else " (coast)")
    return Configuration(label=label, config=config, time=time, model=model,
                         axial_acceleration=accel, thrust_station=station, mass=mass,
                         slosh_frequency=slosh_f)


def _acceleration(vehicle: Vehicle, config: str, thrust: float, stage: Stage,
                  propellant: dict[str, float]) -> float:
    """Axial acceleration that sets the slosh springs: g on the pad, T/m in flight (0
    while coasting)."""
    if config == "launcher":
        return vehicle.g
    if thrust == 0.0:
        return 0.0
    dry = _stick(vehicle, stage.aft_station, {k: 0.0 for k in propellant}, 0.0, 0.0)[0]
    return thrust / (dry.mass_properties().mass + sum(propellant.values()))


def _stick(vehicle: Vehicle, aft: float, propellant: dict[str, float], accel: float,
           time: float) -> tuple[StickModel, dict[str, float]]:
    tb = vehicle.table
    keep = np.flatnonzero(tb.stations[1:] <= aft + 1e-12)
    bays = slice(0, keep[-1] + 1)
    model = StickModel(
        stations=tb.stations[: keep[-1] + 2], EI=tb.EI[bays], KAG=tb.KAG[bays],
        rhoA=tb.rhoA[bays], rhoI=tb.rhoI[bays], EA=tb.EA[bays],
        diameter=tb.diameter[bays], elements_per_bay=vehicle.elements_per_bay,
        name=vehicle.name,
    )
    for m in vehicle.masses:
        if m.x <= aft:
            model = model.add_mass(m.x, m.mass, m.inertia, m.name)
    for j in vehicle.joints:
        if j.x < aft:
            model = model.add_joint(j.x, j.stiffness)
    for motor in vehicle.motors:
        if propellant.get(motor.name, 0.0) > 0.0:
            fwd, end, mu, rot = motor.grain(vehicle.burn_fraction(motor, time))
            model = model.add_line_mass(fwd, end, mu, rot, f"{motor.name} grain")
    slosh_f = {}
    for t in vehicle.tanks:
        m_liq = propellant.get(t.name, 0.0)
        if m_liq <= 0.0:
            continue
        if m_liq < MIN_SLOSH_FILL * t.propellant_mass:
            model = model.add_mass(t.bottom, m_liq, 0.0, f"{t.name} residual liquid")
            continue
        h = m_liq / (t.density * np.pi * t.radius**2)
        # the analog's masses and heights do not depend on the acceleration (only its
        # springs do), so while coasting it is built at 1 and locked
        an = cylindrical_tank_slosh(t.radius, h, t.density, accel if accel > 0 else 1.0)
        if accel > 0:
            fixed = (an.fixed_mass, t.bottom - an.fixed_height, an.fixed_inertia)
            # a shallow fill's slosh mass sits a fraction of a millimetre off the bottom:
            # there, not a sliver element (its moment arm is below 1e-3 of the tank)
            h_s = float(an.slosh_height[0])
            h_s = 0.0 if abs(h_s) < SLOSH_SNAP * (t.bottom - t.top) else h_s
            model = model.add_slosh(t.bottom - h_s, an.slosh_mass[0], an.stiffness[0],
                                    t.name)
            slosh_f[t.name] = float(an.frequency[0])
        else:
            fixed = (an.liquid_mass, t.bottom - h / 2, an.liquid_inertia)
        model = _fixed_liquid(model, vehicle.liquid, t, h, *fixed)
    return model, slosh_f


def _fixed_liquid(model: StickModel, how: str, tank: Tank, fill: float, mass: float,
                  cg: float, inertia: float) -> StickModel:
    """The tank's non-sloshing liquid (``mass`` with its CG station and pitch inertia
    about it) on the beam, distributed along the tank or lumped (:mod:`beams.liquid`)."""
    name = f"{tank.name} fixed liquid"
    if how == "lumped":
        return model.add_mass(cg, mass, inertia, name)
    return distributed_liquid(mass, cg, inertia, bottom=tank.bottom,
                              surface=tank.bottom - fill, top=tank.top,
                              name=name).add_to(model)

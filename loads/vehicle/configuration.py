"""The lateral stick model of a vehicle at one analysis condition.

On the launcher (at lift-off): the first stage's stack with full tanks, the launcher
springs, and gravity as a fixed-direction axial load. In flight at time ``t``: the stack
of the stage burning then, the propellant remaining, free-free, and the thrust as a
follower force at the gimbal. Each tank's liquid is a slosh spring-mass (first mode of
the flat-bottom cylinder at the current axial acceleration, :mod:`beams.slosh`) plus the
non-sloshing part as a point mass with its pitch inertia.

Units: the vehicle's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, get_args

import numpy as np

from beams import StickModel
from beams.modes import Modes
from beams.slosh import cylindrical_tank_slosh
from fem import checks
from fem.errors import InputError
from loads.options import Config, ModesOptions

if TYPE_CHECKING:
    from loads.vehicle.model import Stage, Vehicle

CONFIGS: tuple[str, ...] = get_args(Config)
# A tank holding less than this fraction of its loaded propellant (the last seconds before
# burnout) gets no slosh analog: its liquid is a point mass at the tank bottom. The
# analog's masses would sit a fraction of a millimetre from the bottom station with a
# spring below the round-off of the assembled stiffness, and its mode carries no load.
MIN_SLOSH_FILL = 1e-4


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

    def modes(self, n: int = ModesOptions().n_modes) -> Modes:
        """The lowest ``n`` modes of this configuration (rigid-body modes included and
        first), axial load included."""
        return self.model.modes(n, axial_acceleration=self.axial_acceleration,
                                thrust_station=self.thrust_station)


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
    stage = vehicle.stage_at(time)
    propellant = vehicle.propellant(time)
    model, slosh_f = _stick(vehicle, stage.aft_station, propellant,
                            _acceleration(vehicle, config, stage, propellant))
    mass = model.mass_properties().mass
    if launcher is not None and config == "launcher":
        model = model.add_spring(launcher.x, launcher.lateral, launcher.rotational)
        accel, station, label = vehicle.g, launcher.x, "launcher (lift-off)"
    else:
        accel, station, label = stage.thrust / mass, stage.gimbal, f"flight t={time:g} s"
    return Configuration(label=label, config=config, time=time, model=model,
                         axial_acceleration=accel, thrust_station=station, mass=mass,
                         slosh_frequency=slosh_f)


def _acceleration(vehicle: Vehicle, config: str, stage: Stage,
                  propellant: dict[str, float]) -> float:
    """Axial acceleration that sets the slosh springs: g on the pad, T/m in flight."""
    if config == "launcher":
        return vehicle.g
    dry = _stick(vehicle, stage.aft_station, {k: 0.0 for k in propellant}, 1.0)[0]
    return stage.thrust / (dry.mass_properties().mass + sum(propellant.values()))


def _stick(vehicle: Vehicle, aft: float, propellant: dict[str, float], accel: float
           ) -> tuple[StickModel, dict[str, float]]:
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
    slosh_f = {}
    for t in vehicle.tanks:
        m_liq = propellant.get(t.name, 0.0)
        if m_liq <= 0.0:
            continue
        if m_liq < MIN_SLOSH_FILL * t.propellant_mass:
            model = model.add_mass(t.bottom, m_liq, 0.0, f"{t.name} residual liquid")
            continue
        h = m_liq / (t.density * np.pi * t.radius**2)
        an = cylindrical_tank_slosh(t.radius, h, t.density, accel)
        model = model.add_mass(t.bottom - an.fixed_height, an.fixed_mass,
                               an.fixed_inertia, f"{t.name} fixed liquid")
        model = model.add_slosh(t.bottom - an.slosh_height[0], an.slosh_mass[0],
                                an.stiffness[0], t.name)
        slosh_f[t.name] = float(an.frequency[0])
    return model, slosh_f

"""The vehicle: one immutable description of everything the analyst gives.

A :class:`Vehicle` holds the structure (station table), its attachments (point masses,
joints), propellant tanks, stages, the launcher, the longitudinal-model data, the
autopilot, the flight conditions and the analysis settings, in one unit system. It is
built in Python or read once from a TOML + CSV pair (:func:`loads.vehicle.load_vehicle`),
and every analysis receives it. Each part checks itself when constructed and the
vehicle checks how the parts fit together, so a vehicle built or varied in code
(``dataclasses.replace``) passes the same checks as one read from a file.

Units: the vehicle's :attr:`Vehicle.units` throughout (consistent: length, mass, s,
force); stations from the nose tip, positive aft.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from fem import checks
from fem.compare import read_only, summary_repr
from fem.errors import MISSING, InputError
from fem.memo import memoized
from loads.design.spec import Allowables, DesignSpec
from loads.environment.flight_condition import FlightCondition
from loads.environment.trajectory import Launch
from loads.options import Options
from loads.units import SI, UnitSystem
from loads.vehicle.configuration import CONFIGS, Configuration, configuration
from loads.vehicle.control import ControlSystem

O = TypeVar("O", bound=Options)

def item_label(kind: str, index: int, name: str = "") -> str:
    """How errors name the ``index``-th (0-based) item of a file's ``[[kind]]`` array:
    ``[[tank]] #2 "stage-1 fuel"``."""
    return f"[[{kind}]] #{index + 1}" + (f' "{name}"' if name else "")


def _on(where: str, x: float, x0: float, x1: float) -> None:
    if not (x0 <= x <= x1):
        raise InputError(where, x, f"must lie on the vehicle, within [{x0:g}, {x1:g}]")


@dataclass(frozen=True, eq=False)
class StationTable:
    """Per-bay properties between consecutive stations (the station CSV).

    stations : (n_bays + 1,) increasing; EI, KAG, EA, rhoA, rhoI, diameter : (n_bays,)
    (``KAG`` may be +inf: shear-rigid); notes : one text per bay.
    """

    stations: np.ndarray
    EI: np.ndarray
    KAG: np.ndarray
    EA: np.ndarray
    rhoA: np.ndarray
    rhoI: np.ndarray
    diameter: np.ndarray
    notes: tuple[str, ...] = ()

    __repr__ = summary_repr  # one line, not the arrays

    def __post_init__(self) -> None:
        x = checks.finite_array("stations", self.stations)
        if x.ndim != 1 or x.size < 2:
            raise InputError("stations", x.shape, "need at least two stations (one bay)")
        steps = np.flatnonzero(np.diff(x) <= 0)
        if steps.size:
            i = int(steps[0])
            raise InputError(f"bay {i + 1} x_aft", x[i + 1],
                             f"must lie aft of its x_fwd {x[i]:g}")
        n = x.size - 1
        arrays = {"stations": x}
        for name, low in (("EI", "positive"), ("KAG", "positive"), ("EA", "positive"),
                          ("rhoA", "positive"), ("rhoI", "non_negative"),
                          ("diameter", "positive")):
            a = np.atleast_1d(checks.finite_array(name, getattr(self, name),
                                                  allow_inf=name == "KAG"))
            if a.shape != (n,):
                raise InputError(name, a.shape, f"needs one value per bay ({n} bays)")
            bad = np.flatnonzero(a <= 0 if low == "positive" else a < 0)
            if bad.size:
                i = int(bad[0])
                raise InputError(f"bay {i + 1} {name}", a[i],
                                 "must be > 0" if low == "positive" else "must be >= 0")
            arrays[name] = a
        for name, a in arrays.items():
            object.__setattr__(self, name, a)
        notes = tuple(self.notes) if self.notes else ("",) * n
        if len(notes) != n or not all(isinstance(s, str) for s in notes):
            raise InputError("notes", self.notes, f"needs one text per bay ({n} bays)")
        object.__setattr__(self, "notes", notes)
        read_only(self)  # its arrays as read-only views

    @property
    def n_bays(self) -> int:
        return int(self.stations.size - 1)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, StationTable):
            return NotImplemented
        return self.notes == other.notes and all(
            np.array_equal(getattr(self, c), getattr(other, c))
            for c in ("stations", "EI", "KAG", "EA", "rhoA", "rhoI", "diameter"))

    def __hash__(self) -> int:
        return hash((self.stations.tobytes(), self.EI.tobytes(), self.notes))


@dataclass(frozen=True)
class PointItem:
    """A point mass of the vehicle with its pitch inertia about its own CG."""

    name: str
    x: float
    mass: float
    inertia: float = 0.0

    def __post_init__(self) -> None:
        _text("name", self.name)
        checks.finite("x", self.x)
        checks.positive("mass", self.mass)
        checks.non_negative("inertia", self.inertia)


@dataclass(frozen=True)
class JointItem:
    """A rotational spring joint (moment/rad) between the sections forward and aft of
    station ``x``."""

    name: str
    x: float
    stiffness: float

    def __post_init__(self) -> None:
        _text("name", self.name)
        checks.finite("x", self.x)
        checks.positive("stiffness", self.stiffness)


@dataclass(frozen=True)
class Fin:
    """A set of fins (or any lifting surface) whose normal force acts at station ``x``:
    ``normal_force_slope`` is ``C_N_alpha`` times its reference area (area per rad), so
    that the fins carry ``q normal_force_slope alpha`` (from wind-tunnel data, DATCOM or
    Barrowman's method; linear in the angle of attack). They fly with the stack they are
    on (dropped with an earlier stage when aft of the flying stack)."""

    name: str
    x: float
    normal_force_slope: float

    def __post_init__(self) -> None:
        _text("name", self.name)
        checks.finite("x", self.x)
        checks.positive("normal_force_slope", self.normal_force_slope)


@dataclass(frozen=True)
class Tank:
    """Upright flat-bottom cylindrical tank of ``stage``; the liquid fills from
    ``bottom`` (the aft end, larger x) toward ``top``."""

    name: str
    stage: int
    top: float
    bottom: float
    radius: float
    density: float
    propellant_mass: float
    ullage_pressure: float = 0.0
    pressure_times: tuple[float, ...] = ()
    pressure_values: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        _text("name", self.name)
        checks.integer("stage", self.stage)
        checks.finite("ullage_pressure", self.ullage_pressure)
        times = tuple(checks.non_negative(f"pressure_times[{i}]", t)
                      for i, t in enumerate(self.pressure_times))
        values = tuple(checks.finite(f"pressure_values[{i}]", p)
                       for i, p in enumerate(self.pressure_values))
        if len(times) != len(values):
            raise InputError("pressure_values", len(values), f"needs one per "
                             f"pressure_times ({len(times)})")
        if any(b <= a for a, b in zip(times, times[1:])):
            raise InputError("pressure_times", list(times), "must increase")
        object.__setattr__(self, "pressure_times", times)
        object.__setattr__(self, "pressure_values", values)
        checks.finite("top", self.top)
        checks.finite("bottom", self.bottom)
        checks.positive("radius", self.radius)
        checks.positive("density", self.density)
        checks.non_negative("propellant_mass", self.propellant_mass)
        if self.bottom <= self.top:
            raise InputError("bottom", self.bottom, f"must lie aft of top ({self.top:g}): "
                             "the liquid fills from the bottom")
        if self.propellant_mass > self.capacity * (1 + 1e-9):
            raise InputError("propellant_mass", self.propellant_mass,
                             f"exceeds the tank's capacity {self.capacity:.6g}")

    def pressure_at(self, time: float) -> float:
        """Ullage pressure above the outside at ``time`` s from lift-off: the schedule
        ``pressure_times``/``pressure_values`` interpolated linearly and held beyond its
        ends, else ``ullage_pressure`` (the pad and lift-off value)."""
        if not self.pressure_times:
            return float(self.ullage_pressure)
        return float(np.interp(time, self.pressure_times, self.pressure_values))

    @property
    def capacity(self) -> float:
        """Liquid mass of the full tank."""
        return self.density * np.pi * self.radius**2 * (self.bottom - self.top)


NOZZLES = ("gimballed", "fixed")
BURNS = ("radial", "end")
LIQUID_MODELS = ("distributed", "lumped")
RELEASES = ("simultaneous", "sequential")
DAMPING_MODELS = ("dashpots", "modal")
#: Configurations a vehicle keeps built (:meth:`Vehicle.configuration`): the report's
#: flight times and a campaign's conditions are a few dozen at most.
CONFIGURATIONS_KEPT = 64


@dataclass(frozen=True)
class Motor:
    """Solid-propellant grain of ``stage`` between stations ``fwd`` and ``aft``: a hollow
    cylinder of ``outer_radius`` with an initial port (bore) of ``port_radius``.

    Its mass is spread over the grain length (no slosh). ``burn`` says how it goes:
    ``"radial"`` (internal burning: the port grows, the mass per length falls uniformly
    along the grain and the rotary inertia per length ``mu (R_o^2 + R_i^2) / 4`` with it)
    or ``"end"`` (end burning, cigarette: the grain shortens from its aft face toward
    ``fwd`` at a constant cross-section).
    """

    name: str
    stage: int
    fwd: float
    aft: float
    propellant_mass: float
    outer_radius: float
    port_radius: float = 0.0
    burn: str = "radial"

    def __post_init__(self) -> None:
        _text("name", self.name)
        checks.integer("stage", self.stage)
        checks.finite("fwd", self.fwd)
        checks.finite("aft", self.aft)
        checks.positive("propellant_mass", self.propellant_mass)
        checks.positive("outer_radius", self.outer_radius)
        checks.non_negative("port_radius", self.port_radius)
        checks.choice("burn", self.burn, BURNS)
        if self.aft <= self.fwd:
            raise InputError("aft", self.aft, f"must lie aft of fwd ({self.fwd:g})")
        if self.port_radius >= self.outer_radius:
            raise InputError("port_radius", self.port_radius,
                             f"must be smaller than outer_radius ({self.outer_radius:g})")

    @property
    def length(self) -> float:
        return self.aft - self.fwd

    def grain(self, fraction: float) -> tuple[float, float, float, float]:
        """The grain left at ``fraction`` of its propellant (0 to 1): its stations
        ``(fwd, aft)``, mass per length and pitch rotary inertia per length."""
        f = float(np.clip(fraction, 0.0, 1.0))
        mu0 = self.propellant_mass / self.length
        ro2, ri2 = self.outer_radius**2, self.port_radius**2
        if self.burn == "end":
            return self.fwd, self.fwd + f * self.length, mu0, mu0 * (ro2 + ri2) / 4
        # radial: the burnt area pi (R_i^2 - R_i0^2) grows with the mass burnt
        ri2_now = ro2 - f * (ro2 - ri2)
        return self.fwd, self.aft, f * mu0, f * mu0 * (ro2 + ri2_now) / 4


@dataclass(frozen=True)
class Stage:
    """A stage: it flies with everything forward of ``aft_station``; it burns from
    ``ignition`` to ``ignition + burn_time`` (s) at constant ``thrust`` applied at the
    ``gimbal`` station (the nozzle's thrust station: the gimbal of a ``"gimballed"``
    nozzle, the throat of a ``"fixed"`` one); its tanks and motors drain in proportion
    over the burn. It is dropped at ``separation`` (None: at the next stage's ignition;
    never for the last stage); between burnout and separation it coasts with the stack.
    """

    number: int
    ignition: float
    burn_time: float
    thrust: float
    gimbal: float
    aft_station: float
    nozzle: str = "gimballed"
    separation: float | None = None

    def __post_init__(self) -> None:
        checks.integer("number", self.number, minimum=1)
        checks.non_negative("ignition", self.ignition)
        checks.positive("burn_time", self.burn_time)
        checks.positive("thrust", self.thrust)
        checks.finite("gimbal", self.gimbal)
        checks.finite("aft_station", self.aft_station)
        checks.choice("nozzle", self.nozzle, NOZZLES)
        if self.separation is not None:
            checks.finite("separation", self.separation)
            if self.separation < self.burnout:
                raise InputError("separation", self.separation,
                                 f"must not precede the burnout at {self.burnout:g} s")
        if self.gimbal > self.aft_station:
            raise InputError("gimbal", self.gimbal,
                             f"must lie on the flying stack (aft end {self.aft_station:g})")

    @property
    def burnout(self) -> float:
        return self.ignition + self.burn_time


@dataclass(frozen=True)
class Phase:
    """What flies at ``time``: the ``stage`` whose stack it is, whether that stage is
    burning (``thrust`` > 0) or the stack coasts (``thrust`` = 0)."""

    time: float
    stage: Stage
    thrust: float

    @property
    def burning(self) -> bool:
        return self.thrust > 0

    @property
    def kind(self) -> str:
        return "burn" if self.burning else "coast"


@dataclass(frozen=True)
class Support:
    """One launcher support at station ``x`` (a rail shoe, a tower arm, a hold-down
    post): ``lateral`` (force/length), ``rotational`` (moment/rad) and ``axial``
    (force/length) springs to ground; ``travel``, for a sequential release, the
    distance the vehicle moves along the launcher before this support lets go (a rail
    shoe: from its position to the rail's end)."""

    x: float
    lateral: float = 0.0
    rotational: float = 0.0
    axial: float = 0.0
    travel: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        _text("name", self.name)
        checks.finite("x", self.x)
        for name in ("lateral", "rotational", "axial", "travel"):
            checks.non_negative(name, getattr(self, name))
        if self.lateral == 0 and self.rotational == 0 and self.axial == 0:
            raise InputError("lateral", 0.0, "a support needs a lateral, rotational or "
                             "axial stiffness > 0")


@dataclass(frozen=True)
class Launcher:
    """The launcher: its ``supports`` (at least one; the vehicle needs a lateral
    restraint), the ``height`` of the aft-most support above the ground (sets the wind
    profile), and how the supports let go at lift-off: ``"simultaneous"`` (hold-down
    posts, a tower) or ``"sequential"`` (a rail: each support when the vehicle has
    moved its ``travel``, the forward shoe first)."""

    supports: tuple[Support, ...]
    height: float = 0.0
    release: str = "simultaneous"

    def __post_init__(self) -> None:
        supports = _items("supports", self.supports, Support)
        if not supports:
            raise InputError("supports", (), "a launcher needs at least one support")
        object.__setattr__(self, "supports", tuple(sorted(supports, key=lambda s: s.x)))
        checks.non_negative("height", self.height)
        checks.choice("release", self.release, RELEASES)
        xs = [s.x for s in self.supports]
        if len(set(xs)) < len(xs):
            raise InputError("supports x", xs, "two supports at one station: give one "
                             "support with the summed springs")
        if all(s.lateral == 0 and s.rotational == 0 for s in self.supports):
            raise InputError("lateral", 0.0, "a launcher needs a lateral or rotational "
                             "stiffness > 0 (give both for hold-down posts)")
        if self.release == "sequential" and len(self.supports) < 2:
            raise InputError("release", self.release, "needs two supports or more")

    @classmethod
    def single(cls, x: float, lateral: float = 0.0, rotational: float = 0.0,
               axial: float = 0.0, height: float = 0.0) -> Launcher:
        """One support at station ``x`` (the format's original ``[launcher]``)."""
        return cls((Support(x, lateral, rotational, axial, name="support"),), height)

    @property
    def base(self) -> float:
        """Station of the aft-most support: the one ``height`` is given at."""
        return self.supports[-1].x

    @property
    def x(self) -> float:
        """Station of the axial reaction: the aft-most support with an axial spring (the
        aft-most support when none has one)."""
        axial = [s for s in self.supports if s.axial > 0]
        return (axial or list(self.supports))[-1].x

    @property
    def axial(self) -> float:
        """Axial stiffness of the supports together (force/length)."""
        return float(sum(s.axial for s in self.supports))

    def release_order(self) -> tuple[tuple[float, tuple[Support, ...]], ...]:
        """Groups of supports that let go together, in order, with the travel at which
        each group releases (one group at travel 0 for a simultaneous release)."""
        if self.release == "simultaneous":
            return ((0.0, self.supports),)
        travels = sorted({s.travel for s in self.supports})
        return tuple((d, tuple(s for s in self.supports if s.travel == d)) for d in travels)


@dataclass(frozen=True)
class Longitudinal:
    """Data of the longitudinal analog: wall material (``E`` as a pressure, Poisson's
    ``nu``), target modal damping ratios of the first launcher modes, thrust rise time,
    and how the ratios are applied: ``"dashpots"`` between neighbouring structural nodes
    calibrated to them (seed eq 59: a physical damping, which may be unable to give
    some sets of ratios) or ``"modal"`` (classical modal damping: always exact)."""

    E: float
    nu: float
    damping: tuple[float, ...] = ()
    rise_time: float = 1.0
    damping_model: str = "dashpots"

    def __post_init__(self) -> None:
        checks.choice("damping_model", self.damping_model, DAMPING_MODELS)
        checks.positive("E", self.E)
        nu = checks.finite("nu", self.nu)
        if not 0.0 < nu < 0.5:
            raise InputError("nu", self.nu, "must lie in (0, 0.5)")
        damping = tuple(checks.ratio(f"damping[{i}]", z)
                        for i, z in enumerate(_items("damping", self.damping, (int, float))))
        object.__setattr__(self, "damping", damping)
        checks.positive("rise_time", self.rise_time)


@dataclass(frozen=True)
class TrajectoryInput:
    """``[trajectory]``: the flight path of the in-flight analyses, either given as a
    table (``time``, ``velocity``, and ``altitude`` or ``density``, ``mach`` optional)
    or computed (a planar point-mass ascent from the stages' thrust and propellant: the
    launch line ``launch_angle`` degrees from the horizontal held until
    ``pitch_over_time``, a kick of ``pitch_over_angle`` degrees, then a gravity turn
    (no kick: the launch line is held, a straight climb), with drag ``C_D`` (constant, or
    a table against Mach) on ``reference_area`` (None: the largest diameter's disc) in
    the standard atmosphere).
    """

    time: tuple[float, ...] = ()
    velocity: tuple[float, ...] = ()
    altitude: tuple[float, ...] = ()
    density: tuple[float, ...] = ()
    mach: tuple[float, ...] = ()
    launch_angle: float = 90.0
    pitch_over_time: float | None = None
    pitch_over_angle: float = 0.0
    drag_coefficient: float = 0.4
    drag_mach: tuple[float, ...] = ()
    drag_cd: tuple[float, ...] = ()
    reference_area: float | None = None
    launch_altitude: float = 0.0
    end_time: float | None = None
    dt: float | None = None

    def __post_init__(self) -> None:
        for name in ("time", "velocity", "altitude", "density", "mach", "drag_mach",
                     "drag_cd"):
            object.__setattr__(self, name, tuple(
                checks.finite(f"{name}[{i}]", v)
                for i, v in enumerate(_items(name, getattr(self, name), (int, float)))))
        if self.pitch_over_angle and self.pitch_over_time is None:
            raise InputError("pitch_over_time", MISSING, f"is required with a pitch-over "
                             f"angle ({self.pitch_over_angle:g} degrees)")
        self.launch()  # the launch's own checks, named by these keys
        checks.non_negative("drag_coefficient", self.drag_coefficient)
        if len(self.drag_mach) != len(self.drag_cd):
            raise InputError("drag_cd", len(self.drag_cd), f"needs one value per drag_mach "
                             f"({len(self.drag_mach)})")
        if self.drag_mach and np.any(np.diff(self.drag_mach) <= 0):
            raise InputError("drag_mach", self.drag_mach, "must increase")
        for i, c in enumerate(self.drag_cd):
            checks.non_negative(f"drag_cd[{i}]", c)
        if self.reference_area is not None:
            checks.positive("reference_area", self.reference_area)
        if self.end_time is not None:
            checks.positive("end_time", self.end_time)
        if self.dt is not None:
            checks.positive("dt", self.dt)
        if self.given:
            n = len(self.time)
            if n < 2:
                raise InputError("time", self.time, "a trajectory table needs two rows or "
                                 "more")
            for name in ("velocity", "altitude", "density", "mach"):
                col = getattr(self, name)
                if col and len(col) != n:
                    raise InputError(name, len(col), f"needs one value per time ({n})")
            if not self.velocity:
                raise InputError("velocity", (), "a trajectory table needs a velocity column")
            if not (self.altitude or self.density):
                raise InputError("altitude", (), "a trajectory table needs an altitude or "
                                 "a density column")

    @property
    def given(self) -> bool:
        """Whether the trajectory is a table (else it is computed)."""
        return bool(self.time)

    def launch(self) -> Launch:
        """The launch of the computed ascent (:class:`loads.environment.trajectory.Launch`)."""
        return Launch(self.launch_angle, self.pitch_over_angle, self.pitch_over_time,
                      launch_altitude=self.launch_altitude)


@dataclass(frozen=True)
class Source:
    """Where a vehicle was read from: the TOML and station CSV, path and text."""

    path: Path
    text: str
    stations_path: Path
    stations_text: str


@dataclass(frozen=True)
class Vehicle:
    """A launch vehicle or missile, in one consistent unit system.

    Parameters
    ----------
    name : for tables and titles.
    table : the station table (structure: EI, KAG, EA, rhoA, rhoI, diameter per bay).
    stages : at least one; ordered by ignition (sorted on construction).
    units : the unit system of every number (default SI).
    elements_per_bay : equal Timoshenko elements per bay (attachments add nodes).
    gravity : standard gravity in ``units`` (default: 9.80665 m/s^2 converted).
    masses, joints, tanks : point masses, rotational joints, liquid-propellant tanks.
    motors : solid-propellant grains.
    fins : fin sets (aerodynamic normal force at a station, in flight).
    liquid : how each tank's non-sloshing liquid sits on the beam: ``"distributed"``
        along its wetted length (seed 001 sec. 2.2: mass and rotary inertia per length
        giving each tank's liquid the mass, CG and pitch inertia of the capped tank) or
        ``"lumped"`` (one point mass with that inertia, for comparison).
    launcher : the launcher and its supports (None: no launcher analyses).
    longitudinal : data of the longitudinal analog (None: no thrust study).
    control : autopilot and actuator (None: no closed-loop flight analysis).
    flight_conditions : points of the trajectory for the in-flight analyses.
    trajectory : the flight path (a table or a computed ascent); None: none.
    flight_times : s from lift-off, the flight configurations the report shows.
    design : factors of safety and load events (``[design]``; default: the usual
        factors and the default events of :func:`loads.design.loads.default_events`).
    allowables : line-load allowables per bay (optional station-table columns).
    settings : analysis options read from the file's ``[analysis.<name>]`` tables (one
        instance per analysis named; :meth:`options` gives the defaults for the others).
    source : the files it was read from (None when built in Python); not part of its
        identity (equality, :meth:`digest`).
    """

    name: str
    table: StationTable
    stages: tuple[Stage, ...]
    units: UnitSystem = SI
    elements_per_bay: int = 4
    gravity: float | None = None
    masses: tuple[PointItem, ...] = ()
    joints: tuple[JointItem, ...] = ()
    tanks: tuple[Tank, ...] = ()
    motors: tuple[Motor, ...] = ()
    fins: tuple[Fin, ...] = ()
    liquid: str = "distributed"
    launcher: Launcher | None = None
    longitudinal: Longitudinal | None = None
    control: ControlSystem | None = None
    flight_conditions: tuple[FlightCondition, ...] = ()
    trajectory: TrajectoryInput | None = None
    flight_times: tuple[float, ...] = (0.0,)
    design: DesignSpec = field(default_factory=DesignSpec)
    allowables: Allowables | None = None
    settings: tuple[Options, ...] = ()
    source: Source | None = field(default=None, compare=False, repr=False)
    # Configurations already built (see StickModel.memoized): a campaign's cases of one
    # vehicle share their stick models and so the modes solved on them; never pickled.
    _memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    __repr__ = summary_repr  # one line, not the arrays

    def __getstate__(self) -> dict:
        return self.__dict__ | {"_memo": {}}

    def __post_init__(self) -> None:
        # fields are named as the file names them, so that one message serves both
        _text("[vehicle] name", self.name)
        if not isinstance(self.units, UnitSystem):
            raise InputError("[vehicle] units", self.units, "must be a loads.units.UnitSystem")
        if not isinstance(self.table, StationTable):
            raise InputError("table", type(self.table).__name__, "must be a StationTable")
        checks.integer("[vehicle] elements_per_bay", self.elements_per_bay, minimum=1)
        checks.choice("[vehicle] liquid", self.liquid, LIQUID_MODELS)
        g = self.units.gravity if self.gravity is None else self.gravity
        object.__setattr__(self, "gravity", checks.positive("[vehicle] gravity", g))
        for name, kind in (("masses", PointItem), ("joints", JointItem), ("tanks", Tank),
                           ("motors", Motor), ("fins", Fin), ("stages", Stage),
                           ("flight_conditions", FlightCondition), ("settings", Options)):
            object.__setattr__(self, name, _items(name, getattr(self, name), kind))
        object.__setattr__(self, "stages", tuple(sorted(self.stages, key=lambda s: s.ignition)))
        times = _items("[analysis] flight_times", self.flight_times, (int, float))
        object.__setattr__(self, "flight_times", tuple(
            checks.non_negative(f"[analysis] flight_times[{i}]", t) for i, t in enumerate(times)))
        if not isinstance(self.design, DesignSpec):
            raise InputError("design", type(self.design).__name__, "must be a DesignSpec")
        n_bays = len(self.table.stations) - 1
        if self.allowables is not None and len(self.allowables.compression) != n_bays:
            raise InputError("allowables", len(self.allowables.compression),
                             f"needs one row per bay ({n_bays})")
        for name, part in (("launcher", Launcher), ("longitudinal", Longitudinal),
                           ("control", ControlSystem), ("trajectory", TrajectoryInput),
                           ("allowables", Allowables)):
            val = getattr(self, name)
            if val is not None and not isinstance(val, part):
                raise InputError(name, type(val).__name__, f"must be a {part.__name__} or None")
        _check_assembly(self)

    # --- the flight sequence -------------------------------------------------------

    def separation(self, stage: Stage) -> float:
        """When ``stage`` is dropped (s): its ``separation``, else the next stage's
        ignition; inf for the last stage."""
        i = self.stages.index(stage)
        if stage.separation is not None:
            return stage.separation
        return self.stages[i + 1].ignition if i + 1 < len(self.stages) else np.inf

    def phase(self, time: float) -> Phase:
        """What flies at ``time`` (s from lift-off): the stack of the last stage not yet
        separated, burning or coasting."""
        time = checks.non_negative("time", time)
        stage = self.stages[-1]
        for s in self.stages:
            if time < self.separation(s):
                stage = s
                break
        burning = stage.ignition <= time <= stage.burnout
        return Phase(time, stage, stage.thrust if burning else 0.0)

    def stage_at(self, time: float) -> Stage:
        """The stage whose stack flies at ``time`` (burning or coasting; see
        :meth:`phase`)."""
        return self.phase(time).stage

    def burn_fraction(self, item: Tank | Motor, time: float) -> float:
        """Fraction of ``item``'s propellant left at ``time``: 1 before its stage's
        ignition, falling linearly to 0 at its burnout."""
        stage = next(s for s in self.stages if s.number == item.stage)
        return float(np.clip(1.0 - (time - stage.ignition) / stage.burn_time, 0.0, 1.0))

    def propellant(self, time: float) -> dict[str, float]:
        """Propellant mass in each tank and motor of the flying stack at ``time``, by
        name (those dropped with an earlier stage are absent)."""
        aft = self.stage_at(time).aft_station
        parts: tuple[Tank | Motor, ...] = (*self.tanks, *self.motors)
        return {p.name: p.propellant_mass * self.burn_fraction(p, time) for p in parts
                if (p.bottom if isinstance(p, Tank) else p.aft) <= aft + 1e-12}

    def configuration(self, config: str = "flight", time: float = 0.0) -> Configuration:
        """The stick model and axial condition on the ``"launcher"`` (lift-off, gravity,
        launcher springs) or in ``"flight"`` at ``time`` s (free-free, follower thrust).
        See :func:`loads.vehicle.configuration.configuration`; built once per ``config``
        and ``time`` (the vehicle is immutable), so the modes solved on it are kept."""
        key = (checks.choice("config", config, CONFIGS), checks.non_negative("time", time))
        return memoized(self._memo, key, lambda: configuration(self, config, time),
                        CONFIGURATIONS_KEPT, keep=("digest",))

    @property
    def g(self) -> float:
        """Standard gravity in the vehicle's units (``gravity`` as resolved)."""
        assert self.gravity is not None  # resolved on construction
        return self.gravity

    # --- settings ------------------------------------------------------------------

    def options(self, cls: type[O]) -> O:
        """The options of ``cls``'s analysis as the vehicle file sets them (the class's
        defaults where the file is silent)."""
        for o in self.settings:
            if type(o) is cls:
                return o
        return cls()

    def flight_condition(self, name: str | None = None) -> FlightCondition:
        """The ``[[flight_condition]]`` called ``name`` (None: the first)."""
        if not self.flight_conditions:
            raise InputError("flight_condition", None,
                             "the vehicle has no [[flight_condition]] (time, velocity, "
                             "density of the in-flight analyses)")
        if name is None:
            return self.flight_conditions[0]
        for c in self.flight_conditions:
            if c.name == name:
                return c
        raise InputError("flight condition", name, "is not one of the vehicle's: "
                         + ", ".join(repr(c.name) for c in self.flight_conditions))

    # --- variants and files (loads.vehicle.builder; imported when called: it imports
    # this module) -------------------------------------------------------------------

    def with_mass(self, name: str, x: float, mass: float, inertia: float = 0.0) -> Vehicle:
        """This vehicle with a point mass added to it, so that every configuration
        (its ``a_x = T / m``, slosh springs, launcher weight) carries the mass; see
        :func:`loads.vehicle.builder.with_mass`."""
        from loads.vehicle import builder  # noqa: PLC0415 - it imports this module
        return builder.with_mass(self, name, x, mass, inertia)

    def moved_mass(self, name: str, x: float) -> Vehicle:
        """This vehicle with its point mass ``name`` at station ``x``
        (:func:`loads.vehicle.builder.moved_mass`)."""
        from loads.vehicle import builder  # noqa: PLC0415 - it imports this module
        return builder.moved_mass(self, name, x)

    def without_mass(self, name: str) -> Vehicle:
        """This vehicle without its point mass ``name``
        (:func:`loads.vehicle.builder.without_mass`)."""
        from loads.vehicle import builder  # noqa: PLC0415 - it imports this module
        return builder.without_mass(self, name)

    def scaled_stiffness(self, factor: float,
                         region: tuple[float, float] | None = None) -> Vehicle:
        """This vehicle with EI, KAG, EA of its bays (those whose midpoint lies in
        ``region``) times ``factor`` (:func:`loads.vehicle.builder.scaled_stiffness`)."""
        from loads.vehicle import builder  # noqa: PLC0415 - it imports this module
        return builder.scaled_stiffness(self, factor, region)

    def with_fill(self, tank_name: str, fraction: float) -> Vehicle:
        """This vehicle with the tank ``tank_name`` loaded to ``fraction`` (0 to 1) of
        its capacity (:func:`loads.vehicle.builder.with_fill`)."""
        from loads.vehicle import builder  # noqa: PLC0415 - it imports this module
        return builder.with_fill(self, tank_name, fraction)

    def with_joint(self, name: str, x: float, stiffness: float) -> Vehicle:
        """This vehicle with a rotational joint added at station ``x``
        (:func:`loads.vehicle.builder.with_joint`)."""
        from loads.vehicle import builder  # noqa: PLC0415 - it imports this module
        return builder.with_joint(self, name, x, stiffness)

    def joint_stiffness(self, name: str, stiffness: float) -> Vehicle:
        """This vehicle with its joint ``name`` of rotational ``stiffness``
        (:func:`loads.vehicle.builder.joint_stiffness`)."""
        from loads.vehicle import builder  # noqa: PLC0415 - it imports this module
        return builder.joint_stiffness(self, name, stiffness)

    def to_files(self, folder: str | Path, name: str | None = None) -> Path:
        """Write this vehicle as a TOML + station CSV pair in ``folder`` that reads back
        equal; returns the TOML's path (:func:`loads.vehicle.builder.to_files`)."""
        from loads.vehicle import builder  # noqa: PLC0415 - it imports this module
        return builder.to_files(self, folder, name)

    # --- identity ------------------------------------------------------------------

    def as_dict(self) -> dict[str, Any]:
        """Every input as plain JSON-able values (the source files excluded)."""
        return {f.name: _plain(getattr(self, f.name)) for f in fields(self)
                if f.name not in ("source", "_memo")}

    def digest(self) -> str:
        """SHA-256 of :meth:`as_dict`: equal for equal inputs, whatever file layout,
        comments or unit spelling they came from."""
        if "digest" not in self._memo:  # every campaign record carries it
            blob = json.dumps(self.as_dict(), sort_keys=True, allow_nan=True)
            self._memo["digest"] = hashlib.sha256(blob.encode()).hexdigest()
        return self._memo["digest"]


def _items(name: str, value: Any, kind: type | tuple[type, ...]) -> tuple:
    """``value`` as a tuple of ``kind``, or an error naming what is there instead."""
    if isinstance(value, (str, bytes)) or not isinstance(value, (tuple, list)):
        raise InputError(name, type(value).__name__, "must be a tuple (or list) of "
                         + (kind.__name__ if isinstance(kind, type) else "numbers"))
    for i, it in enumerate(value):
        if isinstance(it, bool) or not isinstance(it, kind):
            raise InputError(f"{name}[{i}]", type(it).__name__, "must be a "
                             + (kind.__name__ if isinstance(kind, type) else "number"))
    return tuple(value)


def launcher_of(vehicle: Vehicle) -> Launcher:
    """The vehicle's launcher, or an error saying the analysis needs one."""
    if vehicle.launcher is None:
        raise InputError("launcher", MISSING, "the vehicle has no [launcher] table: the "
                         "ground analyses need the vehicle standing on one")
    return vehicle.launcher


def _text(field_name: str, value: Any) -> None:
    if not isinstance(value, str):
        raise InputError(field_name, value, "must be text")


def _plain(value: Any) -> Any:
    if isinstance(value, UnitSystem):
        return value.name
    if isinstance(value, Options):
        return {"analysis": value.analysis, **{k: _plain(v) for k, v in value.as_dict().items()}}
    if is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in fields(value)}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


def _check_assembly(v: Vehicle) -> None:
    """How the parts fit together: on the vehicle, on a stage, in order."""
    st = v.table.stations
    x0, x1 = float(st[0]), float(st[-1])
    for i, m in enumerate(v.masses):
        _on(f"{item_label('mass', i, m.name)} x", m.x, x0, x1)
    for i, f in enumerate(v.fins):
        _on(f"{item_label('fin', i, f.name)} x", f.x, x0, x1)
    for i, j in enumerate(v.joints):
        if not x0 < j.x < x1:
            raise InputError(f"{item_label('joint', i, j.name)} x", j.x,
                             f"must lie inside the vehicle, within ({x0:g}, {x1:g})")
    if not v.stages:
        raise InputError("[[stage]]", None, "at least one stage is required")
    numbers = [s.number for s in v.stages]
    for i, s in enumerate(v.stages):
        where = item_label("stage", i, f"stage {s.number}")
        if numbers.count(s.number) > 1:
            raise InputError(f"{where} number", s.number, "is used by two stages")
        _on(f"{where} gimbal", s.gimbal, x0, x1)
        if not np.any(np.isclose(st, s.aft_station, rtol=0, atol=1e-9 * (x1 - x0))):
            raise InputError(f"{where} aft_station", s.aft_station,
                             "must be a station of the station table (a bay boundary)")
        if i > 0:
            prev = v.stages[i - 1]
            if s.ignition < prev.burnout:
                raise InputError(f"{where} ignition", s.ignition, f"must follow the "
                                 f"burnout of stage {prev.number} at {prev.burnout:g} s")
            if prev.separation is not None and prev.separation > s.ignition:
                raise InputError(f"{item_label('stage', i - 1, f'stage {prev.number}')} "
                                 "separation", prev.separation, f"must not follow the "
                                 f"ignition of stage {s.number} at {s.ignition:g} s")
            if not s.aft_station < prev.aft_station:
                raise InputError(f"{where} aft_station", s.aft_station,
                                 f"must lie forward of stage {prev.number}'s "
                                 f"({prev.aft_station:g}): a later stage flies without "
                                 "the earlier one")
    first = v.stages[0]
    if not np.isclose(first.aft_station, x1, rtol=0, atol=1e-9 * (x1 - x0)):
        raise InputError(f"{item_label('stage', 0, f'stage {first.number}')} aft_station",
                         first.aft_station, f"must be the aft end of the station table "
                         f"({x1:g}): bays aft of it would belong to no stage")
    if v.stages[-1].separation is not None:
        last = v.stages[-1]
        raise InputError(f"{item_label('stage', len(v.stages) - 1, f'stage {last.number}')}"
                         " separation", last.separation, "the last stage is never dropped "
                         "(leave separation out)")
    names = [t.name for t in v.tanks] + [m.name for m in v.motors]
    spans = []
    parts: tuple[tuple[str, tuple[Tank | Motor, ...]], ...] = (("tank", v.tanks),
                                                               ("motor", v.motors))
    for kind, items in parts:
        for i, t in enumerate(items):
            where = item_label(kind, i, t.name)
            fwd, aft = (t.top, t.bottom) if isinstance(t, Tank) else (t.fwd, t.aft)
            ends = ("top", "bottom") if isinstance(t, Tank) else ("fwd", "aft")
            _on(f"{where} {ends[0]}", fwd, x0, x1)
            _on(f"{where} {ends[1]}", aft, x0, x1)
            if names.count(t.name) > 1:
                raise InputError(f"{where} name", t.name, "is the name of another tank or "
                                 "motor (the propellant is tracked by name)")
            if t.stage not in numbers:
                raise InputError(f"{where} stage", t.stage, "names no [[stage]] (stages: "
                                 + ", ".join(map(str, numbers)) + ")")
            own = next(s for s in v.stages if s.number == t.stage)
            if aft > own.aft_station + 1e-9 * (x1 - x0):
                raise InputError(f"{where} {ends[1]}", aft, f"lies aft of its stage's aft "
                                 f"station {own.aft_station:g}")
            spans.append((fwd, aft, where, ends))
    spans.sort()
    for (_, a1, wa, _), (b0, _, wb, eb) in zip(spans, spans[1:]):
        if b0 < a1:
            raise InputError(f"{wb} {eb[0]}", b0, f"overlaps {wa} (aft end {a1:g})")
    if v.launcher is not None:
        for i, sup in enumerate(v.launcher.supports):
            _on(f"[[launcher.support]] #{i + 1} x" if len(v.launcher.supports) > 1
                else "[launcher] x", sup.x, x0, x1)
        first = v.stages[0]
        if first.ignition != 0.0:
            raise InputError(f"{item_label('stage', 0, f'stage {first.number}')} ignition",
                             first.ignition, "must be 0 for a vehicle on a launcher: lift-off "
                             "is at the first ignition")
    for i, time in enumerate(v.flight_times):
        checks.non_negative(f"[analysis] flight_times[{i}]", time)
    cnames = [c.name for c in v.flight_conditions]
    for i, c in enumerate(v.flight_conditions):
        where = item_label("flight_condition", i, c.name)
        if c.name and cnames.count(c.name) > 1:
            raise InputError(f"{where} name", c.name, "is used by two flight conditions")
        stage = v.stage_at(c.time)
        if v.control is not None and v.control.gyro_station > stage.aft_station:
            raise InputError("[control] gyro_station", v.control.gyro_station,
                             f"lies aft of the stack flying at {where} (stage "
                             f"{stage.number}, aft end {stage.aft_station:g})")
    if v.control is not None:
        _on("[control] gyro_station", v.control.gyro_station, x0, x1)
    kinds = [type(o) for o in v.settings]
    for o in v.settings:
        if kinds.count(type(o)) > 1:
            raise InputError("settings", o.analysis, "sets one analysis twice")

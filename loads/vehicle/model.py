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
from fem.errors import MISSING, InputError
from loads.environment.flight_condition import FlightCondition
from loads.options import Options
from loads.units import SI, UnitSystem
from loads.vehicle.configuration import Configuration, configuration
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
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        notes = tuple(self.notes) if self.notes else ("",) * n
        if len(notes) != n or not all(isinstance(s, str) for s in notes):
            raise InputError("notes", self.notes, f"needs one text per bay ({n} bays)")
        object.__setattr__(self, "notes", notes)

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

    def __post_init__(self) -> None:
        _text("name", self.name)
        checks.integer("stage", self.stage)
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

    @property
    def capacity(self) -> float:
        """Liquid mass of the full tank."""
        return self.density * np.pi * self.radius**2 * (self.bottom - self.top)


@dataclass(frozen=True)
class Stage:
    """A stage: it flies with everything forward of ``aft_station`` from ``ignition`` to
    ``ignition + burn_time`` (s), at constant ``thrust`` applied at the ``gimbal``
    station; its tanks drain in proportion over the burn."""

    number: int
    ignition: float
    burn_time: float
    thrust: float
    gimbal: float
    aft_station: float

    def __post_init__(self) -> None:
        checks.integer("number", self.number, minimum=1)
        checks.non_negative("ignition", self.ignition)
        checks.positive("burn_time", self.burn_time)
        checks.positive("thrust", self.thrust)
        checks.finite("gimbal", self.gimbal)
        checks.finite("aft_station", self.aft_station)
        if self.gimbal > self.aft_station:
            raise InputError("gimbal", self.gimbal,
                             f"must lie on the flying stack (aft end {self.aft_station:g})")

    @property
    def burnout(self) -> float:
        return self.ignition + self.burn_time


@dataclass(frozen=True)
class Launcher:
    """Launcher support at station ``x``: ``lateral`` (force/length), ``rotational``
    (moment/rad) and ``axial`` (force/length, the longitudinal model's K_0; 0 when none)
    stiffness; ``height`` of that station above the ground (sets the wind profile)."""

    x: float
    lateral: float = 0.0
    rotational: float = 0.0
    axial: float = 0.0
    height: float = 0.0

    def __post_init__(self) -> None:
        checks.finite("x", self.x)
        for name in ("lateral", "rotational", "axial", "height"):
            checks.non_negative(name, getattr(self, name))
        if self.lateral == 0 and self.rotational == 0:
            raise InputError("lateral", 0.0, "a launcher needs a lateral or rotational "
                             "stiffness > 0 (give both for hold-down posts)")


@dataclass(frozen=True)
class Longitudinal:
    """Data of the longitudinal analog: wall material (``E`` as a pressure, Poisson's
    ``nu``), target modal damping ratios of the first launcher modes, thrust rise time."""

    E: float
    nu: float
    damping: tuple[float, ...] = ()
    rise_time: float = 1.0

    def __post_init__(self) -> None:
        checks.positive("E", self.E)
        nu = checks.finite("nu", self.nu)
        if not 0.0 < nu < 0.5:
            raise InputError("nu", self.nu, "must lie in (0, 0.5)")
        damping = tuple(checks.ratio(f"damping[{i}]", z)
                        for i, z in enumerate(_items("damping", self.damping, (int, float))))
        object.__setattr__(self, "damping", damping)
        checks.positive("rise_time", self.rise_time)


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
    masses, joints, tanks : point masses, rotational joints, propellant tanks.
    launcher : the launcher support (None: the vehicle has no launcher analyses).
    longitudinal : data of the longitudinal analog (None: no thrust study).
    control : autopilot and actuator (None: no closed-loop flight analysis).
    flight_conditions : points of the trajectory for the in-flight analyses.
    flight_times : s from lift-off, the flight configurations the report shows.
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
    launcher: Launcher | None = None
    longitudinal: Longitudinal | None = None
    control: ControlSystem | None = None
    flight_conditions: tuple[FlightCondition, ...] = ()
    flight_times: tuple[float, ...] = (0.0,)
    settings: tuple[Options, ...] = ()
    source: Source | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        # fields are named as the file names them, so that one message serves both
        _text("[vehicle] name", self.name)
        if not isinstance(self.units, UnitSystem):
            raise InputError("[vehicle] units", self.units, "must be a loads.units.UnitSystem")
        if not isinstance(self.table, StationTable):
            raise InputError("table", type(self.table).__name__, "must be a StationTable")
        checks.integer("[vehicle] elements_per_bay", self.elements_per_bay, minimum=1)
        g = self.units.gravity if self.gravity is None else self.gravity
        object.__setattr__(self, "gravity", checks.positive("[vehicle] gravity", g))
        for name, kind in (("masses", PointItem), ("joints", JointItem), ("tanks", Tank),
                           ("stages", Stage), ("flight_conditions", FlightCondition),
                           ("settings", Options)):
            object.__setattr__(self, name, _items(name, getattr(self, name), kind))
        object.__setattr__(self, "stages", tuple(sorted(self.stages, key=lambda s: s.ignition)))
        times = _items("[analysis] flight_times", self.flight_times, (int, float))
        object.__setattr__(self, "flight_times", tuple(
            checks.non_negative(f"[analysis] flight_times[{i}]", t) for i, t in enumerate(times)))
        for name, part in (("launcher", Launcher), ("longitudinal", Longitudinal),
                           ("control", ControlSystem)):
            val = getattr(self, name)
            if val is not None and not isinstance(val, part):
                raise InputError(name, type(val).__name__, f"must be a {part.__name__} or None")
        _check_assembly(self)

    # --- the flight sequence -------------------------------------------------------

    def stage_at(self, time: float) -> Stage:
        """The stage burning at ``time`` (s from lift-off)."""
        for s in self.stages:
            if s.ignition <= time <= s.burnout:
                return s
        spans = ", ".join(f"stage {s.number}: {s.ignition:g}-{s.burnout:g} s"
                          for s in self.stages)
        raise InputError("time", time, f"no stage is burning then ({spans})")

    def propellant(self, time: float) -> dict[str, float]:
        """Propellant mass in each tank of the flying stack at ``time``."""
        stage = self.stage_at(time)
        left = {}
        for t in self.tanks:
            if t.bottom > stage.aft_station:
                continue  # dropped with an earlier stage
            if t.stage == stage.number:
                frac = 1.0 - (time - stage.ignition) / stage.burn_time
                left[t.name] = t.propellant_mass * max(frac, 0.0)
            else:
                left[t.name] = t.propellant_mass
        return left

    def configuration(self, config: str = "flight", time: float = 0.0) -> Configuration:
        """The stick model and axial condition on the ``"launcher"`` (lift-off, gravity,
        launcher springs) or in ``"flight"`` at ``time`` s (free-free, follower thrust).
        See :func:`loads.vehicle.configuration.configuration`."""

        return configuration(self, config, time)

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

    # --- identity ------------------------------------------------------------------

    def as_dict(self) -> dict[str, Any]:
        """Every input as plain JSON-able values (the source files excluded)."""
        return {f.name: _plain(getattr(self, f.name)) for f in fields(self)
                if f.name != "source"}

    def digest(self) -> str:
        """SHA-256 of :meth:`as_dict`: equal for equal inputs, whatever file layout,
        comments or unit spelling they came from."""
        blob = json.dumps(self.as_dict(), sort_keys=True, allow_nan=True)
        return hashlib.sha256(blob.encode()).hexdigest()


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
    tank_stages = set(numbers)
    names = [t.name for t in v.tanks]
    spans = []
    for i, t in enumerate(v.tanks):
        where = item_label("tank", i, t.name)
        _on(f"{where} top", t.top, x0, x1)
        _on(f"{where} bottom", t.bottom, x0, x1)
        if names.count(t.name) > 1:
            raise InputError(f"{where} name", t.name, "is the name of another tank (the "
                             "propellant is tracked by tank name)")
        if t.stage not in tank_stages:
            raise InputError(f"{where} stage", t.stage, "names no [[stage]] (stages: "
                             + ", ".join(map(str, numbers)) + ")")
        own = next(s for s in v.stages if s.number == t.stage)
        if t.bottom > own.aft_station + 1e-9 * (x1 - x0):
            raise InputError(f"{where} bottom", t.bottom, f"lies aft of its stage's aft "
                             f"station {own.aft_station:g}")
        spans.append((t.top, t.bottom, where))
    spans.sort()
    for (_, a1, wa), (b0, _, wb) in zip(spans, spans[1:]):
        if b0 < a1:
            raise InputError(f"{wb} top", b0, f"overlaps {wa} (bottom {a1:g})")
    if v.launcher is not None:
        _on("[launcher] x", v.launcher.x, x0, x1)
    for i, time in enumerate(v.flight_times):
        try:
            v.stage_at(time)
        except InputError as err:
            raise InputError(f"[analysis] flight_times[{i}]", time, err.expected) from None
    cnames = [c.name for c in v.flight_conditions]
    for i, c in enumerate(v.flight_conditions):
        where = item_label("flight_condition", i, c.name)
        if c.name and cnames.count(c.name) > 1:
            raise InputError(f"{where} name", c.name, "is used by two flight conditions")
        try:
            stage = v.stage_at(c.time)
        except InputError as err:
            raise InputError(f"{where} time", c.time, err.expected) from None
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

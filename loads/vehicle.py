"""Vehicle description (TOML + CSV station table) and its analysis configurations.

A vehicle file is a TOML document with a ``[vehicle]`` table naming the CSV station
table, and arrays of tables ``[[mass]]``, ``[[joint]]``, ``[[tank]]``, ``[[stage]]``
plus ``[launcher]`` and ``[analysis]``; the embedded default
(``loads/data/default_vehicle.toml``) documents every key. From it,
:meth:`Vehicle.configuration` builds the lateral :class:`beams.StickModel` of the
vehicle on its launcher at lift-off or in flight at a given time, with the propellant
remaining, the slosh analog of each tank at the current axial acceleration, and the
axial condition (gravity with a fixed-direction reaction on the pad; follower thrust
at the gimbal in flight).

Units: SI throughout (m, kg, s, N); stations from the nose tip, positive aft.
"""

from __future__ import annotations

import csv
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from beams import StickModel
from beams.modes import Modes
from beams.slosh import cylindrical_tank_slosh
from fem.errors import InputError

CONFIGS = ("launcher", "flight")
# A tank holding less than this fraction of its loaded propellant (the last seconds before
# burnout) gets no slosh analog: its liquid is a point mass at the tank bottom. The
# analog's masses would sit a fraction of a millimetre from the bottom station with a
# spring below the round-off of the assembled stiffness, and its mode carries no load.
MIN_SLOSH_FILL = 1e-4


@dataclass(frozen=True)
class StationTable:
    """Per-bay properties between consecutive stations (see the CSV header)."""

    stations: np.ndarray
    EI: np.ndarray
    KAG: np.ndarray
    EA: np.ndarray
    rhoA: np.ndarray
    rhoI: np.ndarray
    diameter: np.ndarray
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class PointItem:
    """A point mass of the vehicle (kg, kg m^2 about its own CG)."""

    name: str
    x: float
    mass: float
    inertia: float


@dataclass(frozen=True)
class JointItem:
    name: str
    x: float
    stiffness: float


@dataclass(frozen=True)
class Tank:
    """Upright flat-bottom cylindrical tank; the liquid fills from ``bottom`` (aft)."""

    name: str
    stage: int
    top: float
    bottom: float
    radius: float
    density: float
    propellant_mass: float

    @property
    def capacity(self) -> float:
        return self.density * np.pi * self.radius**2 * (self.bottom - self.top)


@dataclass(frozen=True)
class Stage:
    number: int
    ignition: float
    burn_time: float
    thrust: float
    gimbal: float
    aft_station: float


@dataclass(frozen=True)
class Launcher:
    """Launcher support at station ``x``: lateral (N/m), rotational (N m/rad) and axial
    (N/m, the longitudinal model's K_0; 0 when the file gives none) stiffness; ``height``
    of that station above the ground (m; sets the ground-wind profile on the vehicle)."""

    x: float
    lateral: float
    rotational: float
    axial: float = 0.0
    height: float = 0.0


@dataclass(frozen=True)
class Longitudinal:
    """Data of the longitudinal analog: wall material (E in Pa, Poisson's ratio), target
    modal damping ratios of the first launcher modes, thrust rise time (s)."""

    E: float
    nu: float
    damping: tuple[float, ...]
    rise_time: float


@dataclass(frozen=True)
class Configuration:
    """One analysis condition of the vehicle.

    Attributes
    ----------
    label : e.g. ``"flight t=60 s"``
    config : ``"launcher"`` or ``"flight"``
    time : s from lift-off
    model : the lateral stick model (supports included on the launcher)
    axial_acceleration : m/s^2 (gravity on the launcher, thrust / mass in flight)
    thrust_station : axial reaction station (launcher support or engine gimbal)
    mass : total mass (kg)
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

    def modes(self, n: int = 12) -> Modes:
        """Modes of this configuration (axial load included)."""
        return self.model.modes(n, axial_acceleration=self.axial_acceleration,
                                thrust_station=self.thrust_station)


@dataclass(frozen=True)
class Vehicle:
    """A vehicle read from a file; build analysis models with :meth:`configuration`."""

    name: str
    table: StationTable
    elements_per_bay: int
    gravity: float
    masses: tuple[PointItem, ...]
    joints: tuple[JointItem, ...]
    tanks: tuple[Tank, ...]
    stages: tuple[Stage, ...]
    launcher: Launcher | None
    flight_times: tuple[float, ...]
    source: str = ""
    longitudinal: Longitudinal | None = None

    def stage_at(self, time: float) -> Stage:
        """The stage burning at ``time`` (s from lift-off)."""
        for s in self.stages:
            if s.ignition <= time <= s.ignition + s.burn_time:
                return s
        spans = ", ".join(f"stage {s.number}: {s.ignition:g}-{s.ignition + s.burn_time:g} s"
                          for s in self.stages)
        raise InputError("time", time, f"no stage is burning then ({spans})")

    def propellant(self, time: float) -> dict[str, float]:
        """Propellant mass (kg) in each tank of the flying stack at ``time``."""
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
        launcher springs) or in ``"flight"`` at ``time`` s (free-free, follower thrust)."""
        if config not in CONFIGS:
            raise InputError("config", config, f"must be one of {CONFIGS}")
        time = float(time)
        launcher = self.launcher
        if config == "launcher":
            if launcher is None:
                raise InputError("launcher", None, "the vehicle file has no [launcher] table")
            if time != 0.0:
                raise InputError("time", time, "the launcher configuration is at lift-off (0 s)")
            stage = self.stage_at(0.0)
        else:
            stage = self.stage_at(time)
        propellant = self.propellant(time)
        aft = stage.aft_station
        model, slosh_f = self._stick(aft, propellant, self._acceleration(config, stage, propellant))
        mass = model.mass_properties().mass
        if launcher is not None and config == "launcher":
            model = model.add_spring(launcher.x, launcher.lateral, launcher.rotational)
            accel, station, label = self.gravity, launcher.x, "launcher (lift-off)"
        else:
            accel, station, label = stage.thrust / mass, stage.gimbal, f"flight t={time:g} s"
        return Configuration(label=label, config=config, time=time, model=model,
                             axial_acceleration=accel, thrust_station=station, mass=mass,
                             slosh_frequency=slosh_f)

    def _acceleration(self, config: str, stage: Stage, propellant: dict[str, float]) -> float:
        """Axial acceleration that sets the slosh springs: g on the pad, T/m in flight."""
        if config == "launcher":
            return self.gravity
        dry = self._stick(stage.aft_station, {k: 0.0 for k in propellant}, 1.0)[0]
        return stage.thrust / (dry.mass_properties().mass + sum(propellant.values()))

    def _stick(self, aft: float, propellant: dict[str, float], accel: float):
        tb = self.table
        keep = np.flatnonzero(tb.stations[1:] <= aft + 1e-12)
        if keep.size == 0 or not np.isclose(tb.stations[keep[-1] + 1], aft):
            raise InputError("aft_station", aft, "must be a station of the station table")
        bays = slice(0, keep[-1] + 1)
        model = StickModel(
            stations=tb.stations[: keep[-1] + 2], EI=tb.EI[bays], KAG=tb.KAG[bays],
            rhoA=tb.rhoA[bays], rhoI=tb.rhoI[bays], EA=tb.EA[bays],
            diameter=tb.diameter[bays], elements_per_bay=self.elements_per_bay,
            name=self.name,
        )
        for m in self.masses:
            if m.x <= aft:
                model = model.add_mass(m.x, m.mass, m.inertia, m.name)
        for j in self.joints:
            if j.x < aft:
                model = model.add_joint(j.x, j.stiffness)
        slosh_f = {}
        for t in self.tanks:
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


# --- reading files -----------------------------------------------------------------


def default_vehicle() -> Vehicle:
    """The embedded default vehicle (``loads/data/default_vehicle.toml``)."""
    with resources.as_file(resources.files("loads") / "data" / "default_vehicle.toml") as p:
        return load_vehicle(p)


def vehicle_from(path: str | Path | None) -> Vehicle:
    """The vehicle in ``path``, or the embedded default vehicle when ``path`` is None
    (what every command does with its ``--vehicle`` option)."""
    return default_vehicle() if path is None else load_vehicle(path)


def default_vehicle_path() -> Path:
    return Path(str(resources.files("loads") / "data" / "default_vehicle.toml"))


def load_vehicle(path: str | Path) -> Vehicle:
    """Read a vehicle TOML file (and the station CSV it names).

    Raises
    ------
    InputError
        Naming the file, the table and the key of any missing or bad value.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("vehicle file", str(path), "does not exist")
    try:
        doc = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        raise InputError("vehicle file", str(path), f"is not valid TOML: {err}") from None
    r = _Reader(path.name)
    head = r.table(doc, "vehicle")
    csv_path = path.parent / r.get(head, "stations", "vehicle", str)
    table = read_station_table(csv_path)
    vehicle = Vehicle(
        name=r.get(head, "name", "vehicle", str, default=path.stem),
        table=table,
        elements_per_bay=r.get(head, "elements_per_bay", "vehicle", int, default=4),
        gravity=r.positive(head, "gravity", "vehicle", default=9.80665),
        masses=tuple(
            PointItem(name=r.get(m, "name", f"mass[{i}]", str, default=f"mass {i}"),
                      x=r.number(m, "x", f"mass[{i}]"),
                      mass=r.positive(m, "mass", f"mass[{i}]"),
                      inertia=r.non_negative(m, "inertia", f"mass[{i}]", default=0.0))
            for i, m in enumerate(r.array(doc, "mass"))),
        joints=tuple(
            JointItem(name=r.get(j, "name", f"joint[{i}]", str, default=f"joint {i}"),
                      x=r.number(j, "x", f"joint[{i}]"),
                      stiffness=r.positive(j, "stiffness", f"joint[{i}]"))
            for i, j in enumerate(r.array(doc, "joint"))),
        tanks=tuple(_tank(r, t, i) for i, t in enumerate(r.array(doc, "tank"))),
        stages=tuple(sorted((_stage(r, s, i) for i, s in enumerate(r.array(doc, "stage"))),
                            key=lambda s: s.ignition)),
        launcher=_launcher(r, doc.get("launcher")),
        flight_times=tuple(float(t) for t in doc.get("analysis", {}).get("flight_times", [0.0])),
        source=str(path),
        longitudinal=_longitudinal(r, doc.get("longitudinal")),
    )
    _check_vehicle(vehicle, path.name)
    return vehicle


def read_station_table(path: str | Path) -> StationTable:
    """Read a station CSV: columns ``x_fwd, x_aft, EI, KAG, EA, rhoA, rhoI, diameter``
    (optional ``note``), one row per bay, contiguous; ``#`` lines are comments."""
    path = Path(path)
    if not path.is_file():
        raise InputError("stations", str(path), "station table file does not exist")
    cols = ("x_fwd", "x_aft", "EI", "KAG", "EA", "rhoA", "rhoI", "diameter")
    lines = [ln for ln in path.read_text().splitlines()
             if ln.strip() and not ln.lstrip().startswith("#")]
    reader = csv.DictReader(lines)
    missing = [c for c in cols if c not in (reader.fieldnames or [])]
    if missing:
        raise InputError(f"{path.name} columns", reader.fieldnames, f"missing {missing}")
    rows = list(reader)
    if not rows:
        raise InputError(path.name, "no rows", "needs at least one bay")
    data = {c: np.empty(len(rows)) for c in cols}
    for i, row in enumerate(rows):
        for c in cols:
            try:
                data[c][i] = float(row[c])
            except (TypeError, ValueError):
                raise InputError(f"{path.name} row {i + 1} column {c}", row[c],
                                 "must be a number") from None
    gaps = np.flatnonzero(data["x_aft"][:-1] != data["x_fwd"][1:])
    if gaps.size:
        i = int(gaps[0])
        raise InputError(f"{path.name} row {i + 2} x_fwd", data["x_fwd"][i + 1],
                         f"bays must be contiguous: previous x_aft is {data['x_aft'][i]}")
    stations = np.concatenate([data["x_fwd"][:1], data["x_aft"]])
    return StationTable(stations=stations, EI=data["EI"], KAG=data["KAG"], EA=data["EA"],
                        rhoA=data["rhoA"], rhoI=data["rhoI"], diameter=data["diameter"],
                        notes=tuple(r.get("note", "") or "" for r in rows))


class _Reader:
    """Typed access to TOML tables with errors naming file, table and key."""

    def __init__(self, file: str) -> None:
        self.file = file

    def table(self, doc: dict, key: str) -> dict:
        if not isinstance(doc.get(key), dict):
            raise InputError(f"{self.file} [{key}]", doc.get(key), "table is missing")
        return doc[key]

    def array(self, doc: dict, key: str) -> list[dict]:
        val = doc.get(key, [])
        if not isinstance(val, list) or not all(isinstance(v, dict) for v in val):
            raise InputError(f"{self.file} [[{key}]]", val, "must be an array of tables")
        return val

    _missing = object()

    def get(self, t: dict, key: str, where: str, typ, default=_missing):
        if key not in t:
            if default is self._missing:
                raise InputError(f"{self.file} {where}.{key}", None, "is required")
            return default
        val = t[key]
        if typ is float and isinstance(val, int) and not isinstance(val, bool):
            val = float(val)
        if not isinstance(val, typ) or isinstance(val, bool):
            raise InputError(f"{self.file} {where}.{key}", val, f"must be {typ.__name__}")
        return val

    def number(self, t, key, where, default=_missing) -> float:
        v = self.get(t, key, where, float, default)
        if not np.isfinite(v):
            raise InputError(f"{self.file} {where}.{key}", v, "must be finite")
        return v

    def positive(self, t, key, where, default=_missing) -> float:
        v = self.number(t, key, where, default)
        if v <= 0:
            raise InputError(f"{self.file} {where}.{key}", v, "must be > 0")
        return v

    def non_negative(self, t, key, where, default=_missing) -> float:
        v = self.number(t, key, where, default)
        if v < 0:
            raise InputError(f"{self.file} {where}.{key}", v, "must be >= 0")
        return v


def _tank(r: _Reader, t: dict, i: int) -> Tank:
    w = f"tank[{i}]"
    tank = Tank(name=r.get(t, "name", w, str, default=f"tank {i}"),
                stage=r.get(t, "stage", w, int), top=r.number(t, "top", w),
                bottom=r.number(t, "bottom", w), radius=r.positive(t, "radius", w),
                density=r.positive(t, "density", w),
                propellant_mass=r.non_negative(t, "propellant_mass", w))
    if tank.bottom <= tank.top:
        raise InputError(f"{r.file} {w}.bottom", tank.bottom,
                         f"must be aft of top ({tank.top}): the liquid fills from the bottom")
    if tank.propellant_mass > tank.capacity * (1 + 1e-9):
        raise InputError(f"{r.file} {w}.propellant_mass", tank.propellant_mass,
                         f"exceeds the tank capacity {tank.capacity:.1f} kg")
    return tank


def _stage(r: _Reader, s: dict, i: int) -> Stage:
    w = f"stage[{i}]"
    return Stage(number=r.get(s, "number", w, int), ignition=r.non_negative(s, "ignition", w),
                 burn_time=r.positive(s, "burn_time", w), thrust=r.positive(s, "thrust", w),
                 gimbal=r.number(s, "gimbal", w), aft_station=r.number(s, "aft_station", w))


def _launcher(r: _Reader, t: dict | None) -> Launcher | None:
    if t is None:
        return None
    return Launcher(x=r.number(t, "x", "launcher"),
                    lateral=r.non_negative(t, "lateral", "launcher", default=0.0),
                    rotational=r.non_negative(t, "rotational", "launcher", default=0.0),
                    axial=r.non_negative(t, "axial", "launcher", default=0.0),
                    height=r.non_negative(t, "height", "launcher", default=0.0))


def _longitudinal(r: _Reader, t: dict | None) -> Longitudinal | None:
    if t is None:
        return None
    nu = r.number(t, "nu", "longitudinal")
    if not 0.0 < nu < 0.5:
        raise InputError(f"{r.file} longitudinal.nu", nu, "must lie in (0, 0.5)")
    damping = t.get("damping", [])
    if not isinstance(damping, list) or not all(
            isinstance(z, (int, float)) and 0 <= z < 1 for z in damping):
        raise InputError(f"{r.file} longitudinal.damping", damping,
                         "must be a list of damping ratios in [0, 1)")
    return Longitudinal(E=r.positive(t, "E", "longitudinal"), nu=nu,
                        damping=tuple(float(z) for z in damping),
                        rise_time=r.positive(t, "rise_time", "longitudinal", default=1.0))


def _check_vehicle(v: Vehicle, file: str) -> None:
    x0, x1 = v.table.stations[0], v.table.stations[-1]

    def on(where: str, x: float) -> None:
        if not (x0 <= x <= x1):
            raise InputError(f"{file} {where}", x, f"must lie on the vehicle [{x0}, {x1}]")

    for i, m in enumerate(v.masses):
        on(f"mass[{i}].x", m.x)
    for i, j in enumerate(v.joints):
        on(f"joint[{i}].x", j.x)
    for i, t in enumerate(v.tanks):
        on(f"tank[{i}].top", t.top)
        on(f"tank[{i}].bottom", t.bottom)
        if t.stage not in {s.number for s in v.stages}:
            raise InputError(f"{file} tank[{i}].stage", t.stage, "names no [[stage]]")
    if not v.stages:
        raise InputError(f"{file} [[stage]]", None, "at least one stage is required")
    for i, s in enumerate(v.stages):
        on(f"stage[{i}].gimbal", s.gimbal)
        on(f"stage[{i}].aft_station", s.aft_station)
        if s.gimbal > s.aft_station:
            raise InputError(f"{file} stage[{i}].gimbal", s.gimbal,
                             f"must lie on the flying stack (aft end {s.aft_station})")
    if v.launcher is not None:
        on("launcher.x", v.launcher.x)
    for time in v.flight_times:
        v.stage_at(time)

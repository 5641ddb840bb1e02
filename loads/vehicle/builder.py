"""Variants of a vehicle built in code, and a vehicle written back to its files.

Each variant function takes a :class:`~loads.vehicle.Vehicle` and returns a new one
(the vehicle is immutable): a point mass added, moved or removed, the bays' stiffness
scaled, a tank's fill level set, a joint added or stiffened. The result is built by the
vehicle's own constructor, so it passes the checks a file passes, and a bad value is
refused with the message :func:`~loads.vehicle.load_vehicle` gives for the same value
written in the file, less the file name (``[[mass]] #7 "ballast" x = 40.0: must lie on
the vehicle, within [0, 30]``). Everything derived from the vehicle is derived again:
the configurations are rebuilt from it, so the flight axial acceleration ``a_x = T / m``,
the slosh analogs (set by ``a_x`` and the fill) and the weight on the launcher follow a
variant's masses. What is changed is the :class:`Vehicle`, never a derived
:class:`beams.StickModel`: ``vehicle.configuration(...).model.add_mass(...)`` gives a
heavier beam under the old ``a_x``.

A variant forgets its ``source`` (None: built in Python): the files it was read from no
longer describe it (a report would name them, a command line would reload them).
:func:`to_files` writes it as a new pair.

One thing is not derived again: a flight condition the reader took from a computed
trajectory (``at = "max q"``, or a time without velocity and density) is stored on the
vehicle as numbers, so a variant keeps the nominal's (the vehicle no longer knows
which numbers were derived). To move it with a heavier variant, write the variant
(:func:`to_files`), give its ``[[flight_condition]]`` back as the original file did,
and read it.

:func:`to_files` writes the TOML (every key the format declares in
:mod:`loads.vehicle.schema`, left out where it equals the format's default) and the
station CSV (the allowable columns when the vehicle has allowables; a trajectory table
as its own CSV), numbers as ``repr`` so that every float reads back exactly, and reads
the files back to check that they give the same vehicle.

Units: the vehicle's own (a variant's numbers and the files written are in
:attr:`Vehicle.units`).

Example
-------
>>> import tempfile
>>> from loads.vehicle import default_vehicle, load_vehicle
>>> v = default_vehicle()
>>> heavy = v.with_mass("ballast", 5.0, 1000.0)
>>> heavy.configuration("flight", 0.0).mass - v.configuration("flight", 0.0).mass
1000.0
>>> v.with_fill("stage-2 fuel (RP-1)", 1.5)  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
fem.errors.InputError: [[tank]] #1 ... propellant_mass = ...: exceeds the tank's capacity 8124.39
>>> with tempfile.TemporaryDirectory() as folder:
...     back = load_vehicle(heavy.to_files(folder))
>>> back == heavy, back.source.path.name
(True, 'gts_2_generic_two_stage_liquid_missile.toml')
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import fields, replace
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from fem import checks
from fem.errors import InputError
from loads.options import did_you_mean
from loads.vehicle import schema
from loads.vehicle.model import (
    JointItem,
    PointItem,
    TrajectoryInput,
    Vehicle,
    item_label,
)
from loads.vehicle.reader import ALLOWABLE_COLUMNS, TRAJECTORY_COLUMNS, load_vehicle

T = TypeVar("T")

__all__ = ["joint_stiffness", "moved_mass", "scaled_stiffness", "station_csv",
           "to_files", "vehicle_toml", "with_fill", "with_joint", "with_mass",
           "without_mass"]


# --- variants ----------------------------------------------------------------------


def with_mass(vehicle: Vehicle, name: str, x: float, mass: float,
              inertia: float = 0.0) -> Vehicle:
    """``vehicle`` with a point mass ``mass`` at station ``x`` (pitch ``inertia`` about
    its own CG), appended to its ``[[mass]]`` list.

    The mass is added to the vehicle, not to a stick model, so every configuration
    built from the result carries it and recomputes what depends on it: the flight
    ``a_x = T / m`` (so the slosh springs and the geometric stiffness), the launcher's
    weight, the mass properties of the stages. ``name`` must be new: the other variant
    functions find a mass by its name.
    """
    where = item_label("mass", len(vehicle.masses), name)
    _new_name(vehicle.masses, "mass", name, where)
    item = _part(where, PointItem, name=name, x=x, mass=mass, inertia=inertia)
    return _varied(vehicle, masses=(*vehicle.masses, item))


def moved_mass(vehicle: Vehicle, name: str, x: float) -> Vehicle:
    """``vehicle`` with its point mass ``name`` at station ``x`` (mass, inertia and its
    place in the list kept)."""
    i = _index(vehicle.masses, "mass", name)
    item = _part(item_label("mass", i, name), replace, vehicle.masses[i], x=x)
    return _varied(vehicle, masses=_put(vehicle.masses, i, item))


def without_mass(vehicle: Vehicle, name: str) -> Vehicle:
    """``vehicle`` without its point mass ``name``."""
    i = _index(vehicle.masses, "mass", name)
    return _varied(vehicle, masses=vehicle.masses[:i] + vehicle.masses[i + 1:])


def scaled_stiffness(vehicle: Vehicle, factor: float,
                     region: tuple[float, float] | None = None) -> Vehicle:
    """``vehicle`` with EI, KAG and EA of its bays times ``factor``: of every bay
    (``region`` None) or of those whose midpoint lies in ``region = (x_fwd, x_aft)``.

    This is the campaign's ``stiffness_scale`` parameter
    (:func:`loads.campaign.variants.variant`), so a study in code and a campaign file
    vary the vehicle alike, and its errors name the value as a campaign file does
    (``stiffness_scale = 0.0: must be finite and > 0``; the region as ``[regions]
    region``). Joints keep their stiffness (:func:`joint_stiffness`).
    """
    # the campaign layer sits above the vehicle's and imports it: imported on use
    from loads.campaign.variants import regions_from, variant  # noqa: PLC0415

    span = list(region) if isinstance(region, (tuple, list)) else region
    regions = () if region is None else regions_from({"region": span})
    key = "stiffness_scale" if region is None else "stiffness_scale.region"
    try:
        out = variant(vehicle, {key: factor}, regions, where="")
    except InputError as err:
        raise InputError(err.field.strip(), err.value, err.expected) from None
    return out if out is vehicle else _varied(out)


def with_fill(vehicle: Vehicle, tank_name: str, fraction: float) -> Vehicle:
    """``vehicle`` with the tank ``tank_name`` loaded to ``fraction`` of its capacity
    (0 empty, 1 full to its top): its ``propellant_mass`` at ignition, which its stage
    drains over the burn.

    The fraction is checked as the propellant mass it gives, by the tank's own checks,
    so a fill beyond 1 or below 0 is refused as the file's ``propellant_mass`` would be
    (``exceeds the tank's capacity``, ``must be finite and >= 0``). The slosh analog is
    not stored: each configuration builds it from the new fill level.
    """
    i = _index(vehicle.tanks, "tank", tank_name)
    tank = vehicle.tanks[i]
    f = checks.number("fraction", fraction)
    item = _part(item_label("tank", i, tank.name), replace, tank,
                 propellant_mass=f * tank.capacity)
    return _varied(vehicle, tanks=_put(vehicle.tanks, i, item))


def with_joint(vehicle: Vehicle, name: str, x: float, stiffness: float) -> Vehicle:
    """``vehicle`` with a rotational spring joint of ``stiffness`` (moment/rad) at
    station ``x`` (inside the vehicle), appended to its ``[[joint]]`` list; ``name``
    must be new."""
    where = item_label("joint", len(vehicle.joints), name)
    _new_name(vehicle.joints, "joint", name, where)
    item = _part(where, JointItem, name=name, x=x, stiffness=stiffness)
    return _varied(vehicle, joints=(*vehicle.joints, item))


def joint_stiffness(vehicle: Vehicle, name: str, stiffness: float) -> Vehicle:
    """``vehicle`` with its joint ``name`` of rotational ``stiffness`` (moment/rad)."""
    i = _index(vehicle.joints, "joint", name)
    item = _part(item_label("joint", i, name), replace, vehicle.joints[i],
                 stiffness=stiffness)
    return _varied(vehicle, joints=_put(vehicle.joints, i, item))


def _varied(vehicle: Vehicle, **changes: Any) -> Vehicle:
    # replace() runs Vehicle.__init__, so every cross-check and a fresh memo of
    # configurations; the source files no longer describe the result
    return replace(vehicle, source=None, **changes)


def _part(where: str, make: Callable[..., T], *args: Any, **kw: Any) -> T:
    """``make(*args, **kw)``, its error located as the reader locates it: a part's own
    key (``mass``) prefixed with its item (``[[mass]] #7 "ballast"``)."""
    try:
        return make(*args, **kw)
    except InputError as err:
        field = err.field if err.field.startswith("[") else f"{where} {err.field}"
        raise InputError(field, err.value, err.expected) from None


def _index(items: Sequence[Any], kind: str, name: str) -> int:
    """Where the item called ``name`` is in ``items`` (one of them, or an error)."""
    at = [i for i, it in enumerate(items) if it.name == name]
    if len(at) == 1:
        return at[0]
    names = [it.name for it in items]
    if at:
        raise InputError(f"[[{kind}]] name", name, f"names {len(at)} of the vehicle's "
                         f"[[{kind}]] items (#{', #'.join(str(i + 1) for i in at)}): give "
                         "them distinct names to vary one")
    raise InputError(f"[[{kind}]] name", name, f"names no [[{kind}]] of the vehicle"
                     + (did_you_mean(name, names) if names else f" (it has no [[{kind}]])"))


def _new_name(items: Sequence[Any], kind: str, name: str, where: str) -> None:
    if any(it.name == name for it in items):
        raise InputError(f"{where} name", name, f"is the name of another {kind} (the "
                         f"variant functions find a {kind} by its name)")


def _put(items: tuple[T, ...], i: int, item: T) -> tuple[T, ...]:
    return items[:i] + (item,) + items[i + 1:]


# --- files ---------------------------------------------------------------------------


def to_files(vehicle: Vehicle, folder: str | Path, name: str | None = None) -> Path:
    """Write ``vehicle`` as ``<name>.toml`` and ``<name>_stations.csv`` (and
    ``<name>_trajectory.csv`` for a trajectory table) in ``folder``; returns the TOML's
    path, which :func:`~loads.vehicle.load_vehicle` reads back equal to ``vehicle``.

    ``name`` defaults to the stem of the file the vehicle was read from, else to its
    name made a file name. The files are read back before returning: a value the format
    cannot hold (a trajectory without flight conditions, which the reader would give
    one at maximum dynamic pressure; a note with a line break) raises an
    :class:`InputError` naming the field, with the files left in ``folder`` to look at.
    The vehicle's own source files are never overwritten (the campaign tables a vehicle
    file may also hold are not part of the vehicle and would be lost).
    """
    folder = Path(folder)
    if name is None:
        name = vehicle.source.path.stem if vehicle.source is not None else _file_name(
            vehicle.name)
    if not isinstance(name, str) or not name or Path(name).name != name:
        raise InputError("name", name, "must be a file name, without folders")
    toml, stations = folder / f"{name}.toml", folder / f"{name}_stations.csv"
    trajectory = folder / f"{name}_trajectory.csv"
    given = vehicle.trajectory is not None and vehicle.trajectory.given
    if vehicle.source is not None:
        own = {vehicle.source.path.resolve(), vehicle.source.stations_path.resolve()}
        for p in (toml, stations, *((trajectory,) if given else ())):
            if p.resolve() in own:
                raise InputError("to_files", str(p), "is a file this vehicle was read from: "
                                 "give another folder or name")
    # every text first, so that a field the format lacks writes nothing
    texts = {toml: vehicle_toml(vehicle, stations.name, trajectory.name if given else None),
             stations: station_csv(vehicle)}
    if vehicle.trajectory is not None and given:
        texts[trajectory] = trajectory_csv(vehicle.trajectory)
    folder.mkdir(parents=True, exist_ok=True)
    for path, text in texts.items():
        path.write_text(text, encoding="utf-8")
    _check_reads_back(vehicle, toml)
    return toml


def _file_name(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_").lower() or "vehicle"


def _check_reads_back(vehicle: Vehicle, path: Path) -> None:
    """The files at ``path`` give ``vehicle`` again, or an error naming the first field
    that differs (``source`` aside)."""
    try:
        back = load_vehicle(path)
    except InputError as err:
        raise InputError("to_files", str(path), f"the files written do not read back: "
                         f"{err}") from None
    for f in fields(vehicle):
        if f.compare and getattr(vehicle, f.name) != getattr(back, f.name):
            raise InputError(f.name, getattr(vehicle, f.name), "reads back from the files "
                             f"written as {getattr(back, f.name)!r}: the vehicle file "
                             "format cannot hold it")


def vehicle_toml(vehicle: Vehicle, stations: str, trajectory: str | None = None) -> str:
    """The vehicle file of ``vehicle`` (TOML text), naming the station CSV ``stations``
    and, for a trajectory table, the trajectory CSV ``trajectory`` (paths relative to
    the file).

    Tables in the order of :data:`loads.vehicle.schema.TABLES`; a key is left out where
    the vehicle holds None (the reader's rule applies: "the next stage's ignition") or
    the format's default. Every field of every part must be a key of its table: a field
    the format does not declare is an error here, not a value silently dropped.
    """
    src = vehicle.source
    out = ["# Vehicle file written by loads.vehicle.builder.to_files from "
           + (repr(src.path.name) if src is not None else "a vehicle built in Python")
           + f"; units {vehicle.units.name}.",
           "# Numbers as the vehicle holds them (repr: floats read back exactly).", ""]
    head = {"format": schema.FORMAT_VERSION, "name": vehicle.name,
            "units": vehicle.units.name, "stations": stations,
            "elements_per_bay": vehicle.elements_per_bay, "gravity": vehicle.gravity,
            "liquid": vehicle.liquid}
    out += _table(schema.VEHICLE, head, "[vehicle]", defaults=True)
    for spec, items in ((schema.MASS, vehicle.masses), (schema.JOINT, vehicle.joints),
                        (schema.TANK, vehicle.tanks), (schema.MOTOR, vehicle.motors),
                        (schema.FIN, vehicle.fins), (schema.STAGE, vehicle.stages)):
        for it in items:
            out += _table(spec, _fields(it), spec.header)
    if vehicle.launcher is not None:
        out += _launcher(vehicle)
    if vehicle.longitudinal is not None:
        out += _table(schema.LONGITUDINAL, _fields(vehicle.longitudinal), "[longitudinal]")
    if vehicle.control is not None:
        c = _fields(vehicle.control)
        actuator = c.pop("actuator")
        c["compensation_num"], c["compensation_den"] = c.pop("compensation")
        out += _table(schema.CONTROL, c, "[control]")
        out += _table(schema.ACTUATOR, _fields(actuator), "[control.actuator]",
                      always=True)
    for cond in vehicle.flight_conditions:
        # the conditions as resolved: a time, its velocity and density
        out += _table(schema.FLIGHT_CONDITION, _fields(cond), "[[flight_condition]]")
    if vehicle.trajectory is not None:
        t = _fields(vehicle.trajectory)
        if trajectory is not None:
            t = {"file": trajectory} | {k: v for k, v in t.items() if k not in
                                        TRAJECTORY_COLUMNS and v != _DEFAULT_PATH[k]}
        else:
            t = {k: v for k, v in t.items() if k not in TRAJECTORY_COLUMNS or v}
        out += _table(schema.TRAJECTORY, t, "[trajectory]", always=True)
    d = _fields(vehicle.design)
    events = d.pop("events")
    out += _table(schema.DESIGN, d, "[design]", always=bool(events))
    for ev in events:
        out += _table(schema.EVENT, _fields(ev), "[[design.event]]")
    out += _table(schema.ANALYSIS, {"flight_times": vehicle.flight_times}, "[analysis]",
                  always=bool(vehicle.settings))
    subs = {s.name: s for s in schema.ANALYSIS.subtables}
    for o in vehicle.settings:
        key = o.analysis.replace("-", "_")
        # not filled by the reader: the options class's defaults are
        out += _table(subs[key], o.as_dict(), f"[analysis.{key}]", always=True)
    return "\n".join(out)


#: A trajectory's computed-ascent fields as TrajectoryInput defaults them: a table read
#: from a file takes these (the reader refuses computed keys beside ``file``).
_DEFAULT_PATH = {f.name: f.default for f in fields(TrajectoryInput)}


def _launcher(vehicle: Vehicle) -> list[str]:
    """``[launcher]``: the single-support keys when one support is all it has (named
    and released as the reader names a single support), else ``[[launcher.support]]``."""
    lau = vehicle.launcher
    assert lau is not None
    common = {"height": lau.height, "release": lau.release}
    (first, *rest) = lau.supports
    if not rest and first.name == "support" and first.travel == 0.0:
        single = {k: getattr(first, k) for k in ("x", "lateral", "rotational", "axial")}
        return _table(schema.LAUNCHER, single | common, "[launcher]")
    out = _table(schema.LAUNCHER, common, "[launcher]", always=True)
    for sup in lau.supports:
        out += _table(schema.SUPPORT, _fields(sup), "[[launcher.support]]")
    return out


def _fields(obj: Any) -> dict[str, Any]:
    return {f.name: getattr(obj, f.name) for f in fields(obj)}


def _table(spec: schema.Table, values: Mapping[str, Any], header: str,
           defaults: bool = False, always: bool = False) -> list[str]:
    """The lines of one table: ``header``, then ``key = value`` for each key of
    ``spec`` in ``values`` that is not None and (unless ``defaults``) not the format's
    default; no lines at all for an empty table unless ``always`` or it is an array
    item (an empty ``[[mass]]`` would still be an item)."""
    unknown = [k for k in values if k not in spec.key_names]
    if unknown:
        raise InputError(f"{header} {unknown[0]}", values[unknown[0]], "is not a key of "
                         "the vehicle file format (loads.vehicle.schema): the file "
                         "cannot hold it")
    lines = []
    for key in spec.keys:
        v = values.get(key.name)
        if v is None or (not defaults and _is_default(key, v)):
            continue
        lines.append(f"{key.name} = {_value(key.type, v)}")
    if not (lines or always or spec.array):
        return []
    return [header, *lines, ""]


def _is_default(key: schema.Key, value: Any) -> bool:
    if key.required or isinstance(key.default, schema.Described) or key.default is None:
        return False
    if isinstance(key.default, list):
        return list(value) == key.default
    return bool(value == key.default)


def _value(kind: str, v: Any) -> str:
    """``v`` as a TOML value of the schema's ``kind``."""
    if kind == "number":
        return _number(v)
    if kind == "integer":
        return str(int(v))
    if kind == "bool":
        return "true" if v else "false"
    if kind == "text":
        return _string(v)
    if kind == "numbers":
        return "[" + ", ".join(_number(x) for x in v) + "]"
    if kind == "texts":
        return "[" + ", ".join(_string(x) for x in v) + "]"
    raise AssertionError(kind)  # pragma: no cover


def _number(v: Any) -> str:
    """The shortest text that reads back as the same float (``repr``), with an exponent
    from 1e6 up (``2.0e+10``, not ``20000000000.0``: numpy's shortest-unique digits in
    scientific form, the same digits ``repr`` gives)."""
    x = float(v)
    text = repr(x)
    if "e" in text or not np.isfinite(x) or abs(x) < 1e6:
        return text
    return np.format_float_scientific(x, unique=True, trim="0", exp_digits=1)


_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f",
            "\r": "\\r"}


def _string(s: str) -> str:
    """A TOML basic string: quotes, backslashes and control characters escaped (TOML
    refuses them raw; JSON's escaping would leave DEL raw and split astral characters
    into surrogates, which TOML refuses too)."""
    return '"' + "".join(_ESCAPES.get(c) or (f"\\u{ord(c):04X}" if ord(c) < 0x20
                                             or ord(c) == 0x7F else c) for c in s) + '"'


def station_csv(vehicle: Vehicle) -> str:
    """The station CSV of ``vehicle``: one row per bay, the columns of
    :data:`loads.vehicle.schema.CSV_COLUMNS` (the allowable columns only when the vehicle
    has allowables, an empty cell for a bay without one), numbers as ``repr``."""
    tb, allow = vehicle.table, vehicle.allowables
    names = [c for c, _, _ in schema.CSV_COLUMNS
             if c not in ALLOWABLE_COLUMNS or allow is not None]
    buf = io.StringIO()
    buf.write(f"# Station table of {vehicle.units.name} numbers, written by "
              "loads.vehicle.builder.to_files.\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(names)
    cols: dict[str, Any] = {
        "x_fwd": tb.stations[:-1], "x_aft": tb.stations[1:], "EI": tb.EI, "KAG": tb.KAG,
        "EA": tb.EA, "rhoA": tb.rhoA, "rhoI": tb.rhoI, "diameter": tb.diameter,
        "note": tb.notes}
    if allow is not None:
        cols |= dict(zip(ALLOWABLE_COLUMNS, (allow.compression, allow.tension,
                                             allow.tension_yield)))
    for i in range(tb.n_bays):
        w.writerow([_cell(cols[c][i]) for c in names])
    return buf.getvalue()


def trajectory_csv(path: TrajectoryInput) -> str:
    """The trajectory table of ``path`` as the CSV ``[trajectory] file`` reads: the
    columns it has, numbers as ``repr``."""
    names = [c for c in TRAJECTORY_COLUMNS if getattr(path, c)]
    rows = zip(*(getattr(path, c) for c in names))
    return "\n".join([",".join(names), *(",".join(_number(v) for v in r)
                                          for r in rows)]) + "\n"


def _cell(v: Any) -> str:
    if v is None:
        return ""  # no allowable for this bay
    if isinstance(v, str):
        return v
    return _number(v)

"""Reading a vehicle file (TOML) and its station table (CSV), strictly.

Every table and key must be one of :mod:`loads.vehicle.schema`; anything else is an
error naming the file, the table, the key and the nearest valid name. Values are checked
for type here (a number is not text, an integer is not 2.0) and for range by the parts
of :mod:`loads.vehicle.model`, the same checks a vehicle built in Python passes. Every
error is one :class:`fem.errors.InputError` line; nothing is computed before the whole
vehicle has been read.
"""

from __future__ import annotations

import csv
import tomllib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from fem.errors import MISSING, InputError
from loads.design.spec import Allowables, DesignSpec, EventSpec
from loads.options import Options, did_you_mean, nearest, options_class
from loads.units import unit_system
from loads.vehicle import schema
from loads.vehicle.control import Actuator, ControlSystem
from loads.vehicle.flight_path import ConditionInput, with_conditions
from loads.vehicle.model import (
    Fin,
    JointItem,
    Launcher,
    Longitudinal,
    Motor,
    PointItem,
    Source,
    Stage,
    StationTable,
    Support,
    Tank,
    TrajectoryInput,
    Vehicle,
    item_label,
)

T = TypeVar("T")


def load_vehicle(path: str | Path) -> Vehicle:
    """Read a vehicle TOML file and the station CSV it names.

    Raises
    ------
    InputError
        One line naming the file, the table or row, the key and the value of the first
        problem found: a missing or unreadable file, an unknown table or key (with the
        nearest valid name), a wrong type, a value out of range, parts that do not fit
        together (a mass off the vehicle, a tank naming no stage).
    """
    path = Path(path)
    text = _read_text(path, "vehicle file")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"vehicle file {path}", path.name, f"is not valid TOML: {err}"
                         ) from None
    r = _Reader(path.name)
    r.tables(doc, schema.TABLES, ignore=schema.CAMPAIGN_TABLES)
    head = r.keys(doc["vehicle"], schema.VEHICLE, "[vehicle]")
    if head["format"] != schema.FORMAT_VERSION:
        raise InputError(f"{path.name} [vehicle] format", head["format"],
                         f"this package reads format {schema.FORMAT_VERSION}")
    units = r.build("[vehicle] units", unit_system, head["units"])
    csv_path = path.parent / head["stations"]
    csv_text = _read_text(csv_path, f"{path.name} [vehicle] stations")
    table = read_station_table(csv_path, csv_text)
    allowables = read_allowables(csv_path, csv_text)

    def items(key: str, spec: schema.Table, make: Callable[..., T]) -> tuple[T, ...]:
        out = []
        for i, raw in enumerate(doc.get(key, [])):
            label = str(raw.get("name", f"stage {raw.get('number')}" if key == "stage" else ""))
            kw = r.keys(raw, spec, item_label(key, i, label))
            if "name" in kw and kw["name"] is None:
                kw["name"] = f"{key} {i + 1}" if key != "flight_condition" else ""
            out.append(r.build(item_label(key, i, label), make, **kw))
        return tuple(out)

    launcher = None if "launcher" not in doc else _launcher(r, doc["launcher"])
    longitudinal = None
    if "longitudinal" in doc:
        kw = r.keys(doc["longitudinal"], schema.LONGITUDINAL, "[longitudinal]")
        kw["damping"] = tuple(kw["damping"])
        longitudinal = r.build("[longitudinal]", Longitudinal, **kw)
    analysis = r.keys(doc.get("analysis", {}), schema.ANALYSIS, "[analysis]")
    settings = tuple(r.build(f"[analysis.{name}]", _options(name), **value)
                     for name, value in analysis.items() if name != "flight_times")
    stages = items("stage", schema.STAGE, Stage)
    masses = items("mass", schema.MASS, PointItem)
    joints = items("joint", schema.JOINT, JointItem)
    tanks = items("tank", schema.TANK, _tank)
    motors = items("motor", schema.MOTOR, Motor)
    fins = items("fin", schema.FIN, Fin)
    conditions = items("flight_condition", schema.FLIGHT_CONDITION, ConditionInput)
    control = _control(r, doc.get("control"))
    design = _design(r, doc.get("design"))
    trajectory = None if "trajectory" not in doc else _trajectory(r, path, doc["trajectory"])
    try:
        vehicle = Vehicle(
            name=head["name"] or path.stem, table=table, units=units, stages=stages,
            elements_per_bay=head["elements_per_bay"], gravity=head["gravity"],
            liquid=head["liquid"], masses=masses, joints=joints, tanks=tanks, motors=motors,
            fins=fins,
            launcher=launcher, longitudinal=longitudinal, control=control,
            trajectory=trajectory, flight_times=tuple(analysis["flight_times"]),
            design=design, allowables=allowables, settings=settings,
            source=Source(path, text, csv_path, csv_text))
        # conditions last: those taken from the trajectory need the vehicle built
        return with_conditions(vehicle, conditions)
    except InputError as err:
        raise InputError(f"{path.name} {err.field}", err.value, err.expected) from None


def _tank(**kw: Any) -> Tank:
    kw = kw | {k: tuple(kw[k]) for k in ("pressure_times", "pressure_values")}
    return Tank(**kw)


def _design(r: _Reader, raw: dict | None) -> DesignSpec:
    if raw is None:
        return DesignSpec()
    kw = r.keys(raw, schema.DESIGN, "[design]")
    events = []
    for i, ev in enumerate(kw.pop("event", [])):
        where = f"[[design.event]] {i + 1} ('{ev.get('name', '')}')"
        e = r.keys(ev, schema.EVENT, where)
        if e["lateral"] is not None:
            e["lateral"] = tuple(e["lateral"])
        events.append(r.build(where, EventSpec, **e))
    return r.build("[design]", DesignSpec, events=tuple(events), **kw)


def _options(name: str) -> Callable[..., Options]:
    """The options class of ``[analysis.<name>]``, its errors named by key alone (the
    reader names the table)."""
    cls = options_class(name)

    def make(**kw: Any) -> Options:
        try:
            return cls(**kw)
        except InputError as err:
            key = err.field.removeprefix(f"{cls.analysis} option ")
            raise InputError(key, err.value, err.expected) from None

    return make


def _launcher(r: _Reader, raw: dict) -> Launcher:
    kw = r.keys(raw, schema.LAUNCHER, "[launcher]")
    given = [k for k in ("x", "lateral", "rotational", "axial") if k in raw]
    rows = kw.pop("support", None)
    common = {"height": kw["height"], "release": kw["release"]}
    if rows is None:
        if kw["x"] is None:
            raise InputError(f"{r.file} [launcher] x", MISSING, "is required (or give "
                             "[[launcher.support]] tables)")
        sup = r.build("[launcher]", Support, kw["x"], kw["lateral"], kw["rotational"],
                      kw["axial"], name="support")
        return r.build("[launcher]", Launcher, (sup,), **common)
    if given:
        raise InputError(f"{r.file} [launcher] {given[0]}", raw[given[0]], "give the "
                         "springs in each [[launcher.support]], not in [launcher]")
    sups = []
    for i, row in enumerate(rows):
        where = f"[[launcher.support]] #{i + 1}"
        kws = r.keys(row, schema.SUPPORT, where)
        kws["name"] = kws["name"] or f"support {i + 1}"
        sups.append(r.build(where, Support, **kws))
    return r.build("[launcher]", Launcher, tuple(sups), **common)


def _trajectory(r: _Reader, path: Path, raw: dict) -> TrajectoryInput:
    kw = r.keys(raw, schema.TRAJECTORY, "[trajectory]")
    file = kw.pop("file")
    for k in ("drag_mach", "drag_cd"):
        kw[k] = tuple(kw[k])
    if file is not None:
        computed = [k for k in raw if k != "file"]
        if computed:
            raise InputError(f"{r.file} [trajectory] {computed[0]}", raw[computed[0]],
                             "applies to a computed trajectory, not to one read from file")
        kw = read_trajectory_table(path.parent / file)
    return r.build("[trajectory]", TrajectoryInput, **kw)


TRAJECTORY_COLUMNS = ("time", "velocity", "altitude", "density", "mach")


def read_trajectory_table(path: Path) -> dict[str, tuple[float, ...]]:
    """The columns of a trajectory CSV (``time``, ``velocity``, and ``altitude`` or
    ``density``; ``mach`` optional), checked like the station table."""
    text = _read_text(path, "[trajectory] file")
    lines, rows, header = _csv_table(path, text, TRAJECTORY_COLUMNS, "a header line and "
                                     "one row per time")
    cols: dict[str, list[float]] = {h: [] for h in header}
    for (line_no, _), row in zip(lines[1:], rows[1:]):
        if len(row) != len(header):
            raise InputError(f"{path.name} line {line_no}", f"{len(row)} fields",
                             f"needs {len(header)}, one per column of the header")
        for h, cell in zip(header, row):
            v = _csv_number(path.name, line_no, h, cell.strip())
            if h == "time" and cols[h] and v <= cols[h][-1]:
                raise InputError(f"{path.name} line {line_no} time", v, "must increase")
            if h != "time" and h != "altitude" and v <= 0:
                raise InputError(f"{path.name} line {line_no} {h}", v, "must be > 0")
            cols[h].append(v)
    return {h: tuple(v) for h, v in cols.items()}


def _control(r: _Reader, raw: dict | None) -> ControlSystem | None:
    if raw is None:
        return None
    kw = r.keys(raw, schema.CONTROL, "[control]")
    act = r.build("[control.actuator]", Actuator,
                  **r.keys(kw.pop("actuator"), schema.ACTUATOR, "[control.actuator]"))
    comp = (tuple(kw.pop("compensation_num")), tuple(kw.pop("compensation_den")))
    return r.build("[control]", ControlSystem, actuator=act, compensation=comp, **kw)


# --- the station table -----------------------------------------------------------


def read_station_table(path: str | Path, text: str | None = None) -> StationTable:
    """Read a station CSV: columns ``x_fwd, x_aft, EI, KAG, EA, rhoA, rhoI, diameter``
    (optional ``note``), one row per bay, forward to aft and contiguous; ``#`` lines are
    comments. Errors name the file, the line and the column."""
    path = Path(path)
    text = _read_text(path, "station table") if text is None else text
    valid = [c for c, _, _ in schema.CSV_COLUMNS]
    lines, rows, header = _csv_table(path, text, valid, "a header line and one row per bay")
    missing = [c for c in valid if c not in OPTIONAL_COLUMNS and c not in header]
    if missing:
        raise InputError(f"{path.name} line {lines[0][0]} columns", header,
                         f"missing {', '.join(missing)}")
    if len(rows) < 2:
        raise InputError(f"{path.name}", "no rows", "needs at least one bay")
    data: dict[str, list[float]] = {c: [] for c in valid if c not in OPTIONAL_COLUMNS}
    notes = []
    for (line_no, _), row in zip(lines[1:], rows[1:]):
        if len(row) != len(header):
            raise InputError(f"{path.name} line {line_no}", f"{len(row)} fields",
                             f"needs {len(header)}, one per column of the header")
        cells = dict(zip(header, (c.strip() for c in row)))
        for c in data:
            data[c].append(_csv_number(path.name, line_no, c, cells[c]))
        notes.append(cells.get("note", ""))
    x_fwd, x_aft = np.array(data["x_fwd"]), np.array(data["x_aft"])
    line_of = [n for n, _ in lines[1:]]
    for i in range(len(x_fwd)):
        if not x_aft[i] > x_fwd[i]:
            raise InputError(f"{path.name} line {line_of[i]} x_aft", x_aft[i],
                             f"must lie aft of x_fwd {x_fwd[i]:g}")
        if i and x_fwd[i] != x_aft[i - 1]:
            how = "overlaps" if x_fwd[i] < x_aft[i - 1] else "leaves a gap after"
            raise InputError(f"{path.name} line {line_of[i]} x_fwd", x_fwd[i],
                             f"{how} the previous bay (x_aft {x_aft[i - 1]:g}): bays must "
                             "be contiguous")
    try:
        return StationTable(stations=np.concatenate([x_fwd[:1], x_aft]),
                            EI=np.array(data["EI"]), KAG=np.array(data["KAG"]),
                            EA=np.array(data["EA"]), rhoA=np.array(data["rhoA"]),
                            rhoI=np.array(data["rhoI"]),
                            diameter=np.array(data["diameter"]), notes=tuple(notes))
    except InputError as err:
        # "bay N column" -> the file's line of that bay
        field = err.field
        if field.startswith("bay "):
            n, col = field[4:].split(" ", 1)
            field = f"line {line_of[int(n) - 1]} {col}"
        raise InputError(f"{path.name} {field}", err.value, err.expected) from None


#: Station-table columns that may be left out: the note and the line-load allowables.
ALLOWABLE_COLUMNS = ("allowable_compression", "allowable_tension", "allowable_tension_yield")
OPTIONAL_COLUMNS = ("note", *ALLOWABLE_COLUMNS)


def read_allowables(path: str | Path, text: str | None = None) -> Allowables | None:
    """The line-load allowables of a station CSV (None without any allowable column); an
    empty cell gives that bay none. Errors name the file, the line and the column."""
    path = Path(path)
    text = _read_text(path, "station table") if text is None else text
    lines, rows, header = _csv_table(path, text, [c for c, _, _ in schema.CSV_COLUMNS],
                                     "a header line and one row per bay")
    given = [c for c in ALLOWABLE_COLUMNS if c in header]
    if not given:
        return None
    cols: dict[str, list[float | None]] = {c: [] for c in ALLOWABLE_COLUMNS}
    for (line_no, _), row in zip(lines[1:], rows[1:]):
        cells = dict(zip(header, (c.strip() for c in row)))
        for c in ALLOWABLE_COLUMNS:
            cell = cells.get(c, "")
            v = None if cell == "" else _csv_number(path.name, line_no, c, cell)
            if v is not None and not v > 0:
                raise InputError(f"{path.name} line {line_no} {c}", cell, "must be > 0 "
                                 "(an empty cell: no allowable for the bay)")
            cols[c].append(v)
    return Allowables(tuple(cols["allowable_compression"]),
                      tuple(cols["allowable_tension"]),
                      tuple(cols["allowable_tension_yield"]))


def _csv_table(path: Path, text: str, valid: Sequence[str], needs: str
               ) -> tuple[list[tuple[int, str]], list[list[str]], list[str]]:
    """The numbered non-comment lines of a CSV text, its rows and its header, the
    header's columns checked against ``valid`` (unknown or given twice: an error
    naming the file, the line and the nearest valid name)."""
    lines = [(n, ln) for n, ln in enumerate(text.splitlines(), start=1)
             if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise InputError(f"{path.name}", "empty", f"needs {needs}")
    rows = list(csv.reader([ln for _, ln in lines]))
    header = [h.strip() for h in rows[0]]
    for h in header:
        if header.count(h) > 1:
            raise InputError(f"{path.name} line {lines[0][0]} column", h, "is given twice")
        if h not in valid:
            raise InputError(f"{path.name} line {lines[0][0]} column", h,
                             "unknown" + did_you_mean(h, list(valid)))
    return lines, rows, header


def _csv_number(file: str, line: int, column: str, cell: str) -> float:
    try:
        v = float(cell)
    except ValueError:
        raise InputError(f"{file} line {line} {column}", cell, "must be a number") from None
    if np.isnan(v) or (np.isinf(v) and not (column == "KAG" and v > 0)):
        raise InputError(f"{file} line {line} {column}", cell, "must be finite"
                         + (" (or inf: shear-rigid)" if column == "KAG" else ""))
    return v


# --- files and TOML tables -----------------------------------------------------------


def _read_text(path: Path, what: str) -> str:
    if not path.exists():
        raise InputError(what, str(path), "does not exist")
    if not path.is_file():
        raise InputError(what, str(path), "is not a file")
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise InputError(what, str(path), f"cannot be read: {err.strerror}") from None
    if not raw.strip():
        raise InputError(what, str(path), "is empty")
    if b"\0" in raw:
        raise InputError(what, str(path), "is a binary file, not text")
    try:
        return raw.decode("utf-8-sig")  # a byte-order mark, as some editors write, is dropped
    except UnicodeDecodeError as err:
        raise InputError(what, str(path), f"is not UTF-8 text (byte {err.start})") from None


class _Reader:
    """Checks a TOML document against the schema, naming ``file`` in every error."""

    def __init__(self, file: str) -> None:
        self.file = file

    def tables(self, doc: dict, specs: tuple[schema.Table, ...],
               ignore: tuple[str, ...] = ()) -> None:
        by_name = {t.name: t for t in specs}
        for name, value in doc.items():
            if name in ignore:
                continue
            if name not in by_name:
                form = f"[[{name}]]" if isinstance(value, list) else f"[{name}]"
                close = nearest(name, by_name)
                hint = (f"; did you mean {by_name[close].header}?" if close else
                        "; valid: " + ", ".join(t.header for t in specs))
                raise InputError(f"{self.file} {form}", _brief(value), "unknown table" + hint)
            spec = by_name[name]
            if spec.array and not (isinstance(value, list)
                                   and all(isinstance(v, dict) for v in value)):
                raise InputError(f"{self.file} {spec.header}", _brief(value),
                                 f"must be an array of tables, written {spec.header}")
            if not spec.array and not isinstance(value, dict):
                raise InputError(f"{self.file} {spec.header}", _brief(value),
                                 f"must be a table, written {spec.header}")
        for spec in specs:
            if spec.required and spec.name not in doc:
                raise InputError(f"{self.file} {spec.header}", MISSING, "is required")

    def keys(self, raw: dict, spec: schema.Table, where: str, fill: bool = True
             ) -> dict[str, Any]:
        """The keys of ``raw``, typed, with the defaults of the keys not given (unless
        not ``fill``); sub-tables as raw dicts, except ``[analysis.*]``: typed, unfilled
        (the options classes hold their defaults)."""
        subs = {s.name.rsplit(".", 1)[-1]: s for s in spec.subtables}
        valid = spec.key_names + tuple(subs)
        out: dict[str, Any] = {}
        for key, value in raw.items():
            if key in subs and subs[key].array:
                if not (isinstance(value, list) and all(isinstance(v, dict) for v in value)):
                    raise InputError(f"{self.file} {where} {key}", _brief(value),
                                     f"must be an array of tables, written "
                                     f"[[{spec.name}.{key}]]")
                out[key] = value
                continue
            if key in subs:
                if not isinstance(value, dict):
                    raise InputError(f"{self.file} {where} {key}", _brief(value),
                                     f"must be a table, written [{spec.name}.{key}]")
                out[key] = (self.keys(value, subs[key], f"[{spec.name}.{key}]", fill=False)
                            if spec.name == "analysis" else value)
                continue
            if key not in spec.key_names:
                raise InputError(f"{self.file} {where} {key}", _brief(value),
                                 "unknown key" + did_you_mean(key, valid))
            out[key] = self.value(value, spec.key(key), f"{where} {key}")
        for k in spec.keys if fill else ():
            if k.name not in out:
                if k.required:
                    raise InputError(f"{self.file} {where} {k.name}", MISSING, "is required")
                out[k.name] = None if isinstance(k.default, schema.Described) else k.default
        for name, s in subs.items():
            if s.required and name not in out:
                raise InputError(f"{self.file} [{spec.name}.{name}]", MISSING, "is required")
        return out

    def value(self, value: Any, key: schema.Key, where: str) -> Any:
        field = f"{self.file} {where}"
        if key.type == "number":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(field, value, f"must be a number, not {_kind(value)}")
            return float(value)
        if key.type == "integer":
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError(field, value, f"must be an integer, not {_kind(value)}")
            return value
        if key.type == "bool":
            if not isinstance(value, bool):
                raise InputError(field, value, "must be true or false")
            return value
        if key.type == "text":
            if not isinstance(value, str):
                raise InputError(field, value, f"must be text in quotes, not {_kind(value)}")
            if key.choices and value not in key.choices:
                close = nearest(value, key.choices)
                raise InputError(field, value, "must be one of "
                                 + ", ".join(f'"{c}"' for c in key.choices)
                                 + (f'; did you mean "{close}"?' if close else ""))
            return value
        if key.type == "texts":
            if not isinstance(value, list) or any(not isinstance(v, str) for v in value):
                raise InputError(field, _brief(value), "must be a list of texts in quotes")
            for v in value:
                if key.choices and v not in key.choices:
                    close = nearest(v, key.choices)
                    raise InputError(field, v, "must be one of "
                                     + ", ".join(f'"{c}"' for c in key.choices)
                                     + (f'; did you mean "{close}"?' if close else ""))
            return list(value)
        if key.type == "numbers":
            if not isinstance(value, list) or any(
                    isinstance(v, bool) or not isinstance(v, (int, float)) for v in value):
                raise InputError(field, _brief(value), "must be a list of numbers")
            return [float(v) for v in value]
        raise AssertionError(key.type)  # pragma: no cover

    def build(self, where: str, make: Callable[..., T], *args: Any, **kw: Any) -> T:
        """``make(*args, **kw)`` with its InputError located in the file."""
        try:
            return make(*args, **kw)
        except InputError as err:
            # a part's own key ("radius") gets its place; a cross-check names it already
            field = err.field if err.field.startswith("[") else f"{where} {err.field}"
            raise InputError(f"{self.file} {field}", err.value, err.expected) from None


def _kind(value: Any) -> str:
    return {bool: "true/false", str: "text", int: "an integer", float: "a number",
            list: "a list", dict: "a table"}.get(type(value), type(value).__name__)


class _Shown(str):
    """A description shown as it is in an error (no quotes)."""

    def __repr__(self) -> str:
        return str(self)


def _brief(value: Any) -> Any:
    if isinstance(value, dict):
        return _Shown("{" + ", ".join(list(value)[:4]) + (", ..." if len(value) > 4 else "")
                      + "}")
    if isinstance(value, list) and value and isinstance(value[0], dict):
        return _Shown(f"{len(value)} table(s)")
    return value



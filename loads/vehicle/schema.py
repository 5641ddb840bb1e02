"""The vehicle file format, declared once: every table and key, its type, unit and
default. The reader (:mod:`loads.vehicle.reader`) enforces it, and :func:`reference`
renders it as the Markdown reference in the README (a test keeps the two equal).

Format version 1. A file without ``[vehicle] format`` is read as version 1 (the format
of every file written before the key existed).
"""

from __future__ import annotations

import re
import typing
from dataclasses import MISSING, dataclass, fields
from typing import Any, Literal

from loads.design.spec import AXIAL_SOURCES, COMBINATIONS, KINDS, LATERAL_SOURCES
from loads.options import ANALYSIS_OPTIONS, Options
from loads.units import UNIT_SYSTEMS, unit_system
from loads.vehicle.control import SWIVEL_EQUATIONS
from loads.vehicle.model import (
    BURNS,
    DAMPING_MODELS,
    LIQUID_MODELS,
    NOZZLES,
    RELEASES,
)

FORMAT_VERSION = 1

Type = Literal["number", "integer", "text", "bool", "numbers", "texts", "table"]


class _Required:
    def __repr__(self) -> str:
        return "required"


REQUIRED: Any = _Required()


class Described(str):
    """A default that is a rule, not a value (``"the file name"``): shown as text."""


@dataclass(frozen=True)
class Key:
    """One key of a table: ``type``, the quantity kind of its ``unit`` (None:
    dimensionless or not a number), ``default`` (:data:`REQUIRED` if none) and ``doc``."""

    name: str
    type: Type
    unit: str | None = None
    default: Any = REQUIRED
    doc: str = ""
    choices: tuple[str, ...] = ()

    @property
    def required(self) -> bool:
        return self.default is REQUIRED


@dataclass(frozen=True)
class Table:
    """A ``[table]`` or an ``[[array]]`` of tables, with its keys and sub-tables."""

    name: str
    array: bool
    keys: tuple[Key, ...]
    doc: str
    subtables: tuple[Table, ...] = ()
    required: bool = False

    def key(self, name: str) -> Key:
        return next(k for k in self.keys if k.name == name)

    @property
    def key_names(self) -> tuple[str, ...]:
        return tuple(k.name for k in self.keys)

    @property
    def header(self) -> str:
        return f"[[{self.name}]]" if self.array else f"[{self.name}]"


def options_table(cls: type[Options]) -> Table:
    """The ``[analysis.<name>]`` table of an analysis's options."""
    hints = typing.get_type_hints(cls)
    keys = []
    for f in fields(cls):
        hint = hints[f.name]
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        base = args[0] if args and typing.get_origin(hint) is not Literal else hint
        choices: tuple[str, ...] = ()
        if typing.get_origin(base) is Literal:
            kind: Type = "text"
            choices = typing.get_args(base)
        else:
            kind = typing.cast(Type, {float: "number", int: "integer", bool: "bool",
                                      str: "text"}[base])
        default = None if f.default is MISSING else f.default
        keys.append(Key(f.name, kind, f.metadata.get("unit"), default,
                        f.metadata.get("help", ""), choices))
    para = " ".join((cls.__doc__ or "").strip().split("\n\n")[0].split())
    doc = re.split(r"\.\s+(?=[A-Z`])", para.split(": ", 1)[-1], maxsplit=1)[0].rstrip(".")
    return Table(cls.analysis.replace("-", "_"), False, tuple(keys),
                 f"options of `missile-dynamics {cls.analysis}`: {doc}")


VEHICLE = Table("vehicle", False, (
    Key("format", "integer", None, FORMAT_VERSION, "version of this format"),
    Key("name", "text", None, Described("the file name"), "vehicle name for tables and titles"),
    Key("units", "text", None, "SI", "unit system of every number in both files",
        UNIT_SYSTEMS),
    Key("stations", "text", None, REQUIRED, "station CSV, relative to this file"),
    Key("elements_per_bay", "integer", None, 4, "equal Timoshenko elements per bay "
        "(attachments add nodes)"),
    Key("gravity", "number", "acceleration", Described("9.80665 m/s^2 in the file's units"),
        "standard gravity: the axial acceleration on the pad"),
    Key("liquid", "text", None, "distributed", "non-sloshing liquid of each tank along its "
        "wetted length (seed 001 sec. 2.2) or as one point mass", LIQUID_MODELS),
), "what the vehicle is, its units and its station table", required=True)

MASS = Table("mass", True, (
    Key("name", "text", None, Described("mass N"), "label"),
    Key("x", "number", "length", REQUIRED, "station of its CG"),
    Key("mass", "number", "mass", REQUIRED, "> 0"),
    Key("inertia", "number", "inertia", 0.0, "pitch inertia about its own CG, >= 0"),
), "point masses: equipment, engines, payload")

FIN = Table("fin", True, (
    Key("name", "text", None, Described("fin N"), "label"),
    Key("x", "number", "length", REQUIRED, "station of the fin set's centre of pressure"),
    Key("normal_force_slope", "number", "area", REQUIRED, "C_N_alpha times its reference "
        "area, per rad: normal force / (q alpha)"),
), "fin sets: a normal force at a station in flight (fin-stabilized vehicles)")

JOINT = Table("joint", True, (
    Key("name", "text", None, Described("joint N"), "label"),
    Key("x", "number", "length", REQUIRED, "station, inside the vehicle"),
    Key("stiffness", "number", "rotational_stiffness", REQUIRED, "> 0"),
), "rotational spring joints between the sections forward and aft of a station")

TANK = Table("tank", True, (
    Key("name", "text", None, Described("tank N"), "label (slosh tables name tanks by it)"),
    Key("stage", "integer", None, REQUIRED, "number of the [[stage]] that burns it"),
    Key("top", "number", "length", REQUIRED, "forward end"),
    Key("bottom", "number", "length", REQUIRED, "aft end (the liquid fills from it)"),
    Key("radius", "number", "length", REQUIRED, "inner radius, > 0"),
    Key("density", "number", "density", REQUIRED, "liquid density, > 0"),
    Key("propellant_mass", "number", "mass", REQUIRED, "loaded liquid, at most the "
        "capacity"),
    Key("ullage_pressure", "number", "pressure", 0.0, "ullage pressure above the outside "
        "on the pad (relieves the wall's compression in the design loads; 0: vented)"),
    Key("pressure_times", "numbers", "time", [], "s from lift-off of a pressure schedule "
        "in flight (none: ullage_pressure throughout)"),
    Key("pressure_values", "numbers", "pressure", [], "the pressure at each "
        "pressure_times, linear between, held beyond"),
), "liquid-propellant tanks: upright flat-bottom cylinders")

MOTOR = Table("motor", True, (
    Key("name", "text", None, Described("motor N"), "label"),
    Key("stage", "integer", None, REQUIRED, "number of the [[stage]] that burns it"),
    Key("fwd", "number", "length", REQUIRED, "forward end of the grain"),
    Key("aft", "number", "length", REQUIRED, "aft end of the grain"),
    Key("propellant_mass", "number", "mass", REQUIRED, "loaded grain, > 0"),
    Key("outer_radius", "number", "length", REQUIRED, "grain outer radius (case inner)"),
    Key("port_radius", "number", "length", 0.0, "initial bore radius, < outer_radius"),
    Key("burn", "text", None, "radial", "internal burning (the port grows along the whole "
        "grain) or end burning (the grain shortens toward fwd)", BURNS),
), "solid-propellant grains: mass spread over the grain, no slosh")

STAGE = Table("stage", True, (
    Key("number", "integer", None, REQUIRED, "stage number, unique"),
    Key("ignition", "number", "time", REQUIRED, "s from lift-off"),
    Key("burn_time", "number", "time", REQUIRED, "> 0; its tanks drain in proportion"),
    Key("thrust", "number", "force", REQUIRED, "constant thrust, > 0"),
    Key("gimbal", "number", "length", REQUIRED, "thrust station"),
    Key("aft_station", "number", "length", REQUIRED, "aft end of the stack this stage "
        "flies (a station of the table; the first stage's is the table's aft end)"),
    Key("nozzle", "text", None, "gimballed", "a gimballed (thrust-vector control) or a "
        "fixed nozzle", NOZZLES),
    Key("separation", "number", "time", Described("the next stage's ignition"), "s from "
        "lift-off when the stage is dropped (coasting with the stack after burnout until "
        "then); not for the last stage"),
), "stages, in any order (sorted by ignition)", required=True)

SUPPORT = Table("launcher.support", True, (
    Key("name", "text", None, Described("support N"), "label, e.g. \"forward shoe\""),
    Key("x", "number", "length", REQUIRED, "support station"),
    Key("lateral", "number", "stiffness", 0.0, "lateral spring to ground"),
    Key("rotational", "number", "rotational_stiffness", 0.0, "rotational spring to "
        "ground"),
    Key("axial", "number", "stiffness", 0.0, "axial spring (longitudinal model)"),
    Key("travel", "number", "length", 0.0, "sequential release: vehicle travel along the "
        "launcher before this support lets go (a rail shoe: to the rail's end)"),
), "launcher supports (rail shoes, tower arms, hold-down posts); instead of the "
   "single-support keys x, lateral, rotational, axial")

LAUNCHER = Table("launcher", False, (
    Key("x", "number", "length", Described("required without [[launcher.support]]"),
        "station of a single support"),
    Key("lateral", "number", "stiffness", 0.0, "single support: lateral spring to ground"),
    Key("rotational", "number", "rotational_stiffness", 0.0, "single support: rotational "
        "spring to ground"),
    Key("axial", "number", "stiffness", 0.0, "single support: axial spring K_0 "
        "(longitudinal model)"),
    Key("height", "number", "length", 0.0, "height of the aft-most support above the "
        "ground (wind profile)"),
    Key("release", "text", None, "simultaneous", "supports let go together, or each at its "
        "travel (a rail: the forward shoe first)", RELEASES),
), "the launcher: springs to ground at one station, or at each [[launcher.support]]",
   subtables=(SUPPORT,))
LONGITUDINAL = Table("longitudinal", False, (
    Key("E", "number", "pressure", REQUIRED, "Young's modulus of the tank walls"),
    Key("nu", "number", None, REQUIRED, "Poisson's ratio, in (0, 0.5)"),
    Key("damping", "numbers", None, [], "target modal damping ratios of the first "
        "launcher modes (dashpot calibration)"),
    Key("rise_time", "number", "time", 1.0, "raised-cosine thrust build-up"),
    Key("damping_model", "text", None, "dashpots", "dashpots calibrated to the ratios "
        "(physical, may fail to reach some sets) or classical modal damping (exact)",
        DAMPING_MODELS),
), "data of the longitudinal spring-mass analog (thrust build-up)")

ACTUATOR = Table("control.actuator", False, (
    Key("loop_gain", "number", "frequency", REQUIRED, "K_v / (A r), 1/s"),
    Key("stiffness", "number", "rotational_stiffness", REQUIRED, "K_a: rod, mounts and "
        "back-up structure"),
    Key("area_arm", "number", "displacement_per_rad", REQUIRED, "A r: piston area times "
        "lever arm"),
    Key("valve_delay", "number", "time", 0.0, "valve action time (first-order lag)"),
    Key("fluid_volume", "number", "volume", 0.0, "oil under compression (0: stiff oil)"),
    Key("bulk_modulus", "number", "pressure", Described("required if fluid_volume > 0"),
        "of the oil"),
), "the hydraulic thrust-vector actuator", required=True)

CONTROL = Table("control", False, (
    Key("gyro_station", "number", "length", REQUIRED, "station of the attitude and rate "
        "gyros"),
    Key("attitude_gain", "number", None, REQUIRED, "K_theta, rad of engine per rad"),
    Key("rate_gain", "number", "time", REQUIRED, "K_R"),
    Key("compensation_num", "numbers", None, [1.0], "numerator of G_c(s), highest "
        "power first"),
    Key("compensation_den", "numbers", None, [1.0], "denominator of G_c(s)"),
    Key("swivel_fraction", "number", None, 1.0, "thrust of the swiveling engines over "
        "the total, in (0, 1]"),
    Key("engine_damping", "number", "rotational_damping", 0.0, "B_e at the gimbal"),
    Key("engine_spring", "number", "rotational_stiffness", 0.0, "K_e at the gimbal"),
    Key("swivel_equation", "text", None, "eq23", "engine equation of the seed",
        SWIVEL_EQUATIONS),
    Key("accept_unstable_compensation", "bool", None, False, "analyse an unstable G_c on "
        "purpose"),
), "autopilot and thrust-vector control (engines: the heaviest point mass aft of the "
   "burning stage's gimbal)", subtables=(ACTUATOR,))

FLIGHT_CONDITION = Table("flight_condition", True, (
    Key("name", "text", None, Described("condition N"), "label, e.g. \"max q\""),
    Key("time", "number", "time", Described("required unless at is given"),
        "s from lift-off"),
    Key("at", "text", None, Described("none"), "a trajectory event instead of a time: "
        "the maximum dynamic pressure of [trajectory]", ("max q",)),
    Key("velocity", "number", "velocity", Described("from [trajectory]"), "> 0"),
    Key("density", "number", "density", Described("from [trajectory]"), "air density, > 0"),
), "points of the trajectory for the in-flight analyses (the first is their default; "
   "none: maximum dynamic pressure of [trajectory])")

TRAJECTORY = Table("trajectory", False, (
    Key("file", "text", None, Described("none: computed"), "trajectory CSV, relative to "
        "this file: columns time, velocity, and altitude or density, mach optional"),
    Key("launch_angle", "number", None, 90.0, "computed: degrees from the horizontal"),
    Key("pitch_over_time", "number", "time", Described("required with a kick"),
        "computed: end of the rise along the launch line"),
    Key("pitch_over_angle", "number", None, 0.0, "computed: kick in degrees, then a "
        "gravity turn (0: the launch line is held)"),
    Key("drag_coefficient", "number", None, 0.4, "computed: C_D on reference_area (when "
        "no Mach table)"),
    Key("drag_mach", "numbers", None, [], "computed: Mach numbers of a C_D table"),
    Key("drag_cd", "numbers", None, [], "computed: C_D at each drag_mach"),
    Key("reference_area", "number", "area", Described("the largest diameter's disc"),
        "computed: drag reference area"),
    Key("launch_altitude", "number", "length", 0.0, "computed: altitude of the pad"),
    Key("end_time", "number", "time", Described("last burnout + 10 %"), "computed: "
        "integrated until then (or impact)"),
    Key("dt", "number", "time", Described("0.1 s"), "computed: output interval"),
), "the flight path: a table, or a planar point-mass ascent in the 1976 standard "
   "atmosphere")
EVENT = Table("design.event", True, (
    Key("name", "text", None, REQUIRED, "label, unique"),
    Key("kind", "text", None, REQUIRED, "what happens then; sets the defaults of the "
        "keys below (README, \"Design loads\")", tuple(KINDS)),
    Key("lateral", "texts", None, Described("the kind's"), "analyses whose moments and "
        "shears the event takes", LATERAL_SOURCES),
    Key("axial", "text", None, Described("the kind's"), "axial load acting with them",
        AXIAL_SOURCES),
    Key("combine", "text", None, Described("the kind's"), "lateral loads of several "
        "analyses: peaks added, root-sum-square, or one transient's instant",
        COMBINATIONS),
    Key("condition", "text", None, Described("the first"), "the [[flight_condition]] of a "
        "flight event (name); \"stage N\" for a burnout of one stage"),
    Key("drag", "number", "force", 0.0, "axial drag in flight, at the nose"),
    Key("wind_speed", "number", "velocity", 0.0, "flight: crosswind built up by wind "
        "shear, its quasi-steady trimmed loads added to the gust's"),
), "load events of the design loads (none: one of every kind that applies)")

DESIGN = Table("design", False, (
    Key("yield_factor", "number", None, 1.1, "factor of safety on yield (NASA-STD-5001B, "
        "metallic, tested)"),
    Key("ultimate_factor", "number", None, 1.4, "factor of safety on ultimate "
        "(NASA-STD-5001B)"),
), "design loads: factors of safety and load events", subtables=(EVENT,))

ANALYSIS = Table("analysis", False, (
    Key("flight_times", "numbers", "time", [0.0], "flight configurations the report "
        "shows modes of"),
), "analysis settings: options of each analysis, overriding the package defaults",
    subtables=tuple(options_table(c) for c in ANALYSIS_OPTIONS.values()))

#: Tables a vehicle file may hold, in the order the reference lists them.
TABLES: tuple[Table, ...] = (VEHICLE, MASS, JOINT, TANK, MOTOR, FIN, STAGE, LAUNCHER,
                             LONGITUDINAL, CONTROL, FLIGHT_CONDITION, TRAJECTORY, DESIGN,
                             ANALYSIS)
#: Tables of a campaign declared in the vehicle file, read by :mod:`loads.campaign`.
CAMPAIGN_TABLES = ("campaign", "case", "grid", "monte_carlo", "regions", "statistics")

#: Station CSV columns: name, quantity kind, description.
CSV_COLUMNS: tuple[tuple[str, str | None, str], ...] = (
    ("x_fwd", "length", "forward station of the bay"),
    ("x_aft", "length", "aft station of the bay (the next bay's x_fwd)"),
    ("EI", "flexural_rigidity", "flexural rigidity, > 0"),
    ("KAG", "force", "shear rigidity with the shear coefficient, > 0 (inf: shear-rigid)"),
    ("EA", "force", "axial rigidity, > 0 (longitudinal model)"),
    ("rhoA", "mass_per_length", "structural mass per length, > 0"),
    ("rhoI", "rotary_inertia_per_length", "rotary inertia per length, >= 0"),
    ("diameter", "length", "outer diameter, > 0 (aerodynamics, wind; the design loads' "
     "shell radius is half of it)"),
    ("allowable_compression", "line_load", "optional: buckling line-load allowable at "
     "ultimate, > 0 (an empty cell: none for that bay)"),
    ("allowable_tension", "line_load", "optional: tensile line-load allowable at "
     "ultimate, > 0"),
    ("allowable_tension_yield", "line_load", "optional: tensile line-load allowable at "
     "yield, > 0"),
    ("note", None, "optional text"),
)


def reference() -> str:
    """The format as Markdown: one table per TOML table, then the CSV columns; units as
    SI / US-ft / US-in labels."""

    systems = [unit_system(n) for n in ("SI", "US-ft", "US-in")]

    def unit(kind: str | None) -> str:
        if kind is None:
            return "-"
        labels = [s.label(kind) for s in systems]
        return labels[0] if len(set(labels)) == 1 else " / ".join(labels)

    def default(k: Key) -> str:
        if k.required:
            return "**required**"
        if isinstance(k.default, Described):
            return str(k.default)
        return "none (see meaning)" if k.default is None else f"`{_toml(k.default)}`"

    out = []
    for t in _flat(TABLES):
        out += [f"**`{t.header}`** {t.doc}" + (" (required)" if t.required else ""), "",
                "| key | type | unit (SI / US-ft / US-in) | default | meaning |",
                "|---|---|---|---|---|"]
        for k in t.keys:
            kind = k.type + (" (" + ", ".join(f'"{c}"' for c in k.choices) + ")"
                             if k.choices else "")
            out.append(f"| `{k.name}` | {kind} | {unit(k.unit)} | {default(k)} | {k.doc} |")
        out.append("")
    out += ["**Station CSV** (one row per bay, forward to aft, contiguous; `#` lines are "
            "comments)", "", "| column | unit (SI / US-ft / US-in) | meaning |",
            "|---|---|---|"]
    out += [f"| `{c}` | {unit(k)} | {d} |" for c, k, d in CSV_COLUMNS]
    return "\n".join(out) + "\n"


def _flat(tables: tuple[Table, ...]) -> list[Table]:
    out = []
    for t in tables:
        out.append(t)
        for s in t.subtables:
            out.append(Table(f"{t.name}.{s.name}" if "." not in s.name else s.name,
                             s.array, s.keys, s.doc, (), s.required))
    return out


def _toml(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if value is None:
        return "none"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return repr(value)

"""Campaign specifications: cases, grids, and the campaign TOML file.

A *case* names an analysis (:data:`loads.campaign.cases.ANALYSES`) and the options it
changes (the fields of that analysis's options class, :mod:`loads.options`); a campaign is
a vehicle and its cases. Every case's options are checked when the campaign is built, so
a misspelt or out-of-range parameter stops the campaign before anything runs.

Campaign files (TOML)::

    [campaign]
    name = "pad winds"
    vehicle = "default"            # or a vehicle TOML path, relative to this file
    units = "SI"                   # optional: the numbers' units, checked against the vehicle's

    [[grid]]                       # every combination of the list-valued parameters
    analysis = "release"
    name = "release {speed} m/s zeta {zeta}"
    speed = [15.0, 26.8224]
    zeta = [0.0, 0.02]

    [[case]]                       # one named case
    name = "modes on the pad"
    analysis = "modes"
    config = "launcher"

A ``[campaign]`` table may also sit in a vehicle TOML itself (``vehicle`` then defaults
to that file).
"""

from __future__ import annotations

import itertools
import json
import tomllib
from collections import Counter
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

from fem.compare import summary_repr
from fem.errors import MISSING, InputError
from loads.campaign.cases import ANALYSES, OPTIONS
from loads.campaign.dispersions import MonteCarlo, monte_carlo_from
from loads.campaign.statistics import StatisticsSpec, statistics_from
from loads.campaign.variants import (
    REGIONAL,
    VEHICLE_PARAMETERS,
    Region,
    check_parameter,
    is_vehicle_parameter,
    regions_from,
    variant,
)
from loads.options import Options, did_you_mean, merged
from loads.vehicle import Vehicle, default_vehicle, load_vehicle, schema


@dataclass(frozen=True)
class Case:
    """One load case: ``analysis`` (a key of :data:`loads.campaign.cases.ANALYSES`) with
    the parameters ``params`` changes (sorted ``(name, value)`` pairs): options of the
    analysis, and vehicle parameters (:mod:`loads.campaign.variants`).

    ``group``: the Monte-Carlo set the case was drawn for (statistics are per group;
    "" for grid and named cases); ``regions``: the regions its vehicle parameters name
    (they enter the store key: a region moved is another case).
    """

    name: str
    analysis: str
    params: tuple[tuple[str, Any], ...] = ()
    group: str = ""
    regions: tuple[Region, ...] = ()

    @property
    def parameters(self) -> dict[str, Any]:
        return dict(self.params)

    def options(self, vehicle: Vehicle) -> Options:
        """The case's options on ``vehicle``: its file settings, then the parameters
        that are options (not vehicle parameters)."""
        cls = OPTIONS[self.analysis]
        own = {k: v for k, v in self.params if not is_vehicle_parameter(k)}
        try:
            return merged(vehicle.options(cls), own)
        except InputError as err:
            raise InputError(f"case '{self.name}' {err.field}", err.value,
                             err.expected) from None

    def vehicle(self, vehicle: Vehicle) -> Vehicle:
        """``vehicle`` with the case's vehicle parameters applied (itself if none)."""
        return variant(vehicle, self.parameters, self.regions, f"case '{self.name}'")


@dataclass(frozen=True)
class Campaign:
    """A named set of cases on one vehicle (default: the embedded default vehicle).

    The analyses and every case's options are checked on construction; names must be
    unique (they label tables and envelopes).
    """

    name: str
    cases: tuple[Case, ...]
    vehicle: Vehicle = field(default_factory=default_vehicle)
    regions: tuple[Region, ...] = ()
    monte_carlo: tuple[MonteCarlo, ...] = ()
    statistics: StatisticsSpec = field(default_factory=lambda: StatisticsSpec())

    __repr__ = summary_repr  # one line, not the arrays

    def __post_init__(self) -> None:
        names = [c.name for c in self.cases]
        counts = Counter(names)
        dup = sorted(n for n, k in counts.items() if k > 1)
        if dup:
            raise InputError("case names", dup[:5], "must be unique in a campaign")
        object.__setattr__(self, "cases", tuple(self._checked(c) for c in self.cases))

    def _checked(self, c: Case) -> Case:
        """``c`` validated on the vehicle (every parameter an option of its analysis or
        a vehicle parameter), with the regions its parameters name attached."""
        if c.analysis not in ANALYSES:
            raise InputError(f"case '{c.name}' analysis", c.analysis,
                             "unknown" + did_you_mean(c.analysis, ANALYSES))
        known = OPTIONS[c.analysis].field_names()
        used = []
        for k, v in c.params:
            if is_vehicle_parameter(k):
                check_parameter(k, v, self.regions, f"case '{c.name}'", self.vehicle)
                base, _, region = k.partition(".")
                if base in REGIONAL:
                    used += [r for r in self.regions if r.name == region]
            elif k not in known:
                raise InputError(f"case '{c.name}' {c.analysis} option {k}", v, "unknown"
                                 + did_you_mean(k, known + VEHICLE_PARAMETERS))
        for r in set(used):
            r.bays(self.vehicle)  # a region must hold a bay of this vehicle
        c.options(self.vehicle)
        return replace(c, regions=tuple(sorted(set(used), key=lambda r: r.name)))

    def groups(self) -> dict[str, list[Case]]:
        """The cases of each Monte-Carlo set, by group label, in campaign order."""
        out: dict[str, list[Case]] = {}
        for c in self.cases:
            if c.group:
                out.setdefault(c.group, []).append(c)
        return out

def make_case(name: str, analysis: str, **params: Any) -> Case:
    """A :class:`Case` with parameters given as keywords (JSON-able values)."""
    for k, v in params.items():
        try:
            json.dumps(v)
        except TypeError:
            raise InputError(f"case '{name}' parameter {k}", v, "must be JSON-able") from None
    return Case(name, analysis, tuple(sorted(params.items())))


def grid(analysis: str, name: str, **params: Any) -> list[Case]:
    """Every combination of the list-valued ``params`` (others fixed); ``name`` is a
    format string of the parameters, e.g. ``"release {speed} m/s"``."""
    lists = {k: v for k, v in params.items() if isinstance(v, list)}
    fixed = {k: v for k, v in params.items() if not isinstance(v, list)}
    out = []
    for combo in itertools.product(*lists.values()):
        p = fixed | dict(zip(lists, combo))
        try:
            label = name.format(**p)
        except KeyError as err:
            raise InputError("grid name", name, f"names an unknown parameter {err}") from None
        except (ValueError, IndexError) as err:
            raise InputError("grid name", name, f"is not a valid format string: {err}"
                             ) from None
        out.append(make_case(label, analysis, **p))
    return out


def group_label(mc: MonteCarlo, index: int) -> str:
    """The label of the ``index``-th Monte-Carlo set (its statistics are filed under it)."""
    return f"monte_carlo #{index + 1} ({mc.analysis}, {mc.cases} cases)"


def monte_carlo_cases(mc: MonteCarlo, group: str, set_number: int | None = None
                      ) -> list[Case]:
    """The cases of a Monte-Carlo set, named (``set_number``: its number among several
    sets, in the default names) and grouped."""
    out = []
    for i, params in enumerate(mc.case_parameters()):
        c = make_case(mc.case_name(i + 1, params, set_number), mc.analysis, **params)
        out.append(replace(c, group=group))
    return out


def default_campaign_path() -> Path:
    """The embedded default campaign (``loads/campaign/data``)."""
    return Path(str(resources.files("loads.campaign") / "data" / "default_campaign.toml"))


def load_campaign(path: str | Path, vehicle: Vehicle | None = None) -> Campaign:
    """Read a campaign TOML (or the ``[campaign]`` table of a vehicle TOML); ``vehicle``
    replaces the one the file names (the CLI's ``--vehicle``)."""
    path = Path(path)
    if not path.is_file():
        raise InputError("campaign file", str(path), "does not exist")
    try:
        doc = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise InputError("campaign file", str(path), f"is not valid TOML: {err}") from None
    head = doc.get("campaign")
    if not isinstance(head, dict):
        raise InputError(f"{path.name} [campaign]", MISSING, "table is missing")
    unknown = set(head) - set(_HEAD_KEYS)
    if unknown:
        key = sorted(unknown)[0]
        raise InputError(f"{path.name} [campaign] {key}", head[key],
                         "unknown key" + did_you_mean(key, _HEAD_KEYS))
    vehicle_tables = {t.name for t in schema.TABLES}  # a campaign inside a vehicle file
    for table in doc:
        if table not in schema.CAMPAIGN_TABLES and table not in vehicle_tables:
            raise InputError(f"{path.name} [{table}]", "table", "unknown table"
                             + did_you_mean(table, schema.CAMPAIGN_TABLES))
    for table in ("case", "grid", "monte_carlo"):
        if table in doc and not (isinstance(doc[table], list)
                                 and all(isinstance(t, dict) for t in doc[table])):
            raise InputError(f"{path.name} [[{table}]]", "table", "must be an array of "
                             f"tables, written [[{table}]]")
    if vehicle is None:
        vehicle = _vehicle_of(path, doc, head)
    if "units" in head and head["units"] != vehicle.units.name:
        raise InputError(f"{path.name} [campaign] units", head["units"],
                         f"the campaign's numbers are in these units, the vehicle "
                         f"'{vehicle.name}' in {vehicle.units.name}")
    cases: list[Case] = []
    for i, g in enumerate(doc.get("grid", [])):
        g = dict(g)
        analysis = _analysis(path, f"[[grid]] #{i + 1}", g.pop("analysis", None))
        name = g.pop("name", f"{analysis} " + " ".join(f"{k}={{{k}}}" for k in g))
        cases += grid(analysis, str(name), **g)
    for i, c in enumerate(doc.get("case", [])):
        c = dict(c)
        analysis = _analysis(path, f"[[case]] #{i + 1}", c.pop("analysis", None))
        name = c.pop("name", f"case {i + 1}")
        cases.append(make_case(str(name), analysis, **c))
    regions = regions_from(doc.get("regions"), f"{path.name} [regions]")
    sets = []
    tables = doc.get("monte_carlo", [])
    for i, t in enumerate(tables):
        mc = monte_carlo_from(t, f"{path.name} [[monte_carlo]] #{i + 1}")
        sets.append(mc)
        cases += monte_carlo_cases(mc, group_label(mc, i), i + 1 if len(tables) > 1 else None)
    if not cases:
        raise InputError(f"{path.name} [[case]]/[[grid]]/[[monte_carlo]]", None,
                         "declares no case")
    stats_spec = statistics_from(doc.get("statistics"), f"{path.name} [statistics]")
    try:
        return Campaign(str(head.get("name", path.stem)), tuple(cases), vehicle,
                        regions, tuple(sets), stats_spec)
    except InputError as err:
        raise InputError(f"{path.name} {err.field}", err.value, err.expected) from None


_HEAD_KEYS = ("name", "vehicle", "units")


def _analysis(path: Path, where: str, value: Any) -> str:
    if not isinstance(value, str):
        raise InputError(f"{path.name} {where} analysis", value, "is required (text)")
    return value


def _vehicle_of(path: Path, doc: dict, head: dict) -> Vehicle:
    field_ = head.get("vehicle", "self" if "vehicle" in doc else "default")
    if field_ == "default":
        return default_vehicle()
    if field_ == "self":
        return load_vehicle(path)
    target = path.parent / str(field_)
    if not target.is_file():
        raise InputError(f"{path.name} [campaign] vehicle", field_, "does not exist")
    return load_vehicle(target)

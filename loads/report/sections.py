"""The analyses the command line and the report run, one entry each: its options class,
whether it applies to a vehicle (and in one line why not), and how it runs and presents
itself. ``missile-dynamics <analysis>`` runs one entry; ``missile-dynamics report`` runs
the standard sections built from them (:func:`standard_sections`)."""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

from fem.compare import summary_repr
from fem.errors import InputError, ModelError
from loads.analyses.flight import flight_analysis
from loads.analyses.ground_wind import GroundWindLoads, ground_wind_loads, resultant_vs_speed
from loads.analyses.modes import modes_analysis
from loads.analyses.release import launch_in_wind
from loads.analyses.shock import shock_analysis
from loads.analyses.thrust import release_study
from loads.campaign import load_campaign, run_campaign
from loads.design.loads import design_loads
from loads.options import (
    DesignLoadsOptions,
    FlightOptions,
    GroundWindOptions,
    ModesOptions,
    NastranOptions,
    Options,
    ReleaseOptions,
    ShockOptions,
    StatisticsOptions,
    ThrustOptions,
)
from loads.report.campaign import campaign_output
from loads.report.design import design_output
from loads.report.flight import flight_output
from loads.report.ground_wind import ground_wind_output
from loads.report.modes import modes_output
from loads.report.nastran import nastran_output
from loads.report.output import Output
from loads.report.release import release_output
from loads.report.shock import shock_output
from loads.report.thrust import thrust_output
from loads.vehicle import Vehicle

#: Results of the sections already run in one report, by analysis name: a section may
#: reuse an earlier one's result (the release's swings reuse the ground-wind analysis).
Done = Mapping[str, Any]


@dataclass(frozen=True)
class Analysis:
    """One analysis of the command line and the report.

    ``applies(vehicle, options)`` is None, or the one line saying why it does not apply;
    ``run(vehicle, options, out, done)`` returns ``(result, output)``.
    """

    name: str
    title: str
    options: type[Options]
    applies: Callable[[Vehicle, Any], str | None]
    run: Callable[[Vehicle, Any, Path, Done], tuple[Any, Output]]

    __repr__ = summary_repr  # one line, not the arrays


def _needs_launcher(vehicle: Vehicle, options: Any = None) -> str | None:
    return None if vehicle.launcher is not None else "the vehicle has no [launcher] table"


def _modes_applies(vehicle: Vehicle, options: ModesOptions) -> str | None:
    return _needs_launcher(vehicle) if options.config == "launcher" else None


def _thrust_applies(vehicle: Vehicle, options: Any = None) -> str | None:
    if vehicle.longitudinal is None:
        return "the vehicle has no [longitudinal] table (wall material, damping, rise time)"
    if vehicle.launcher is None or vehicle.launcher.axial <= 0:
        return "the launcher has no axial stiffness ([launcher] axial)"
    return None


def _flight_applies(vehicle: Vehicle, options: FlightOptions) -> str | None:
    given = [getattr(options, k) for k in ("time", "velocity", "density")]
    if not vehicle.flight_conditions and None in given:
        return ("the vehicle has no [[flight_condition]] and no [trajectory] (time, "
                "velocity, density of the in-flight analysis)")
    return None


def _run_modes(vehicle: Vehicle, options: ModesOptions, out: Path, done: Done):
    r = modes_analysis(vehicle, options)
    return r, modes_output(r, out)


def _run_ground_wind(vehicle: Vehicle, options: GroundWindOptions, out: Path, done: Done):
    r = ground_wind_loads(vehicle, options)
    sweep = resultant_vs_speed(vehicle, None, options, modes=r.modes)
    return r, ground_wind_output(r, sweep, vehicle.name, out)


def _run_release(vehicle: Vehicle, options: ReleaseOptions, out: Path, done: Done):
    gw = done.get("ground-wind")
    # launch_in_wind reuses it only if it was run with the swing's options
    st = launch_in_wind(vehicle, options,
                        ground_wind=gw if isinstance(gw, GroundWindLoads) else None)
    return st, release_output(st, vehicle.name, out)


def _run_thrust(vehicle: Vehicle, options: ThrustOptions, out: Path, done: Done):
    st = release_study(vehicle, options)
    return st, thrust_output(st, vehicle.name, out)


def _run_shock(vehicle: Vehicle, options: ShockOptions, out: Path, done: Done):
    r = shock_analysis(vehicle, options)
    return r, shock_output(r, out)


def _run_flight(vehicle: Vehicle, options: FlightOptions, out: Path, done: Done):
    r = flight_analysis(vehicle, options)
    return r, flight_output(r, out)


def _statistics_applies(vehicle: Vehicle, options: StatisticsOptions) -> str | None:
    if options.campaign is not None:
        return None
    src = vehicle.source
    if src is None:
        return "the vehicle was not read from a file: give --campaign (a campaign TOML)"
    if "monte_carlo" not in tomllib.loads(src.text):
        return ("the vehicle file declares no [[monte_carlo]] set (give --campaign, or add "
                "a [campaign] with [[monte_carlo]] tables to the file)")
    return None


def _run_statistics(vehicle: Vehicle, options: StatisticsOptions, out: Path, done: Done):
    src = vehicle.source
    path = Path(options.campaign) if options.campaign is not None else (
        src.path if src is not None else None)
    assert path is not None  # _statistics_applies
    camp = load_campaign(path, vehicle)
    if not camp.monte_carlo:
        raise InputError("statistics campaign", str(path), "declares no [[monte_carlo]] set")
    folder = Path(out) / "statistics"
    result = run_campaign(camp, folder / "store", options.workers, progress=False)
    if result.failed:  # statistics over the cases that ran would be biased: refuse them
        first = next(r for r in result.records if r.status == "error")
        raise ModelError(f"{len(result.failed)} of {len(camp.cases)} Monte-Carlo cases "
                         f"failed, e.g. '{first.name}': {first.error}")
    return result, campaign_output(result, folder)


def _run_design(vehicle: Vehicle, options: DesignLoadsOptions, out: Path, done: Done):
    names = tuple(n.strip() for n in (options.events or "").split(",") if n.strip())
    # the report's sections ran with the vehicle's options: their results are reused
    d = design_loads(vehicle, done, names)
    return d, design_output(d, out)


def _run_nastran(vehicle: Vehicle, options: NastranOptions, out: Path, done: Done):
    return None, nastran_output(vehicle, options, out)


ANALYSES: dict[str, Analysis] = {a.name: a for a in (
    Analysis("modes", "Modes", ModesOptions, _modes_applies, _run_modes),
    Analysis("ground-wind", "Ground winds on the launcher (seed Fig. 17)", GroundWindOptions,
             _needs_launcher, _run_ground_wind),
    Analysis("release", "Launch in a wind (seed Figs. 19-20)", ReleaseOptions,
             _needs_launcher, _run_release),
    Analysis("thrust", "Thrust build-up and release, axial loads (seed Fig. 22)",
             ThrustOptions, _thrust_applies, _run_thrust),
    Analysis("shock", "Ground-shock response bounds (seed sec. 5.4)", ShockOptions,
             _needs_launcher, _run_shock),
    Analysis("flight", "In-flight stability and discrete gust (seed secs. 2-4)",
             FlightOptions, _flight_applies, _run_flight),
    Analysis("statistics", "Statistical loads (Monte-Carlo campaign)", StatisticsOptions,
             _statistics_applies, _run_statistics),
    Analysis("design-loads", "Design loads: events, envelope, line loads, margins",
             DesignLoadsOptions, lambda v, o: None, _run_design),
    Analysis("nastran", "NASTRAN bulk-data deck", NastranOptions,
             lambda v, o: _needs_launcher(v) if o.config == "launcher" else None,
             _run_nastran),
)}


@dataclass(frozen=True)
class Section:
    """A report section: an analysis with its options."""

    key: str
    title: str
    analysis: Analysis
    options: Options

    __repr__ = summary_repr  # one line, not the arrays


#: The report's sections by default, in the order they run ("modes" expands to the
#: launcher and every flight time of the vehicle). The design loads run last, reusing
#: the analyses' results, and are shown first (:data:`SHOWN_FIRST`).
REPORT_ANALYSES = ("modes", "ground-wind", "release", "thrust", "shock", "flight",
                   "statistics", "design-loads")
#: Sections the report shows before the others, whatever order they ran in.
SHOWN_FIRST = ("design-loads",)


def standard_sections(vehicle: Vehicle, analyses: tuple[str, ...] = REPORT_ANALYSES,
                      options: Mapping[str, Options] | None = None) -> tuple[Section, ...]:
    """The report's sections for ``vehicle``: each named analysis with the vehicle's
    options, replaced by ``options[name]`` where given; ``"modes"`` as one section on the
    launcher and one per ``[analysis] flight_times``."""
    options = dict(options or {})
    out = []
    for name in analyses:
        a = ANALYSES[name]
        opts = options.get(name) or vehicle.options(a.options)
        if name == "modes":
            assert isinstance(opts, ModesOptions)
            out.append(Section("modes_launcher", "Modes on the launcher (lift-off)", a,
                               replace(opts, config="launcher", time=0.0)))
            for t in vehicle.flight_times:
                out.append(Section(f"modes_flight_t{t:g}", f"Modes in flight at t = {t:g} s",
                                   a, replace(opts, config="flight", time=t)))
        else:
            out.append(Section(name.replace("-", "_"), a.title, a, opts))
    return tuple(out)


def command_line(section: Section, vehicle: Vehicle) -> str:
    """The command that reproduces a section: its analysis, the vehicle file it was run
    with, and every option that differs from what the vehicle file sets."""
    a, opts = section.analysis, section.options
    base = vehicle.options(a.options)
    parts = ["missile-dynamics", a.name]
    if vehicle.source is not None:
        parts += ["--vehicle", str(vehicle.source.path)]
    for f in fields(opts):
        value = getattr(opts, f.name)
        if value == getattr(base, f.name) and not (a.name == "modes" and f.name == "config"):
            continue
        flag = next((x for x in f.metadata.get("flags", ()) if x.startswith("--")),
                    "--" + f.name.replace("_", "-"))
        if isinstance(value, bool):
            if value:
                parts.append(flag)
            continue
        # repr: the shortest text that reads back as the same float
        parts += [flag, repr(value) if isinstance(value, float) else str(value)]
    return " ".join(parts)

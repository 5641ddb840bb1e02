"""Options of every analysis, each with its one default: the registry that the Python API,
the command line, the report and campaign cases share.

Each analysis has a frozen dataclass of typed fields. A field's metadata gives its help
text, the kind of physical quantity (for unit labels), its command-line flags and whether
the report exposes it. Where the right default is physical and depends on the unit
system or the vehicle (a wind speed, a reference height, a gust length), the field
defaults to ``None`` and the analysis says in its docstring what ``None`` resolves to;
nothing specific to one vehicle is written here.

The layering of values, lowest first: the defaults below, the vehicle file's
``[analysis.<name>]`` table (:attr:`loads.vehicle.Vehicle.settings`), then what the caller
passes (keyword overrides in Python, flags on the command line, parameters of a campaign
case). :func:`merged` does the last step and checks every value.

Example
-------
>>> from loads.options import ReleaseOptions, merged
>>> merged(ReleaseOptions(), {"n_modes": 6}).n_modes
6
>>> merged(ReleaseOptions(), {"n_mode": 6})
Traceback (most recent call last):
...
fem.errors.InputError: release option n_mode = 6: unknown; did you mean 'n_modes'?
"""

from __future__ import annotations

import difflib
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any, Literal, TypeVar

import numpy as np

from fem import checks
from fem.errors import InputError

O = TypeVar("O", bound="Options")


def option(default: Any, help: str, *, unit: str | None = None,
           flags: tuple[str, ...] = (), main: bool = False, check: str | None = None) -> Any:
    """A dataclass field with its documentation.

    ``unit``: the quantity kind (:data:`loads.units.KINDS`) of a physical value;
    ``flags``: command-line spellings (default ``--field-name``); ``main``: exposed by
    ``report`` as ``--<analysis>-<field>``; ``check``: ``"positive"``,
    ``"non_negative"``, ``"ratio"`` (in [0, 1)), ``"fraction"`` (in (0, 1]) or
    ``"count"`` (an int >= 1; ``"count0"``: >= 0)."""
    return field(default=default, metadata={"help": help, "unit": unit, "flags": flags,
                                            "main": main, "check": check})


@dataclass(frozen=True)
class Options:
    """Base of the analysis options: type and range checks of every field."""

    #: Name of the analysis (the CLI subcommand and the ``[analysis.<name>]`` key).
    analysis: typing.ClassVar[str] = ""

    def __post_init__(self) -> None:
        hints = _hints(type(self))
        for f in fields(self):
            value = getattr(self, f.name)
            checked = _check_value(f"{self.analysis} option {f.name}", value, hints[f.name],
                                   f.metadata.get("check"))
            object.__setattr__(self, f.name, checked)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls))

    def as_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _hints(cls: type) -> dict[str, Any]:
    """The resolved field types of an options class (resolving them costs milliseconds,
    and a campaign builds its cases' options thousands of times: kept per class)."""
    if cls not in _HINTS:
        _HINTS[cls] = typing.get_type_hints(cls)
    return _HINTS[cls]


_HINTS: dict[type, dict[str, Any]] = {}


def merged(options: O, overrides: Mapping[str, Any] | None = None) -> O:
    """``options`` with ``overrides`` applied; an unknown name is an error naming the
    nearest valid one, a bad value an error naming the field."""
    if not overrides:
        return options
    if not isinstance(overrides, Mapping):
        raise InputError(f"{options.analysis} options", type(overrides).__name__,
                         "must be a mapping of option names to values")
    known = type(options).field_names()
    for key in overrides:
        if key not in known:
            raise InputError(f"{options.analysis} option {key}", overrides[key],
                             "unknown" + did_you_mean(key, known))
    return replace(options, **dict(overrides))


def nearest(name: str, valid: typing.Iterable[str]) -> str | None:
    """The closest of ``valid`` to a misspelt ``name`` (difflib ratio >= 0.6), or None."""
    close = difflib.get_close_matches(name, list(valid), n=1, cutoff=0.6)
    return close[0] if close else None


def did_you_mean(name: str, valid: typing.Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest of ``valid``, or the list of them."""
    valid = list(valid)
    close = nearest(name, valid)
    if close is not None:
        return f"; did you mean '{close}'?"
    return f"; valid: {', '.join(valid)}" if valid else ""


def _check_value(where: str, value: Any, hint: Any, check: str | None) -> Any:
    """``value`` checked against the annotation ``hint`` (float, int, bool, str, Literal,
    a tuple of floats, or any of these ``| None``) and the range ``check``."""
    args = typing.get_args(hint)
    if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
        if value is None and type(None) in args:
            return None
        (hint,) = [a for a in args if a is not type(None)]
        args = typing.get_args(hint)
    if typing.get_origin(hint) is Literal:
        return checks.choice(where, value, args)
    if hint is bool:
        if not isinstance(value, (bool, np.bool_)):
            raise InputError(where, value, "must be true or false")
        return bool(value)
    if hint is int:
        low = {"count": 1, "count0": 0}.get(check or "")
        return checks.integer(where, value, low)
    if hint is float:
        if check == "positive":
            return checks.positive(where, value)
        if check == "non_negative":
            return checks.non_negative(where, value)
        if check == "ratio":
            return checks.ratio(where, value)
        if check == "fraction":
            v = checks.finite(where, value)
            if not 0 < v <= 1:
                raise InputError(where, value, "must lie in (0, 1]")
            return v
        return checks.finite(where, value)
    if hint is str:
        if not isinstance(value, str):
            raise InputError(where, value, "must be text")
        return value
    raise TypeError(f"{where}: unsupported option type {hint!r}")  # pragma: no cover


# --- the analyses ------------------------------------------------------------------

Config = Literal["launcher", "flight"]
GustShape = Literal["1-cosine", "triangular"]
Turbulence = Literal["dryden", "von_karman"]


@dataclass(frozen=True)
class ModesOptions(Options):
    """``modes``: the bending-sloshing modes of one configuration."""

    analysis: typing.ClassVar[str] = "modes"

    config: Config = option("flight", "on the launcher at lift-off, or free-free in "
                            "flight")
    time: float = option(0.0, "flight time from lift-off", unit="time",
                         check="non_negative")
    n_modes: int = option(12, "elastic modes (rigid-body modes added, not counted)",
                          flags=("-n", "--n-modes"), check="count", main=True)


@dataclass(frozen=True)
class WindOptions(Options):
    """The mean wind on the pad, shared by the ground-wind and release analyses so that
    both start from the same steady state: ``speed``, ``reference_height`` and
    ``air_density`` default (None) to the seed's 60 mph, 10 m and ISA sea level in the
    vehicle's units."""

    speed: float | None = option(None, "mean wind speed at the reference height "
                                 "(default 60 mph, seed Fig. 17)", unit="velocity",
                                 check="positive", main=True)
    exponent: float = option(0.0, "power-law profile exponent (0: uniform, as seed Fig. 17; "
                             "1/7 for open terrain)", check="non_negative")
    reference_height: float | None = option(None, "height where the speed applies "
                                            "(default 10 m)", unit="length",
                                            check="positive")
    drag_coefficient: float = option(0.55, "steady drag coefficient C_DS (seed Fig. 17)",
                                     flags=("--cd", "--drag-coefficient"), check="positive")
    air_density: float | None = option(None, "air density (default ISA sea level)",
                                       unit="density", check="positive")


@dataclass(frozen=True)
class GroundWindOptions(WindOptions):
    """``ground-wind``: steady drag and vortex-shedding loads on the launcher (seed 001
    sec. 5.1). The wind fields are those of :class:`WindOptions`."""

    analysis: typing.ClassVar[str] = "ground-wind"

    zeta: float = option(0.01, "modal damping ratio of the launcher modes", check="ratio",
                         main=True)
    method: Literal["full", "diagonal", "miles"] = option(
        "full", "random-response integration: full double sum, diagonal, or Miles")
    n_modes: int = option(12, "launcher modes kept", flags=("-n", "--n-modes"),
                          check="count")
    correlation_diameters: float | None = option(
        None, "span-wise correlation length in diameters (default: fully correlated, "
        "seed eq. 34)", flags=("--correlation",), check="positive")
    exposure_time: float | None = option(None, "exposure time: Davenport expected peak "
                                         "instead of the fixed peak factor",
                                         unit="time", flags=("--exposure",),
                                         check="positive")
    sigma_factor: float = option(3.0, "peak factor k of eq. 46 (3 sigma)", check="positive")
    sweep_points: int = option(48, "speeds of the resultant-vs-speed sweep, in equal steps "
                               "up to twice the wind speed", check="count0")
    azimuth: float = option(0.0, "degrees from the wind direction to the body plane whose "
                            "moment a campaign case reports beside the resultant (0: the "
                            "along-wind plane)")


@dataclass(frozen=True)
class ReleaseOptions(WindOptions):
    """``release``: launch in a wind (seed 001 sec. 5.2). The wind fields are those of
    :class:`WindOptions`, as the ground-wind analysis's."""

    analysis: typing.ClassVar[str] = "release"

    zeta: float = option(0.02, "post-release modal damping (seed sec. 5.2.2)", check="ratio",
                         main=True)
    undamped: bool = option(True, "also run the undamped case beside zeta (seed Fig. 20 "
                            "shows both)")
    n_modes: int = option(10, "free-free elastic modes kept (slosh included)",
                          flags=("-n", "--n-modes"), check="count", main=True)
    constrained_modes: int = option(3, "launcher bending modes used as extra starts",
                                    flags=("--constrained", "--constrained-modes"),
                                    check="count0")
    swing: Literal["ground-wind", "base-moment"] = option(
        "ground-wind", "amplitude of the constrained-mode starts: k sigma of the "
        "ground-wind lift response, or the steady drag's base moment")
    swing_sigma: float = option(3.0, "k of the ground-wind swings: each constrained-mode "
                                "start at k times its rms modal coordinate",
                                check="positive")
    duration: float | None = option(None, "transient length (default 5 periods of the "
                                    "first free-free bending mode)", unit="time",
                                    check="positive")
    dt: float | None = option(None, "output step (default 1/20 of the highest mode's "
                              "period)", unit="time", check="positive")


@dataclass(frozen=True)
class ThrustOptions(Options):
    """``thrust``: thrust build-up and release on the longitudinal analog (seed 001
    sec. 5.3, Fig. 22)."""

    analysis: typing.ClassVar[str] = "thrust"

    low_release: float = option(0.5, "release thrust of case A, fraction of full thrust",
                                check="fraction")
    intermediate_release: float = option(0.9, "release thrust of cases B and C, fraction "
                                         "of full thrust", check="fraction")
    post_release: float | None = option(None, "time simulated after release or lift-off "
                                        "(default 10 periods of the first free-free "
                                        "axial mode)", unit="time", check="positive")
    dt: float | None = option(None, "output interval (default 1/8 of the highest mode's "
                              "period with method 'peaks', 1/20 with 'sampled')",
                              unit="time", check="positive", main=True)
    method: Literal["peaks", "sampled"] = option(
        "peaks", "peaks: exact propagation on the coarse output grid and the exact peak "
        "of each spring load between samples; sampled: the fine-step propagation with "
        "the maxima read on the samples (the method before issue 13)")


#: Pulse shapes, named as test specifications name them (MIL-STD-810H Method 516).
PulseShape = Literal["half-sine", "haversine", "terminal-peak-sawtooth",
                     "initial-peak-sawtooth", "triangle", "square"]


@dataclass(frozen=True)
class ShockOptions(Options):
    """``shock``: ground-shock bounds on the launcher (seed 001 sec. 5.4). The record is a
    single ground-acceleration pulse of ``shape`` (the MIL-STD-810 Method 516 shapes);
    ``sample_rate`` None: 10 samples per cycle at 3 times the highest mode kept (the top
    of the spectra) and at least 20 per pulse, a whole number in the pulse."""

    analysis: typing.ClassVar[str] = "shock"

    shape: PulseShape = option("half-sine", "shape of the ground-acceleration pulse",
                               main=True)
    peak_g: float = option(0.5, "peak ground acceleration of the pulse, in g",
                           check="positive", main=True)
    duration: float = option(0.05, "pulse duration", unit="time", check="positive",
                             main=True)
    sample_rate: float | None = option(None, "samples per second of the record (default "
                                       "from the modes kept and the pulse)",
                                       unit="frequency", check="positive", main=True)
    band_limited: bool = option(False, "read the record as band-limited: resample it "
                                "finer (polyphase FIR, as pyyeti's srs does) before the "
                                "spectra; for smooth pulses only (the jumps of a square "
                                "or sawtooth pulse would ring)")
    zeta: float = option(0.02, "modal damping ratio of every mode", check="ratio")
    n_modes: int = option(12, "launcher modes kept", flags=("-n", "--n-modes"),
                          check="count")


@dataclass(frozen=True)
class FlightOptions(Options):
    """``flight``: the coupled in-flight model (seed 001 secs. 2-4) at one of the
    vehicle's ``[[flight_condition]]`` (default: the first), with its time, velocity or
    density overridden where given. Defaults left None: a 30 ft/s gust amplitude in the
    vehicle's units, the gust length that makes the gust last one period of the first
    bending mode, the gust response's step and duration from the model's poles
    (:func:`loads.flight.response.gust_grid`), MIL-F-8785C Dryden turbulence of 3 m/s
    and 1750 ft. Closed loop for a burning gimballed stage with [control], open loop
    otherwise (:func:`loads.flight.model.flight_model`)."""

    analysis: typing.ClassVar[str] = "flight"

    condition: str | None = option(None, "name of the [[flight_condition]] (default the "
                                   "first)", main=True)
    time: float | None = option(None, "flight time, overriding the condition's",
                                unit="time", check="non_negative")
    velocity: float | None = option(None, "flight velocity, overriding the condition's",
                                    unit="velocity", check="positive")
    density: float | None = option(None, "air density, overriding the condition's",
                                   unit="density", check="positive")
    n_modes: int = option(10, "elastic bending-sloshing modes", flags=("-n", "--n-modes"),
                          check="count")
    gust: GustShape = option("1-cosine", "discrete gust shape", flags=("--gust",))
    gust_amplitude: float | None = option(None, "discrete gust velocity (default 30 ft/s)",
                                          unit="velocity", check="positive", main=True)
    gust_length: float | None = option(None, "discrete gust length, twice the gradient "
                                       "distance (default: lasts one first-bending "
                                       "period)", unit="length", check="positive",
                                       main=True)
    gust_duration: float | None = option(None, "length of the gust time response "
                                         "(default: the gust time plus one period of "
                                         "the slowest oscillatory pole, the attitude "
                                         "loop or the weathercock)", unit="time",
                                         check="positive", main=True)
    gust_dt: float | None = option(None, "output step of the gust response (default 1/20 "
                                   "of the shorter of the shortest period kept and the "
                                   "gust time)", unit="time", check="positive", main=True)
    bending_zeta: float = option(0.005, "damping ratio of the bending modes in flight",
                                 check="ratio")
    slosh_zeta: float = option(0.01, "damping ratio of the slosh modes in flight",
                               check="ratio")
    turbulence: Turbulence = option("dryden", "continuous turbulence spectrum")
    turbulence_sigma: float | None = option(None, "rms transverse turbulence (default "
                                            "3 m/s)", unit="velocity", check="positive")
    turbulence_scale: float | None = option(None, "turbulence scale length (default "
                                            "1750 ft)", unit="length", check="positive")


@dataclass(frozen=True)
class NastranOptions(Options):
    """``nastran``: the stick model as a NASTRAN bulk-data deck (the [nastran] extra)."""

    analysis: typing.ClassVar[str] = "nastran"

    config: Config = option("launcher", "on the launcher at lift-off, or free-free in "
                            "flight")
    time: float = option(0.0, "flight time from lift-off", unit="time",
                         check="non_negative")
    n_modes: int = option(12, "modes requested by the EIGRL card, rigid-body modes "
                          "included as NASTRAN counts them (0: bulk data only)",
                          flags=("-n", "--n-modes"), check="count0")
    axial: bool = option(False, "leave the axial DOF free (default: planar bending, T1 "
                         "held)")


@dataclass(frozen=True)
class StatisticsOptions(Options):
    """``statistics``: statistical loads of the Monte-Carlo sets of a campaign (its
    ``[[monte_carlo]]`` tables): per station the mean, standard deviation, maximum and
    governing case, and the tolerance limits at the campaign's ``[statistics]`` levels
    (default P99.87/50 and P99/90), with their convergence. Cases are stored under
    ``OUT/statistics/store``, so a rerun reads them back."""

    analysis: typing.ClassVar[str] = "statistics"

    campaign: str | None = option(None, "campaign TOML declaring [[monte_carlo]] sets "
                                  "(default: the [campaign] of the vehicle file itself)")
    workers: int = option(1, "local processes running the cases", check="count",
                          main=True)


@dataclass(frozen=True)
class DesignLoadsOptions(Options):
    """``design-loads``: the design loads of the vehicle's load events (its
    ``[[design.event]]`` tables, or one event of every kind that applies): bending
    moment, shear and axial load along the vehicle per event and enveloped, with the
    governing event and time, the equivalent line loads of the shell bays and their
    margins of safety against the station table's allowables. Each event's analyses
    run with the vehicle's own options."""

    analysis: typing.ClassVar[str] = "design-loads"

    events: str | None = option(None, "comma-separated names of the events to compute "
                                "(default: every event)")


#: Every analysis's options class, by analysis name.
ANALYSIS_OPTIONS: dict[str, type[Options]] = {
    cls.analysis: cls for cls in (ModesOptions, GroundWindOptions, ReleaseOptions,
                                  ThrustOptions, ShockOptions, FlightOptions, NastranOptions,
                                  StatisticsOptions, DesignLoadsOptions)
}


def options_class(analysis: str) -> type[Options]:
    """The options class of ``analysis`` (``"ground-wind"`` or ``"ground_wind"``)."""
    key = analysis.replace("_", "-")
    if key not in ANALYSIS_OPTIONS:
        raise InputError("analysis", analysis,
                         "unknown" + did_you_mean(key, ANALYSIS_OPTIONS))
    return ANALYSIS_OPTIONS[key]



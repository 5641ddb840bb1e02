"""The analyses a campaign case can name: each runs one analysis of
:mod:`loads.analyses` on the campaign's vehicle with the case's options and returns a
:class:`CaseOutput`, station-wise outputs (enveloped over cases) and scalars.

Station-wise outputs are sampled at the vehicle's bay stations (the station table),
taking the section just aft of each node and the aft end at the last station, so that
cases of one vehicle share their stations and can be enveloped.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from beams.conventions import node_section
from fem.errors import ModelError
from loads.analyses.ground_wind import ground_wind_loads
from loads.analyses.modes import modes_analysis
from loads.analyses.release import launch_in_wind
from loads.analyses.shock import shock_analysis
from loads.analyses.thrust import release_study
from loads.options import (
    DesignLoadsOptions,
    FlightOptions,
    GroundWindOptions,
    ModesOptions,
    Options,
    ReleaseOptions,
    ShockOptions,
    ThrustOptions,
)
from loads.response.shock_bounds import METHODS
from loads.vehicle import Vehicle


@dataclass(frozen=True)
class StationOutput:
    """One station-wise output of a case: ``values`` at ``stations``; ``kind`` is the
    quantity kind of its unit (:data:`loads.units.KINDS`)."""

    name: str
    kind: str
    stations: tuple[float, ...]
    values: tuple[float, ...]


@dataclass(frozen=True)
class Scalar:
    """One number of a case; ``kind`` as :class:`StationOutput` (None: dimensionless or
    the unit is in the name, e.g. ``_deg``, ``_Hz``)."""

    name: str
    kind: str | None
    value: float


@dataclass(frozen=True)
class CaseOutput:
    """What a case produced."""

    stations_outputs: tuple[StationOutput, ...] = ()
    scalars: tuple[Scalar, ...] = ()

    def output(self, name: str) -> StationOutput:
        for o in self.stations_outputs:
            if o.name == name:
                return o
        raise KeyError(name)

    def scalar(self, name: str) -> float:
        for s in self.scalars:
            if s.name == name:
                return s.value
        raise KeyError(name)

    def non_finite(self) -> str | None:
        """The name of the first output or scalar holding a NaN or infinity, or None."""
        for o in self.stations_outputs:
            if not np.all(np.isfinite(o.values)):
                return o.name
        for s in self.scalars:
            if not np.isfinite(s.value):
                return s.name
        return None

    def as_dict(self) -> dict[str, Any]:
        return {"stations_outputs": [vars(o) | {"stations": list(o.stations),
                                                "values": list(o.values)}
                                     for o in self.stations_outputs],
                "scalars": [vars(s) for s in self.scalars]}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> CaseOutput:
        return cls(tuple(StationOutput(o["name"], o["kind"], tuple(o["stations"]),
                                       tuple(o["values"])) for o in d["stations_outputs"]),
                   tuple(Scalar(s["name"], s["kind"], s["value"]) for s in d["scalars"]))


def _at(element_x: np.ndarray, values: np.ndarray, stations: np.ndarray) -> np.ndarray:
    """Values on the section just aft of each station's node (the aft end at the last)."""
    return np.array([values[node_section(element_x, s)] for s in stations])


def _station(name: str, kind: str, x: np.ndarray, values: np.ndarray) -> StationOutput:
    return StationOutput(name, kind, tuple(float(v) for v in x),
                         tuple(float(v) for v in values))


def release_case(vehicle: Vehicle, options: Options) -> CaseOutput:
    assert isinstance(options, ReleaseOptions)
    st = launch_in_wind(vehicle, options)
    x = st.system.model.stations
    # every start, at the case's damping (the undamped reference run aside)
    peak = np.max([_at(st.element_x, r.peak_moment[-1], x)
                   for (_, z), r in st.responses.items() if z == options.zeta], axis=0)
    pre = _at(st.element_x, np.abs(st.starts[0].moment), x)
    return CaseOutput(
        (_station("release_peak_moment", "moment", x, peak),
         _station("pre_release_moment", "moment", x, pre)),
        (Scalar("total_drag", "force", st.wind.total_drag() if st.wind else 0.0),))


def modes_case(vehicle: Vehicle, options: Options) -> CaseOutput:
    assert isinstance(options, ModesOptions)
    md = modes_analysis(vehicle, options).modes
    return CaseOutput((), tuple(Scalar(f"f{i + 1}_Hz", None, float(f))
                                for i, f in enumerate(md.frequency)))


def ground_wind_case(vehicle: Vehicle, options: Options) -> CaseOutput:
    assert isinstance(options, GroundWindOptions)
    gw = ground_wind_loads(vehicle, options)
    x = np.asarray(gw.bay_stations, float)
    rows = gw.table(x)
    outs = tuple(_station(name, "moment", x, np.array([getattr(r, f) for r in rows]))
                 for f, name in (("resultant", "ground_wind_resultant_moment"),
                                 ("steady_drag", "ground_wind_steady_moment"),
                                 ("oscillatory_drag", "ground_wind_drag_peak_moment"),
                                 ("oscillatory_lift", "ground_wind_lift_peak_moment")))
    # the body plane at the case's azimuth (a wind rose disperses the direction)
    ends = [node_section(gw.element_x, float(s), "fwd") for s in x]
    plane = gw.plane_moment(options.azimuth)
    outs += (_station("ground_wind_plane_moment", "moment", x,
                      np.array([plane[e, k] for e, k in ends])),)
    return CaseOutput(outs, (Scalar("base_resultant_moment", "moment",
                                    max(r.resultant for r in rows)),))


def shock_case(vehicle: Vehicle, options: Options) -> CaseOutput:
    """Lateral ground-shock pulse on the launcher: the modal bounds of the moment."""
    assert isinstance(options, ShockOptions)
    r = shock_analysis(vehicle, options)
    x = r.configuration.model.stations
    ex = r.modes.element_x
    outs = tuple(_station(f"shock_{m}_moment", "moment", x,
                          _at(ex, r.bounds.moment.method(m), x))
                 for m in METHODS if m != "nrl")
    outs += (_station("shock_exact_moment", "moment", x, _at(ex, r.exact.moment, x)),)
    return CaseOutput(outs, ())


def gust_case(vehicle: Vehicle, options: Options) -> CaseOutput:
    """Discrete gust through the closed loop in flight: peak total moment (mode
    acceleration) at the bay stations of the flying stack."""
    # imported here: the flight model needs python-control, seconds to import in every
    # worker of a campaign that has no gust case
    from loads.analyses.flight import flight_analysis  # noqa: PLC0415

    assert isinstance(options, FlightOptions)
    res = flight_analysis(vehicle, options)
    g = res.gust
    if g is None:
        raise ModelError(f"gust case: {res.skipped}")
    x = vehicle.configuration("flight", res.model.condition.time).model.stations
    peak = _at(g.element_x, g.peak_moment(), x)   # true peaks between samples
    return CaseOutput(
        (_station("gust_peak_moment", "moment", x, peak),),
        (Scalar("peak_alpha_T_deg", None, float(np.degrees(np.abs(g.alpha_T).max()))),
         Scalar("peak_engine_angle_deg", None, float(np.degrees(np.abs(g.delta).max())))))


def thrust_case(vehicle: Vehicle, options: Options) -> CaseOutput:
    """Thrust build-up and release on the longitudinal analog (seed 001 Fig. 22): the
    largest post-release compression and tension of each spring over cases A-D (the
    release thresholds are options; the rise time is the vehicle parameter
    ``rise_time``). Stations are the springs' (nose to tail)."""
    assert isinstance(options, ThrustOptions)
    if vehicle.longitudinal is None:
        raise ModelError(f"thrust case: the vehicle '{vehicle.name}' has no [longitudinal] "
                         "table")
    st = release_study(vehicle, options)
    x = np.asarray(st.stations, float)
    comp = np.max([c.max_compression for c in st.cases], axis=0)
    tens = np.max([c.max_tension for c in st.cases], axis=0)
    return CaseOutput((_station("thrust_max_compression", "force", x, comp),
                       _station("thrust_max_tension", "force", x, tens)),
                      (Scalar("peak_compression", "force", float(comp.max())),))


def design_loads_case(vehicle: Vehicle, options: Options) -> CaseOutput:
    """The design loads of the vehicle's events (``events``: some of them by name): the
    envelope over the events of the moment, shear, axial compression and tension and of
    the compression line load, at the bay stations; the least margin of safety where
    the station table gives allowables. Dispersing vehicle parameters then gives the
    statistics of the design loads themselves."""
    from loads.design.loads import design_loads  # noqa: PLC0415 - it imports the analyses

    assert isinstance(options, DesignLoadsOptions)
    names = tuple(n.strip() for n in (options.events or "").split(",") if n.strip())
    d = design_loads(vehicle, events=names)
    x = np.asarray(vehicle.table.stations, float)
    tol = 1e-9 * float(np.ptp(x))
    at = np.array([int(np.argmin(np.abs(d.stations - s))) for s in x])
    if np.any(np.abs(d.stations[at] - x) > tol):  # design_stations keeps every bay station
        raise ModelError("design-loads case: a bay station is missing from the design "
                         "stations")
    env = d.envelope
    outs = [_station("design_moment", "moment", x, env.moment.values[at]),
            _station("design_compression", "force", x, env.compression.values[at]),
            _station("design_tension", "force", x, env.tension.values[at])]
    if env.shear is not None:
        outs.append(_station("design_shear", "force", x, env.shear.values[at]))
    ll = np.max([np.where(np.asarray(e.present), d.line_loads[e.name].compression, -np.inf)
                 for e in d.events], axis=0)
    # a station no event holds (only upper-stage flight events) carries no line load
    ll = np.where(np.isfinite(ll), ll, 0.0)
    outs.append(_station("design_line_load_compression", "line_load", x, ll[at]))
    least = [m.least for m in d.margins if m.least is not None and np.isfinite(m.least)]
    scalars = (Scalar("least_margin", None, float(min(least))),) if least else ()
    return CaseOutput(tuple(outs), scalars)


#: Analyses a case can name: ``f(vehicle, options) -> CaseOutput``, and the options class
#: each takes (a case's parameters are fields of it).
ANALYSES: dict[str, Callable[[Vehicle, Options], CaseOutput]] = {
    "release": release_case,
    "ground-wind": ground_wind_case,
    "shock": shock_case,
    "gust": gust_case,
    "modes": modes_case,
    "thrust": thrust_case,
    "design-loads": design_loads_case,
}
OPTIONS: dict[str, type[Options]] = {
    "release": ReleaseOptions,
    "ground-wind": GroundWindOptions,
    "shock": ShockOptions,
    "gust": FlightOptions,
    "modes": ModesOptions,
    "thrust": ThrustOptions,
    "design-loads": DesignLoadsOptions,
}

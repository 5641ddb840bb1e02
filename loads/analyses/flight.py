"""The in-flight analysis (seed 001 secs. 2-4, Figs. 10-14): the coupled model of
:mod:`loads.flight` at one flight condition, its poles and margins (closed loop for a
burning gimballed stage with an autopilot; open loop, with the airframe's static margin,
weathercock and body-bending stability, otherwise), the response to a discrete gust with
the bending moments by mode acceleration, and the rms loads in continuous turbulence.
An unstable model gets its stability table and no gust loads (they would grow without
bound): :attr:`FlightResult.skipped` says why.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from beams.conventions import node_section
from fem.compare import summary_repr
from fem.errors import ModelError
from loads.environment.flight_condition import FlightCondition
from loads.environment.spectra import GustSpectrum
from loads.flight.model import FlightModel, flight_model
from loads.flight.response import (
    GustTimeResponse,
    RandomGustLoads,
    first_bending_period,
    gust_response,
    random_gust_loads,
)
from loads.flight.stability import StabilityTable, stability
from loads.frames import to_frame
from loads.options import FlightOptions, merged
from loads.units import UnitSystem
from loads.vehicle import Vehicle


@dataclass(frozen=True)
class GustPeakRow:
    """Peak moments at the forward end of an element during the discrete gust: total,
    pseudostatic and dynamic (mode acceleration), and the rms in turbulence."""

    station: float
    total: float
    pseudostatic: float
    dynamic: float
    rms_random: float


@dataclass(frozen=True)
class FlightResult:
    """Stability, gust and turbulence loads of one flight condition.

    Attributes
    ----------
    vehicle, units, options : as run (``options`` with the gust length and amplitude,
        the turbulence and the condition resolved).
    model : the coupled linear model; stability : poles and margins.
    gust : the discrete-gust time response; random : rms loads in turbulence (both
        None when the model is unstable: ``skipped`` says so, else it is "").
    gust_amplitude, gust_length : the gust met.
    station : the node where the gust's total moment peaks (forward of the gimbal; None
        without a gust response).
    """

    vehicle: str
    units: UnitSystem
    options: FlightOptions
    model: FlightModel
    stability: StabilityTable
    gust: GustTimeResponse | None
    random: RandomGustLoads | None
    gust_amplitude: float
    gust_length: float
    station: float | None
    skipped: str = ""

    __repr__ = summary_repr  # one line, not the arrays

    def rms_at(self, station: float) -> float:
        if self.random is None:
            raise ModelError(f"no turbulence loads: {self.skipped}")
        e, end = node_section(self.random.element_x, station)
        return float(self.random.rms_moment[e, end])

    def rows(self) -> list[GustPeakRow]:
        """Peak and rms moments per element (empty without a gust response)."""
        g, r = self.gust, self.random
        if g is None or r is None:
            return []
        total = g.peak_moment()   # true peaks between samples; the parts: sampled
        return [GustPeakRow(float(g.element_x[e, 0]), float(total[e, 0]),
                            float(np.abs(g.moment_static[e, 0]).max()),
                            float(np.abs(g.moment_dynamic[e, 0]).max()),
                            float(r.rms_moment[e, 0])) for e in range(g.element_x.shape[0])]

    def to_frame(self) -> Any:
        m = self.units.label("moment")
        return to_frame(self.rows(), {"station": self.units.length, "total": m,
                                      "pseudostatic": m, "dynamic": m, "rms_random": m})


def turbulence(units: UnitSystem, options: FlightOptions) -> GustSpectrum:
    """The continuous-turbulence spectrum of ``options`` (defaults: MIL-F-8785C, 3 m/s,
    1750 ft, in ``units``)."""
    sigma = options.turbulence_sigma or units.turbulence_sigma
    scale = options.turbulence_scale or units.turbulence_scale
    return GustSpectrum(options.turbulence, sigma=sigma, scale_length=scale)


def flight_condition(vehicle: Vehicle, options: FlightOptions) -> FlightCondition:
    """The condition ``options`` name, with its time, velocity or density replaced where
    the options give one (all three given: no ``[[flight_condition]]`` is needed)."""
    given = {k: getattr(options, k) for k in ("time", "velocity", "density")
             if getattr(options, k) is not None}
    if len(given) == 3 and options.condition is None:
        return FlightCondition(**given, name="given")
    return replace(vehicle.flight_condition(options.condition), **given)


def flight_analysis(vehicle: Vehicle, options: FlightOptions | None = None,
                    **overrides: Any) -> FlightResult:
    """Build the coupled model of ``vehicle`` at the flight condition of ``options``
    (default: the vehicle's ``[analysis.flight]`` and first ``[[flight_condition]]``),
    its stability table, and, if it is stable, the discrete-gust and turbulence
    responses."""
    opts = merged(options or vehicle.options(FlightOptions), overrides)
    cond = flight_condition(vehicle, opts)
    model = flight_model(vehicle, cond, None, opts.n_modes, opts.bending_zeta,
                         opts.slosh_zeta)
    amplitude = opts.gust_amplitude or vehicle.units.design_gust_speed
    # default length: the gust lasts one first-bending period, t_g = L / V
    length = opts.gust_length or cond.velocity * first_bending_period(model)
    tab = stability(model)
    resolved = replace(opts, gust_amplitude=amplitude, gust_length=length)
    if not tab.stable:
        why = (f"the {model.loop}-loop model is unstable (see its poles): no gust or "
               "turbulence loads, they would grow without bound")
        return FlightResult(vehicle.name, vehicle.units, resolved, model, tab, None, None,
                            amplitude, length, None, why)
    gust = gust_response(model, opts.gust, amplitude, length, opts.gust_duration,
                         opts.gust_dt)
    rnd = random_gust_loads(model, turbulence(vehicle.units, opts))
    pk = gust.peak_moment()[:, 0]
    fwd = np.flatnonzero(gust.element_x[:, 0] <= model.gimbal)
    station = float(gust.element_x[fwd[np.argmax(pk[fwd])], 0])
    resolved = replace(resolved, gust_dt=float(gust.t[1] - gust.t[0]),
                       gust_duration=float(gust.t[-1]))
    return FlightResult(vehicle.name, vehicle.units, resolved, model, tab, gust, rnd,
                        amplitude, length, station)

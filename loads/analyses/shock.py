"""Ground shock on the launcher (seed 001 sec. 5.4): the shock-spectrum bounds of the
bending moment of the launcher-borne vehicle under a half-sine lateral ground
acceleration, against the exact modal time history of the same modes
(:mod:`loads.response.shock_bounds`).

The record's sample rate, unless given, is 20 samples per period of the highest mode
kept and at least 20 per pulse, rounded up so that the pulse spans a whole number of
samples: the spectra are exact for the sampled (piecewise-linear) record, and 20
samples per period keep that record within ``1 - cos(pi / 20)`` = 1.2 % of the smooth
pulse at the highest mode.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from beams.modes import Modes
from loads.environment.ground_shock import GroundRecord, half_sine
from loads.frames import to_frame
from loads.options import ShockOptions, merged
from loads.response import shock_spectra
from loads.response.shock_bounds import (
    METHODS,
    Conservatism,
    ExactPeaks,
    ShockBounds,
    base_participation,
    conservatism,
)
from loads.units import UnitSystem
from loads.vehicle import Configuration, Vehicle
from loads.vehicle.model import launcher_of

#: Samples per period of the highest mode (and per pulse duration) by default.
SAMPLES_PER_PERIOD = 20


@dataclass(frozen=True)
class StationRow:
    """Peak bending moment at the aft end of an element: exact (modal time history) and
    the four estimates, by method (magnitudes)."""

    station: float
    exact: float
    estimates: dict[str, float]


@dataclass(frozen=True)
class ShockModeRow:
    """One mode: frequency (Hz), kind, participation factor ``Gamma``, relative-
    displacement spectrum ``SD`` at it (length), its peak moment at the section of the
    largest exact moment."""

    mode: int
    frequency_hz: float
    kind: str
    gamma: float
    sd: float
    peak_moment: float


@dataclass(frozen=True)
class ShockResult:
    """Ground-shock bounds of one vehicle on its launcher.

    Attributes
    ----------
    vehicle, units, options : as run.
    configuration : the launcher configuration; modes : its modes.
    record : the ground acceleration (length/s^2).
    bounds, exact, summary : the modal bounds, the exact peaks, their ratios.
    spectra : shock spectra of the record by kind (for plots), over ``0.2 f_1`` to
        ``3 f_max``.
    """

    vehicle: str
    units: UnitSystem
    options: ShockOptions
    configuration: Configuration
    modes: Modes
    record: GroundRecord
    bounds: ShockBounds
    exact: ExactPeaks
    summary: Conservatism
    spectra: dict[str, shock_spectra.ShockSpectrum]

    def station_rows(self) -> list[StationRow]:
        """Moment at the aft end of every element: exact peak and the four estimates."""
        b, e = self.bounds, self.exact
        return [StationRow(float(b.element_x[j, 1]), float(e.moment[j, 1]),
                           {m: float(b.moment.method(m)[j, 1]) for m in METHODS})
                for j in range(b.element_x.shape[0])]

    def mode_rows(self) -> list[ShockModeRow]:
        b = self.bounds
        at = int(np.argmax(self.exact.moment[:, 1]))
        return [ShockModeRow(i + 1, float(b.frequency[i]), self.modes.kind[i],
                             float(b.gamma[i]), float(b.displacement_spectrum[i]),
                             float(b.modal_moment[at, 1, i])) for i in range(len(b.frequency))]

    def to_frame(self) -> Any:
        flat = [{"station": r.station, "exact": r.exact, **r.estimates}
                for r in self.station_rows()]
        m = self.units.label("moment")
        return to_frame(flat, {"station": self.units.length, "exact": m}
                        | {k: m for k in METHODS})


def sample_rate_for(modes: Modes, duration: float) -> float:
    """Default record rate: :data:`SAMPLES_PER_PERIOD` per period of the highest mode and
    per pulse, rounded up to a whole number of samples in the pulse."""
    rate = SAMPLES_PER_PERIOD * max(float(modes.frequency.max()), 1.0 / duration)
    return float(np.ceil(rate * duration) / duration)


def shock_analysis(vehicle: Vehicle, options: ShockOptions | None = None,
                   **overrides: Any) -> ShockResult:
    """The launcher configuration at lift-off under a half-sine lateral ground shock of
    ``peak_g`` g and ``duration`` s (default 0.5 g, 50 ms: an assumption, not a measured
    record; seed 001 Fig. 26 is not legible in the OCR, and a half-sine is the customary
    single-pulse idealization of a ground shock)."""
    opts = merged(options or vehicle.options(ShockOptions), overrides)
    launcher_of(vehicle)
    cfg = vehicle.configuration("launcher", 0.0)
    modes = cfg.modes(opts.n_modes)
    gamma = base_participation(cfg.model, modes, (cfg.thrust_station,))
    rate = opts.sample_rate or sample_rate_for(modes, opts.duration)
    rec = half_sine(opts.peak_g, opts.duration, rate, vehicle.g)
    summary, bounds, exact = conservatism(modes, gamma, rec, opts.zeta)
    f = np.geomspace(0.2 * modes.frequency.min(), 3.0 * modes.frequency.max(), 200)
    spec = {k: shock_spectra.srs(rec.acceleration, rec.sample_rate, f, zeta=opts.zeta,
                                 kind=k) for k in shock_spectra.KINDS}
    return ShockResult(vehicle.name, vehicle.units, opts, cfg, modes, rec, bounds, exact,
                       summary, spec)

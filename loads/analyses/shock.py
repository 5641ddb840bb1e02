"""Ground shock on the launcher (seed 001 sec. 5.4): the shock-spectrum bounds of the
bending moment of the launcher-borne vehicle under a lateral ground-acceleration pulse
(:func:`loads.environment.ground_shock.pulse`: half-sine, haversine, sawtooth, triangle,
square), against the exact modal time history of the same modes
(:mod:`loads.response.shock_bounds`).

The record from the model
-------------------------
Unless ``sample_rate`` is given, the record has
:data:`~loads.response.shock_spectra.MIN_SAMPLES_PER_CYCLE` (10) samples per cycle at the
top of the spectra, 3 times the highest mode kept (so 30 per period of that mode, more
than the 20 that keep a smooth pulse's piecewise-linear record within
``1 - cos(pi / 20)`` = 1.2 % there), and at least :data:`SAMPLES_PER_PULSE` per pulse,
rounded up to a whole number of samples in the pulse. Checked before the record is made:

- the pulse spans at least 4 samples and a whole number of them
  (:func:`loads.environment.ground_shock.pulse_steps`);
- modes at or above the record's Nyquist frequency are left out (the samples carry
  nothing there), and so are the modes above ``n_modes``: one note each in the result;
- a given rate with fewer than 10 samples per cycle at the top spectrum frequency warns
  (:class:`~loads.response.shock_spectra.UndersampledWarning`, a ``UserWarning``)
  naming the rate that is enough;
- the exact modal history runs at the record's rate over the pulse and three periods of
  the first mode (its size is bounded as if at 100 samples per period of the highest
  mode, the rate of :func:`loads.response.shock_bounds.exact_peaks`): a rate that would
  make it larger than :data:`MAX_HISTORY_VALUES` is refused (a 1e-6 s pulse resolved by
  20 samples needs 2e7 samples/s: 1e9 values on a 0.5 Hz first mode), and the message
  gives the shortest pulse or the highest rate that fits.

The exact peaks
---------------
The modal history ``M(x, t) = sum m_n(x) q_n(t)`` is exact between samples for the
piecewise-linear record, and so is the free vibration after it (zero input from the
last sample on, as the spectra's residual reads it). :func:`exact_peaks` reports its true
peaks between samples (:mod:`fem.peaks`), not the largest of 100 samples per period
(which misses a crest by up to ``1 - cos(pi / 100)`` = 5e-4): the bounds' conservatism
is measured against the exact peak.

Errors and warnings name the option as the user sets it (``--sample-rate`` on
``shock``, ``--shock-sample-rate`` on ``report``, ``sample_rate`` in
``[analysis.shock]``).

Units: the vehicle's (:attr:`loads.vehicle.Vehicle.units`); the pulse's peak in g
(``vehicle.g``); time in s and frequency in Hz in every unit system.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from beams.modes import Modes
from fem.compare import summary_repr
from fem.errors import InputError
from fem.peaks import FirstOrderHold, HeldHistory, OutputMap, combine
from fem.transient import ModalTransient
from loads.environment.ground_shock import GroundRecord, pulse, pulse_steps
from loads.frames import to_frame
from loads.options import ShockOptions, merged
from loads.response import shock_spectra
from loads.response.shock_bounds import (
    METHODS,
    Conservatism,
    ExactPeaks,
    ShockBounds,
    base_participation,
    first_ring_down,
    history_rate,
    ratios_to_exact,
    shock_bounds,
    z_ring,
)
from loads.units import UnitSystem
from loads.vehicle import Configuration, Vehicle
from loads.vehicle.model import launcher_of

#: Samples per pulse at least, by default: the piecewise-linear half-sine's area is then
#: within 0.2 % (``1 - (pi/20) cot(pi/40) / 2``).
SAMPLES_PER_PULSE = 20
#: Spectra (for the plots) from 0.2 f_1 to 3 f_max, at 200 frequencies: the residual
#: spectrum's low-frequency rise and the quasi-static end above the modes.
SPECTRUM_SPAN = (0.2, 3.0)
SPECTRUM_POINTS = 200
#: The spectra end below 0.4 times a given rate (2.5 samples per cycle): the srs refuses
#: frequencies at or above the Nyquist frequency.
NYQUIST_FRACTION = 0.4
#: Largest exact modal history (modes x samples): it holds the modal forces and the
#: responses in float64, 2 x 8 bytes x 5e7 = 800 MB.
MAX_HISTORY_VALUES = 5e7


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
    configuration : the launcher configuration; modes : its modes kept.
    record : the ground acceleration (length/s^2), as the spectra read it (resampled
        when ``options.band_limited``).
    bounds, exact, summary : the modal bounds, the exact peaks, their ratios.
    spectra : shock spectra of the record by kind (for plots), over ``0.2 f_1`` to
        ``3 f_max`` (below ``0.4`` times a given sample rate).
    notes : one line per thing left out or doubtful (modes above ``n_modes`` or the
        Nyquist frequency, an under-resolving sample rate).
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
    notes: tuple[str, ...] = ()

    __repr__ = summary_repr  # one line, not the arrays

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
    """Default record rate: :data:`~loads.response.shock_spectra.MIN_SAMPLES_PER_CYCLE`
    per cycle at the top of the spectra (3 f_max) and :data:`SAMPLES_PER_PULSE` per
    pulse, rounded up to a whole number of samples in the pulse."""
    f_top = SPECTRUM_SPAN[1] * float(modes.frequency.max())
    rate = max(shock_spectra.MIN_SAMPLES_PER_CYCLE * f_top, SAMPLES_PER_PULSE / duration)
    return _whole(rate, duration)


def spectrum_frequencies(modes: Modes, sample_rate: float) -> np.ndarray:
    """Frequencies of the plotted spectra (Hz): :data:`SPECTRUM_POINTS` from
    ``0.2 f_1`` to ``3 f_max``, ending below :data:`NYQUIST_FRACTION` of the rate."""
    lo, hi = SPECTRUM_SPAN
    top = min(hi * float(modes.frequency.max()), NYQUIST_FRACTION * sample_rate)
    return np.geomspace(lo * float(modes.frequency.min()), top, SPECTRUM_POINTS)


def option_names(name: str) -> str:
    """How a user sets the shock option ``name``: its flag on the ``shock`` subcommand,
    on ``report`` (main options only) and its key in ``[analysis.shock]``."""
    f = {f.name: f for f in fields(ShockOptions)}[name]
    dashed = name.replace("_", "-")
    parts = ["/".join(f.metadata.get("flags") or (f"--{dashed}",)) + " on `shock`"]
    if f.metadata.get("main"):
        parts.append(f"--{ShockOptions.analysis}-{dashed} on `report`")
    return ", ".join(parts + [f"{name} in [analysis.{ShockOptions.analysis}]"])


def shock_analysis(vehicle: Vehicle, options: ShockOptions | None = None,
                   **overrides: Any) -> ShockResult:
    """The launcher configuration at lift-off under a lateral ground-acceleration pulse of
    ``shape``, ``peak_g`` g and ``duration`` s (default a 0.5 g, 50 ms half-sine: an
    assumption, not a measured record; seed 001 Fig. 26 is not legible in the OCR, and a
    half-sine is the customary single-pulse idealization of a ground shock).

    Raises
    ------
    InputError
        An option the model cannot use (see the module docstring), before the record is
        made; the message names the option as the command line spells it.

    Warns
    -----
    UndersampledWarning
        A given ``sample_rate`` with fewer than 10 samples per cycle at the top of the
        spectra (not when ``band_limited``).
    """
    opts = merged(options or vehicle.options(ShockOptions), overrides)
    if opts.sample_rate is not None:  # before any computation
        _check_pulse(opts.duration, opts.sample_rate)
    launcher_of(vehicle)
    cfg = vehicle.configuration("launcher", 0.0)
    requested, next_f = _launcher_modes(cfg, opts.n_modes)
    enough = sample_rate_for(requested, opts.duration)
    rate = enough if opts.sample_rate is None else opts.sample_rate
    _check_size(rate, requested, opts)
    modes, notes = _below_nyquist(cfg, requested, rate, enough)
    if next_f is not None:
        notes = (f"modes {opts.n_modes + 1} and up (from {_hz(next_f)}) left out: above "
                 f"n_modes = {opts.n_modes}",) + notes
    f = spectrum_frequencies(modes, rate)
    f_top = max(float(f[-1]), float(modes.frequency.max()))
    if not opts.band_limited and rate < shock_spectra.MIN_SAMPLES_PER_CYCLE * f_top:
        message = _undersampled(rate, f_top, enough)
        warnings.warn(message, shock_spectra.UndersampledWarning, stacklevel=2)
        notes += (message,)
    gamma = base_participation(cfg.model, modes, (cfg.thrust_station,))
    rec = pulse(opts.shape, opts.peak_g, opts.duration, rate, vehicle.g)
    if opts.band_limited:
        rec = _band_limited(rec, f_top)
    with warnings.catch_warnings():  # warned above, once, in the options' names
        warnings.simplefilter("ignore", shock_spectra.UndersampledWarning)
        bounds = shock_bounds(modes, gamma, rec.acceleration, rec.sample_rate, opts.zeta)
        exact = exact_peaks(modes, gamma, rec, opts.zeta, bounds)
        summary = ratios_to_exact(modes, rec, bounds, exact)
        spec = {k: shock_spectra.srs(rec.acceleration, rec.sample_rate, f, zeta=opts.zeta,
                                     kind=k) for k in shock_spectra.KINDS}
    return ShockResult(vehicle.name, vehicle.units, opts, cfg, modes, rec, bounds, exact,
                       summary, spec, notes)


# --- the exact history ---------------------------------------------------------------


def exact_peaks(modes: Modes, gamma: np.ndarray, rec: GroundRecord, zeta: float,
                bounds: ShockBounds) -> ExactPeaks:
    """True peaks (between samples) of the exact modal history of ``rec`` and of the
    free vibration after it (module docstring), the relative deflection and the moment
    ``sum m_n q_n`` (mode displacement, as :mod:`loads.response.shock_bounds` recovers
    it), with the time of each moment peak.

    The ring-down lasts :func:`~loads.response.shock_bounds.first_ring_down`, doubled
    until it cannot beat the peak found (the criterion of
    :func:`~loads.response.shock_bounds.conservatism`: mode ``n``'s amplitude after the
    record is at most its residual peak over ``e^{-pi zeta / sqrt(1 - zeta^2)}`` and
    decays like ``e^{-zeta w_n t}``).
    """
    h = 1.0 / rec.sample_rate
    z = np.full(modes.n, float(zeta))
    g = np.asarray(gamma, float)
    a = np.asarray(rec.acceleration, float)
    res = ModalTransient(modes.omega, z, h).solve(-g[:, None] * a[None, :])
    during = HeldHistory(FirstOrderHold.modal(modes.omega, z, -g[:, None], h),
                         np.vstack([res.q, res.qd]), a[None, :])
    moment, deflection = (OutputMap(np.concatenate([r, np.zeros_like(r)], axis=-1))
                          for r in (modes.moment, modes.deflection))
    t_end = (a.size - 1) * h
    free = _FreeVibration(modes.omega, z, res.q[:, -1], res.qd[:, -1], t_end, h)
    crest = np.abs(bounds.modal_moment) * np.exp(np.pi * z_ring(zeta))
    m_during = during.extremes(moment)
    ring = first_ring_down(modes)
    while True:
        after = free.history(ring)
        m_all = combine([m_during, after.extremes(moment)])
        peak = m_all.peak
        tail = np.sum(crest * np.exp(-zeta * modes.omega * ring), axis=-1)
        if np.all(tail < peak + 1e-12 * peak.max()) or ring > 1e3:
            break
        ring *= 2.0
    d_all = combine([during.extremes(deflection), after.extremes(deflection)])
    return ExactPeaks(deflection=d_all.peak, moment=peak, time_of_moment=m_all.time_of_peak,
                      sample_rate=float(rec.sample_rate))


@dataclass(frozen=True)
class _FreeVibration:
    """The modes ringing down from ``q0``, ``v0`` at ``t0`` with no input, sampled at
    the record's step ``h`` (exact at any step; the record's keeps the screening of the
    peaks as tight as during the record)."""

    omega: np.ndarray
    zeta: np.ndarray
    q0: np.ndarray
    v0: np.ndarray
    t0: float
    h: float

    def history(self, duration: float) -> HeldHistory:
        n = self.omega.size
        steps = max(1, int(np.ceil(duration / self.h)))
        res = ModalTransient(self.omega, self.zeta, self.h).solve(
            np.zeros((n, steps + 1)), self.q0, self.v0)
        held = FirstOrderHold.modal(self.omega, self.zeta, np.zeros((n, 0)), self.h)
        return HeldHistory(held, np.vstack([res.q, res.qd]), np.zeros((0, steps + 1)),
                           self.t0)


# --- checks and notes ----------------------------------------------------------------


def _check_pulse(duration: float, rate: float) -> None:
    """The pulse resolvable at a given rate (``ground_shock.pulse_steps``'s rule)."""
    pulse_steps(duration, rate, "shock option duration",
                f" ({option_names('duration')}; {option_names('sample_rate')})")


def _launcher_modes(cfg: Configuration, n: int) -> tuple[Modes, float | None]:
    """The lowest ``n`` modes, and the frequency of the next (None: the model has no
    more)."""
    try:
        modes = cfg.modes(n)
    except InputError as err:
        if err.field != "n":
            raise
        raise InputError("shock option n_modes", n, f"{err.expected}: lower it "
                         f"({option_names('n_modes')})") from None
    try:
        return modes, float(cfg.modes(n + 1).frequency[-1])
    except InputError:
        return modes, None


def _check_size(rate: float, modes: Modes, opts: ShockOptions) -> None:
    """Refuse a rate at which the exact modal history would exceed
    :data:`MAX_HISTORY_VALUES` (the pulse and the first ring-down, at its rate)."""
    ring = first_ring_down(modes)
    fine = history_rate(modes, rate)
    size = modes.n * ((opts.duration + ring) * fine + 1)
    if size <= MAX_HISTORY_VALUES:
        return
    why = (f"the exact modal history over the pulse and the ring-down of mode 1 "
           f"({ring:.3g} s) would hold {size:.2g} values at {fine:.3g} samples/s "
           f"({modes.n} modes; at most {MAX_HISTORY_VALUES:.0e})")
    # Above 100 samples per period of the highest mode the history runs at the record's
    # rate: size ~ n_modes (ring / duration) SAMPLES_PER_PULSE for a short pulse.
    if opts.sample_rate is None:
        shortest = modes.n * ring * SAMPLES_PER_PULSE / MAX_HISTORY_VALUES
        raise InputError("shock option duration", opts.duration,
                         f"too short for this model: {SAMPLES_PER_PULSE} samples in the "
                         f"pulse need {rate:.3g} samples/s, and {why}; use a duration "
                         f">= {shortest:.2g} s ({option_names('duration')})")
    highest = MAX_HISTORY_VALUES / (modes.n * (opts.duration + ring))
    raise InputError("shock option sample_rate", rate, f"too high for this model: {why}; "
                     f"use at most {highest:.4g} samples/s ({option_names('sample_rate')})")


def _below_nyquist(cfg: Configuration, modes: Modes, rate: float, enough: float
                   ) -> tuple[Modes, tuple[str, ...]]:
    """The modes below the record's Nyquist frequency, and a note naming the others."""
    nyquist = rate / 2
    above = np.flatnonzero(modes.frequency >= nyquist)
    if above.size == 0:
        return modes, ()
    k = int(above[0])  # frequencies ascend
    if k == 0:
        raise InputError("shock option sample_rate", rate,
                         f"has its Nyquist frequency {_hz(nyquist)} at or below mode 1 "
                         f"({_hz(float(modes.frequency[0]))}): use {enough:.6g} "
                         f"samples/s ({option_names('sample_rate')})")
    which = f"mode {k + 1}" if k + 1 == modes.n else f"modes {k + 1}-{modes.n}"
    note = (f"{which} ({_band(modes.frequency[k:])}) left out: above the record's "
            f"Nyquist frequency {_hz(nyquist)} (sample_rate = {rate:g} samples/s; "
            f"{enough:.6g} keeps them: {option_names('sample_rate')})")
    return cfg.modes(k), (note,)


def _undersampled(rate: float, f_top: float, enough: float) -> str:
    ppc = rate / f_top
    loss = 1.0 - np.sinc(1.0 / ppc) ** 2
    return (f"shock sample_rate = {rate:g} samples/s gives {ppc:.3g} samples per cycle at "
            f"{_hz(f_top)}, the top of the spectra (fewer than "
            f"{shock_spectra.MIN_SAMPLES_PER_CYCLE}): read as linear between samples, the "
            f"record reads a smooth pulse's spectra up to {loss:.1%} low there; "
            f"{enough:.6g} samples/s is enough ({option_names('sample_rate')}), or read "
            f"the record as band-limited ({option_names('band_limited')})")


def _band_limited(rec: GroundRecord, f_top: float) -> GroundRecord:
    a, rate = shock_spectra.band_limited_resample(rec.acceleration, rec.sample_rate, f_top)
    if rate == rec.sample_rate:
        return rec
    return GroundRecord(f"{rec.name} (band-limited, resampled to {rate:g} samples/s)",
                        rec.family, a, rate)


def _whole(rate: float, duration: float) -> float:
    """``rate`` raised to a whole number of samples in ``duration`` (``1e-12``: a
    product that is whole up to round-off stays)."""
    return float(np.ceil(rate * duration * (1 - 1e-12)) / duration)


def _hz(f: float) -> str:
    return f"{f / 1e3:.3g} kHz" if f >= 1e3 else f"{f:.3g} Hz"


def _band(f: np.ndarray) -> str:
    lo, hi = float(f.min()), float(f.max())
    if lo == hi:
        return _hz(lo)
    if lo >= 1e3:
        return f"{lo / 1e3:.3g}-{hi / 1e3:.3g} kHz"
    return f"{lo:.3g}-{_hz(hi)}" if hi < 1e3 else f"{_hz(lo)}-{_hz(hi)}"

r"""Shock response spectra of a base-acceleration (or force) history, with true peaks.

The oscillator
--------------
A single-degree-of-freedom oscillator of natural frequency ``w = 2 pi f`` and damping
ratio ``zeta = 1 / (2 Q)`` sits on a base with acceleration ``a(t)``. Its displacement
relative to the base obeys

.. math::  q'' + 2 \zeta w q' + w^2 q = -a(t),

and the spectra report the peaks of

- ``relative_displacement``: ``q`` (units of ``a`` times s^2),
- ``pseudo_velocity``: ``w q``,
- ``absolute_acceleration``: ``q'' + a = -(2 zeta w q' + w^2 q)`` (units of ``a``).

All three are functions of the state ``x = [q, q']`` alone. The oscillator is at rest at
the first sample (``x = 0`` at ``t_0``; a non-zero first sample is a step of the base
acceleration at ``t_0``, which leaves the state continuous), and the input is linear
between samples.

Samples: a ramp-invariant recursive filter
------------------------------------------
With the input linear between samples, one step of ``h = 1 / sample_rate`` is exactly
(first-order hold, the recurrence of :class:`fem.transient.ModalTransient`, whose
coefficients this module reuses)

.. math::  x_{k+1} = \Phi x_k + g_s p_k + g_e p_{k+1}, \qquad p = -a.

An output ``y = c^T x`` then follows the second-order recursive filter
``Y(z) / A(z) = (b_0 + b_1 z^{-1} + b_2 z^{-2}) / (1 - tr(Phi) z^{-1} + det(Phi) z^{-2})``
with ``b_0 = -c^T g_e``, ``b_1 = -(c^T g_s - c^T J g_e)``, ``b_2 = c^T J g_s`` and
``J = adj(Phi)`` (from ``(zI - Phi)^{-1} = adj(zI - Phi) / det`` and
``adj(zI - Phi) = zI - adj(Phi)``). These are Smallwood's ramp-invariant filters
(D. O. Smallwood, "An improved recursive formula for calculating shock response
spectra", *Shock and Vibration Bulletin* 51 (1981); ISO 18431-4); the tests check them
against the closed-form coefficients of REFERENCES.md. Each frequency is one
``scipy.signal.lfilter`` call over the record, the fastest way numpy/scipy offer to run a
recursion.

True peaks between samples
--------------------------
Within step ``k`` the response to the linear input ``p(s) = p_k + beta s`` is, exactly,

.. math::  q(s) = \frac{p_k + \beta s}{w^2} - \frac{2 \zeta \beta}{w^3}
           + e^{-\zeta w s} (A \cos w_d s + B \sin w_d s),

``w_d = w sqrt(1 - zeta^2)``, with ``A``, ``B`` from the state at the step start; every
output is ``alpha_0 + alpha_1 s`` plus a damped sinusoid. The state at a step start is
recovered from two consecutive filter outputs (``y_k = c^T x_k``,
``y_{k+1} = c^T (Phi x_k + g_s p_k + g_e p_{k+1})``).

Which steps are searched: a crest lies within ``h/2`` of a sample, so it exceeds that
sample by at most ``h^2 max|y''| / 8``. Sample peaks within twice that bound of the
largest (smallest) sample are kept, with ``|y''|`` bounded through the equation of
motion by the peaks of the output, the input and its slope (``_screen_margin``); they
are found from block extremes, without a second pass over the record (``_Scan``). Of
those steps, the ones where ``y'`` changes sign and whose crest could beat the sample
extreme (above the chord of the end values, a damped sinusoid of amplitude ``R`` rises at most
``R (1 - cos(w_d h / 2) + 1 - e^{-zeta w h})``) are solved: the zero of ``y'`` by a
safeguarded Newton iteration (closed-form ``y'`` and ``y''``), and the peak value is the
closed form there. No upsampling factor to choose; the tests compare against searching
every step.

Round-off: the recursion runs in ``lfilter``'s direct form, whose round-off grows like
``eps / (w h)^2`` when the poles crowd ``z = 1``: ~1e-11 at ``w h = 3e-3`` (5 Hz at
10 kHz), ~3e-8 at ``w h = 6e-5`` (0.1 Hz at 10 kHz). Below that, resample the record.

Samples per cycle: linear or band-limited
-----------------------------------------
Read as linear between samples, a sampled sinusoid of frequency ``f`` at ``f_s`` samples
per second is the sinusoid convolved with a triangle of one step: its amplitude is
``sinc^2(f / f_s)`` of the original (``sinc x = sin(pi x) / (pi x)``), 3.3 % low at 10
samples per cycle, 10 % low at 5.7. That is exact for a record that *is* piecewise
linear (a ramp, a sawtooth, a square pulse), and a loss for a band-limited record
(measured, or a smooth pulse sampled coarsely). :func:`srs` warns
(:class:`UndersampledWarning`) when the record has fewer than
:data:`MIN_SAMPLES_PER_CYCLE` samples per cycle at the highest spectrum frequency; with
``band_limited=True`` it first resamples the record by an integer factor to at least
:data:`BAND_LIMITED_SAMPLES_PER_CYCLE` there (``scipy.signal.resample_poly``, a
Kaiser-windowed FIR; :func:`band_limited_resample`), as pyyeti's ``srs`` does by default,
and filters the finer record exactly: ``1 - sinc^2(1/20)`` = 0.8 % at most is left.

Residual peaks
--------------
After the record the base acceleration is zero and the oscillator rings down freely from
its final state: ``y(t) = e^{-zeta w t} (a cos w_d t + b sin w_d t)``. Its extrema are at
the zeros of ``y'``, half a damped period apart and alternating in sign with decaying
size, so the positive and negative residual peaks are the larger of ``y(t_end)`` and the
first two extrema: closed form.

Force histories
---------------
:func:`force_srs` is the spectrum of a force ``F(t)`` (seed 001, sec. 5.4, closing
remark on thrust build-up): the peak spring force ``w^2 x`` of a unit-mass oscillator
``x'' + 2 zeta w x' + w^2 x = F(t)``, the *equivalent static force*. A mass-normalized
mode ``n`` loaded by ``F`` at DOF ``j`` then peaks at ``|q_n| <= |phi_jn| ESF(f_n) / w_n^2``.

Units: consistent units, nothing converted; frequencies in Hz, sample rate in Hz.

Example
-------
>>> import numpy as np
>>> from loads.response import shock_spectra as shock
>>> t = np.arange(111) / 10_000.0                    # 11 ms half-sine at 10 kHz
>>> a = np.sin(np.pi * t / 0.011)                    # 1 g peak, in g
>>> s = shock.srs(a, 10_000.0, [10.0, 100.0, 1000.0], Q=10.0)
>>> bool(s.maximax[2] > 1.0)                         # above the pulse at high frequency
True
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from scipy import signal as sps

from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from fem.export import to_frame, write_table_csv
from fem.transient import ModalTransient, uniform_step

KINDS = ("absolute_acceleration", "relative_displacement", "pseudo_velocity")
FORCE_KIND = "equivalent_static_force"
# Screening: steps next to a sample peak within _SAFETY h^2 max|y''| / 8 of the largest
# sample value are kept (a crest lies within h/2 of a sample, so it exceeds that sample
# by at most h^2 max|y''| / 8); |y''| is bounded from the peaks of y and of the input.
_SAFETY = 2.0
# Samples per block of the one-pass search for the extremes (see _Scan).
_BLOCK = 4096
# Candidate steps refined together: ~2^18 steps (tens of MB of work arrays at most).
_BATCH = 1 << 18
# Safeguarded Newton on y' within one step: converges in ~4 iterations (y' is a damped
# sinusoid over less than half a period); 40 bounds the bisection fall-back (2^-40 h).
_ITERATIONS = 40
#: Fewer samples per cycle than this at the highest spectrum frequency: a warning (a
#: band-limited record's spectrum reads up to 1 - sinc^2(1/10) = 3.3 % low there).
MIN_SAMPLES_PER_CYCLE = 10
#: ``band_limited=True`` resamples to at least this many samples per cycle at the highest
#: frequency: 0.8 % at most left of the piecewise-linear reading (pyyeti's default is 12).
BAND_LIMITED_SAMPLES_PER_CYCLE = 20


class UndersampledWarning(UserWarning):
    """The record has fewer than :data:`MIN_SAMPLES_PER_CYCLE` samples per cycle at the
    highest spectrum frequency (see the module docstring)."""


@dataclass(frozen=True)
class ShockSpectrum:
    """Peaks of one response of the oscillator, at each frequency.

    Attributes
    ----------
    frequency : (n,) natural frequencies (Hz).
    kind : ``"absolute_acceleration"`` (units of the input), ``"relative_displacement"``
        (input units times s^2), ``"pseudo_velocity"`` (input units times s) or
        ``"equivalent_static_force"`` (:func:`force_srs`; units of the force).
    zeta : damping ratio (fraction of critical), ``1 / (2 Q)``.
    sample_rate : Hz; duration : record length ``(n_samples - 1) / sample_rate`` (s).
    primary_positive, primary_negative : (n,) largest value of the response and largest
        value of its negative during the record (``t_0 <= t <= t_end``), both >= 0.
    residual_positive, residual_negative : (n,) the same after the record
        (``t >= t_end``, free vibration with zero input).
    """

    frequency: np.ndarray
    kind: str
    zeta: float
    sample_rate: float
    duration: float
    primary_positive: np.ndarray
    primary_negative: np.ndarray
    residual_positive: np.ndarray
    residual_negative: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def Q(self) -> float:
        """Quality factor ``1 / (2 zeta)`` (inf when undamped)."""
        return float(np.inf) if self.zeta == 0 else 1.0 / (2.0 * self.zeta)

    @property
    def positive(self) -> np.ndarray:
        """(n,) largest positive response, primary or residual."""
        return np.maximum(self.primary_positive, self.residual_positive)

    @property
    def negative(self) -> np.ndarray:
        """(n,) largest negative response (as a magnitude), primary or residual."""
        return np.maximum(self.primary_negative, self.residual_negative)

    @property
    def primary(self) -> np.ndarray:
        """(n,) largest magnitude during the record."""
        return np.maximum(self.primary_positive, self.primary_negative)

    @property
    def residual(self) -> np.ndarray:
        """(n,) largest magnitude after the record."""
        return np.maximum(self.residual_positive, self.residual_negative)

    @property
    def maximax(self) -> np.ndarray:
        """(n,) largest magnitude at any time."""
        return np.maximum(self.positive, self.negative)

    def table(self) -> list[dict[str, float]]:
        """One row per frequency with every part of the spectrum."""
        return [{"frequency_hz": float(f), "maximax": float(m), "positive": float(p),
                 "negative": float(n), "primary": float(pr), "residual": float(r)}
                for f, m, p, n, pr, r in zip(self.frequency, self.maximax, self.positive,
                                             self.negative, self.primary, self.residual)]

    def to_frame(self) -> Any:
        """:meth:`table` as a ``pandas.DataFrame`` (pandas optional:
        :func:`fem.export.to_frame`)."""
        return to_frame(self.table(), {"frequency_hz": "Hz"})

    def to_csv(self, path: str | Path) -> Path:
        """Write :meth:`table` to CSV."""

        return write_table_csv(path, self.table())

    def plot(self, label: str = "") -> Figure:
        """Maximax, primary and residual spectra on log-log axes."""
        import matplotlib.pyplot as plt  # noqa: PLC0415 - pyplot only for interactive plots

        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        ax.loglog(self.frequency, self.maximax, color="k", lw=1.8, label="maximax")
        ax.loglog(self.frequency, self.primary, "--", color="C0", lw=1.0, label="primary")
        ax.loglog(self.frequency, self.residual, ":", color="C3", lw=1.2, label="residual")
        ax.set_xlabel("natural frequency (Hz)")
        ax.set_ylabel(self.kind.replace("_", " "))
        ax.set_title(f"shock response spectrum, Q = {self.Q:.3g} {label}".strip(), fontsize=10)
        ax.grid(which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        return fig


def srs(
    signal: Any, sample_rate: float, frequencies: Any, Q: float = 10.0,
    kind: str = "absolute_acceleration", zeta: float | None = None,
    band_limited: bool = False,
) -> ShockSpectrum:
    """Shock response spectrum of a base-acceleration history sampled uniformly.

    Parameters
    ----------
    signal : array_like, shape (n_samples,)
        Base acceleration at ``t_k = k / sample_rate``, linear between samples,
        ``n_samples >= 2``; the oscillator is at rest at the first sample.
    sample_rate : float
        Samples per second (Hz), > 0.
    frequencies : array_like, shape (n,)
        Natural frequencies (Hz), each > 0 and below the Nyquist frequency
        ``sample_rate / 2`` (the samples cannot carry the input above it).
    Q : float
        Quality factor ``1 / (2 zeta)``, > 0.5 (underdamped); ``inf`` for no damping.
    kind : str
        ``"absolute_acceleration"``, ``"relative_displacement"`` or ``"pseudo_velocity"``.
    zeta : float, optional
        Damping ratio, ``0 <= zeta < 1``; replaces ``Q`` when given.
    band_limited : bool
        Read the record as band-limited rather than linear between samples: resample it
        first to :data:`BAND_LIMITED_SAMPLES_PER_CYCLE` samples per cycle at the highest
        frequency (:func:`band_limited_resample`; see the module docstring). The result's
        ``sample_rate`` is the resampled record's.

    Returns
    -------
    ShockSpectrum

    Raises
    ------
    InputError
        Bad signal, rate, frequencies, damping or kind (before any computation).

    Warns
    -----
    UndersampledWarning
        Fewer than :data:`MIN_SAMPLES_PER_CYCLE` samples per cycle at the highest
        frequency, and not ``band_limited``.
    """
    if kind not in KINDS:
        raise InputError("kind", kind, f"must be one of {KINDS}")
    a = _signal("signal", signal)
    rate = _rate(sample_rate)
    freq = _frequencies(frequencies, rate)
    z = _damping(Q, zeta)
    a, rate = _as_read(a, rate, freq, _flag("band_limited", band_limited))
    base = "relative_displacement" if kind == "pseudo_velocity" else kind
    parts = _peaks(a, rate, freq, z, base)
    if kind == "pseudo_velocity":
        parts = tuple(2 * np.pi * freq * p for p in parts)
    return ShockSpectrum(freq, kind, z, rate, (a.size - 1) / rate, *parts)


def srs_of_history(
    time: Any, signal: Any, frequencies: Any, Q: float = 10.0,
    kind: str = "absolute_acceleration", zeta: float | None = None,
    band_limited: bool = False,
) -> ShockSpectrum:
    """:func:`srs` of a record given with its sample times, which must be uniformly
    spaced (:func:`fem.transient.uniform_step`: to ``1e-6`` of a step)."""
    a = _signal("signal", signal)
    dt = uniform_step(time)
    if np.size(time) != a.size:
        raise InputError("time", np.shape(time), f"must have the signal's length {a.size}")
    return srs(a, 1.0 / dt, frequencies, Q=Q, kind=kind, zeta=zeta,
               band_limited=band_limited)


def force_srs(
    force: Any, sample_rate: float, frequencies: Any, Q: float = 10.0,
    zeta: float | None = None, band_limited: bool = False,
) -> ShockSpectrum:
    """Equivalent-static-force spectrum of a force history.

    The peak spring force ``w^2 |x|`` of the unit-mass oscillator
    ``x'' + 2 zeta w x' + w^2 x = F(t)``: the static force that would deflect it as much.
    Divided by ``max |F|`` it is the dynamic load factor. Same parameters as :func:`srs`
    with the force in place of the base acceleration; kind ``"equivalent_static_force"``.
    """
    F = _signal("force", force)
    rate = _rate(sample_rate)
    freq = _frequencies(frequencies, rate)
    z = _damping(Q, zeta)
    F, rate = _as_read(F, rate, freq, _flag("band_limited", band_limited))
    # x'' + ... = F is the relative displacement under a base acceleration a = -F.
    parts = _peaks(-F, rate, freq, z, "relative_displacement")
    parts = tuple((2 * np.pi * freq) ** 2 * p for p in parts)
    return ShockSpectrum(freq, FORCE_KIND, z, rate, (F.size - 1) / rate, *parts)


def filter_coefficients(
    frequencies: Any, sample_rate: float, zeta: float, kind: str = "absolute_acceleration",
) -> tuple[np.ndarray, np.ndarray]:
    """Ramp-invariant filter from the base acceleration to ``kind``, per frequency.

    Returns
    -------
    b, a : ndarray, shape (n, 3)
        ``scipy.signal.lfilter`` numerators and denominators (``a[:, 0] = 1``). See the
        module docstring for the derivation from the exact step recurrence.
    """
    if kind not in KINDS:
        raise InputError("kind", kind, f"must be one of {KINDS}")
    rate = _rate(sample_rate)
    freq = _frequencies(frequencies, rate)
    z = _damping(10.0, zeta)
    solver = ModalTransient(2 * np.pi * freq, np.full(freq.size, z), 1.0 / rate)
    c = _output_vector(kind, 2 * np.pi * freq, z)
    return _coefficients(solver, c)


def band_limited_resample(signal: Any, sample_rate: float, highest_frequency: float
                          ) -> tuple[np.ndarray, float]:
    """The record resampled by the smallest integer factor that gives at least
    :data:`BAND_LIMITED_SAMPLES_PER_CYCLE` samples per cycle at ``highest_frequency``
    (Hz), and its rate; unchanged when it has them already.

    ``scipy.signal.resample_poly`` (Kaiser-windowed FIR, the signal taken as zero
    outside the record), trimmed to the record's duration: the last sample stays at
    ``t_end``. An integer factor keeps every original sample time on the new grid.
    """
    a = _signal("signal", signal)
    rate = _rate(sample_rate)
    f_top = checks.positive("highest_frequency", highest_frequency)
    up = int(np.ceil(BAND_LIMITED_SAMPLES_PER_CYCLE * f_top / rate))
    if up <= 1:
        return a, rate
    return sps.resample_poly(a, up, 1)[: (a.size - 1) * up + 1], rate * up


# --- the algorithm ------------------------------------------------------------------


def _as_read(a: np.ndarray, rate: float, freq: np.ndarray, band_limited: bool
             ) -> tuple[np.ndarray, float]:
    """The record as the spectra read it: resampled when ``band_limited``, else as is,
    with a warning when it is too coarse for a band-limited record."""
    f_top = float(freq.max())
    if band_limited:
        return band_limited_resample(a, rate, f_top)
    ppc = rate / f_top
    if ppc < MIN_SAMPLES_PER_CYCLE:
        loss = 1.0 - np.sinc(1.0 / ppc) ** 2
        warnings.warn(
            f"the record has {ppc:.3g} samples per cycle at {f_top:g} Hz, the highest "
            f"spectrum frequency (fewer than {MIN_SAMPLES_PER_CYCLE}): read as linear "
            f"between samples, a band-limited record's spectrum there reads up to "
            f"{loss:.1%} low; sample at >= {MIN_SAMPLES_PER_CYCLE * f_top:g} samples/s "
            "or pass band_limited=True to resample it", UndersampledWarning,
            stacklevel=3)
    return a, rate


def _output_vector(kind: str, omega: np.ndarray, zeta: float) -> np.ndarray:
    """(n, 2) ``c`` with ``y = c^T [q, q']`` for each frequency."""
    if kind == "absolute_acceleration":
        return np.column_stack([-(omega**2), -2.0 * zeta * omega])
    scale = omega if kind == "pseudo_velocity" else np.ones_like(omega)
    return np.column_stack([scale, np.zeros_like(omega)])


def _coefficients(solver: ModalTransient, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    Phi, g_s, g_e = solver.transition, solver.load_start, solver.load_end
    J = np.stack([np.stack([Phi[:, 1, 1], -Phi[:, 0, 1]], 1),
                  np.stack([-Phi[:, 1, 0], Phi[:, 0, 0]], 1)], 1)  # adj(Phi)
    cJ = np.einsum("ni,nij->nj", c, J)
    # Input a = -p: numerator signs flipped.
    b = -np.column_stack([np.einsum("ni,ni->n", c, g_e),
                          np.einsum("ni,ni->n", c, g_s) - np.einsum("ni,ni->n", cJ, g_e),
                          -np.einsum("ni,ni->n", cJ, g_s)])
    det = Phi[:, 0, 0] * Phi[:, 1, 1] - Phi[:, 0, 1] * Phi[:, 1, 0]
    den = np.column_stack([np.ones(len(c)), -(Phi[:, 0, 0] + Phi[:, 1, 1]), det])
    return b, den


@dataclass(frozen=True)
class _Steps:
    """Steps to search for an inter-sample peak, gathered over all frequencies."""

    freq: np.ndarray   # frequency index of each step
    y0: np.ndarray     # output at the step start and end
    y1: np.ndarray
    a0: np.ndarray     # input at the step start and end
    a1: np.ndarray
    x0: np.ndarray     # (m, 2) state at the step start (filled in by _recover)


def _peaks(a: np.ndarray, rate: float, freq: np.ndarray, zeta: float, kind: str):
    """Primary positive/negative and residual positive/negative peaks of ``kind``."""
    h = 1.0 / rate
    omega = 2 * np.pi * freq
    solver = ModalTransient(omega, np.full(freq.size, zeta), h)
    c = _output_vector(kind, omega, zeta)
    b, den = _coefficients(solver, c)
    n_f, n_s = freq.size, a.size
    top, bottom = np.zeros(n_f), np.zeros(n_f)
    size, rate_max = float(np.max(np.abs(a))), float(np.max(np.abs(np.diff(a)))) * rate
    pending: list[tuple[int, np.ndarray, np.ndarray, np.ndarray]] = []
    n_pending, last = 0, np.empty((n_f, 2))
    for i in range(n_f):
        scan = _Scan.run(b[i], den[i], a, _initial_state(b[i], den[i], a, solver, c[i], i))
        top[i], bottom[i] = scan.top, scan.bottom
        margin = _screen_margin(kind, omega[i], zeta, h, max(top[i], -bottom[i]), size,
                                rate_max)
        k, y0, y1 = scan.peak_steps(top[i] - margin, bottom[i] + margin)
        pending.append((i, k, y0, y1))
        n_pending += k.size
        last[i] = scan.last
        if n_pending > _BATCH or i == n_f - 1:
            _refine(pending, solver, c, kind, zeta, a, h, top, bottom)
            pending, n_pending = [], 0
    pos, neg = np.maximum(top, 0.0), np.maximum(-bottom, 0.0)
    final = _final_state(solver, c, last, a[-2], a[-1], n_s)
    res_pos, res_neg = _residual(final, c, omega, zeta)
    parts = (pos, neg, res_pos, res_neg)
    if not all(np.all(np.isfinite(p)) for p in parts):  # overflow of a huge input
        raise ModelError("the shock spectrum overflowed: rescale the signal")
    return parts


def _refine(pending, solver, c, kind, zeta, a, h, top, bottom) -> None:
    """Raise ``top`` / lower ``bottom`` to the true extrema inside the candidate steps
    of the frequencies in ``pending``, all at once."""
    index = np.repeat([p[0] for p in pending], [p[1].size for p in pending])
    k = np.concatenate([p[1] for p in pending])
    y0 = np.concatenate([p[2] for p in pending])
    y1 = np.concatenate([p[3] for p in pending])
    x0 = _recover(solver, c, index, y0, y1, a[k], a[k + 1])
    x0[k == 0] = 0.0  # at rest at the first sample, exactly
    high, low = _step_extrema(solver, kind, zeta, index, x0, a[k], a[k + 1], h,
                              (top[index], bottom[index]))
    np.maximum.at(top, index, high)
    np.minimum.at(bottom, index, low)


def _initial_state(b, den, a, solver, c, i) -> np.ndarray | None:
    """``lfilter`` state for the oscillator at rest at the first sample.

    From zero initial conditions ``lfilter`` responds as if the input had ramped up
    from 0 over the step before ``t_0``, which leaves ``x_0 = g_e p_0``; the free
    response from ``-g_e p_0`` cancels that, through the filter's initial state.
    """
    if a[0] == 0.0:
        return None  # lfilter's own zero initial state
    x_init = -solver.load_end[i] * (-a[0])
    f0 = c @ x_init
    f1 = c @ (solver.transition[i] @ x_init)
    # Run the free response (which obeys the filter's recursion) back two steps.
    fm1 = (-den[1] * f0 - f1) / den[2]
    fm2 = (-den[1] * fm1 - f0) / den[2]
    return sps.lfiltic(b, den, [fm1, fm2])


def _screen_margin(kind: str, omega: float, zeta: float, h: float, peak: float,
                   size: float, rate_max: float) -> float:
    """How far below the largest sample a step's crest may start (see ``_SAFETY``).

    ``|y''|`` is bounded by the equation of motion with ``|q'| <~ w |q|``: for the
    relative displacement ``|q''| <= |a| + w^2 (1 + 2 zeta) |q|``; for the absolute
    acceleration ``y'' = -(2 zeta w (y' - a') + w^2 (y - a))``.
    """
    if kind == "absolute_acceleration":
        curvature = omega**2 * (1 + 2 * zeta) * (peak + size) + 2 * zeta * omega * rate_max
    else:
        curvature = size + omega**2 * (1 + 2 * zeta) * peak
    return _SAFETY * h**2 * curvature / 8.0


@dataclass(frozen=True)
class _Scan:
    """One frequency's filter output with the extremes of each block of ``_BLOCK``
    samples, from one pass each (a row-wise reduction costs within ~10 % of a flat
    ``max``); a threshold then only looks into the blocks whose extremes reach it."""

    y: np.ndarray
    block_max: np.ndarray
    block_min: np.ndarray

    @classmethod
    def run(cls, b, den, a, zi) -> _Scan:
        y = sps.lfilter(b, den, a) if zi is None else sps.lfilter(b, den, a, zi=zi)[0]
        m = y.size // _BLOCK * _BLOCK
        blocks = y[:m].reshape(-1, _BLOCK)
        tail = y[m:]
        high, low = blocks.max(axis=1), blocks.min(axis=1)
        if tail.size:
            high, low = np.append(high, tail.max()), np.append(low, tail.min())
        return cls(y, high, low)

    @property
    def top(self) -> float:
        return float(self.block_max.max())

    @property
    def bottom(self) -> float:
        return float(self.block_min.min())

    @property
    def last(self) -> np.ndarray:
        """The last two outputs."""
        return self.y[-2:]

    def peak_steps(self, high: float, low: float):
        """Steps on either side of each sample peak reaching ``high`` (maxima) or
        ``low`` (minima): start indices and the outputs at both ends."""
        y, n = self.y, self.y.size
        blocks = np.flatnonzero((self.block_max >= high) | (self.block_min <= low))
        if blocks.size == 0:
            return np.zeros(0, int), np.zeros(0), np.zeros(0)
        k = np.concatenate([
            j * _BLOCK + np.flatnonzero((seg >= high) | (seg <= low))
            for j in blocks for seg in (y[j * _BLOCK:(j + 1) * _BLOCK],)])
        k = k[_local_peaks(y, k, high, low)]
        steps = np.unique(np.concatenate([k[k >= 1] - 1, k[k <= n - 2]]))
        return steps, y[steps], y[steps + 1]


def _local_peaks(y: np.ndarray, k: np.ndarray, high: float, low: float) -> np.ndarray:
    """Which of the samples ``k`` of ``y`` are local maxima ``>= high`` or local minima
    ``<= low`` (boolean mask)."""
    n = y.size
    here = y[k]
    left, right = y[np.maximum(k - 1, 0)], y[np.minimum(k + 1, n - 1)]
    is_max = (here >= high) & (here >= left) & (here >= right)
    is_min = (here <= low) & (here <= left) & (here <= right)
    return is_max | is_min


def _recover(solver, c, index, y0, y1, a0, a1) -> np.ndarray:
    """States ``x_k`` from ``y_k = c^T x_k`` and ``y_{k+1} = c^T x_{k+1}``."""
    Phi = solver.transition[index]
    cc = c[index]
    forced = (np.einsum("ni,ni->n", cc, solver.load_start[index]) * -a0
              + np.einsum("ni,ni->n", cc, solver.load_end[index]) * -a1)
    O = np.stack([cc, np.einsum("ni,nij->nj", cc, Phi)], axis=1)
    rhs = np.stack([y0, y1 - forced], axis=1)
    return np.linalg.solve(O, rhs[:, :, None])[:, :, 0]


def _final_state(solver, c, last, a_prev, a_end, n_s) -> np.ndarray:
    """State at the last sample: recovered at the one before, then one exact step."""
    n = len(c)
    idx = np.arange(n)
    if n_s == 2:
        x = np.zeros((n, 2))  # the one before is the first sample: at rest
    else:
        x = _recover(solver, c, idx, last[:, 0], last[:, 1], np.full(n, a_prev),
                     np.full(n, a_end))
    return (np.einsum("nij,nj->ni", solver.transition, x)
            + solver.load_start * -a_prev + solver.load_end * -a_end)


def _damped(omega: np.ndarray, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    return zeta * omega, omega * np.sqrt(1.0 - zeta**2)


def _derivative(A, B, sigma, wd, times: int = 1):
    """Coefficients of the ``times``-th derivative of ``e^{-sigma s}(A cos + B sin)``."""
    for _ in range(times):
        A, B = -sigma * A + wd * B, -sigma * B - wd * A
    return A, B


def _step_extrema(solver, kind, zeta, index, x0, a0, a1, h, samples):
    """Largest and smallest output inside each candidate step, closed form.

    ``samples``: the largest and smallest sample values of each step's frequency. A step
    whose crest cannot beat them is not searched: above the chord of its end values
    the damped sinusoid of amplitude ``R`` rises at most ``R (1 - cos(w_d h / 2))``
    (crest mid-step), plus ``R (1 - e^{-zeta w h})`` for the decay within the step.
    """
    omega = solver.omega[index]
    sigma, wd = _damped(omega, zeta)
    p0, beta = -a0, -(a1 - a0) / h
    q, v = x0[:, 0], x0[:, 1]
    A = q - (p0 / omega**2 - 2 * zeta * beta / omega**3)
    B = (v - beta / omega**2 + sigma * A) / wd
    if kind == "absolute_acceleration":
        alpha0, alpha1, m = -p0, -beta, 2  # y = a + q_h''
    else:
        alpha0, alpha1, m = p0 / omega**2 - 2 * zeta * beta / omega**3, beta / omega**2, 0
    waves = [_derivative(A, B, sigma, wd, m)]
    waves += [_derivative(*waves[0], sigma, wd), _derivative(*waves[0], sigma, wd, 2)]
    step = _StepCurve(alpha0, alpha1, sigma, wd, np.stack([np.stack(w) for w in waves]))
    ends = np.stack([step.value(np.zeros_like(omega)), step.value(np.full_like(omega, h))])
    rise = np.hypot(*waves[0]) * ((1 - np.cos(0.5 * wd * h)) + (1 - np.exp(-sigma * h)))
    g0, g1 = step.slope(np.zeros_like(omega)), step.slope(np.full_like(omega, h))
    search = np.flatnonzero((g0 * g1 < 0) & ((ends.max(axis=0) + rise > samples[0])
                                             | (ends.min(axis=0) - rise < samples[1])))
    mid = ends[0].copy()
    if search.size:
        sub = step.subset(search)
        mid[search] = sub.value(_root(sub, g0[search], g1[search], h))
    both = np.vstack([ends, mid[None]])
    return both.max(axis=0), both.min(axis=0)


@dataclass(frozen=True)
class _StepCurve:
    """``y(s) = alpha0 + alpha1 s + e^{-sigma s} (A cos w_d s + B sin w_d s)`` in a batch
    of steps; ``waves[j] = (A, B)`` of the ``j``-th derivative of the sinusoid part."""

    alpha0: np.ndarray
    alpha1: np.ndarray
    sigma: np.ndarray
    wd: np.ndarray
    waves: np.ndarray  # (3, 2, m)

    def subset(self, sel: np.ndarray) -> _StepCurve:
        return _StepCurve(self.alpha0[sel], self.alpha1[sel], self.sigma[sel], self.wd[sel],
                          self.waves[:, :, sel])

    def _wave(self, j: int, s: np.ndarray) -> np.ndarray:
        A, B = self.waves[j]
        return np.exp(-self.sigma * s) * (A * np.cos(self.wd * s) + B * np.sin(self.wd * s))

    def value(self, s: np.ndarray) -> np.ndarray:
        return self.alpha0 + self.alpha1 * s + self._wave(0, s)

    def slope(self, s: np.ndarray) -> np.ndarray:
        return self.alpha1 + self._wave(1, s)

    def curvature(self, s: np.ndarray) -> np.ndarray:
        return self._wave(2, s)


def _root(step: _StepCurve, g0: np.ndarray, g1: np.ndarray, h: float) -> np.ndarray:
    """Zero of ``y'`` in (0, h), where it changes sign: Newton kept inside the bracket,
    bisection when a Newton step would leave it."""
    lo, hi, g_lo = np.zeros_like(g0), np.full_like(g0, h), g0
    s = h * g0 / (g0 - g1)  # regula falsi start
    for _ in range(_ITERATIONS):
        g = step.slope(s)
        same = np.sign(g) == np.sign(g_lo)
        lo, g_lo, hi = np.where(same, s, lo), np.where(same, g, g_lo), np.where(same, hi, s)
        with np.errstate(divide="ignore", invalid="ignore"):
            s_new = s - g / step.curvature(s)
        bad = ~np.isfinite(s_new) | (s_new <= lo) | (s_new >= hi)
        s_new = np.where(bad, 0.5 * (lo + hi), s_new)
        converged = bool(np.all(np.abs(s_new - s) <= 1e-15 * h))
        s = s_new
        if converged:
            break
    return s


def _residual(x: np.ndarray, c: np.ndarray, omega: np.ndarray, zeta: float):
    """Positive and negative peaks of the free vibration from the final state."""
    sigma, wd = _damped(omega, zeta)
    q, v = x[:, 0], x[:, 1]
    A, B = q, (v + sigma * q) / wd
    # y = c^T [q, q'] in the free vibration is c0 q + c1 q'.
    Ad, Bd = _derivative(A, B, sigma, wd)
    a_y, b_y = c[:, 0] * A + c[:, 1] * Ad, c[:, 0] * B + c[:, 1] * Bd
    a_d, b_d = _derivative(a_y, b_y, sigma, wd)
    # y' = R cos(theta - phi): zero at theta = phi + pi/2 (mod pi).
    theta1 = np.mod(np.arctan2(b_d, a_d) + 0.5 * np.pi, np.pi)
    values = [a_y]
    for theta in (theta1, theta1 + np.pi):
        t = theta / wd
        values.append(np.exp(-sigma * t) * (a_y * np.cos(theta) + b_y * np.sin(theta)))
    v_all = np.stack(values)
    return np.maximum(v_all.max(axis=0), 0.0), np.maximum(-v_all.min(axis=0), 0.0)


# --- input checks -------------------------------------------------------------------


def _signal(name: str, value: Any) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(name, value, "must be an array of real numbers") from None
    if arr.ndim != 1 or arr.size < 2:
        raise InputError(name, arr.shape, "must be a 1-D record of >= 2 samples")
    if not np.all(np.isfinite(arr)):
        raise InputError(name, "non-finite samples", "must be finite")
    return arr


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(name, value, "must be true or false")
    return bool(value)


def _rate(value: Any) -> float:
    return checks.positive("sample_rate", value)


def _frequencies(value: Any, rate: float) -> np.ndarray:
    try:
        f = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise InputError("frequencies", value, "must be an array of numbers (Hz)") from None
    if f.ndim != 1 or f.size < 1 or not np.all(np.isfinite(f)):
        raise InputError("frequencies", value, "must be a finite 1-D array (Hz)")
    if np.any(f <= 0):
        raise InputError("frequencies", f[f <= 0], "must all be > 0 Hz")
    if np.any(f >= rate / 2):
        raise InputError("frequencies", f[f >= rate / 2],
                         f"must be below the Nyquist frequency {rate / 2:g} Hz "
                         "(sample_rate / 2): the samples cannot carry the input there")
    return f


def _damping(Q: Any, zeta: Any) -> float:
    if zeta is not None:
        try:
            z = float(zeta)
        except (TypeError, ValueError):
            raise InputError("zeta", zeta, "must be a number") from None
        if not np.isfinite(z) or not 0.0 <= z < 1.0:
            raise InputError("zeta", zeta, "must be in [0, 1): underdamped")
        return z
    try:
        q = float(Q)
    except (TypeError, ValueError):
        raise InputError("Q", Q, "must be a number") from None
    if np.isnan(q) or q <= 0.5:
        raise InputError("Q", Q, "must be > 0.5 (zeta = 1/(2Q) < 1: underdamped)")
    return 0.0 if np.isinf(q) else 1.0 / (2.0 * q)


__all__ = ["BAND_LIMITED_SAMPLES_PER_CYCLE", "FORCE_KIND", "KINDS",
           "MIN_SAMPLES_PER_CYCLE", "ShockSpectrum", "UndersampledWarning",
           "band_limited_resample", "filter_coefficients", "force_srs",
           "srs", "srs_of_history"]

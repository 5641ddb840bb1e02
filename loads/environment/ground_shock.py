"""Ground-shock records: single pulses of the test-specification shapes and the
synthetic families of the conservatism study (sums of decaying sines, earthquake-like
filtered noise).

A record is a ground acceleration sampled uniformly, linear between samples. Peaks are
given in g and converted with the ``gravity`` of the caller's unit system.

Pulses (:func:`pulse`) are named as MIL-STD-810H Method 516 and test specifications
name them, ``A`` the peak and ``u = t / T`` the fraction of the duration ``T``:
``"half-sine"`` ``A sin(pi u)``, ``"haversine"`` ``A sin^2(pi u)``,
``"terminal-peak-sawtooth"`` ``A u`` (drops to zero at ``T``),
``"initial-peak-sawtooth"`` ``A (1 - u)`` (jumps to ``A`` at 0), ``"triangle"``
``A (1 - |2 u - 1|)`` (symmetric) and ``"square"`` ``A`` (rectangular). The
piecewise-linear shapes are represented exactly by their samples; a jump at the start is
a non-zero first sample (a step of the base, the oscillators at rest before it), a jump
at the end is the record's end (zero input after it), as the spectra of
:mod:`loads.response.shock_spectra` read a record.
"""

from __future__ import annotations

import typing
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import signal as sps

from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError
from loads.options import PulseShape

#: The pulse shapes, in the options' order (one list: :class:`loads.options.ShockOptions`).
PULSE_SHAPES: tuple[str, ...] = typing.get_args(PulseShape)
#: A pulse spans at least this many samples: with 4 steps a half-sine's crest is a sample
#: and its piecewise-linear area is 5 % low (``(pi/4) cot(pi/8) / 2``); with 2 it is a
#: triangle (21 % low), and a triangle's apex needs an even count.
MIN_PULSE_STEPS = 4
#: ``duration * sample_rate`` must be a whole number to this relative tolerance, so that
#: the pulse's end (a jump for a square or a sawtooth) falls on a sample; 1e-9 absorbs the
#: representation of decimal inputs (0.011 * 2000 = 22.000000000000004).
WHOLE_STEPS_RTOL = 1e-9

_SHAPES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "half-sine": lambda u: np.sin(np.pi * u),
    "haversine": lambda u: np.sin(np.pi * u) ** 2,
    "terminal-peak-sawtooth": lambda u: u,
    "initial-peak-sawtooth": lambda u: 1.0 - u,
    "triangle": lambda u: 1.0 - np.abs(2.0 * u - 1.0),
    "square": np.ones_like,
}


@dataclass(frozen=True)
class GroundRecord:
    """A ground-acceleration record: ``acceleration`` (length/s^2) at ``sample_rate``
    samples per second, linear between samples; ``name`` and ``family`` for tables."""

    name: str
    family: str
    acceleration: np.ndarray
    sample_rate: float

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def duration(self) -> float:
        return (self.acceleration.size - 1) / self.sample_rate


def pulse_steps(duration: float, sample_rate: float, field: str = "duration",
                hint: str = "") -> int:
    """Number of sample steps in a pulse of ``duration`` s at ``sample_rate``, checked:
    at least :data:`MIN_PULSE_STEPS` and whole to :data:`WHOLE_STEPS_RTOL`. ``field``
    and ``hint`` (what to change, appended to the message) let a caller name its own
    option."""
    checks.positive(field, duration)
    checks.positive("sample_rate", sample_rate)
    steps = duration * sample_rate
    if steps < MIN_PULSE_STEPS:
        raise InputError(field, duration, f"spans {steps:.3g} samples at {sample_rate:g} "
                         f"samples/s: at least {MIN_PULSE_STEPS} are needed (lengthen the "
                         f"pulse or raise the sample rate){hint}")
    n = int(round(steps))
    if abs(n - steps) > WHOLE_STEPS_RTOL * steps:
        lo, hi = max(np.floor(steps), MIN_PULSE_STEPS), np.ceil(steps)
        raise InputError(field, duration, f"is not a whole number of samples at "
                         f"{sample_rate:g} samples/s ({steps:.6g}): the pulse's end must "
                         f"fall on a sample; use a sample rate of {lo / duration:.8g} or "
                         f"{hi / duration:.8g} samples/s, or a duration of "
                         f"{n / sample_rate:.8g} s{hint}")
    return n


def pulse(shape: str, peak_g: float, duration: float, sample_rate: float,
          gravity: float) -> GroundRecord:
    """A single ground-acceleration pulse of ``shape`` (:data:`PULSE_SHAPES`, see the
    module docstring), ``peak_g`` g (``gravity``: g in the caller's units), lasting
    ``duration`` s, sampled at ``sample_rate`` per second from ``t = 0`` to ``t = T``.

    The duration must span at least :data:`MIN_PULSE_STEPS` samples and a whole number
    of them (:func:`pulse_steps`); all inputs are checked before anything is computed.

    Example
    -------
    >>> pulse("triangle", 2.0, 0.01, 400.0, 9.80665).acceleration / 9.80665
    array([0., 1., 2., 1., 0.])
    """
    checks.choice("shape", shape, PULSE_SHAPES)
    checks.positive("peak_g", peak_g)
    checks.positive("gravity", gravity)
    n = pulse_steps(duration, sample_rate)
    u = np.arange(n + 1) / n  # t / T, exactly 0 and 1 at the ends
    a = peak_g * gravity * _SHAPES[shape](u)
    return GroundRecord(f"{shape} {peak_g:g} g {1e3 * duration:g} ms", shape, a,
                        float(sample_rate))


def half_sine(peak_g: float, duration: float, sample_rate: float, gravity: float
              ) -> GroundRecord:
    """:func:`pulse` of shape ``"half-sine"``."""
    return pulse("half-sine", peak_g, duration, sample_rate, gravity)


def decaying_sines(seed: int, gravity: float, peak_g: float = 0.3, duration: float = 8.0,
                   sample_rate: float = 400.0, n_terms: int = 6) -> GroundRecord:
    """Sum of decaying sinusoids ``sum A_k e^{-z_k w_k t} sin(w_k t + p_k)`` with seeded
    frequencies (0.4-12 Hz, log-uniform), damping 3-10 %, amplitudes and phases; the
    ground-shock idealization used to synthesize shock spectra (Smallwood & Nord 1974).
    Scaled to ``peak_g``; ends near zero (``e^{-z w T}`` small)."""
    rng = np.random.default_rng(seed)
    f = np.exp(rng.uniform(np.log(0.4), np.log(12.0), n_terms))
    z = rng.uniform(0.03, 0.10, n_terms)
    A = rng.uniform(0.3, 1.0, n_terms)
    ph = rng.uniform(0, 2 * np.pi, n_terms)
    t = np.arange(int(duration * sample_rate) + 1) / sample_rate
    w = 2 * np.pi * f
    a = np.sum(A[:, None] * np.exp(-z[:, None] * w[:, None] * t) * (
        np.sin(w[:, None] * t + ph[:, None]) - np.sin(ph[:, None]) * np.exp(-5 * t)), axis=0)
    # The e^{-5t} term removes the initial jump (start at rest, zero acceleration).
    taper = np.clip((t[-1] - t) / 0.5, 0.0, 1.0)  # last 0.5 s down to zero
    a = a * taper
    return GroundRecord(f"decaying sines #{seed}", "decaying sines",
                        peak_g * gravity * a / np.max(np.abs(a)), sample_rate)


def earthquake_like(seed: int, gravity: float, peak_g: float = 0.3, duration: float = 20.0,
                    sample_rate: float = 400.0) -> GroundRecord:
    """Filtered white noise under a build-up / strong / decay envelope.

    Kanai-Tajimi ground filter (``f_g = 2.5 Hz``, ``zeta_g = 0.6``, firm soil; Kanai
    1957, Tajimi 1960) applied to seeded Gaussian noise, Jennings-Housner-Tsai envelope
    (``(t/2)^2`` to 2 s, 1 until 8 s, ``e^{-0.26 (t - 8)}`` after; 1968), scaled to
    ``peak_g``, with a 1 s taper to zero at the end.
    """
    rng = np.random.default_rng(seed)
    n = int(duration * sample_rate) + 1
    t = np.arange(n) / sample_rate
    wg, zg = 2 * np.pi * 2.5, 0.6
    # Kanai-Tajimi: absolute acceleration of a soil oscillator under white noise.
    num, den = [2 * zg * wg, wg**2], [1.0, 2 * zg * wg, wg**2]
    b, a_d = sps.bilinear(num, den, fs=sample_rate)
    x = sps.lfilter(b, a_d, rng.standard_normal(n))
    env = np.where(t < 2.0, (t / 2.0) ** 2, np.where(t < 8.0, 1.0, np.exp(-0.26 * (t - 8.0))))
    env = env * np.clip((t[-1] - t) / 1.0, 0.0, 1.0)
    a = x * env
    return GroundRecord(f"earthquake-like #{seed} ({duration:g} s)", "earthquake-like",
                        peak_g * gravity * a / np.max(np.abs(a)), sample_rate)


def study_records(gravity: float, fast: bool = False) -> tuple[GroundRecord, ...]:
    """The records of the conservatism study (SI-sized: 0.4-12 Hz content): half-sines of
    four durations at 2000 samples/s, three decaying-sine sums and five earthquake-like
    records (fewer when ``fast``)."""
    def pulse(d: float) -> GroundRecord:
        return half_sine(0.5, d, 2000.0, gravity)

    if fast:
        return (pulse(0.05), decaying_sines(1, gravity),
                earthquake_like(1, gravity, duration=12.0))
    return ((*(pulse(d) for d in (0.02, 0.05, 0.2, 0.5)),)
            + tuple(decaying_sines(s, gravity) for s in (1, 2, 3))
            + tuple(earthquake_like(s, gravity) for s in (1, 2, 3, 4, 5)))

"""Ground-shock records: a half-sine pulse and the synthetic families of the
conservatism study (sums of decaying sines, earthquake-like filtered noise).

A record is a ground acceleration sampled uniformly, linear between samples. Peaks are
given in g and converted with the ``gravity`` of the caller's unit system.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal as sps

from fem import checks
from fem.errors import InputError


@dataclass(frozen=True)
class GroundRecord:
    """A ground-acceleration record: ``acceleration`` (length/s^2) at ``sample_rate``
    samples per second, linear between samples; ``name`` and ``family`` for tables."""

    name: str
    family: str
    acceleration: np.ndarray
    sample_rate: float

    @property
    def duration(self) -> float:
        return (self.acceleration.size - 1) / self.sample_rate


def half_sine(peak_g: float, duration: float, sample_rate: float, gravity: float
              ) -> GroundRecord:
    """Half-sine ground acceleration of ``peak_g`` g (``gravity``: g in the caller's
    units) lasting ``duration`` s, sampled at ``sample_rate`` per second. The duration
    must span at least 4 samples (a pulse shorter than that is not resolved: raise the
    sample rate) and be a whole number of samples to 1e-9."""
    checks.positive("peak_g", peak_g)
    checks.positive("duration", duration)
    checks.positive("sample_rate", sample_rate)
    checks.positive("gravity", gravity)
    steps = duration * sample_rate
    if steps < 4:
        raise InputError("duration", duration, f"spans {steps:.3g} samples at "
                                f"{sample_rate:g} samples/s: at least 4 are needed (raise "
                                "the sample rate)")
    n = int(round(steps))
    if abs(n - steps) > 1e-9 * steps:
        raise InputError("duration", duration, f"is not a whole number of samples "
                                f"at {sample_rate:g} samples/s ({steps:.6g})")
    t = np.arange(n + 1) / sample_rate
    a = peak_g * gravity * np.sin(np.pi * t / (n / sample_rate))
    return GroundRecord(f"half-sine {peak_g:g} g {1e3 * duration:g} ms", "half-sine",
                        a, float(sample_rate))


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

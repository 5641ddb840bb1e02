"""Benchmark: shock response spectrum of 10^4, 10^5 and 10^6 samples at 200 frequencies,
and the band-limited reading of a coarse record.

Ours (:func:`loads.response.shock_spectra.srs`: one ramp-invariant ``lfilter`` per
frequency plus the closed-form true peak between samples and after the record) side by
side, in one run, with

- the plain loop a user would write: Smallwood's absolute-acceleration filter
  (REFERENCES.md) through ``scipy.signal.lfilter`` per frequency, largest |sample|;
- pyyeti's ``srs`` (NASA's toolbox, 1.4.7) with its defaults (``ppc=12``,
  Lanczos upsampling where a frequency has fewer than 12 points per cycle),
  ``time="total"`` (primary and residual, like our maximax) and ``parallel="no"``
  (one core, like ours; the machine is shared).

Accuracy is measured on the 1 g, 11 ms half-sine at 10 kHz (Q = 10, 1 Hz to 2 kHz)
against the independent closed form of the sampled pulse (sum of ramp responses,
:func:`validation.cases.shock_spectra.ramp_reference`). Best of 5 after a warm-up, in
interleaved rounds. The band-limited case: a 1 kHz record read with
``band_limited=True`` (resampled by 4 with ``resample_poly``, then filtered exactly) beside
pyyeti's defaults (which upsample too). The script prints; it never asserts.

Single-threaded BLAS (``OPENBLAS_NUM_THREADS=1``, set here before numpy loads unless
already set): every timed code is single-threaded, and on this shared 2-core machine
OpenBLAS's thread pool made the batched 4x4 ``expm`` behind
:class:`fem.transient.ModalTransient` (our filter coefficients, 200 frequencies) take
0.5-1.6 s of wall and CPU time instead of 1.4 ms.

Run from the repository root: ``python -m benchmarks.bench_shock``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402
import warnings  # noqa: E402

import numpy as np  # noqa: E402
from scipy import signal as sps  # noqa: E402

from loads.response import shock_spectra as shock  # noqa: E402

N_SAMPLES, N_FREQ, RATE, Q = 1_000_000, 200, 10_000.0, 10.0


SIZES = (10_000, 100_000, N_SAMPLES)


def record(seed: int = 1, n: int = N_SAMPLES, rate: float = RATE,
           band: float = 2000.0) -> np.ndarray:
    """Band-limited (``band`` Hz) Gaussian noise under a slow envelope, zero at the
    start."""
    rng = np.random.default_rng(seed)
    b, a = sps.butter(4, band / (rate / 2))
    x = sps.lfilter(b, a, rng.standard_normal(n))
    t = np.arange(n) / rate
    return x * np.sin(np.pi * t / t[-1]) ** 2


def smallwood(f: float, rate: float, q: float) -> tuple[np.ndarray, np.ndarray]:
    """Absolute-acceleration ramp-invariant filter (REFERENCES.md, Smallwood)."""
    zeta = 1 / (2 * q)
    w, dt = 2 * np.pi * f, 1 / rate
    E = np.exp(-zeta * w * dt)
    B = w * np.sqrt(1 - zeta**2) * dt
    C, S = E * np.cos(B), E * np.sin(B)
    return (np.array([1 - S / B, 2 * (S / B - C), E**2 - S / B]),
            np.array([1.0, -2 * C, E**2]))


def plain_loop(x: np.ndarray, freq: np.ndarray) -> np.ndarray:
    out = np.empty(freq.size)
    for i, f in enumerate(freq):
        y = sps.lfilter(*smallwood(f, RATE, Q), x)
        out[i] = max(y.max(), -y.min())
    return out


def interleaved(fns: dict, rounds: int = 5) -> dict[str, tuple[float, float, float, np.ndarray]]:
    """Best wall time, best CPU time (``process_time``: robust to other processes on the
    shared machine), median CPU-time ratio of the first entry to each, and the result.
    One run of each per round, in alternating order, after a warm-up."""
    out = {name: fn() for name, fn in fns.items()}  # warm-up
    wall: dict[str, list[float]] = {name: [] for name in fns}
    cpu: dict[str, list[float]] = {name: [] for name in fns}
    names = list(fns)
    for r in range(rounds):
        for name in names if r % 2 == 0 else names[::-1]:
            t0, c0 = time.perf_counter(), time.process_time()
            out[name] = fns[name]()
            cpu[name].append(time.process_time() - c0)
            wall[name].append(time.perf_counter() - t0)
    first = np.array(cpu[names[0]])
    return {name: (min(wall[name]), min(cpu[name]),
                   float(np.median(first / np.array(cpu[name]))), out[name])
            for name in names}


def accuracy() -> dict[str, float]:
    """Max relative error of the maximax vs the closed form of the sampled half-sine."""
    from validation.cases.shock_spectra import half_sine_samples, ramp_reference

    a = half_sine_samples(RATE)
    freq = np.geomspace(1.0, 2000.0, 40)
    ref = np.array([ramp_reference(a, RATE, f, 1 / (2 * Q)).maximax for f in freq])
    with warnings.catch_warnings():  # 5 per cycle at 2 kHz: the sampled pulse is the reference
        warnings.simplefilter("ignore", shock.UndersampledWarning)
        ours = shock.srs(a, RATE, freq, Q).maximax
    out = {"ours": float(np.max(np.abs(ours / ref - 1)))}
    out["plain loop (no residual)"] = float(np.max(np.abs(plain_loop(a, freq) / ref - 1)))
    try:
        from pyyeti import srs as ysrs
    except ImportError:
        return out
    y_def = ysrs.srs(a, RATE, freq, Q, time="total", parallel="no")
    out["pyyeti defaults"] = float(np.max(np.abs(y_def / ref - 1)))
    y_fft = ysrs.srs(a, RATE, freq, Q, time="total", ppc=50, rolloff="fft", parallel="no")
    out["pyyeti ppc=50 fft"] = float(np.max(np.abs(y_fft / ref - 1)))
    return out


def peers(x: np.ndarray, freq: np.ndarray, rate: float = RATE,
          band_limited: bool = False) -> dict:
    """The timed calls on one record: ours, the plain loop (not for band-limited), pyyeti."""
    fns = {"ours": lambda: shock.srs(x, rate, freq, Q, band_limited=band_limited).maximax}
    if not band_limited:
        fns["plain lfilter loop"] = lambda: plain_loop(x, freq)
    try:
        from pyyeti import srs as ysrs
    except ImportError:
        return fns
    fns["pyyeti srs (defaults)"] = lambda: ysrs.srs(x, rate, freq, Q, time="total",
                                                   parallel="no")
    return fns


def print_rows(title: str, res: dict) -> None:
    print(title)
    ours = res["ours"][3]
    for name, (t, c, ratio, out) in res.items():
        diff = "" if name == "ours" else f"{np.max(np.abs(out / ours - 1)):.2e}"
        print(f"  {name:24s} {t:9.3f} {c:8.3f} {ratio:23.2f} {diff:>22}")


def main() -> None:
    freq = np.geomspace(1.0, 1000.0, N_FREQ)
    print(f"SRS at {RATE:g} Hz, {N_FREQ} frequencies {freq[0]:g}-{freq[-1]:g} Hz, "
          f"Q = {Q:g}, 5 interleaved rounds (3 at 10^6 samples)")
    print(f"  {'':24s} {'wall (s)':>9} {'CPU (s)':>8} {'ours/this CPU (median)':>23} "
          f"{'max rel. diff to ours':>22}")
    for n in SIZES:
        x = record(n=n)
        print_rows(f" {n:,} samples", interleaved(peers(x, freq),
                                                   rounds=3 if n >= N_SAMPLES else 5))
    print("  (the plain loop takes sample peaks only and has no residual; pyyeti upsamples "
          "where a frequency has < 12 points per cycle)")
    # Band-limited: 175 Hz content at 1 kHz (5.7 samples per cycle at the top frequency).
    coarse, f_bl = 1000.0, np.geomspace(1.0, 175.0, N_FREQ)
    for n in (10_000, 100_000):
        x = record(n=n, rate=coarse, band=175.0)
        print_rows(f" band-limited, {n:,} samples at {coarse:g} Hz, 1-175 Hz",
                   interleaved(peers(x, f_bl, coarse, band_limited=True)))
    print("Accuracy, 1 g 11 ms half-sine at 10 kHz, Q = 10, 1 Hz-2 kHz, max rel. error of "
          "maximax vs the closed form of the sampled pulse:")
    for name, err in accuracy().items():
        print(f"  {name:24s} {err:.2e}")


if __name__ == "__main__":
    main()

"""Wall-clock benchmark: 100 uncoupled modal equations over 10^6 time steps.

Run from the repository root::

    python -m benchmarks.bench_transient                      # the issue's case, ~3 min
    python -m benchmarks.bench_transient --steps 100000       # quicker
    python -m benchmarks.bench_transient --lsim-steps 100000  # lsim on a subset, scaled

The modal set: 2 rigid-body modes and 98 elastic modes log-spaced from 0.5 Hz to 2 kHz,
damping ratios from 0.01 (lowest) to 0.05 (highest) in equal steps, unit modal masses.
The time step resolves the highest mode with ``--points-per-cycle`` samples per period
(default 20: dt = 25 us, omega dt = 0.31 at 2 kHz, a 25 s record for 10^6 steps). The
force is broadband: independent standard-normal samples for every mode and step (seed
``--seed``), linear between samples. Initial displacements and velocities are random,
of the size of each mode's stationary random response (rigid-body modes: 0.1 and 0.01),
so that neither the free nor the forced part of the response dominates.

What is measured
----------------
ours
    ``fem.ModalTransient(omega, zeta, dt).solve(force, q0, v0)`` (set-up included):
    q, q', q'' of all modes at all samples, exact for the piecewise-linear force.
SolveUnc
    pyyeti's ``SolveUnc(m, b, k, dt, rb=[0, 1], order=1).tsolve(force, d0, v0)`` with
    m = 1, b = 2 zeta omega, k = omega^2: the same equations and the same first-order
    hold (force linear across the step), integrated with pyyeti's closed-form
    coefficients; the inner loop is compiled by numba when numba is installed (it is
    here; without it SolveUnc runs a Python loop). The force is given twice: C-ordered
    (n_modes, n_steps), as ``fem.modal_force`` or any ``Phi.T @ F`` produces it, and
    Fortran-ordered, the layout SolveUnc works in internally (its best case; the
    conversion is done outside the timer). Ours is timed with both layouts too.
lsim
    ``scipy.signal.lsim`` on the 200-state block-diagonal state-space system
    ``x = [q, q']``, input the 100 modal forces (time-major), output
    ``q'' = p - 2 zeta omega q' - omega^2 q`` (C = [-diag(omega^2), -diag(2 zeta omega)],
    D = I), ``interp=True``: lsim's linear interpolation of the input between samples,
    propagated with the exponential of the augmented matrix (the same first-order-hold
    recurrence, evaluated as one 200x200 / 100x200 vector-matrix product per step in a
    Python loop). Run once (``--lsim-repeats``); ``--lsim-steps`` runs it on the first
    N steps only and scales its time linearly to the full record (the loop is linear in
    the number of steps), compared on those N steps.

Agreement: for every mode and each of q, q', q'', the largest difference over the record
divided by the largest magnitude of the reference over the record,
``max_k |a_ik - b_ik| / max_k |b_ik|``; the tables give the worst mode per frequency band.
A second check rates the one-step coefficients (Phi, g_s, g_e) of ours and of SolveUnc
against an extended-precision (80-bit long double) scaling-and-squaring Taylor series of
the same exponential, to show which side a difference comes from.

Timing: ``time.perf_counter``; each contender is warmed up on a 1,000-step record
(imports, numba's compilation), then timed ``--repeats`` times (default 3), the
contenders interleaved run by run so that slow phases of the shared machine hit all of
them. Best and median wall-clock times are printed, and the least CPU time of this
process (``time.process_time``: user + system, page faults included); ratios use the
best of each (noise only ever adds time: the machine's first-touch page faults on fresh
gigabyte arrays vary by seconds from run to run, and on a shared machine the wall
clock also counts the time other jobs hold the cores, which the CPU time does not).
A benchmark prints; it never asserts. Target (issue 4): at least as fast as SolveUnc,
agreement to 1e-10 relative.

Memory: each of q, q', q'' is 0.8 GB at the default size; the run peaks at an estimated
10-11 GB (ours and SolveUnc kept for comparison while SolveUnc runs again, or while lsim
holds its state history). CPU times of short runs can include OpenBLAS worker threads
still spinning after lsim's warm-up; at the default size this is negligible.
"""

from __future__ import annotations

import argparse
import gc
import os
import platform
import statistics
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any

import numpy as np
import scipy
from scipy import signal

from benchmarks.bench_modes import cpu_model, sci
from fem import CoarseStepWarning, ModalTransient

N_MODES = 100
N_STEPS = 1_000_000
N_RIGID = 2
F_LOW, F_HIGH = 0.5, 2000.0           # Hz, lowest and highest elastic mode
ZETA_LOW, ZETA_HIGH = 0.01, 0.05
POINTS_PER_CYCLE = 20                 # samples per period of the highest mode
TARGET_REL = 1e-10                    # issue 4: agreement with SolveUnc
BANDS = ((0.0, 0.0), (0.5, 5.0), (5.0, 50.0), (50.0, 500.0), (500.0, 2000.0))  # Hz
WARMUP_STEPS = 1000
QUANTITIES = ("q", "qd", "qdd")

Result = tuple[np.ndarray, np.ndarray, np.ndarray]   # q, q', q'' as (n_modes, n_steps)


# --- the problem -----------------------------------------------------------------------


@dataclass(frozen=True)
class ModalSet:
    """Uncoupled modal equations ``q'' + 2 zeta omega q' + omega^2 q = p``.

    Attributes
    ----------
    freq : ndarray, shape (n_modes,)
        Natural frequencies (Hz); 0 for the rigid-body modes.
    omega : ndarray, shape (n_modes,)
        Circular frequencies (rad/s).
    zeta : ndarray, shape (n_modes,)
        Damping ratios (0 for the rigid-body modes, where they would be irrelevant).
    dt : float
        Time step (s).
    """

    freq: np.ndarray
    omega: np.ndarray
    zeta: np.ndarray
    dt: float

    @property
    def n_modes(self) -> int:
        return int(self.freq.size)


def modal_set(n_modes: int, points_per_cycle: float) -> ModalSet:
    """2 rigid-body modes plus elastic modes log-spaced over 0.5 Hz ... 2 kHz."""
    n_rigid = min(N_RIGID, n_modes - 1)
    n_el = n_modes - n_rigid
    freq = np.r_[np.zeros(n_rigid), np.geomspace(F_LOW, F_HIGH, n_el)]
    zeta = np.r_[np.zeros(n_rigid), np.linspace(ZETA_LOW, ZETA_HIGH, n_el)]
    dt = 1.0 / (points_per_cycle * freq.max())
    return ModalSet(freq=freq, omega=2 * np.pi * freq, zeta=zeta, dt=dt)


def load_case(ms: ModalSet, n_steps: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Random force (C-ordered, (n_modes, n_steps)) and initial state.

    The initial state has the rms of the stationary response to the force: samples of
    unit variance, linear in between, are close to white noise of two-sided spectral
    density ``dt / (2 pi)`` below the Nyquist frequency, and
    ``q'' + 2 zeta w q' + w^2 q = white(S0)`` has ``var q = pi S0 / (2 zeta w^3)``,
    ``var q' = w^2 var q`` (Crandall & Mark, *Random Vibration*, 1963, ch. 2).
    """
    rng = np.random.default_rng(seed)
    force = rng.standard_normal((ms.n_modes, n_steps))
    elastic = ms.omega > 0
    rms_q = np.full(ms.n_modes, 0.1)
    rms_v = np.full(ms.n_modes, 0.01)
    w, z = ms.omega[elastic], ms.zeta[elastic]
    rms_q[elastic] = np.sqrt(ms.dt / (4 * z * w**3))
    rms_v[elastic] = w * rms_q[elastic]
    q0 = rms_q * rng.standard_normal(ms.n_modes)
    v0 = rms_v * rng.standard_normal(ms.n_modes)
    return force, q0, v0


# --- the three contenders -------------------------------------------------------------


def run_ours(ms: ModalSet, force: np.ndarray, q0: np.ndarray, v0: np.ndarray) -> Result:
    r = ModalTransient(ms.omega, ms.zeta, ms.dt).solve(force, q0, v0)
    return r.q, r.qd, r.qdd


def solveunc(ms: ModalSet) -> Any:
    from pyyeti.ode import SolveUnc

    n = ms.n_modes
    rigid = np.flatnonzero(ms.omega == 0)
    return SolveUnc(np.ones(n), 2 * ms.zeta * ms.omega, ms.omega**2, ms.dt, rb=rigid, order=1)


def run_solveunc(ms: ModalSet, force: np.ndarray, q0: np.ndarray, v0: np.ndarray) -> Result:
    r = solveunc(ms).tsolve(force, q0, v0)
    return r.d, r.v, r.a


def run_lsim(ms: ModalSet, force_tm: np.ndarray, q0: np.ndarray, v0: np.ndarray) -> Result:
    """lsim on the block-diagonal system; ``force_tm`` is time-major (n_steps, n_modes)."""
    n = ms.n_modes
    i = np.arange(n)
    A = np.zeros((2 * n, 2 * n))
    A[i, n + i] = 1.0
    A[n + i, i] = -ms.omega**2
    A[n + i, n + i] = -2 * ms.zeta * ms.omega
    B = np.zeros((2 * n, n))
    B[n + i, i] = 1.0
    C = np.hstack([np.diag(-ms.omega**2), np.diag(-2 * ms.zeta * ms.omega)])
    D = np.eye(n)
    t = np.arange(force_tm.shape[0]) * ms.dt
    _, y, x = signal.lsim((A, B, C, D), force_tm, t, X0=np.r_[q0, v0])
    return x[:, :n].T, x[:, n:].T, y.T


# --- measurement ----------------------------------------------------------------------


def timed(fn: Callable[[], Result]) -> tuple[float, float, Result]:
    """``(wall-clock s, CPU s of this process, result)``."""
    t0, c0 = time.perf_counter(), time.process_time()
    result = fn()
    return time.perf_counter() - t0, time.process_time() - c0, result


def rel_diff(a: np.ndarray, ref: np.ndarray, chunk: int = 10) -> np.ndarray:
    """Per mode ``max_k |a - ref| / max_k |ref|`` (rows = modes), a few modes at a time
    so that no record-sized temporary is made."""
    out = np.empty(a.shape[0])
    for i in range(0, a.shape[0], chunk):
        s = slice(i, i + chunk)
        scale = np.max(np.abs(ref[s]), axis=1)
        out[s] = np.max(np.abs(a[s] - ref[s]), axis=1) / np.where(scale > 0, scale, 1.0)
    return out


def diffs(a: Result, ref: Result) -> dict[str, np.ndarray]:
    n = min(a[0].shape[1], ref[0].shape[1])   # lsim may run on the first steps only
    return {name: rel_diff(x[:, :n], y[:, :n]) for name, x, y in zip(QUANTITIES, a, ref)}


@dataclass
class Timing:
    """Wall-clock and CPU seconds of the runs of one contender."""

    label: str
    seconds: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)
    scale: float = 1.0          # > 1: measured on a subset, scaled to the full record

    def add(self, wall: float, cpu: float) -> None:
        self.seconds.append(wall)
        self.cpu.append(cpu)

    @property
    def best(self) -> float:
        return min(self.seconds) * self.scale

    @property
    def median(self) -> float:
        return statistics.median(self.seconds) * self.scale

    @property
    def best_cpu(self) -> float:
        return min(self.cpu) * self.scale


# --- one-step coefficients in extended precision --------------------------------------


def reference_coefficients(ms: ModalSet) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``Phi``, ``g_s``, ``g_e`` of every mode from an 80-bit scaling-and-squaring Taylor
    series of the Van Loan exponential, in step-time coordinates ``y = [q, dt q']``,
    input ``dt^2 p`` (all entries O(1) for omega dt <= pi: no cancellation), converted
    back to ``x = [q, q']``. Series: 30 terms after scaling to norm <= 1/2, a truncation
    error below 1e-40; squaring then costs a few long-double ulps (eps 1.1e-19)."""
    ld = np.longdouble
    h = ld(ms.dt)
    W = ms.omega.astype(ld) * h
    n = ms.n_modes
    Z = np.zeros((n, 4, 4), dtype=ld)
    Z[:, 0, 1] = 1
    Z[:, 1, 0] = -(W**2)
    Z[:, 1, 1] = -2 * ms.zeta.astype(ld) * W
    Z[:, 1, 2] = 1
    Z[:, 2, 3] = 1
    norm = float(np.max(np.sum(np.abs(Z), axis=2)))
    squarings = max(0, int(np.ceil(np.log2(norm / 0.5))))
    Zs = Z / ld(2) ** squarings
    E = np.broadcast_to(np.eye(4, dtype=ld), Z.shape).copy()
    term = E.copy()
    for k in range(1, 31):
        term = term @ Zs / ld(k)
        E = E + term
    for _ in range(squarings):
        E = E @ E
    Phi = E[:, :2, :2].copy()
    Phi[:, 0, 1] *= h
    Phi[:, 1, 0] /= h
    to_x = np.array([h * h, h], dtype=ld)
    g_e = E[:, :2, 3] * to_x
    g_s = (E[:, :2, 2] - E[:, :2, 3]) * to_x
    return Phi, g_s, g_e


def coefficient_errors(ms: ModalSet) -> dict[str, np.ndarray]:
    """Per mode, the largest relative error of the 8 one-step coefficients (entries that
    are exactly zero in the reference, as q'-from-q for a rigid-body mode, compared
    absolutely)."""
    Phi, g_s, g_e = reference_coefficients(ms)
    ref = np.concatenate([Phi.reshape(-1, 4), g_s, g_e], axis=1)
    ours = ModalTransient(ms.omega, ms.zeta, ms.dt)
    pc = solveunc(ms).pc
    candidates = {
        "ours": np.concatenate(
            [ours.transition.reshape(-1, 4), ours.load_start, ours.load_end], axis=1),
        "SolveUnc": np.stack([pc.F, pc.G, pc.Fp, pc.Gp, pc.A, pc.Ap, pc.B, pc.Bp], axis=1),
    }
    scale = np.where(ref != 0, np.abs(ref), 1)
    return {name: np.max(np.abs(c.astype(np.longdouble) - ref) / scale, axis=1).astype(float)
            for name, c in candidates.items()}


# --- report ---------------------------------------------------------------------------


def band_masks(ms: ModalSet) -> list[tuple[str, np.ndarray]]:
    out = []
    for lo, hi in BANDS:
        if hi == 0:
            mask, label = ms.freq == 0, "rigid"
        else:
            mask = (ms.freq >= lo) & (ms.freq <= hi) & (ms.freq > 0)
            label = f"{lo:g}-{hi:g} Hz"
        if mask.any():
            out.append((label, mask))
    return out


def versions() -> str:
    from importlib.metadata import PackageNotFoundError, version

    parts = [f"python {platform.python_version()}", f"numpy {np.__version__}",
             f"scipy {scipy.__version__}"]
    for pkg in ("pyyeti", "numba"):
        try:
            parts.append(f"{pkg} {version(pkg)}")
        except PackageNotFoundError:
            parts.append(f"{pkg} n/a")
    return ", ".join(parts)


def header(args: argparse.Namespace, ms: ModalSet) -> None:
    load = os.getloadavg()
    print(f"bench_transient  {datetime.now():%Y-%m-%d %H:%M}  {platform.node()}")
    print(f"  {versions()}")
    print(f"  {os.cpu_count()} CPUs ({cpu_model()}); load average at start "
          f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    n_el = int(np.count_nonzero(ms.freq))
    print(f"  {ms.n_modes} modes ({ms.n_modes - n_el} rigid-body, {n_el} elastic "
          f"{F_LOW:g} Hz ... {F_HIGH:g} Hz, zeta {ZETA_LOW:g} ... {ZETA_HIGH:g}), "
          f"{args.steps:,} steps of dt = {ms.dt:.4g} s ({args.steps * ms.dt:.4g} s), "
          f"omega_max dt = {ms.omega.max() * ms.dt:.3f}")
    print(f"  force: standard-normal samples (seed {args.seed}), linear between samples; "
          "random initial q, q'")
    print(f"  timing: {args.repeats} runs per contender, interleaved, after a "
          f"{WARMUP_STEPS:,}-step warm-up; seconds")
    print()


def print_timings(timings: list[Timing]) -> None:
    print(f"{'contender':<34} {'best':>7} {'median':>7} {'CPU':>7}   wall-clock runs")
    for t in timings:
        runs = ", ".join(f"{s * t.scale:.2f}" for s in t.seconds)
        note = f"   (measured on 1/{t.scale:g} of the steps, scaled)" if t.scale > 1 else ""
        print(f"{t.label:<34} {t.best:>7.2f} {t.median:>7.2f} {t.best_cpu:>7.2f}   "
              f"{runs}{note}")
    print("  best, median: wall-clock s; CPU: least process CPU time (user + system, all "
          "threads) of the runs")
    print()


def print_diffs(ms: ModalSet, table: dict[str, dict[str, np.ndarray]]) -> None:
    print("Agreement: per mode max_k |a - b| / max_k |b|, worst mode of each band")
    bands = band_masks(ms)
    print(f"{'a vs b':<22} {'':>4} " + " ".join(f"{label:>14}" for label, _ in bands)
          + f" {'all':>9} {'worst at':>10}")
    for pair, d in table.items():
        for name in QUANTITIES:
            row = d[name]
            worst = int(np.argmax(row))
            cells = " ".join(f"{sci(float(np.max(row[m]))):>14}" for _, m in bands)
            print(f"{pair:<22} {name:>4} {cells} {sci(float(row.max())):>9} "
                  f"{ms.freq[worst]:>7.3g} Hz")
    print()


def print_coefficients(ms: ModalSet, errors: dict[str, np.ndarray]) -> None:
    print("One-step coefficients (Phi, g_s, g_e) vs an 80-bit Taylor series of the same "
          "exponential:")
    print("max relative error per band")
    bands = band_masks(ms)
    print(f"{'':<22} {'':>4} " + " ".join(f"{label:>14}" for label, _ in bands))
    for name, e in errors.items():
        cells = " ".join(f"{sci(float(np.max(e[m]))):>14}" for _, m in bands)
        print(f"{name:<22} {'':>4} {cells}")
    lowest = int(np.flatnonzero(ms.freq > 0)[0])
    print(f"  (lowest elastic mode {ms.freq[lowest]:g} Hz, omega dt = "
          f"{ms.omega[lowest] * ms.dt:.2e})")
    print()


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def print_targets(t: dict[str, Timing], table: dict[str, dict[str, np.ndarray]]) -> None:
    print("Targets (issue 4)")
    for layout in ("C", "F"):
        ours, su = t[f"ours {layout}"], t[f"SolveUnc {layout}"]
        print(f"{verdict(ours.best <= su.best)}  at least as fast as SolveUnc, {layout}-ordered "
              f"force, wall clock: {su.best / ours.best:.2f}x ({ours.best:.2f} s vs "
              f"{su.best:.2f} s, best of runs; medians {ours.median:.2f} vs {su.median:.2f} s)")
        print(f"{verdict(ours.best_cpu <= su.best_cpu)}  at least as fast as SolveUnc, "
              f"{layout}-ordered force, CPU time: {su.best_cpu / ours.best_cpu:.2f}x "
              f"({ours.best_cpu:.2f} s vs {su.best_cpu:.2f} s)")
    for pair in ("ours vs SolveUnc", "ours vs lsim"):
        if pair in table:
            worst = max(float(v.max()) for v in table[pair].values())
            print(f"{verdict(worst <= TARGET_REL)}  agreement {pair} <= {TARGET_REL:g} "
                  f"relative (q, q', q'', worst mode): {worst:.1e}")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_transient",
                                description=__doc__.split("\n")[0])
    p.add_argument("--modes", type=int, default=N_MODES, help="number of modes (default 100)")
    p.add_argument("--steps", type=int, default=N_STEPS, help="time steps (default 10^6)")
    p.add_argument("--repeats", type=int, default=3, help="timed runs per contender")
    p.add_argument("--points-per-cycle", type=float, default=POINTS_PER_CYCLE,
                   help="samples per period of the highest mode (default 20)")
    p.add_argument("--seed", type=int, default=1, help="seed of the random force")
    p.add_argument("--lsim-steps", type=int, default=None,
                   help="run lsim on the first N steps only and scale (default: all)")
    p.add_argument("--lsim-repeats", type=int, default=1, help="timed lsim runs")
    p.add_argument("--no-lsim", action="store_true", help="leave scipy.signal.lsim out")
    args = p.parse_args(argv)
    if args.modes < 2 or args.steps < 2 or args.repeats < 1:
        p.error("need --modes >= 2, --steps >= 2, --repeats >= 1")

    ms = modal_set(args.modes, args.points_per_cycle)
    header(args, ms)
    force, q0, v0 = load_case(ms, args.steps, args.seed)
    force_f = np.asfortranarray(force)
    # A mode above the Nyquist frequency would be a set-up error of this benchmark.
    warnings.filterwarnings("error", category=CoarseStepWarning)

    print("  warming up ...", file=sys.stderr, flush=True)
    short = force[:, :WARMUP_STEPS]
    run_ours(ms, short, q0, v0)
    run_solveunc(ms, short, q0, v0)
    if not args.no_lsim:
        run_lsim(ms, np.ascontiguousarray(short.T), q0, v0)
    del short

    contenders: dict[str, Callable[[], Result]] = {
        "ours C": lambda: run_ours(ms, force, q0, v0),
        "ours F": lambda: run_ours(ms, force_f, q0, v0),
        "SolveUnc F": lambda: run_solveunc(ms, force_f, q0, v0),
        "SolveUnc C": lambda: run_solveunc(ms, force, q0, v0),
    }
    timings = {k: Timing(k) for k in contenders}
    kept: dict[str, Result] = {}
    table: dict[str, dict[str, np.ndarray]] = {}
    for rep in range(args.repeats):
        for name, fn in contenders.items():
            print(f"  run {rep + 1}/{args.repeats}: {name} ...", file=sys.stderr, flush=True)
            wall, cpu, result = timed(fn)
            timings[name].add(wall, cpu)
            if rep == args.repeats - 1:
                # Keep one result of each solver; the other layout must give the same.
                if name == "ours C":
                    kept["ours"] = result
                elif name == "ours F":
                    table["ours F vs ours C"] = diffs(result, kept["ours"])
                elif name == "SolveUnc F":
                    kept["SolveUnc"] = result
                    table["ours vs SolveUnc"] = diffs(kept["ours"], result)
                else:
                    table["SolveUnc C vs F"] = diffs(result, kept["SolveUnc"])
            del result
            gc.collect()

    if not args.no_lsim:
        n_lsim = min(args.lsim_steps or args.steps, args.steps)
        force_tm = force_f[:, :n_lsim].T       # time-major, C-contiguous for the full record
        del force, force_f, contenders
        gc.collect()
        lsim_t = Timing("lsim", scale=args.steps / n_lsim)
        for rep in range(args.lsim_repeats):
            print(f"  lsim run {rep + 1}/{args.lsim_repeats} ({n_lsim:,} steps) ...",
                  file=sys.stderr, flush=True)
            wall, cpu, lsim_result = timed(lambda: run_lsim(ms, force_tm, q0, v0))
            lsim_t.add(wall, cpu)
        table["ours vs lsim"] = diffs(kept["ours"], lsim_result)
        table["SolveUnc vs lsim"] = diffs(kept["SolveUnc"], lsim_result)
        del lsim_result
        gc.collect()
        timings["lsim"] = lsim_t

    labels = {"ours C": "ours, C-ordered force",
              "ours F": "ours, F-ordered force",
              "SolveUnc C": "SolveUnc, C-ordered force",
              "SolveUnc F": "SolveUnc, F-ordered force",
              "lsim": "scipy.signal.lsim"}
    for k, t in timings.items():
        t.label = labels[k]
    print_timings(list(timings.values()))
    best_ours = min(timings["ours C"].best, timings["ours F"].best)
    print("Ratios (best wall-clock and least CPU time of the runs; > 1: ours faster)")
    for k in ("SolveUnc C", "SolveUnc F", "lsim"):
        if k in timings:
            same = "ours C" if k == "lsim" else f"ours {k[-1]}"
            ratio = timings[k].best / timings[same].best
            ratio_cpu = timings[k].best_cpu / timings[same].best_cpu
            print(f"  {labels[k]:<27} / {labels[same]:<22} {ratio:6.2f}x  (CPU {ratio_cpu:.2f}x)")
    if "lsim" in timings:
        print(f"  (lsim / fastest ours: {timings['lsim'].best / best_ours:.1f}x)")
    print()
    print_diffs(ms, table)
    print_coefficients(ms, coefficient_errors(ms))
    print_targets(timings, table)
    print(f"(1-minute load average at end {os.getloadavg()[0]:.2f}, this run's own ~1 "
          "included)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

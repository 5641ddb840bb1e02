"""Benchmark: full double-sum random response, 30 modes, 200 stations.

Ours (`loads.response.random_response.modal_covariance`, "full": the modal covariance on the
resonance-clustered Gauss grid, then ``R C R^T`` per station) side by side with what a
user would write in plain numpy: the response PSD ``|sum_n R_n H_n W_n|^2 P`` of every
station on a uniform frequency grid, integrated with ``np.trapezoid``. The uniform grid is
refined (doubling) until its error is no larger than ours, so both reach the same
accuracy; the errors are against a converged reference (our grid at 16 Gauss points per
interval, checked against the finest uniform grid). Best of 5 after a warm-up; the
script prints, it never asserts.

Two inputs: the ground-wind lift PSD of the default vehicle at 26.8 m/s (a Gaussian
band: negligible above ~6 Hz, so the uniform grid can stop there) and a Dryden gust PSD
at 300 m/s (slow ``omega^-2`` decay: the uniform grid must reach far above the modes).

Run from the repository root: ``python -m benchmarks.bench_random``.
"""

from __future__ import annotations

import time

import numpy as np

from loads.analyses.ground_wind import analyse
from loads.environment.spectra import GustSpectrum, InputPSD
from loads.environment.wind import WindProfile
from loads.response.random_response import frequency_grid, modal_covariance
from loads.vehicle import default_vehicle

N_MODES, N_STATIONS, ZETA = 30, 200, 0.01


def problem() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, InputPSD]:
    """30 launcher modes of the default vehicle, their fully correlated ground-wind
    generalized forces, and deflection recovery at 200 stations (node shapes linearly
    interpolated)."""
    v = default_vehicle()
    cfg = v.configuration("launcher")
    modes = cfg.modes(N_MODES)
    # the seed's uniform 60 mph wind (Fig. 17), the old default profile of ``analyse``
    wind = WindProfile.uniform(v.units.seed_wind_speed)
    res = analyse(cfg, modes, v.launcher.base, v.launcher.height,  # type: ignore[union-attr]
                  wind, v.units)
    x = np.linspace(modes.x[0], modes.x[-1], N_STATIONS)
    R = np.column_stack([np.interp(x, modes.x, modes.deflection[:, n])
                         for n in range(modes.n)])
    return modes.omega, np.full(modes.n, ZETA), res.load.modal_force, R, res.lift_psd


def ours(w, z, W, R, psd, order=8) -> np.ndarray:
    grid = frequency_grid(w, z, psd.features, order=order)
    return modal_covariance(w, z, np.outer(W, W), psd, "full", grid=grid).mean_square(R)[0]


def plain_numpy(w, z, W, R, psd, omega_max: float, n: int) -> np.ndarray:
    """Trapezoid over a uniform grid of ``n`` points on [0, omega_max], in chunks of
    4096 frequencies (13 MB of complex response per chunk at 200 stations)."""
    omega = np.linspace(0.0, omega_max, n)
    wt = np.full(n, omega[1] - omega[0])
    wt[[0, -1]] *= 0.5  # trapezoid weights
    total = np.zeros(R.shape[0])
    for i in range(0, n, 4096):
        o = omega[i:i + 4096]
        H = 1.0 / (w**2 - o[:, None] ** 2 + 2j * z * w * o[:, None])  # (f, modes)
        r = (H * W) @ R.T                                              # (f, stations)
        total += (wt[i:i + 4096] * psd(o)) @ (np.abs(r) ** 2)
    return total


def best_of(f, repeats: int = 5) -> float:
    f()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def case(name: str, w, z, W, R, psd: InputPSD, omega_max: float) -> None:
    ref = ours(w, z, W, R, psd, order=16)
    ours_ms = ours(w, z, W, R, psd)
    err_ours = float(np.max(np.abs(ours_ms / ref - 1)))
    n = 1025
    while True:
        plain = plain_numpy(w, z, W, R, psd, omega_max, n)
        err_plain = float(np.max(np.abs(plain / ref - 1)))
        # same accuracy as ours (floor 1e-10: round-off of long sums); cap 2^21 points
        if err_plain <= max(err_ours, 1e-10) or n > 2_000_000:
            break
        n = 2 * n - 1
    n_ours = frequency_grid(w, z, psd.features)[0].size
    t_ours = best_of(lambda: ours(w, z, W, R, psd))
    t_plain = best_of(lambda: plain_numpy(w, z, W, R, psd, omega_max, n))
    print(f"\n{name}")
    print(f"  {'':28} {'points':>9} {'time (ms)':>10} {'max rel error':>14}")
    print(f"  {'ours (clustered, full)':28} {n_ours:9d} {1e3 * t_ours:10.2f} {err_ours:14.2e}")
    print(f"  {'plain numpy (uniform)':28} {n:9d} {1e3 * t_plain:10.2f} {err_plain:14.2e}")
    print(f"  ratio plain / ours: {t_plain / t_ours:.1f}x; uniform grid to "
          f"{omega_max / (2 * np.pi):.4g} Hz")
    fine = plain_numpy(w, z, W, R, psd, omega_max, 2 * n - 1)
    print("  reference check: twice finer uniform grid vs reference "
          f"{np.max(np.abs(fine / ref - 1)):.1e}")


def main() -> None:
    w, z, W, R, lift = problem()
    print(f"{N_MODES} launcher modes ({w[0] / 2 / np.pi:.3g}-{w[-1] / 2 / np.pi:.4g} Hz), "
          f"zeta {ZETA}, {N_STATIONS} stations, full double sum")
    # the Gaussian band is below 1e-30 of its peak past its centre + 8.5 half-widths
    c, h = lift.features[0]
    case("ground-wind lift PSD, 26.8 m/s", w, z, W, R, lift, c + 9 * h)
    gust = GustSpectrum("dryden", 1.0, 533.4).temporal(300.0)
    # Dryden decays as omega^-2 and |H|^2 as omega^-4 above the top mode: the uniform
    # grid stops at 10x the top mode (the tail beyond is ~1e-13 of the total)
    case("Dryden gust PSD, 300 m/s", w, z, W, R, gust, 10 * w.max())


if __name__ == "__main__":
    main()

"""Ground winds (seed 001 section 5.1): the Fig. 17-like table of the default vehicle, the
three random-response methods compared, the white-noise closed form, and a Monte-Carlo
time-domain check of the full double-sum integration."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

from fem.transient import solve_modal
from loads.analyses.ground_wind import analyse, resultant_vs_speed
from loads.environment.spectra import GustSpectrum, InputPSD, StrouhalSpectrum, white_noise
from loads.environment.wind import WindProfile
from loads.response.open_loop_gust import open_loop_gust
from loads.response.random_response import (
    modal_covariance,
    response_psd,
    sample_history,
    transfer,
)
from loads.vehicle import default_vehicle
from validation.report import Check, Section, markdown_table, save

# A three-mode test system: modes 1 and 2 12% apart, so their cross terms matter at
# zeta = 0.04 (half-power bands overlap), mode 3 well separated.
MC_OMEGA = 2 * np.pi * np.array([1.0, 1.12, 2.5])
MC_ZETA = np.full(3, 0.04)
MC_FORCE = np.array([1.0, -0.8, 0.5])           # W_n: fully correlated load
MC_RECOVERY = np.array([[1.0, 1.0, 1.0],        # responses r = R q
                        [1.0, -1.0, 0.5],
                        [0.3, 1.0, -1.0]])
# Shedding band centred at 1.06 Hz (S0 0.3 at U/d = 10.6/3), wide (B 0.3): covers modes 1-2.
MC_PSD = StrouhalSpectrum(rms=1.0, strouhal=0.3, bandwidth=0.3).psd(10.6, 3.0)


@dataclass(frozen=True)
class MonteCarlo:
    """Mean squares of ``MC_RECOVERY @ q``: sample estimate, full and diagonal
    integrations, and the standard error of the estimate (one record)."""

    estimate: np.ndarray
    full: np.ndarray
    diagonal: np.ndarray
    std_error: np.ndarray
    duration: float
    dt: float
    periodic: np.ndarray


def monte_carlo(duration: float, dt: float, seed: int, psd: InputPSD = MC_PSD) -> MonteCarlo:
    """Simulate the test system under a Gaussian sample of ``psd`` and compare.

    The force history is the periodic sample of :func:`sample_history` (period
    ``duration``); the exact modal solver (exact for the linear interpolation of the
    samples) runs over two periods and the second is averaged, so the start-up transient
    has decayed by ``exp(-zeta w T)`` < 1e-100. Over one period the estimate
    ``sum_k (a_k^2 + b_k^2) / 2`` of the mean square has variance ``sum_k g_k^2``
    exactly, ``g_k = S_r(w_k) dw`` the response PSD at the sample frequencies.
    """
    rng = np.random.default_rng(seed)
    n = int(round(duration / dt))
    x, w_k = sample_history(psd, n, dt, rng)
    force = MC_FORCE[:, None] * np.concatenate([x, x])[None, :]
    res = solve_modal(MC_OMEGA, MC_ZETA, force, dt)
    r = MC_RECOVERY @ res.q[:, n:]
    estimate = np.mean(r**2, axis=1)
    G = np.outer(MC_FORCE, MC_FORCE)
    full = modal_covariance(MC_OMEGA, MC_ZETA, G, psd, "full").mean_square(MC_RECOVERY)[0]
    diag = modal_covariance(MC_OMEGA, MC_ZETA, G, psd, "diagonal").mean_square(MC_RECOVERY)[0]
    dw = w_k[1]
    g = response_psd(w_k[1:], MC_OMEGA, MC_ZETA, G, psd, MC_RECOVERY) * dw
    # the same record's exact periodic response, in the frequency domain (trigonometric
    # interpolation of the samples instead of the solver's linear one)
    qf = np.fft.rfft(x)[:, None] * transfer(w_k, MC_OMEGA, MC_ZETA) * MC_FORCE
    periodic = np.mean((MC_RECOVERY @ np.fft.irfft(qf, n, axis=0).T) ** 2, axis=1)
    return MonteCarlo(estimate, full, diag, np.sqrt(np.sum(g**2, axis=0)), n * dt, dt,
                      periodic)


def miles_error_single(zetas: np.ndarray) -> np.ndarray:
    """Relative error of Miles vs full, one 1-Hz mode under a smooth band (S0 0.25 at
    U/d 5, B 0.5: the PSD varies on a scale of ~0.6 Hz): the frozen-P error is O(zeta)."""
    psd = StrouhalSpectrum(rms=1.0, strouhal=0.25, bandwidth=0.5).psd(10.0, 2.0)
    w = np.array([2 * np.pi])
    out = []
    for z in zetas:
        full = modal_covariance(w, np.array([z]), np.eye(1), psd, "full").c0[0, 0]
        miles = modal_covariance(w, np.array([z]), np.eye(1), psd, "miles").c0[0, 0]
        out.append(abs(miles / full - 1))
    return np.array(out)


def cqc_coefficient(zeta: float, r: float) -> float:
    """Der Kiureghian's (1981) correlation of two equally damped modal displacements under
    white noise (exact), ``r = w_2 / w_1`` (REFERENCES.md, Shock response spectra)."""
    return 8 * zeta**2 * (1 + r) * r**1.5 / ((1 - r**2) ** 2 + 4 * zeta**2 * r * (1 + r) ** 2)


def two_mode_white(zeta: float, separation: float) -> tuple[float, float, float]:
    """Two modes 1 and ``1 + separation`` Hz, white noise, response ``q_1 - q_2``:
    ``(full, miles, closed form)`` mean squares. Miles drops the cross term only (white
    noise makes each diagonal term exact); the closed form is
    ``s1^2 + s2^2 - 2 rho s1 s2`` with ``s_n^2 = pi P / (4 zeta w_n^3)``."""
    w = 2 * np.pi * np.array([1.0, 1.0 + separation])
    z, G, R, P = np.full(2, zeta), np.ones((2, 2)), np.array([1.0, -1.0]), 1.0
    full = modal_covariance(w, z, G, white_noise(P), "full").mean_square(R)[0]
    miles = modal_covariance(w, z, G, white_noise(P), "miles").mean_square(R)[0]
    s = np.sqrt(np.pi * P / (4 * zeta * w**3))
    exact = s[0] ** 2 + s[1] ** 2 - 2 * cqc_coefficient(zeta, w[1] / w[0]) * s[0] * s[1]
    return float(full), float(miles), float(exact)


def gust_table() -> tuple[list[list[str]], Check]:
    """rms bending moment of the free-free default vehicle at t = 60 s in a random gust
    (its max-q flight condition: 350 m/s, 0.44 kg/m^3; sigma_w 3 m/s), four variants."""
    v = default_vehicle()
    cond = v.flight_condition()
    cfg = v.configuration("flight", cond.time)
    modes = cfg.modes(8)  # 8 elastic modes and the rigid pair
    rows = [["gust PSD", "nose-to-tail lag", "max rms moment (kN m)", "at x (m)",
             "rms moment at x = 18 m (kN m)"]]
    out = None
    for g in (GustSpectrum("dryden", 3.0, 533.4), GustSpectrum("von_karman", 3.0, 762.0)):
        for lag in (True, False):
            r = open_loop_gust(cfg.model, modes, cfg.thrust_station, cond, g, 0.01, lag)
            e = np.unravel_index(int(np.argmax(r.rms_moment)), r.rms_moment.shape)
            i18 = int(np.argmin(np.abs(r.element_x[:, 1] - 18.0)))
            rows.append([f"{g.kind}, L {g.scale_length:g} m", "yes" if lag else "no",
                         f"{r.rms_moment[e] / 1e3:.2f}", f"{r.element_x[e]:.2f}",
                         f"{r.rms_moment[i18, 1] / 1e3:.2f}"])
            out = r
    assert out is not None
    check = Check("gust: slender-body normal force on the Gauss points vs 2 q S_max",
                  out.normal_force_total, 2 * cond.dynamic_pressure * np.pi * 3.0**2 / 4,
                  2e-3, "Gauss rule on the stepwise dS/dx (steps inside elements)")
    return rows, check


def run(fast: bool = False, figures: Path | None = None) -> Section:
    checks: list[Check] = []
    v = default_vehicle()
    cfg = v.configuration("launcher")
    modes = cfg.modes(12)
    lx, lh = v.launcher.base, v.launcher.height  # type: ignore[union-attr]
    prof = WindProfile.uniform(v.units.seed_wind_speed)
    res = {m: analyse(cfg, modes, lx, lh, prof, v.units, method=m)
           for m in ("full", "diagonal", "miles")}
    full = res["full"]

    rows = [["x (m)", "from base (m)", "M_DS (kN m)", "3 M_OD", "3 M_OL", "M_R"]]
    for row in full.table():
        rows.append([f"{row.station:.2f}", f"{row.distance_from_base:.2f}",
                     f"{row.steady_drag / 1e3:.2f}", f"{row.oscillatory_drag / 1e3:.2f}",
                     f"{row.oscillatory_lift / 1e3:.2f}", f"{row.resultant / 1e3:.2f}"])
    table = markdown_table(rows)

    meth = [["method", "base rms lift moment (kN m)", "base rms drag moment (kN m)",
             "vs full (lift)", "vs full (drag)"]]
    for m, r in res.items():
        sl, sd = r.lift.rms_moment[-1, 1], r.drag.rms_moment[-1, 1]
        meth.append([m, f"{sl / 1e3:.3f}", f"{sd / 1e3:.3f}",
                     f"{sl / full.lift.rms_moment[-1, 1]:.3f}",
                     f"{sd / full.drag.rms_moment[-1, 1]:.3f}"])
    meth_table = markdown_table(meth)

    # Steady drag through the modes (P concentrated at omega = 0): mode-displacement sum
    # of the base moment vs the static solve; 12 modes converge to ~5e-4 (measured: 30
    # modes 7e-5), the residual being the element fixed-end terms of mode displacement.
    W = full.load.modal_force
    m_modal = float((modes.moment[-1, 1] * W / modes.omega**2).sum()) * 0.55
    checks.append(Check("steady base moment: modal sum (12 modes) vs static solve", m_modal,
                        float(full.steady.moment[-1, 1]), 2e-3,
                        "mode-displacement truncation at 12 modes (measured 5e-4)"))

    # White noise on one mode: int_0^inf |H|^2 d omega = pi / (4 zeta w^3), exact.
    wn, zn, P = 2 * np.pi * 1.3, 0.01, 2.5
    c = modal_covariance(np.array([wn]), np.array([zn]), np.eye(1), white_noise(P), "full")
    checks.append(Check("white noise, one mode: full integration vs pi P / (4 zeta w^3)",
                        float(c.c0[0, 0]), np.pi * P / (4 * zn * wn**3), 1e-10,
                        "quadrature of the clustered grid (measured 2e-13)"))

    zetas = np.array([0.04, 0.02, 0.01, 0.005, 0.0025])
    err = miles_error_single(zetas)
    slope = float(np.polyfit(np.log(zetas), np.log(err), 1)[0])
    checks.append(Check("Miles vs full, one mode, smooth PSD: error slope vs zeta", slope,
                        1.0, 0.05, "Miles' frozen-P error is O(zeta) (measured 1.004)",
                        kind="abs"))
    sep = np.array([0.05, 0.1, 0.2, 0.4, 0.8])
    two = [two_mode_white(0.01, x) for x in sep]
    err_sep = np.array([abs(m / f - 1) for f, m, _ in two])
    for x, (f, _, e) in zip(sep, two):
        checks.append(Check(f"two modes {x:g} apart, white noise: full vs CQC closed form",
                            f, e, 1e-9, "quadrature of the clustered grid"))
    err_z2 = np.array([abs(two_mode_white(z, 0.3)[1] / two_mode_white(z, 0.3)[0] - 1)
                       for z in zetas])

    mc = monte_carlo(4000.0 if fast else 20000.0, 0.01, seed=20261214)
    for i in range(3):
        checks.append(Check(f"Monte-Carlo r{i + 1}: modal solver vs exact periodic response "
                            "of the same record", float(mc.estimate[i]),
                            float(mc.periodic[i]), 4e-3,
                            "linear interpolation of the force samples attenuates power by "
                            "(omega dt)^2 / 6: 4e-3 at 2.5 Hz (measured ~8e-4)"))
    mc_rows = [["response", "Monte-Carlo", "full", "diagonal", "std error", "MC / full - 1",
                "diagonal / full - 1"]]
    for i in range(3):
        mc_rows.append([f"r{i + 1}", f"{mc.estimate[i]:.5g}", f"{mc.full[i]:.5g}",
                        f"{mc.diagonal[i]:.5g}", f"{mc.std_error[i] / mc.full[i]:.3f}",
                        f"{mc.estimate[i] / mc.full[i] - 1:+.4f}",
                        f"{mc.diagonal[i] / mc.full[i] - 1:+.4f}"])
        checks.append(Check(f"Monte-Carlo mean square r{i + 1} vs full double sum",
                            float(mc.estimate[i]), float(mc.full[i]),
                            float(4 * mc.std_error[i] / mc.full[i]),
                            "4 standard errors of one record's estimate (exact variance "
                            "sum g_k^2 of the periodic Gaussian sample)"))

    # fast: every 3 m/s (still hits the 11 m/s resonance of bending mode 1)
    gust_rows, gust_check = gust_table()
    checks.append(gust_check)

    sweep = resultant_vs_speed(v, np.arange(2.0, 50.5, 3.0 if fast else 1.0))
    fig = Figure(figsize=(14, 4))
    ax = fig.subplots(1, 3)
    x = full.base_station - full.element_x.ravel()
    for y, lab in ((full.steady_moment, "steady drag"), (full.drag_peak, "3 sigma drag"),
                   (full.lift_peak, "3 sigma lift"), (full.resultant, "resultant")):
        ax[0].plot(x, y.ravel() / 1e3, label=lab)
    ax[0].set_xlabel("distance from base (m)")
    ax[0].set_ylabel("moment (kN m)")
    ax[0].set_title("default vehicle, uniform 26.8 m/s", fontsize=9)
    ax[0].legend(fontsize=8)
    for y, lab in ((sweep.steady_drag, "steady"), (sweep.oscillatory_drag, "3 sigma drag"),
                   (sweep.oscillatory_lift, "3 sigma lift"), (sweep.resultant, "resultant")):
        ax[1].plot(sweep.speed, y / 1e3, label=lab)
    ax[1].set_xlabel("wind speed (m/s)")
    ax[1].set_ylabel("base moment (kN m)")
    ax[1].legend(fontsize=8)
    ax[2].loglog(zetas, err, "o-", label="one mode, smooth PSD (O(zeta))")
    ax[2].loglog(zetas, err_z2, "s-", label="two modes 30% apart, white (cross term)")
    ax[2].set_xlabel("zeta")
    ax[2].xaxis.set_minor_formatter(NullFormatter())
    ax[2].set_ylabel("|Miles / full - 1|")
    ax[2].legend(fontsize=7)
    for a in ax:
        a.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig_path = save(fig, "ground_winds", figures)

    i = int(np.argmax(sweep.oscillatory_lift / sweep.steady_drag))
    sep_rows = [["separation (f2/f1 - 1)"] + [f"{s:g}" for s in sep],
                ["Miles error at zeta 0.01"] + [f"{e:.3e}" for e in err_sep]]
    text = f"""
Default vehicle on its launcher, uniform 60-mph (26.8 m/s) wind, steady C_DS 0.55,
lift C_L rms 0.1 at S = 0.27 (Roshko, Re = 5.5e6), drag C_D' rms 0.03 at S = 0.54, Gaussian
band B = 0.2, fully correlated load (seed eq. 34), zeta = 0.01 on 12 launcher modes
(slosh 0.49-0.56 Hz, bending 0.99, 3.79, 8.2 Hz ...). Moments by seed eq. 46 with 3 sigma.

**Finding.** On this vehicle the shedding band at 26.8 m/s (lift 2.41 Hz, drag 4.83 Hz)
falls between the first (0.99 Hz) and second (3.79 Hz) bending modes, so the oscillatory
lift is only {full.lift_peak[-1, 1] / full.steady_moment[-1, 1]:.2f} of the steady-drag
base moment, not the several times of seed Fig. 17 (63.5 / 15.1 = 4.2 at its base). The
seed's proportions appear where the shedding frequency meets the first bending mode: the
3-sigma lift reaches {sweep.oscillatory_lift[i] / sweep.steady_drag[i]:.1f} times the
steady moment at {sweep.speed[i]:g} m/s (S_1 = f_1 d / U = 0.27).

{table}

Methods (eq. 40 full double sum, eq. 41 diagonal, eq. 42 Miles), base moment at 26.8 m/s:
off resonance the input is far from flat across the modes and Miles misses the
quasi-static response to the shedding band.

{meth_table}

Miles' error: O(zeta) from freezing P at each resonance (one mode, smooth band; fitted
slope {slope:.3f}), plus the dropped cross terms, which for white noise are exactly the CQC
correlation (O(zeta^2) for separated modes) and fall as the modes separate
(q_1 - q_2, zeta 0.01):

{markdown_table(sep_rows)}

Monte-Carlo: three-mode system (1, 1.12, 2.5 Hz, zeta 0.04), Gaussian periodic sample of a
shedding PSD, {mc.duration:g} s at dt {mc.dt:g} s, exact modal solver; modes 1 and 2
overlap, so the diagonal approximation is visibly off for r2 while the full double sum
matches the simulation within its standard error. The solver's response also matches the
exact periodic (frequency-domain) response of the same record to 8e-4, the attenuation of
the linear interpolation between force samples. (The synthesis is unbiased: over 200
further seeds the per-record mean square sum_k g_k (A_k^2 + B_k^2) / 2 of a 20,000 s record
averages -0.05% +- 0.1% from the full double sum.)

{markdown_table(mc_rows)}

In-flight random gust (loads.response.open_loop_gust): free-free vehicle at t = 60 s
(350 m/s, q = 27 kPa, sigma_w = 3 m/s), slender-body running load 2 q dS/dx on the nose,
8 elastic modes at zeta 0.01, full double sum with the frequency-dependent generalized
forces of the nose-to-tail gust penetration. No rigid-body response and no control (see
loads.response.open_loop_gust): an estimate of the elastic gust loads only, until the
coupled in-flight analysis exists.

{markdown_table(gust_rows)}
"""
    return Section(title="Ground winds: vortex-shedding random response (seed 001 sec. 5.1)",
                   text=text, checks=tuple(checks), figures=(fig_path,))

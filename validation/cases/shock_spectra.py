"""Shock response spectra against closed forms, and the modal shock bounds of seed 001
sec. 5.4 against exact modal time histories (the measured conservatism).

The references here are independent of :mod:`loads.response.shock_spectra`: the
response of the
oscillator to a piecewise-linear base acceleration is written as a sum of closed-form
step and ramp responses (one per sample, superposed), evaluated on a fine time grid
and polished by ``scipy.optimize.minimize_scalar``; no recursive filter, no state
recovery. Continuous pulses use their own closed-form responses.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from scipy.optimize import minimize_scalar

from loads.environment.ground_shock import GroundRecord, half_sine, study_records
from loads.response import shock_bounds as sb
from loads.response import shock_spectra as shock
from loads.vehicle import Vehicle, default_vehicle
from validation.report import Check, Section, markdown_table, save

PULSE_DURATION, RATE, Q = 0.011, 10_000.0, 10.0
# Reference grid: 40 points per sample step, then a bounded scalar polish to 1e-14 s
# (the grid alone misses a crest by ~(w h / 80)^2 / 2 = 1.2e-4 at 2 kHz).
_GRID_PER_STEP = 40
#: The shock analysis's default ground shock (ShockOptions, with the default vehicle's
#: [analysis.shock] sample rate): a 0.5 g, 50 ms half-sine at 2000 samples/s.
PULSE_G, PULSE_S, PULSE_RATE = 0.5, 0.050, 2000.0


@dataclass(frozen=True)
class ReferencePeaks:
    """Peaks of the closed-form response (all >= 0): primary during the record,
    residual after it."""

    primary_positive: float
    primary_negative: float
    residual_positive: float
    residual_negative: float

    @property
    def maximax(self) -> float:
        return max(self.primary_positive, self.primary_negative,
                   self.residual_positive, self.residual_negative)

    def parts(self) -> np.ndarray:
        return np.array([self.primary_positive, self.primary_negative,
                         self.residual_positive, self.residual_negative])


def half_sine_samples(rate: float = RATE, duration: float = PULSE_DURATION,
                      amplitude: float = 1.0) -> np.ndarray:
    """Samples ``amplitude sin(pi t / duration)`` at ``t = k / rate``, ``0 <= t <= duration``
    (the last sample on the pulse's end when ``duration * rate`` is an integer)."""
    n = int(round(duration * rate))
    t = np.arange(n + 1) / rate
    return amplitude * np.sin(np.pi * t / duration)


def ramp_response(a: np.ndarray, rate: float, f: float, zeta: float, kind: str):
    """``t -> y(t)``: exact response to the samples ``a`` taken linear in between and
    zero after the last one, as a superposition of step and ramp responses.

    ``kind``: ``"relative_displacement"`` or ``"absolute_acceleration"``.
    """
    h = 1.0 / rate
    t_k = np.arange(a.size) * h
    slopes = np.diff(a) / h
    kinks = np.concatenate([[slopes[0]], np.diff(slopes), [-slopes[-1]]])
    steps = np.zeros(a.size)
    steps[0] += a[0]
    steps[-1] -= a[-1]
    w = 2 * np.pi * f
    s, wd = zeta * w, w * np.sqrt(1 - zeta**2)
    A = 2 * zeta / w**3
    B = (s * A - 1 / w**2) / wd

    def y(t):
        tau = np.atleast_1d(np.asarray(t, float))[:, None] - t_k[None, :]
        on = tau > 0
        tau = np.where(on, tau, 0.0)
        e, co, si = np.exp(-s * tau), np.cos(wd * tau), np.sin(wd * tau)
        # q'' + 2 zeta w q' + w^2 q = -r(t): unit ramp r = t, unit step r = 1.
        q_ramp = -(tau / w**2 - 2 * zeta / w**3 + e * (A * co + B * si))
        q_step = -(1 / w**2 - e * (co / w**2 + s / (w**2 * wd) * si))
        q_step_rate = -e * si / wd
        q = (q_ramp * on) @ kinks + (q_step * on) @ steps
        if kind == "relative_displacement":
            return q
        qd = (q_step * on) @ kinks + (q_step_rate * on) @ steps
        return -(2 * zeta * w * qd + w**2 * q)

    return y


def ramp_reference(a: np.ndarray, rate: float, f: float, zeta: float,
                   kind: str = "absolute_acceleration") -> ReferencePeaks:
    """Closed-form peaks of the response to the sampled record ``a`` (linear between
    samples, zero after), found on a fine grid and polished."""
    y = ramp_response(a, rate, f, zeta, kind)
    t_end = (a.size - 1) / rate
    period = 2 * np.pi / (2 * np.pi * f * np.sqrt(1 - zeta**2))
    primary = np.linspace(0.0, t_end, _GRID_PER_STEP * (a.size - 1) + 1)
    # The free vibration's first two extrema lie within one damped period of the end.
    residual = np.linspace(t_end, t_end + 1.3 * period, 4001)
    return ReferencePeaks(*_grid_peaks(y, primary), *_grid_peaks(y, residual))


def _grid_peaks(y, grid: np.ndarray) -> tuple[float, float]:
    values = y(grid)
    out = []
    for sign in (1.0, -1.0):
        j = int(np.argmax(sign * values))
        best = sign * values[j]
        lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, grid.size - 1)]
        r = minimize_scalar(lambda t, sign=sign: -sign * y(t)[0], bounds=(lo, hi),
                            method="bounded", options={"xatol": 1e-14})
        out.append(max(best, -float(r.fun), 0.0))
    return out[0], out[1]


def spectrum_accuracy(n_freq: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Frequencies, our maximax and the reference maximax for the issue's case (1 g,
    11 ms half-sine at 10 kHz, Q = 10, 1 Hz - 2 kHz), absolute acceleration."""
    a = half_sine_samples()
    f = np.geomspace(1.0, 2000.0, n_freq)
    ours = shock.srs(a, RATE, f, Q=Q)
    ref = np.array([ramp_reference(a, RATE, fi, 1 / (2 * Q)).maximax for fi in f])
    return f, ours.maximax, ref


def sawtooth_error() -> float:
    """Largest relative error of the undamped terminal-peak sawtooth spectrum (primary
    and residual) against its continuous closed form (exact: a ramp is linear)."""
    T, A = 0.010, 1.0
    a = A * np.arange(101) / 100
    f = np.geomspace(2.0, 3000.0, 30)
    s = shock.srs(a, RATE, f, zeta=0.0)
    th = 2 * np.pi * f * T
    prim = A * (1 - np.sin(th) / th)
    res = A * np.hypot(1 - np.sin(th) / th, (1 - np.cos(th)) / th)
    return float(max(np.max(np.abs(s.primary_positive / prim - 1)),
                     np.max(np.abs(s.residual / res - 1))))


def half_sine_convergence() -> tuple[list[float], list[float]]:
    """Residual of the continuous undamped half-sine against the sampled one, rates
    2-16 kHz: errors (max over 3 frequencies) and their log2 slopes."""
    f = np.array([7.0, 33.0, 120.0])
    w, Om = 2 * np.pi * f, np.pi / PULSE_DURATION
    exact = 2 * Om * w * np.abs(np.cos(w * PULSE_DURATION / 2)) / np.abs(w**2 - Om**2)
    errors = []
    for rate in (2000.0, 4000.0, 8000.0, 16000.0):
        s = shock.srs(half_sine_samples(rate), rate, f, zeta=0.0)
        errors.append(float(np.max(np.abs(s.residual / exact - 1))))
    return errors, list(-np.diff(np.log2(errors)))


def pyyeti_errors(f: np.ndarray, ref: np.ndarray) -> dict[str, float]:
    """pyyeti's maximax error on the issue's case, if pyyeti is installed."""
    try:
        from pyyeti import srs as ysrs
    except ImportError:
        return {}
    a = half_sine_samples()
    out = {}
    for name, kw in (("defaults (ppc=12, lanczos)", {}),
                     ("ppc=50, fft", {"ppc": 50, "rolloff": "fft"})):
        y = ysrs.srs(a, RATE, f, Q, time="total", parallel="no", **kw)
        out[name] = float(np.max(np.abs(y / ref - 1)))
    return out


@dataclass(frozen=True)
class NewmarkComparison:
    """Peak moments (N m, per element end) and nose deflection (m) of the launcher
    under the default pulse: modal history vs a direct Newmark integration."""

    modal_moment: np.ndarray
    direct_moment: np.ndarray
    elastic_moment: np.ndarray  # direct, section loads from k_e u alone
    modal_nose: float
    direct_nose: float

    def worst(self, moment: np.ndarray) -> float:
        """Largest relative difference to the modal moment where it carries at least
        10 % of its maximum (smaller ones sit near moment nodes)."""
        big = self.modal_moment >= 0.1 * self.modal_moment.max()
        return float(np.max(np.abs(moment[big] / self.modal_moment[big] - 1)))


def default_pulse(vehicle: Vehicle) -> GroundRecord:
    """The default ground shock (:data:`PULSE_G` g, :data:`PULSE_S` s, :data:`PULSE_RATE`
    samples/s) in ``vehicle``'s gravity."""
    return half_sine(PULSE_G, PULSE_S, PULSE_RATE, vehicle.gravity)


def newmark_comparison(rate: float = 10_000.0, duration: float = 0.6) -> NewmarkComparison:
    """The full launcher model ``M u'' + C u' + K u = -M r z''`` (``C``: the damping of
    the 12 kept modes) by :func:`fem.newmark`, section loads from the element end forces
    ``k_e u + m_e (u'' + r z'')``, against :func:`loads.response.shock_bounds.exact_peaks`."""
    from beams.assembly import assemble_model
    from beams.axial import axial_state
    from beams.conventions import section_loads
    from fem import newmark

    vehicle = default_vehicle()
    cfg = vehicle.configuration("launcher", 0.0)
    modes = cfg.modes(12)
    gamma = sb.base_participation(cfg.model, modes, (cfg.thrust_station,))
    asm = assemble_model(cfg.model, (cfg.thrust_station,))
    ax = axial_state(asm, asm.rhoA, cfg.axial_acceleration,
                     cfg.thrust_station, follower=False)
    K = (asm.stiffness + asm.supports.ground_stiffness(asm.n_dof) + ax.stiffness).toarray()
    M = asm.mass.toarray()
    r = asm.rigid_body[:, 0]
    MX = M @ modes.vectors
    C = MX @ np.diag(2 * sb.DEFAULT_ZETA * modes.omega) @ MX.T
    rec = default_pulse(vehicle)
    t = np.arange(int(duration * rate) + 1) / rate
    a = np.interp(t, np.arange(rec.acceleration.size) / rec.sample_rate, rec.acceleration,
                  right=0.0)
    direct = newmark(M, C, K, -(M @ r)[:, None] * a[None, :], 1 / rate)
    d = direct.x[asm.mesh.element_dofs]
    dd = (direct.xdd + r[:, None] * a[None, :])[asm.mesh.element_dofs]
    k_el = asm.k_element + ax.k_element
    elastic = np.einsum("eij,ejt->eit", k_el, d)
    full = elastic + np.einsum("eij,ejt->eit", asm.m_element, dd)
    exact = sb.exact_peaks(modes, gamma, rec.acceleration, rec.sample_rate,
                           ring_down=duration - rec.duration)
    return NewmarkComparison(
        modal_moment=exact.moment,
        direct_moment=np.abs(section_loads(full)[0]).max(axis=2),
        elastic_moment=np.abs(section_loads(elastic)[0]).max(axis=2),
        modal_nose=float(exact.deflection[0]),
        direct_nose=float(np.abs(direct.x[asm.mesh.node_dofs("u")[0]]).max()),
    )


def conservatism_study(fast: bool):
    vehicle = default_vehicle()
    cfg = vehicle.configuration("launcher", 0.0)
    modes = cfg.modes(12)
    gamma = sb.base_participation(cfg.model, modes, (cfg.thrust_station,))
    results = [sb.conservatism(modes, gamma, rec)
               for rec in study_records(vehicle.gravity, fast)]
    return modes, results


def run(fast: bool = False, figures: Path | None = None) -> Section:
    with warnings.catch_warnings():
        # these records are the case's inputs as sampled (linear between samples, which
        # the spectra read exactly); the under-sampling warning is about band-limited
        # signals and says nothing about them
        warnings.simplefilter("ignore", shock.UndersampledWarning)
        f, ours, ref = spectrum_accuracy(12 if fast else 60)
        saw = sawtooth_error()
        conv, slopes = half_sine_convergence()
        modes, results = conservatism_study(fast)
    err = np.abs(ours / ref - 1)
    peers = pyyeti_errors(f, ref)
    nm = newmark_comparison()

    checks = [
        Check("half-sine 1 g 11 ms @ 10 kHz, Q=10: max rel. error vs closed form, 1 Hz-2 kHz",
              float(err.max()), 0.0, 1e-5, "issue 6 target; reference: sum of ramp "
              "responses of the sampled pulse, no filter", kind="abs"),
        Check("terminal-peak sawtooth, undamped: primary and residual vs closed form",
              saw, 0.0, 1e-9, "a ramp is exactly linear between samples: round-off only "
              "(filter ~eps/(w h)^2 at 2 Hz)", kind="abs"),
        Check("half-sine residual vs continuous closed form: convergence slope (min)",
              min(slopes), 2.0, 0.1, "linear interpolation of a smooth pulse: O(h^2)",
              kind="abs"),
    ]
    checks += [
        Check("modal moment history vs direct Newmark of the full model (max rel. diff)",
              nm.worst(nm.direct_moment), 0.0, 1e-3, "Newmark period error (w h)^2/12 = "
              "1.3e-4 at 62 Hz, 12-mode truncation, peak sampling", kind="abs"),
        Check("modal vs direct Newmark: nose deflection", nm.modal_nose, nm.direct_nose,
              1e-3, "same"),
    ]
    rows = [["record", "max M exact (MN m) at x", "ABS", "SRSS", "NRL", "CQC",
             "ABS range (M >= 25 % of max)", "nose ABS", "nose SRSS", "nose NRL"]]
    for c, _, _ in results:
        checks.append(Check(f"ABS bound >= exact peak moment, {c.record}",
                            min(c.moment_ratio_range[0][0], c.moment_ratio[0]), 1.0, 1e-9,
                            "seed eq. 66 is an upper bound", kind="min"))
        lo, hi = c.moment_ratio_range[0]
        rows.append([c.record, f"{c.exact_moment / 1e6:.3f} at {c.moment_station:g} m",
                     *(f"{r:.3f}" for r in c.moment_ratio), f"{lo:.3f}-{hi:.3f}",
                     *(f"{r:.3f}" for r in c.nose_ratio[:3])])
    acc_rows = [["f (Hz)", "ours", "closed form", "rel. error"]]
    for i in np.unique(np.linspace(0, f.size - 1, 8).round().astype(int)):
        acc_rows.append([f"{f[i]:.4g}", f"{ours[i]:.10f}", f"{ref[i]:.10f}",
                         f"{err[i]:.1e}"])
    conv_rows = [["rate (kHz)", "2", "4", "8", "16"],
                 ["max residual error", *(f"{e:.2e}" for e in conv)]]
    peer_rows = [["implementation", "max rel. error of maximax, same case"],
                 ["loads.response.shock_spectra.srs", f"{err.max():.1e}"]]
    peer_rows += [[f"pyyeti 1.4.7 srs, {k}", f"{v:.1e}"] for k, v in peers.items()]

    by_family: dict[str, list[float]] = {}
    for c, _, _ in results:
        by_family.setdefault(c.family, []).append(c.moment_ratio[0])
    summary = "; ".join(f"{fam}: ABS/exact {min(v):.2f}-{max(v):.2f}"
                        for fam, v in by_family.items())
    ratio = np.array([c.moment_ratio for c, _, _ in results])  # (records, methods)
    abs_lo, srss_lo, nrl_lo, cqc_lo = ratio.min(axis=0)
    abs_hi, srss_hi, nrl_hi, cqc_hi = ratio.max(axis=0)
    figs = (save(_figure_spectrum(f, ours, ref), "shock_spectra", figures),
            save(_figure_bounds(results[0]), "shock_bounds", figures))
    nm_full, nm_el = nm.worst(nm.direct_moment), nm.worst(nm.elastic_moment)
    n_slosh, n_bend = modes.kind.count("slosh"), modes.kind.count("bending")
    mass_pct = 100 * modes.effective_mass[:, 0].sum() / modes.participating_mass[0]
    c0, b0, e0 = results[0]
    i = np.unravel_index(np.argmax(e0.moment), e0.moment.shape)
    share = np.abs(b0.modal_moment[i])
    order = np.argsort(share)[::-1][:3]
    top_modes = ", ".join(f"{k + 1} ({modes.kind[k]}, {modes.frequency[k]:.2f} Hz, "
                          f"{share[k] / 1e6:.2f} MN m)" for k in order)
    rho = sb.cqc_correlation(modes.omega, np.full(modes.n, sb.DEFAULT_ZETA))
    rho_max = float(np.max(np.delete(rho[order[0]], order[0])))
    text = f"""
**Shock response spectra** (`loads.response.shock_spectra.srs`): ramp-invariant recursive filters
(Smallwood) per frequency, with the true peak located inside each sampling step from the
closed-form response to the linear-between-samples input, and the residual peak from
the closed-form free vibration after the record. References are independent of the
filter: the response to the sampled record written as a superposition of closed-form
step and ramp responses, evaluated on a 40-per-step grid and polished by
`minimize_scalar`; and the continuous closed forms of the terminal-peak sawtooth
(undamped: primary `A (1 - sin th / th)`, residual
`A sqrt((1 - sin th/th)^2 + ((1 - cos th)/th)^2)`, `th = w T`) and of the half-sine
(undamped residual `2 Omega w |cos(w T/2)| / |w^2 - Omega^2|`, approached like h^2).

**Ground-shock bounds** (`loads.response.shock_bounds`, seed 001 sec. 5.4): the default vehicle
on its launcher at lift-off, 12 modes ({n_slosh} slosh, {n_bend} bending; {mass_pct:.1f} % of
the mass), zeta =
0.02 in every mode, lateral ground acceleration. Participation factors Gamma_n =
phi_n^T M r (seed eq. 65), modal peaks Gamma_n SD(f_n) m_n(x), combined by the absolute
sum (seed eq. 66), SRSS, NRL and CQC, against the exact modal time history of the same
modes (`fem.solve_modal`, exact for the piecewise-linear input, sampled at 100 points
per period of the highest mode; ring-down 3 periods of the lowest, lengthened until
a decay bound on every mode shows that the free vibration cannot beat the peak found).
Ratios are estimate / exact at the station of the largest exact moment
(x = {c0.moment_station:g} m for the first record), with the range of the ABS ratio
over all element ends carrying at least a quarter of that moment. Records: half-sines
(0.5 g, 20-500 ms), sums of six seeded decaying sinusoids (0.4-12 Hz, 0.3 g), and
seeded Kanai-Tajimi filtered noise under a Jennings envelope (earthquake-like, 0.3 g,
20 s).

**Moment recovery.** The modal moment history (mode displacement with the element-force
modal moments of `Modes`) matches a direct Newmark integration of the full
model, whose section loads come from the element end forces `k_e u + m_e u''_abs`, to
{nm_full:.1e} along the vehicle (element ends with >= 10 % of the peak); the
stiffness-only recovery `k_e u` of the same Newmark run differs from it by
{nm_el:.1e}, so the element-force modal moments are the consistent ones.

**Finding**: {summary}. Over all records ABS/exact at the support is
{abs_lo:.2f}-{abs_hi:.2f}, SRSS {srss_lo:.2f}-{srss_hi:.2f}, NRL {nrl_lo:.2f}-{nrl_hi:.2f},
CQC {cqc_lo:.2f}-{cqc_hi:.2f}. The seed's "not more than 15 percent conservative for
earthquake or ground shock inputs" does **not** hold for this vehicle: the largest
modal peaks of the support moment under the first record come from modes {top_modes},
comparable in size and not simultaneous, so their absolute sum overestimates the peak.
SRSS and CQC fall *below* the exact peak for most records: they are estimates, not
bounds. CQC stays close to SRSS here: at 2 % damping the largest correlation of the
dominant mode with any other kept mode is {rho_max:.2f}.
"""
    return Section("Shock spectra and ground-shock bounds (seed 001 sec. 5.4)", text,
                   tuple(checks),
                   (markdown_table(acc_rows), markdown_table(conv_rows),
                    markdown_table(peer_rows), markdown_table(rows)), figs)


def _figure_spectrum(f, ours, ref) -> Figure:
    fig = Figure(figsize=(10, 3.8))
    axes = fig.subplots(1, 2)
    axes[0].loglog(f, ours, "k", lw=1.5, label="loads.response.shock_spectra.srs (maximax)")
    axes[0].loglog(f, ref, "o", color="C1", ms=3, mfc="none", label="closed form")
    axes[0].set_ylabel("absolute acceleration (g)")
    axes[0].set_title("1 g 11 ms half-sine, 10 kHz, Q = 10", fontsize=9)
    axes[1].loglog(f, np.maximum(np.abs(ours / ref - 1), 1e-17), "k.-", lw=0.8)
    axes[1].axhline(1e-5, color="C3", lw=1, ls="--", label="target 1e-5")
    axes[1].set_ylabel("relative error")
    for ax in axes:
        ax.set_xlabel("natural frequency (Hz)")
        ax.grid(which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _figure_bounds(result) -> Figure:
    c, bounds, exact = result
    x = bounds.element_x[:, 1]
    fig = Figure(figsize=(7.5, 3.8))
    ax = fig.subplots()
    ax.plot(x, exact.moment[:, 1] / 1e6, "k", lw=2.2, label="exact modal history")
    for m, style in zip(sb.METHODS, ("-", "--", "-.", ":")):
        ax.plot(x, bounds.moment.method(m)[:, 1] / 1e6, style, lw=1.2, label=m.upper())
    ax.set_xlabel("station x from nose (m)")
    ax.set_ylabel("peak bending moment (MN m)")
    ax.set_title(f"GTS-2 on the launcher, {c.record}", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig

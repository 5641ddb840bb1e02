"""In-flight coupled dynamics of the default vehicle at max q (seed 001 secs. 3-4):
stability table, 1-cosine gust response by mode acceleration, rms gust loads, and a
limit cycle from negative hydraulic damping (Fig. 12's moment ratio)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from loads.environment.gusts import discrete_gust
from loads.environment.spectra import GustSpectrum
from loads.flight.actuator import RateDamping
from loads.flight.model import FlightModel, build, flight_model
from loads.flight.response import gust_response, limit_cycle, random_gust_loads
from loads.flight.stability import stability
from loads.vehicle import Vehicle, default_vehicle
from validation.report import Check, Section, markdown_table, save

#: The discrete gust (the default vehicle's [analysis.flight]: 9 m/s, 60 m 1-cosine) and
#: the output step of its time responses (1/79 of the first bending period at max q).
GUST_SHAPE, GUST_AMPLITUDE, GUST_LENGTH, GUST_DT = "1-cosine", 9.0, 60.0, 0.002
#: Continuous turbulence: Dryden, sigma 3 m/s, L 533.4 m (1750 ft).
TURBULENCE = GustSpectrum("dryden", sigma=3.0, scale_length=533.4)
#: Limit-cycle example: a softer servo (engine resonance on the actuator near the first
#: bending mode, as in the seed's case) whose linear design is stable, with the damping
#: law of loads.flight.actuator.RateDamping (threshold at half the gust's peak engine rate).
#: The default vehicle's [control.actuator] with these values replaced:
LC_ACTUATOR = dict(loop_gain=15.0, stiffness=8.0e6, fluid_volume=4.0e-3)
LC_DAMPING = 9.0e4
LC_RECOVERY = 0.2
#: Fin-stabilized variant of the open-loop check: last bay flared to this diameter (m),
#: and the factor the elastic modes are stiffened by (slosh springs by its 1.5 power).
FLARE_DIAMETER, STIFFEN = 6.0, 1e4
#: Stations of the moment table (m): equipment bay, separation plane, gyro, stage-1
#: intertank, stage-1 LOX tank.
STATIONS = (4.25, 11.0, 15.0, 19.5, 25.0)


def run(fast: bool = False, figures: Path | None = None) -> Section:
    vehicle = default_vehicle()
    fm = flight_model(vehicle, n_modes=10, stations=STATIONS)
    tab = stability(fm)
    gust = _gust(fm)
    rnd = random_gust_loads(fm, TURBULENCE)
    checks = [_rigid_check(fm), _open_loop_check(vehicle), Check(
        "closed loop stable: min over poles of -Re s (1/s)",
        float(-max(p.s.real for p in tab.poles)), 0.0, 0.0,
        "every closed-loop pole in the left half-plane", kind="min")]
    bands = {b.band: b for b in tab.margins}
    checks.append(Check("bending loop gain-stabilized: minus the peak loop gain (dB), "
                        "at least 6 dB",
                        -bands["bending"].peak_gain_db, 6.0, 0.0,
                        "6 dB: the usual minimum gain margin of a gain-stabilized mode",
                        kind="min"))
    notes = []
    figs = [save(_gust_figure(gust), "flight_gust", figures)]
    rows = [["station x (m)", "peak M_T (kN m)", "peak M_R", "peak M_F", "rms, Dryden 3 m/s"]]
    for x in STATIONS:
        rows.append([f"{x:g}", f"{np.abs(gust.at(x)).max() / 1e3:.1f}",
                     f"{np.abs(gust.at(x, 'moment_static')).max() / 1e3:.1f}",
                     f"{np.abs(gust.at(x, 'moment_dynamic')).max() / 1e3:.1f}",
                     f"{_rms_at(rnd, x) / 1e3:.1f}"])
    tables = [_pole_table(tab), _margin_table(tab), markdown_table(rows)]
    if not fast:
        checks += [_axial_check(vehicle), _ma_md_check(vehicle),
                   _rms_convergence_check(vehicle, rnd)]
        lc, lc_checks, lc_table, lc_fig = _limit_cycle(vehicle)
        checks += lc_checks
        tables.append(lc_table)
        figs.append(save(lc_fig, "flight_limit_cycle", figures))
        notes.append(f"Limit cycle: {lc.frequency_hz:.2f} Hz against the first bending "
                     f"mode at {lc.first_bending_hz:.2f} Hz; engine-rate amplitude "
                     f"{lc.rate_amplitude:.4f} rad/s (negative equivalent damping between "
                     f"{lc.describing_band[0]:.4f} and {lc.describing_band[1]:.4f} rad/s).")
    ctl = vehicle.control
    assert ctl is not None  # the default vehicle has its [control]
    text = f"""
The coupled linear model of `loads.flight` (rigid pitch and drift, 4 slosh and 6 bending
modes with the engine clamped, swiveling engines with eq 23, hydraulic servo with valve
lag and oil compressibility, gyros at x = {ctl.gyro_station:g} m, K_theta =
{ctl.attitude_gain:g}, K_R = {ctl.rate_gain:g} s, second-order low-pass
compensation) of the default vehicle at max q (t = 60 s, 350 m/s, q =
{fm.condition.dynamic_pressure / 1e3:.2f} kPa). The airframe is statically unstable
(mu_alpha = {fm.mu_alpha:.3f} 1/s^2: slender-body lift on the nose only). Tables: the
closed-loop poles (each labelled by the uncoupled pole it grew from), the margins of the
loop broken at the actuator command per band (python-control crossings; a phase margin is
python-control's 180 deg + phase at the crossing, wrapped: its magnitude is the distance
to -1), and the bending moments of a 9 m/s, 60 m 1-cosine gust (mode acceleration: M_T =
M_R + M_F, seed eq 24) with the rms moments in Dryden turbulence (sigma 3 m/s, L 533 m)
through the closed loop, integrated up to the highest mode kept.
The gust's length makes its duration (0.17 s) close to the first bending period, so the
dynamic moment M_F is of the order of the pseudostatic M_R here, unlike the seed's
triangular-gust example (M_F < 5 % of M_R), where the gust was long.
A fin-stabilized variant (no autopilot, fixed nozzles, the last bay flared to
{FLARE_DIAMETER:g} m so that the centre of pressure lies aft of the CG) is checked as an
open-loop model: with its elastic modes made {STIFFEN:g} times stiffer, its rigid poles
are the hand-derived short period's (weathercock pair and the drift root near T/(MV)).
"""
    return Section("In-flight coupled dynamics and gust loads (seed secs. 3-4, Figs. 10-14)",
                   text, tuple(checks), tuple(tables), tuple(figs), tuple(notes))


def _gust(fm: FlightModel, duration: float = 4.0):
    """Closed-loop response to the discrete gust (GUST_*), ``duration`` s."""
    return gust_response(fm, GUST_SHAPE, GUST_AMPLITUDE, GUST_LENGTH, duration, GUST_DT)


def _rigid_check(fm) -> Check:
    """The uncontrolled rigid partition against the closed-form cubic."""
    Mz, Kz, Cz = (a[:2, :2] for a in (fm.mass_matrix, fm.stiffness, fm.damping))
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(Mz, Kz), -np.linalg.solve(Mz, Cz)]])
    got = float(np.max(np.linalg.eigvals(A).real))
    MV = fm.mass * fm.condition.velocity
    want = float(np.max(np.roots([1.0, fm.normal_force / MV, -fm.mu_alpha,
                                  fm.mu_alpha * fm.thrust / MV]).real))
    return Check("divergence root of the uncontrolled rigid vehicle (1/s) vs the cubic "
                 "s^3 + N/(MV) s^2 - mu_a s + mu_a T/(MV)", got, want, 1e-9,
                 "round-off of a 4x4 eigenproblem")


def hand_rigid_roots(model, thrust: float, cond) -> tuple[np.ndarray, float, float]:
    r"""Rigid short period with aerodynamics and thrust, derived by hand.

    Translation ``y`` of the CG and pitch ``theta`` about it, the normal force
    ``N_alpha alpha_T`` at the centre of pressure, ``alpha_T = -theta - y'/V``, the
    thrust ``T`` along the body axis (its lateral component ``-T theta``; through the CG,
    no moment):

        M y''     = N alpha_T - T theta
        I theta'' = N (x_cp - x_cg) alpha_T

    With ``v = y'``, ``mu = N (x_cg - x_cp) / I``, ``a = N / (M V)``, ``b = T / (M V)``:
    ``det [[M s + N/V, N + T], [N (x_cp - x_cg) / V, I s^2 + N (x_cp - x_cg)]] = 0``
    gives ``s^3 + a s^2 - mu s + mu b = 0``.

    ``N`` and ``x_cp`` from the outer mould line by hand: the running load
    ``2 q dS/dx`` is constant between the profile's breaks (nose tip, bay mid-stations;
    :mod:`loads.environment.aerodynamics`), so ``N = 2 q S_end`` (telescoping) and ``x_cp
    = sum_k dS_k (x_k + x_k+1) / 2 / S_end``; ``M``, ``I``, ``x_cg`` of the stick model.
    """
    p = model.mass_properties()
    st = np.asarray(model.stations, float)
    xs = np.concatenate([[st[0]], 0.5 * (st[:-1] + st[1:])])
    S = np.pi * np.concatenate([[0.0], model.diameter]) ** 2 / 4
    N = 2 * cond.dynamic_pressure * S[-1]
    x_cp = float(np.sum(np.diff(S) * 0.5 * (xs[:-1] + xs[1:])) / S[-1])
    mu = N * (p.cg - x_cp) / p.pitch_inertia
    MV = p.mass * cond.velocity
    return np.roots([1.0, N / MV, -mu, mu * thrust / MV]), mu, x_cp


def _open_loop_check(vehicle: Vehicle) -> Check:
    """The fin-stabilized variant (no autopilot, fixed nozzles, the last bay flared to
    6 m: the flare's slender-body lift stands for fins) with its elastic modes made very
    stiff: the open-loop weathercock pole against the hand-derived rigid short period
    (translation and pitch about the CG, ``N_alpha alpha_T`` at the centre of pressure,
    ``alpha_T = -theta - y'/V``, thrust along the axis):
    ``s^3 + N/(M V) s^2 - mu_a s + mu_a T/(M V) = 0``, ``N = 2 q S_end`` and ``x_cp`` from
    the outer mould line by hand (running load constant between the profile breaks)."""
    d = np.array(vehicle.table.diameter)
    d[-1] = FLARE_DIAMETER
    fin = replace(vehicle, control=None, table=replace(vehicle.table, diameter=d),
                  stages=tuple(replace(s, nozzle="fixed") for s in vehicle.stages))
    cond = fin.flight_condition()
    cfg = fin.configuration("flight", cond.time)
    k = STIFFEN
    model = replace(cfg.model, EI=cfg.model.EI * k, KAG=cfg.model.KAG * k,
                    joints=tuple(replace(j, stiffness=j.stiffness * k)
                                 for j in cfg.model.joints),
                    slosh=tuple(replace(s, stiffness=s.stiffness * k**1.5)
                                for s in cfg.model.slosh))
    T = fin.phase(cond.time).thrust
    m = build(model, T, cfg.thrust_station, cond, None, n_modes=4)
    want, _, _ = hand_rigid_roots(model, T, cond)
    got = np.linalg.eigvals(m.A)
    err = max(float(np.min(np.abs(got - s)) / abs(s)) for s in want)
    return Check("fin-stabilized open loop, elastic modes stiffened: rigid poles (weathercock "
                 "pair, drift) vs the hand-derived short period, max abs(s - s_hand) / "
                 "abs(s_hand)", err, 0.0, 1e-5, "residual coupling to the modes above "
                 "3000 rad/s, O((abs(s)/w_1)^2) times the coupling ratios (seen 6e-7)",
                 kind="abs")


def _axial_check(vehicle) -> Check:
    """Free-free first bending frequency with the follower thrust vs without axial load."""
    cfg = vehicle.configuration("flight", 60.0)
    with_ax = cfg.modes(8)
    without = cfg.model.modes(8, axial_acceleration=0.0)
    b = [i for i, k in enumerate(without.kind) if k == "bending"][0]
    return Check("first bending: frequency without axial load / with follower thrust",
                 float(without.frequency[b] / with_ax.frequency[b]), 1.0, 0.02,
                 "the coupled model drops the axial load from the modes; seed Fig. 4 "
                 "quotes ~1 % in free flight")


def _rms_convergence_check(vehicle, rnd) -> Check:
    fine = random_gust_loads(flight_model(vehicle, n_modes=20, stations=STATIONS), TURBULENCE)
    return Check("peak rms gust moment (Dryden), 10 modes / 20 modes",
                 float(rnd.rms_moment.max() / fine.rms_moment.max()), 1.0, 1e-2,
                 "integrated up to the highest mode kept (loads.flight.response): the "
                 "answer must not depend on the truncation")


def _ma_md_check(vehicle) -> Check:
    # on the lumped liquid, as the seed's truncation claims elsewhere: the distributed
    # liquid leaves 2.5e-3 above mode 40 (validation case "Distributed vs lumped liquid")
    m = flight_model(replace(vehicle, liquid="lumped"), n_modes=40)
    r = _gust(m, duration=1.0)
    x = 19.5
    ma, md = r.at(x), r.at(x, "moment_displacement")
    return Check("gust moment at x = 19.5 m, 40 modes, liquid lumped: max abs(M_MA - M_MD) / "
                 "max abs(M_MA)",
                 float(np.abs(ma - md).max() / np.abs(ma).max()), 0.0, 1e-3,
                 "mode displacement converges to mode acceleration as modes are added; "
                 "what is left is the static response of the modes above the 40th",
                 kind="abs")


def _limit_cycle(vehicle: Vehicle):
    base = vehicle.control
    assert base is not None  # the default vehicle has its [control]
    ctrl = replace(base, actuator=replace(base.actuator, **LC_ACTUATOR),
                   engine_damping=LC_DAMPING)
    fm = flight_model(vehicle, control=ctrl, n_modes=10)
    t = np.arange(0.0, 8.0, GUST_DT)
    ag = discrete_gust(GUST_SHAPE, GUST_AMPLITUDE, GUST_LENGTH, fm.condition.velocity, t)
    lin = _gust(fm, duration=8.0)
    law = RateDamping(LC_DAMPING, rate=0.5 * float(np.abs(lin.delta_rate).max()),
                      recovery=LC_RECOVERY)
    lc = limit_cycle(fm, law, ag, t)
    checks = [Check("limit-cycle frequency / first bending frequency", lc.frequency_hz
                    / lc.first_bending_hz, 1.0, 0.1,
                    "seed sec. 4.1: the limit cycle was near the first bending frequency")]
    rows = [["x / L", "M_LC / M_D"]]
    L = fm.system.modes.x[-1]
    xs = lc.element_x[:, 0]
    for f in np.linspace(0.0, 0.9, 10):
        e = int(np.argmin(np.abs(xs - f * L)))
        rows.append([f"{xs[e] / L:.2f}", f"{lc.ratio[e, 0]:.3f}"])
    return lc, checks, markdown_table(rows), _lc_figure(lc, L)


def _rms_at(rnd, x: float) -> float:
    e = int(np.argmin(np.abs(rnd.element_x[:, 0] - x)))
    return float(rnd.rms_moment[e, 0])


def _pole_table(tab) -> str:
    rows = [["pole", "Re s (1/s)", "Im s (rad/s)", "f (Hz)", "damping"]]
    for p in tab.poles:
        rows.append([p.label, f"{p.s.real:.4f}", f"{p.s.imag:.4f}", f"{p.frequency_hz:.3f}",
                     f"{p.damping:.4f}"])
    return markdown_table(rows)


def _margin_table(tab) -> str:
    rows = [["band", "stabilized", "peak dB", "gain margins dB @ rad/s",
             "phase margins deg @ rad/s"]]
    for m in tab.margins:
        gm = ", ".join(f"{g:.1f} @ {w:.2f}" for g, w in zip(m.gain_margins_db,
                                                           m.phase_crossings)) or "-"
        pm = ", ".join(f"{p:.1f} @ {w:.2f}" for p, w in zip(m.phase_margins_deg,
                                                           m.gain_crossings)) or "-"
        rows.append([m.band, m.stabilization, f"{m.peak_gain_db:.1f}", gm, pm])
    return markdown_table(rows)


def _gust_figure(g) -> Figure:
    fig = Figure(figsize=(6.4, 5.4))
    ax = fig.subplots(2, 1, sharex=True)
    ax[0].plot(g.t, np.degrees(g.alpha_g), label="alpha_g")
    ax[0].plot(g.t, np.degrees(g.alpha_T), label="alpha_T")
    ax[0].plot(g.t, np.degrees(g.delta), label="delta")
    ax[0].set_ylabel("deg")
    ax[0].legend(fontsize=7)
    x = 15.0
    ax[1].plot(g.t, g.at(x, "moment_static") / 1e3, label="M_R")
    ax[1].plot(g.t, g.at(x, "moment_dynamic") / 1e3, label="M_F")
    ax[1].plot(g.t, g.at(x) / 1e3, "k", lw=1, label="M_T")
    ax[1].set_ylabel(f"kN m at x = {x:g} m")
    ax[1].set_xlabel("t (s)")
    ax[1].legend(fontsize=7)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("1-cosine gust at max q (cf. seed Figs. 13-14)", fontsize=9)
    fig.tight_layout()
    return fig


def _lc_figure(lc, L) -> Figure:
    fig = Figure(figsize=(6.4, 5.4))
    ax = fig.subplots(2, 1)
    ax[0].plot(lc.t, lc.delta_rate)
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("engine rate (rad/s)")
    ax[1].plot(lc.element_x[:, 0] / L, lc.ratio[:, 0])
    ax[1].set_xlabel("x / L")
    ax[1].set_ylabel("M_LC / M_D")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(f"limit cycle {lc.frequency_hz:.2f} Hz (first bending "
                 f"{lc.first_bending_hz:.2f} Hz; cf. seed Fig. 12)", fontsize=9)
    fig.tight_layout()
    return fig

"""Presenting the in-flight analysis: stability and margins tables, gust peaks, CSVs and
figures (seed 001 Figs. 10-14)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fem.export import write_table_csv
from loads.analyses.flight import FlightResult
from loads.flight.response import GustTimeResponse
from loads.report import figures
from loads.report.output import Column, Output, Table


def flight_output(res: FlightResult, out: Path) -> Output:
    """Write ``flight_poles.csv`` and, with a gust response, ``flight_gust_peaks.csv``,
    ``flight_gust.csv`` and ``flight_gust.png`` under ``out``; ``flight_loop.png`` for a
    closed loop, ``flight_airframe.csv`` (per-mode coupled damping) for an open loop.
    The tables: the closed-loop poles and loop margins of a controlled vehicle, or the
    open-loop poles and the airframe's stability, with one line saying which and why."""
    u, m, g, st = res.units, res.model, res.gust, res.stability
    out = Path(out)
    files = [write_table_csv(out / "flight_poles.csv", [
        {"label": p.label, "real": p.s.real, "imag": p.s.imag,
         "frequency_hz": p.frequency_hz, "damping": p.damping} for p in st.poles])]
    figs: list[figures.SavedFigure] = []
    if g is not None:
        files += _gust_csvs(res, g, out)
        figs.append(_gust_png(res, g, out / "flight_gust.png"))
    poles = Table(
        f"{m.loop}-loop poles ({m.label}): " + ("STABLE" if st.stable else "UNSTABLE"),
        (Column("label"), Column("Re s", "1/s", ".4f"), Column("Im s", "rad/s", ".4f"),
         Column("f", "Hz", ".3f"), Column("zeta", "", ".4f")),
        tuple((p.label, p.s.real, p.s.imag, p.frequency_hz, p.damping) for p in st.poles),
        note="WARNING: the compensation G_c has a right-half-plane pole"
        if st.compensation_unstable else "")
    if st.airframe is None:
        figs.append(_loop_png(res, out / "flight_loop.png"))
        second = _margin_table(res)
    else:
        second = _airframe_table(res)
        files.append(write_table_csv(out / "flight_airframe.csv", [
            {"mode": r.label, "kind": r.kind, "uncoupled_hz": r.uncoupled_hz,
             "frequency_hz": r.frequency_hz, "structural_damping": r.zeta,
             "damping": r.damping, "aero_damping": r.aero_damping,
             "unstable": r.unstable} for r in st.airframe.modes]))
    files += [f.path for f in figs]
    data = {"vehicle": res.vehicle, "units": {"moment": u.label("moment"), "station": u.length,
                                              "velocity": u.label("velocity")},
            **st.as_json(),
            "gust": {"shape": res.options.gust, "amplitude": res.gust_amplitude,
                     "length": res.gust_length},
            "skipped": res.skipped, "gust_peaks": [vars(r) for r in res.rows()]}
    if g is not None:
        data["peak_alpha_T_deg"] = float(np.degrees(np.abs(g.alpha_T).max()))
        data["peak_engine_angle_deg"] = float(np.degrees(np.abs(g.delta).max()))
    return Output(f"{res.vehicle} -- in flight, {m.label}", _summary(res),
                  (poles, second), _notes(res), tuple(figs), tuple(files), data)


def _gust_csvs(res: FlightResult, g: GustTimeResponse, out: Path) -> list[Path]:
    u, M = res.units, res.units.tag("moment")
    L = u.tag("length")
    station = _station(res)
    peaks = write_table_csv(out / "flight_gust_peaks.csv", [
        {f"station_{L}": r.station, f"peak_total_{M}": r.total,
         f"peak_pseudostatic_{M}": r.pseudostatic, f"peak_dynamic_{M}": r.dynamic,
         f"rms_random_{M}": r.rms_random} for r in res.rows()])
    N = g.q.shape[0]
    hist = [{"t_s": float(t), "alpha_g_rad": float(a), "alpha_T_rad": float(b),
             "delta_rad": float(c), f"M_R_{M}": float(d), f"M_F_{M}": float(e),
             f"M_T_{M}": float(f), **{f"q{i + 1}_dd": float(q[i]) for i in range(N)}}
            for t, a, b, c, d, e, f, q in zip(
                g.t, g.alpha_g, g.alpha_T, g.delta, g.at(station, "moment_static"),
                g.at(station, "moment_dynamic"), g.at(station), g.qdd.T)]
    return [peaks, write_table_csv(out / "flight_gust.csv", hist)]


def _station(res: FlightResult) -> float:
    if res.station is None:
        raise AssertionError("a flight result with a gust response has its station")
    return res.station


def _margin_table(res: FlightResult) -> Table:
    st = res.stability
    return Table(
        f"loop broken at the actuator command ({st.open_loop_unstable} open-loop "
        "right-half-plane pole(s))",
        (Column("band"), Column("stabilized"), Column("peak |L|", "dB", ".1f"),
         Column("GM @ rad/s", "dB"), Column("PM @ rad/s", "deg")),
        tuple((b.band, b.stabilization, b.peak_gain_db,
               ", ".join(f"{x:.1f}@{w:.2f}" for x, w in zip(b.gain_margins_db,
                                                            b.phase_crossings)) or "-",
               ", ".join(f"{x:.1f}@{w:.2f}" for x, w in zip(b.phase_margins_deg,
                                                            b.gain_crossings)) or "-")
              for b in st.margins))


def _airframe_table(res: FlightResult) -> Table:
    air = res.stability.airframe
    if air is None:
        raise AssertionError("an open-loop stability table has its airframe")
    flagged = air.unstable_modes
    return Table(
        "elastic modes with the aerodynamic and thrust coupling (open loop): "
        + (f"{len(flagged)} UNSTABLE (aeroelastic divergence/flutter)" if flagged
           else "every mode damped"),
        (Column("mode"), Column("f uncoupled", "Hz", ".3f"), Column("f coupled", "Hz", ".3f"),
         Column("zeta structural", "", ".4f"), Column("zeta coupled", "", ".5f"),
         Column("aero zeta", "", ".5f"), Column("stability")),
        tuple((r.label, r.uncoupled_hz, r.frequency_hz, r.zeta, r.damping, r.aero_damping,
               "UNSTABLE" if r.unstable else "damped") for r in air.modes))


def _summary(res: FlightResult) -> tuple[str, ...]:
    u, m, st = res.units, res.model, res.stability
    c = m.condition
    V, dens = u.label("velocity"), u.label("density")
    qd, qu = u.scaled("force", c.dynamic_pressure)
    td, tu = figures.scale_of(u, "force", m.thrust)
    lines = [
        f"{m.loop} loop: {m.note}",
        f"{c.label()}: V = {c.velocity:.5g} {V}, rho = {c.density:.4g} {dens}, q = "
        f"{c.dynamic_pressure / qd:.4g} {qu}/{u.length}^2",
        f"mass {m.mass:.6g} {u.label('mass')}, CG x = {m.cg:.3f} {u.length}, I = "
        f"{m.inertia:.4e} {u.label('inertia')}, thrust {m.thrust / td:.4g} {tu} (a_x = "
        f"{m.axial_acceleration:.3f} {u.label('acceleration')}) at x = {m.gimbal:g} "
        f"{u.length}, {m.nozzle} nozzle",
        f"N_alpha = {m.normal_force:.4e} {u.force}/rad, center of pressure x = "
        f"{m.center_of_pressure:.3f} {u.length}, static margin {m.static_margin:.3f} "
        f"calibers (d = {m.reference_diameter:g} {u.length}), mu_alpha = "
        f"{m.mu_alpha:.4f} 1/s^2" + ("" if m.mu_c is None else f", mu_c = {m.mu_c:.4f} "
                                     "1/s^2"),
    ]
    e, ctl = m.engine, m.control
    if e is not None and ctl is not None:
        lines += [
            f"engines: {e.mass:.5g} {u.label('mass')}, CG {e.offset:.3f} {u.length} aft "
            f"of the gimbal x = {m.gimbal:g} {u.length}, I_e = {e.gimbal_inertia:.5g} "
            f"{u.label('inertia')}; K0 = {m.K0:.4e}, K1 = {m.K1:.4e} (seed eq 11); "
            f"{e.equation}",
            f"autopilot: gyro x = {ctl.gyro_station:g} {u.length}, K_theta = "
            f"{ctl.attitude_gain:g}, K_R = {ctl.rate_gain:g} s, G_c = "
            f"{list(ctl.compensation[0])}/{list(ctl.compensation[1])}"]
    if st.airframe is not None:
        lines += st.airframe.lines()[:2]
    return tuple(lines)


def _notes(res: FlightResult) -> tuple[str, ...]:
    u, m, g, rnd = res.units, res.model, res.gust, res.random
    if g is None or rnd is None:
        return (res.skipped, "moments: " + m.system.modes.moment_convention)
    V = u.label("velocity")
    station = _station(res)
    pk = g.peak_moment()[:, 0]
    fwd = g.element_x[:, 0] <= m.gimbal
    md, mu = figures.scale_of(u, "moment", pk[fwd])
    engine = (f", engine {np.degrees(np.abs(g.delta).max()):.3f} deg"
              if m.loop == "closed" else "")
    return (
        f"{res.options.gust} gust {res.gust_amplitude:.4g} {V} over {res.gust_length:.4g} "
        f"{u.length} (response {g.t[-1]:.3g} s at {g.t[1] - g.t[0]:.3g} s steps): peak "
        f"alpha_T {np.degrees(np.abs(g.alpha_T).max()):.3f} deg{engine}",
        f"peak total moment {pk[fwd].max() / md:.4g} {mu} at x = {station:g} "
        f"{u.length} (pseudostatic "
        f"{np.abs(g.at(station, 'moment_static')).max() / md:.4g}, dynamic "
        f"{np.abs(g.at(station, 'moment_dynamic')).max() / md:.4g} {mu}; mode "
        "acceleration)",
        f"random gust ({rnd.spectrum.kind}, sigma {rnd.spectrum.sigma:.4g} {V}): rms moment "
        f"there {res.rms_at(station) / md:.4g} {mu}, rms alpha_T "
        f"{np.degrees(rnd.rms_alpha_T):.3f} deg",
        "moments: " + m.system.modes.moment_convention,
    )


def _gust_png(res: FlightResult, g: GustTimeResponse, path: Path) -> figures.SavedFigure:
    u, m = res.units, res.model
    station = _station(res)
    fig, ax = figures.new_figure(7.5, 8.2, 3, 1, sharex=True)
    a0, a1, a2 = ax[:, 0]
    a0.plot(g.t, np.degrees(g.alpha_g), label="alpha_g (gust)")
    a0.plot(g.t, np.degrees(g.alpha_T), label="alpha_T")
    if m.loop == "closed":
        a0.plot(g.t, np.degrees(g.delta), label="delta (engine)")
    a0.set_ylabel("deg")
    a0.set_title("angles", fontsize=9)
    bending = [k for k in range(len(m.kind)) if m.kind[k] == "bending"]
    for i, j in enumerate(bending[:3]):
        a1.plot(g.t, g.qdd[j], label=f"q''  bending {i + 1}")
    a1.set_ylabel("modal accel.")
    a1.set_title("bending-mode accelerations", fontsize=9)
    parts = (g.at(station, "moment_static"), g.at(station, "moment_dynamic"),
             g.at(station))
    div, unit = figures.scale_of(u, "moment", *parts)
    a2.plot(g.t, parts[0] / div, label="M_R pseudostatic")
    a2.plot(g.t, parts[1] / div, label="M_F dynamic")
    a2.plot(g.t, parts[2] / div, "k", label="M_T total")
    a2.set_ylabel(f"{unit}")
    a2.set_title(f"bending moment at x = {station:g} {u.length}", fontsize=9)
    a2.set_xlabel("t (s)")
    for a in (a0, a1, a2):
        figures.finish(a)
    fig.suptitle(f"{m.label}: {res.options.gust} gust response, {m.loop} loop (cf. seed "
                 "Figs. 13-14)", fontsize=10)
    return figures.save(fig, path, (
        "Gust response against time: gust and total angle of attack"
        + (" and engine angle" if m.loop == "closed" else "") + "; "
        "the first bending modes' accelerations; the pseudostatic, dynamic and total "
        f"bending moment at the station where it peaks, x = {station:g} {u.length}."))


def _loop_png(res: FlightResult, path: Path) -> figures.SavedFigure:
    m, st = res.model, res.stability
    fig, ax = figures.new_figure(7.5, 6.2, 2, 1, sharex=True)
    L = st.loop_response
    a0, a1 = ax[:, 0]
    a0.semilogx(st.omega, 20 * np.log10(np.abs(L)), label="|L|")
    a0.axhline(0, color="0.5", lw=0.8, label="0 dB")
    a0.set_ylabel("|L| (dB)")
    a1.semilogx(st.omega, np.degrees(np.unwrap(np.angle(L))), label="phase of L")
    a1.set_ylabel("phase (deg)")
    a1.set_xlabel("rad/s")
    for a in (a0, a1):
        seen = set()
        for w, kd in zip(m.omega, m.kind):
            a.axvline(w, color="C1" if kd == "slosh" else "C2", lw=0.5, ls=":",
                      label=f"{kd} modes" if kd not in seen else None)
            seen.add(kd)
        figures.finish(a)
    fig.suptitle(f"{m.label}: loop broken at the actuator command", fontsize=10)
    return figures.save(fig, path, (
        "Open-loop frequency response at the actuator command, gain and phase against "
        "frequency, with the slosh and bending modes marked."))

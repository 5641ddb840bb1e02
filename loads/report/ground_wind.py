"""Presenting the ground-wind loads: the seed Fig. 17-like table, CSVs and figures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fem.export import write_table_csv
from loads.analyses.ground_wind import GroundWindLoads, SpeedSweep
from loads.environment.spectra import reynolds_number, shedding_frequency
from loads.report import figures
from loads.report.output import Column, Output, Table


def ground_wind_output(res: GroundWindLoads, sweep: SpeedSweep, vehicle: str, out: Path
                       ) -> Output:
    """Write ``ground_wind_moments.csv``, ``ground_wind_deflection.csv``,
    ``ground_wind_speed_sweep.csv`` and two figures under ``out``."""
    u = res.units
    out = Path(out)
    L, M, V = u.length, u.tag("moment"), u.label("velocity")
    files = [_moments_csv(res, out / "ground_wind_moments.csv"),
             _deflection_csv(res, out / "ground_wind_deflection.csv"),
             write_table_csv(out / "ground_wind_speed_sweep.csv", [
                 {f"speed_{u.tag('velocity')}": float(s), f"base_steady_drag_{M}": float(a),
                  f"base_peak_drag_{M}": float(b), f"base_peak_lift_{M}": float(c),
                  f"base_resultant_{M}": float(d)}
                 for s, a, b, c, d in zip(sweep.speed, sweep.steady_drag,
                                          sweep.oscillatory_drag, sweep.oscillatory_lift,
                                          sweep.resultant)])]
    figs = [_moments_png(res, sweep, vehicle, out / "ground_wind_moments.png"),
            _psd_png(res, out / "ground_wind_psd.png")]
    files += [f.path for f in figs]
    rows = res.table()
    div, unit = figures.scale_of(u, "moment", np.array([r.resultant for r in rows]))
    table = Table(
        f"bending moment: steady drag, peak oscillatory drag and lift ({res.peak_description}),"
        " resultant (eq. 46)",
        (Column("x", L, ".2f"), Column("from base", L, ".2f"), Column("M_DS", unit, ".4g"),
         Column("k M_OD", unit, ".4g"), Column("k M_OL", unit, ".4g"),
         Column("M_R", unit, ".4g")),
        tuple((r.station, r.distance_from_base, r.steady_drag / div,
               r.oscillatory_drag / div, r.oscillatory_lift / div, r.resultant / div)
              for r in rows))
    tables = [table]
    if len(res.support_stations) > 1:
        sup = res.support_table()
        by_x = _support_names(res)
        tables.append(Table(
            "bending moment at each support (the section just forward of it), aft-most "
            "(the base) first",
            (Column("support", "", ""), Column("x", L, ".2f"), Column("M_DS", unit, ".4g"),
             Column("k M_OD", unit, ".4g"), Column("k M_OL", unit, ".4g"),
             Column("M_R", unit, ".4g")),
            tuple((by_x[r.station], r.station, r.steady_drag / div, r.oscillatory_drag / div,
                   r.oscillatory_lift / div, r.resultant / div) for r in sup)))
    f = res.modes.frequency
    speed, d = res.reference_speed, res.reference_diameter
    lift_st = res.lift_psd.features[0][0] * d / (2 * np.pi * speed)
    lam = res.load.correlation_length
    corr = "full (seed eq. 34)" if np.isinf(lam) else f"exp(-|dx| / {lam:.4g} {L})"
    re = reynolds_number(speed, d, u.air_kinematic_viscosity)
    summary = (
        f"Re = {re:.2e} at {speed:.4g} {V}, d = {d:g} {L}; lift shedding "
        f"{shedding_frequency(lift_st, speed, d):.3g} Hz (S = {lift_st:.3g}), drag band at "
        "twice it",
        "launcher modes (Hz): " + ", ".join(f"{x:.3g}" for x in f),
        f"correlation: {corr}",
    )
    i = int(np.argmax(sweep.oscillatory_lift / np.maximum(sweep.steady_drag, 1e-300)))
    notes = (f"largest lift/steady ratio at the base over the sweep: "
             f"{sweep.oscillatory_lift[i] / sweep.steady_drag[i]:.2f} at "
             f"{sweep.speed[i]:.4g} {V}",
             f"moments are magnitudes in {u.label('moment')} scaled as shown; stations from "
             "the nose",
             f"base = the aft-most support, x = {res.base_station:g} {L} (the wind datum): "
             "the base moment (speed sweep, PSD) is on the section just forward of it"
             + ("; with several supports the largest moment may be at a forward one: see "
                "the moments at each support" if len(res.support_stations) > 1 else ""))
    data = {"vehicle": vehicle, "case": res.label,
            "units": {"station": L, "moment": u.label("moment"), "speed": V},
            "peak": res.peak_description, "table": [vars(r) for r in rows],
            "base_station": res.base_station,
            "supports": [{"name": _support_names(res)[r.station], **vars(r)}
                         for r in res.support_table()],
            "speed_sweep": {"speed": sweep.speed.tolist(),
                            "base_resultant": sweep.resultant.tolist()}}
    return Output(f"{vehicle} -- ground-wind loads on the launcher ({res.label})", summary,
                  tuple(tables), notes, tuple(figs), tuple(files), data)


def _support_names(res: GroundWindLoads) -> dict[float, str]:
    """Each support's name by station (``x = ...`` when the result has no names)."""
    names = res.support_names or tuple(f"x = {x:g}" for x in res.support_stations)
    return dict(zip(res.support_stations, names))


def _moments_csv(res: GroundWindLoads, path: Path) -> Path:
    u = res.units
    L, M, F = u.tag("length"), u.tag("moment"), u.tag("force")
    rows = []
    for e in range(res.element_x.shape[0]):
        for end in (0, 1):
            x = float(res.element_x[e, end])
            rows.append({
                f"station_{L}": x, f"distance_from_base_{L}": res.base_station - x,
                f"steady_drag_{M}": float(res.steady_moment[e, end]),
                f"peak_drag_{M}": float(res.drag_peak[e, end]),
                f"peak_lift_{M}": float(res.lift_peak[e, end]),
                f"resultant_{M}": float(res.resultant[e, end]),
                f"rms_drag_{M}": float(res.drag.rms_moment[e, end]),
                f"rms_lift_{M}": float(res.lift.rms_moment[e, end]),
                f"steady_shear_{F}": float(res.steady.shear[e, end]),
                f"rms_drag_shear_{F}": float(res.drag.rms_shear[e, end]),
                f"rms_lift_shear_{F}": float(res.lift.rms_shear[e, end])})
    return write_table_csv(path, rows)


def _deflection_csv(res: GroundWindLoads, path: Path) -> Path:
    """Deflection at the nodes: steady, rms drag and lift, and seed eq. 46's u_max."""
    L = res.units.tag("length")
    k = 3.0
    u_ds = res.steady.deflection
    u_od, u_ol = res.drag.rms_deflection, res.lift.rms_deflection
    u_max = np.hypot(np.abs(u_ds) + k * u_od, k * u_ol)
    return write_table_csv(path, [
        {f"station_{L}": float(x), f"distance_from_base_{L}": float(res.base_station - x),
         f"steady_drag_{L}": float(a), f"rms_drag_{L}": float(b), f"rms_lift_{L}": float(c),
         f"u_max_eq46_3sigma_{L}": float(d)}
        for x, a, b, c, d in zip(res.modes.x, u_ds, u_od, u_ol, u_max)])


def _moments_png(res: GroundWindLoads, sweep: SpeedSweep, vehicle: str, path: Path
                 ) -> figures.SavedFigure:
    u = res.units
    fig, ax = figures.new_figure(11, 4.4, 1, 2)
    x = res.element_x.ravel()
    curves = ((res.steady_moment, "steady drag"), (res.drag_peak, "peak osc. drag"),
              (res.lift_peak, "peak osc. lift"), (res.resultant, "resultant eq. 46"))
    div, unit = figures.scale_of(u, "moment", res.resultant)
    for y, lab in curves:
        ax[0, 0].plot(x, y.ravel() / div, label=lab)
    figures.station_axis(ax[0, 0], u)
    ax[0, 0].set_ylabel(f"bending moment ({unit})")
    ax[0, 0].set_title(res.wind.describe(u.length), fontsize=9)
    figures.finish(ax[0, 0])
    div, unit = figures.scale_of(u, "moment", sweep.resultant)
    for y, lab in ((sweep.steady_drag, "steady drag"), (sweep.oscillatory_drag,
                   "peak osc. drag"), (sweep.oscillatory_lift, "peak osc. lift"),
                   (sweep.resultant, "resultant")):
        ax[0, 1].plot(sweep.speed, y / div, label=lab)
    ax[0, 1].set_xlabel(f"mean wind speed at the reference height ({u.label('velocity')})")
    ax[0, 1].set_ylabel(f"base bending moment ({unit})")
    ax[0, 1].set_title("base moment against wind speed", fontsize=9)
    figures.finish(ax[0, 1])
    fig.suptitle(f"{vehicle}: ground-wind moments", fontsize=10)
    return figures.save(fig, path, (
        "Left: steady-drag, peak oscillatory drag and lift, and resultant bending moment "
        "along the vehicle on its launcher. Right: the same at the base against the mean "
        "wind speed."))


def _psd_png(res: GroundWindLoads, path: Path) -> figures.SavedFigure:
    # up to 1.5x the top of the drag band (centre + 4 half-widths), where the input dies
    c, h = res.drag_psd.features[0]
    f_hz = np.linspace(0.01, 1.5 * (c + 4 * h) / (2 * np.pi), 4000)
    d, lift = res.base_moment_psd(2 * np.pi * f_hz)
    fig, ax = figures.new_figure(7, 4)
    a = ax[0, 0]
    # per Hz for reading: G(f) = 2 pi P(omega)
    a.semilogy(f_hz, 2 * np.pi * lift, label="lift plane")
    a.semilogy(f_hz, 2 * np.pi * d, label="drag plane")
    shown = res.modes.frequency[res.modes.frequency < f_hz[-1]]
    for k, fn in enumerate(shown):
        a.axvline(fn, color="0.7", lw=0.6, label="launcher modes" if k == 0 else None)
    top = 2 * np.pi * max(lift.max(), d.max())
    a.set_ylim(top * 1e-8, top * 3)
    a.set_xlabel("frequency (Hz)")
    a.set_ylabel(f"base moment PSD (({res.units.label('moment')})^2/Hz)")
    a.set_title("base bending-moment PSD", fontsize=9)
    figures.finish(a)
    return figures.save(fig, path, (
        "Power spectral density of the base bending moment in the lift and drag planes "
        "against frequency, with the launcher modes marked."))

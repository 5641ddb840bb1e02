"""Presenting the ground-shock bounds: mode and station tables, CSV, figures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fem.export import write_table_csv
from loads.analyses.shock import ShockResult
from loads.report import figures
from loads.report.output import Column, Output, Table
from loads.response.shock_bounds import METHODS

_TABLE_ROWS = 12  # stations printed in the text table (the CSV has every element end)


def shock_output(res: ShockResult, out: Path) -> Output:
    """Write ``shock_spectrum.csv/.png`` and ``shock_moment_bounds.csv/.png``."""
    u = res.units
    out = Path(out)
    L, A = u.tag("length"), u.tag("acceleration")
    unit_of = {"absolute_acceleration": A, "relative_displacement": L,
               "pseudo_velocity": u.tag("velocity")}
    f = res.spectra["relative_displacement"].frequency
    spec_rows = [{"frequency_hz": float(fi)} | {
        f"{k}_{part}_{unit_of[k]}": float(getattr(s, part)[i])
        for k, s in res.spectra.items() for part in ("maximax", "primary", "residual")}
        for i, fi in enumerate(f)]
    M = u.tag("moment")
    st_rows = res.station_rows()
    files = [write_table_csv(out / "shock_spectrum.csv", spec_rows),
             write_table_csv(out / "shock_moment_bounds.csv", [
                 {f"station_{L}": r.station, f"exact_{M}": r.exact,
                  **{f"{m}_{M}": v for m, v in r.estimates.items()}} for r in st_rows])]
    figs = (_spectrum_png(res, out / "shock_spectrum.png"),
            _bounds_png(res, out / "shock_moment_bounds.png"))
    files += [g.path for g in figs]
    s = res.summary
    modes = Table(
        "modes: participation, displacement spectrum, peak moment at the section of the "
        "largest exact moment",
        (Column("mode", fmt="d"), Column("f", "Hz", ".3f"), Column("kind"),
         Column("Gamma", f"{u.label('mass')}^0.5", ".4g"), Column("SD", u.length, ".4e"),
         Column("R_n", u.label("moment"), ".4e")),
        tuple((r.mode, r.frequency_hz, r.kind, r.gamma, r.sd, r.peak_moment)
              for r in res.mode_rows()))
    pick = np.unique(np.linspace(0, len(st_rows) - 1, _TABLE_ROWS).round().astype(int))
    div, unit = figures.scale_of(u, "moment", np.array([r.exact for r in st_rows]))
    stations = Table(
        f"peak bending moment over time: exact (modal time history of the same "
        f"{len(res.bounds.frequency)} modes) and the four estimates",
        (Column("x", u.length, ".2f"), Column("exact", unit, ".4g"))
        + tuple(Column(m, unit, ".4g") for m in METHODS),
        tuple((st_rows[j].station, st_rows[j].exact / div)
              + tuple(st_rows[j].estimates[m] / div for m in METHODS) for j in pick))
    rec = res.record
    summary = (f"input: {rec.name} horizontal ground acceleration (an assumed pulse), "
               f"{rec.sample_rate:.6g} samples/s; zeta = {res.options.zeta:g} in every mode",)
    ed, eu = figures.scale_of(u, "moment", s.exact_moment)
    notes = (f"largest exact moment {s.exact_moment / ed:.4g} {eu} at x = "
             f"{s.moment_station:g} {u.length}; estimate / exact there: "
             + ", ".join(f"{m} {r:.3f}" for m, r in zip(METHODS, s.moment_ratio)),
             "nose deflection estimate / exact: "
             + ", ".join(f"{m} {r:.3f}" for m, r in zip(METHODS, s.nose_ratio)),
             *res.notes)  # modes left out, a coarse sample rate
    data = {"vehicle": res.vehicle, "configuration": res.configuration.label,
            "units": {"station": u.length, "moment": u.label("moment"),
                      "sd": u.length},
            "pulse": rec.name, "shape": res.options.shape, "sample_rate": rec.sample_rate,
            "zeta": res.options.zeta, "notes": list(res.notes),
            "moment_convention": "beams.conventions.MOMENT_CONVENTION",
            "modes": [vars(r) for r in res.mode_rows()],
            "stations": [vars(r) for r in st_rows], "conservatism": s.row()}
    return Output(f"{res.vehicle} -- {res.configuration.label}: lateral ground shock",
                  summary, (modes, stations), notes, figs, tuple(files), data)


def _spectrum_png(res: ShockResult, path: Path) -> figures.SavedFigure:
    u = res.units
    fig, axes = figures.new_figure(11, 4.4, 1, 2)
    aa, sd = res.spectra["absolute_acceleration"], res.spectra["relative_displacement"]
    g = res.configuration.axial_acceleration  # on the launcher: one g in the vehicle's units
    a0, a1 = axes[0]
    a0.loglog(aa.frequency, aa.maximax / g, "k", lw=1.6, label="maximax")
    a0.loglog(aa.frequency, aa.primary / g, "--", color="C0", lw=1, label="primary")
    a0.loglog(aa.frequency, aa.residual / g, ":", color="C3", lw=1.2, label="residual")
    a0.set_ylabel("absolute acceleration (g)")
    a1.loglog(sd.frequency, sd.maximax, "k", lw=1.6, label="SD maximax")
    a1.loglog(res.bounds.frequency, res.bounds.displacement_spectrum, "o", color="C1", ms=4,
              label="at the modes")
    a1.set_ylabel(f"relative displacement ({u.length})")
    for ax in axes[0]:
        ax.set_xlabel("natural frequency (Hz)")
        ax.grid(which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"shock spectra of the {res.record.name} ground acceleration, "
                 f"zeta = {aa.zeta:g}", fontsize=10)
    return figures.save(fig, path, (
        "Shock response spectra of the ground acceleration: absolute acceleration "
        "(maximax, primary, residual) and relative displacement against natural "
        "frequency, with the values at the launcher modes marked."))


def _bounds_png(res: ShockResult, path: Path) -> figures.SavedFigure:
    u = res.units
    rows = res.station_rows()
    x = np.array([r.station for r in rows])
    exact = np.array([r.exact for r in rows])
    div, unit = figures.scale_of(u, "moment", exact)
    fig, ax = figures.new_figure(7.5, 4.4)
    a = ax[0, 0]
    a.plot(x, exact / div, "k", lw=2.2, label="exact (modal history)")
    for m, style in zip(METHODS, ("-", "--", "-.", ":")):
        a.plot(x, [r.estimates[m] / div for r in rows], style, lw=1.2, label=m.upper())
    figures.station_axis(a, u)
    a.set_ylabel(f"peak bending moment ({unit})")
    a.set_title(f"{res.vehicle} on the launcher, {res.record.name}", fontsize=10)
    figures.finish(a)
    return figures.save(fig, path, (
        "Peak bending moment along the vehicle on its launcher under the ground shock: "
        "the exact modal time history against the ABS, SRSS, NRL and CQC estimates."))

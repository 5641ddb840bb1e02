"""Presenting the thrust build-up and release study: table, CSV and figure (seed 001
Fig. 22)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fem.export import write_table_csv
from loads.analyses.thrust import ReleaseStudy
from loads.report import figures
from loads.report.figures import units_of
from loads.report.output import Column, Output, Table


def thrust_output(study: ReleaseStudy, vehicle: str, out: Path) -> Output:
    """Write ``thrust_release_study.csv`` and ``.png`` under ``out``."""
    u = units_of(study.units)
    out = Path(out)
    F = u.tag("force")
    rows = study.rows()
    csv_rows = [{"spring": r.spring, f"station_{u.tag('length')}": r.station,
                 **{f"{k}_max_compression_{F}": v for k, v in r.max_compression.items()},
                 **{f"{k}_max_tension_{F}": v for k, v in r.max_tension.items()},
                 f"step_T-W_exact_{F}": r.step_exact, f"step_T-W_modal_{F}": r.step_modal}
                for r in rows]
    files = [write_table_csv(out / "thrust_release_study.csv", csv_rows)]
    png = _plot(study, vehicle, out / "thrust_release_study.png")
    files.append(png.path)
    ch = study.model.chain
    on = ch.modes("launcher", min(5, ch.n)).frequency
    free = ch.modes("free", min(4, ch.n - 1)).frequency[1:]
    fd, fu = figures.scale_of(u, "force", ch.weight, study.model.thrust.full)
    summary = [f"longitudinal analog: {ch.n} nodes, {len(ch.springs)} springs; weight "
               f"{ch.weight / fd:.4g} {fu}, full thrust {study.model.thrust.full / fd:.4g} "
               f"{fu}, launcher K0 {ch.launcher_stiffness:.4e} {u.label('stiffness')}",
               "axial modes on the launcher (Hz): " + ", ".join(f"{f:.2f}" for f in on)
               + "; free-free: " + ", ".join(f"{f:.2f}" for f in free)]
    for c in study.cases:
        lift = ", ".join(f"{t:.4f}" for t in c.transient.liftoff_times) or "none"
        summary.append(f"case {c.name}: {c.description}; release "
                       f"{c.transient.release_time:.4f} s, lift-off {lift} s")
    order = sorted(range(len(rows)), key=lambda j: (" " in rows[j].spring, rows[j].station))
    div, unit = figures.scale_of(u, "force", np.array(
        [v for r in rows for v in r.max_compression.values()]))
    table = Table(
        "max compression after release (compression +, weight and damping included; "
        "structure springs by station, then tank models)",
        (Column("spring"), Column("x", u.length, ".2f"))
        + tuple(Column(c.name, unit, ".4g") for c in study.cases)
        + (Column("step T-W", unit, ".4g"),),
        tuple((rows[j].spring, rows[j].station)
              + tuple(rows[j].max_compression[c.name] / div for c in study.cases)
              + (rows[j].step_exact / div,) for j in order))
    d, ref = study.cases[-1].max_compression, study.step_reference
    notes = (f"case D vs the step T - W on the free-free missile: max difference "
             f"{abs(d - ref).max() / abs(ref).max():.1e} of the peak load",)
    data = {"vehicle": vehicle, "units": {"force": u.force, "station": u.length},
            "weight": ch.weight, "full_thrust": study.model.thrust.full,
            "cases": [{"name": c.name, "description": c.description,
                       "release_time_s": c.transient.release_time,
                       "liftoff_times_s": list(c.transient.liftoff_times)}
                      for c in study.cases],
            "table": [vars(r) for r in rows]}
    return Output(f"{vehicle} -- thrust build-up and release (seed 001 sec. 5.3)",
                  tuple(summary), (table,), notes, (png,), tuple(files), data)


def _plot(study: ReleaseStudy, vehicle: str, path: Path) -> figures.SavedFigure:
    """Left: max post-release compression along the vehicle (structure springs as lines,
    tank-model springs as markers). Right: the most loaded spring's load against time
    after release, for every case."""
    u = units_of(study.units)
    fig, ax = figures.new_figure(12, 4.8, 1, 2)
    ax1, ax2 = ax[0]
    names = study.spring_names
    tank = np.array([" " in n for n in names])
    structure = np.flatnonzero(~tank)
    order = structure[np.argsort(study.stations[structure])]
    x = study.stations[order]
    div, unit = figures.scale_of(u, "force", *(c.max_compression for c in study.cases))
    for k, c in enumerate(study.cases):
        color = f"C{k}"
        ax1.plot(x, c.max_compression[order] / div, "o-", ms=3, color=color,
                 label=f"{c.name}: {c.description}")
        if tank.any():
            ax1.plot(study.stations[tank], c.max_compression[tank] / div, "x", ms=5,
                     color=color, label=f"{c.name}: tank-model springs" if k == 0 else None)
    ax1.plot(x, study.step_reference[order] / div, "k--", lw=1,
             label="step T - W on the free missile (exact)")
    figures.station_axis(ax1, u)
    ax1.set_ylabel(f"max compression after release ({unit})")
    ax1.set_title("post-launch axial loads", fontsize=9)
    figures.finish(ax1)
    j = int(np.argmax(study.cases[1].max_compression))
    for k, c in enumerate(study.cases):
        tr = c.transient
        keep = (tr.t >= tr.release_time - 0.2) & (tr.t <= tr.release_time + 1.0)
        ax2.plot(tr.t[keep] - tr.release_time, tr.spring_load[keep, j] / div,
                 lw=0.6 if c.name == "C" else 1.2, color=f"C{k}",
                 zorder=1 if c.name == "C" else 2, label=c.name)
    ax2.axvline(0.0, color="0.5", lw=0.8, ls=":", label="release")
    ax2.set_xlabel("time after release (s)")
    ax2.set_ylabel(f"axial load ({unit}, compression +)")
    ax2.set_title(f"spring {names[j]} {u.length}", fontsize=9)
    figures.finish(ax2)
    fig.suptitle(f"{vehicle}: thrust build-up and release", fontsize=10)
    return figures.save(fig, path, (
        "Left: the largest compression after release in every spring of the longitudinal "
        "model along the vehicle, for release cases A to D and the step reference. Right: "
        "the most loaded spring's axial load against time after release."))

"""Presenting launch in a wind: envelope tables, CSV, VTU and the seed Figs. 19-20 plot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from fem.export import write_table_csv, write_vtu
from loads.analyses.release import LaunchStudy
from loads.report import figures
from loads.report.figures import units_of
from loads.report.output import Column, Output, Table
from loads.units import UnitSystem


def release_output(study: LaunchStudy, vehicle: str, out: Path) -> Output:
    """Write ``release_envelope.csv``, ``release_envelope.vtu`` and ``release.png``."""
    u = units_of(study.units)
    out = Path(out)
    files = [write_envelope_csv(study, out / "release_envelope.csv"),
             envelope_to_vtu(study, out / "release_envelope.vtu")]
    fig = plot_release(study)
    wind = study.wind.describe(u.length) if study.wind is not None else "given loads"
    fig.suptitle(f"{vehicle}: launch in a wind ({wind})", fontsize=10)
    png = figures.save(fig, out / "release.png", (
        "Left: bending moment along the vehicle before release, its expansion in N "
        "free-free modes, and the peak moment after release, undamped and damped. Right: "
        "the peak moment after release against the number of modes kept, at five "
        "stations."))
    files.append(png.path)
    md, el = study.free_modes, study.system.elastic
    freqs, kinds = md.frequency[el], md.kind[el]
    z_lo, z_hi = min(study.dampings), max(study.dampings)
    drag = study.starts[0].name
    rows = study.envelope_table()
    picks = _mode_counts(kinds)
    div, unit = figures.scale_of(u, "moment", np.array(
        [r[f"{drag}, zeta={z_lo:g}"][-1] for r in rows] + [r["pre_release_moment"]
                                                          for r in rows]))
    L = u.length
    main = Table(
        f"peak bending moment after release from the steady-drag state, with N elastic "
        f"modes; zeta = {z_lo:g}, and zeta = {z_hi:g} with all modes",
        (Column("x", L, ".2f"), Column("pre-release", unit, ".4g"),
         Column("expansion", unit, ".4g"))
        + tuple(Column(f"N={k}", unit, ".4g") for k in picks)
        + (Column(f"zeta={z_hi:g}", unit, ".4g"),),
        tuple((r["station"], abs(r["pre_release_moment"]) / div,
               abs(r["expansion_moment"]) / div)
              + tuple(r[f"{drag}, zeta={z_lo:g}"][k - 1] / div for k in picks)
              + (r[f"{drag}, zeta={z_hi:g}"][-1] / div,) for r in rows),
        note="pre-release: moment on the launcher; expansion: its expansion in the N "
             + ("+ 2 modes of the first phase on the rail (every shoe, no axial load)"
                if study.sequential else
                "free-free modes (poor near the base, where free-free modes carry none)"))
    tables = [main]
    others = study.starts[1:]
    if others:
        swing = others[0].name.rsplit(", ", 1)[-1] == "swing"
        how = ((f"each at {study.options.swing_sigma:g} sigma of its modal response to the "
                "vortex-shedding lift of the same wind (lift plane, no steady load)"
                if study.options else "each at its given swing amplitude") if swing else
               "each bent so that its base moment equals the steady drag's (scale by the "
               "real amplitude ratio)")
        vals = [[r[f"{s.name}, zeta={z_hi:g}"][-1] for s in others] for r in rows]
        d2, u2 = figures.scale_of(u, "moment", np.array(vals))
        tables.append(Table(
            f"peak moment after release at the top of a constrained-mode swing, N = "
            f"{len(freqs)}, zeta = {z_hi:g}; {how}",
            (Column("x", L, ".2f"),) + tuple(
                Column(s.name.split(", ")[0].replace("launcher ", ""), u2, ".4g")
                for s in others),
            tuple((r["station"],) + tuple(v / d2 for v in vr) for r, vr in zip(rows, vals))))
    modes = ", ".join(f"{f:.2f}{'s' if k == 'slosh' else ''}" for f, k in zip(freqs, kinds))
    summary = []
    if study.wind is not None:
        fd, fu = figures.scale_of(u, "force", study.wind.total_drag())
        summary.append(f"wind: {wind}, C_D {study.wind.drag_coefficient:g}, total drag "
                       f"{study.wind.total_drag() / fd:.4g} {fu}; released at rest, drag "
                       "still acting")
    summary += [f"free-free elastic modes kept (Hz, s = slosh): {modes}",
                f"transient {study.duration:.3f} s at dt = {study.dt:.2e} s; mode "
                "acceleration"]
    summary += release_lines(study)
    data = {"vehicle": vehicle, "units": {"station": L, "moment": u.label("moment"),
                                          "force": u.force},
            "wind": wind,
            "drag_coefficient": study.wind.drag_coefficient if study.wind else None,
            "total_drag": study.wind.total_drag() if study.wind else None,
            "free_free_modes_hz": [float(f) for f in freqs], "mode_kinds": list(kinds),
            "dampings": list(study.dampings), "duration_s": study.duration,
            "dt_s": study.dt, "starts": [s.name for s in study.starts],
            "release": "sequential" if study.sequential else "simultaneous",
            "liftoff_acceleration": study.liftoff_acceleration,
            "releases": [{"time_s": ev.time, "travel": ev.travel, "supports": list(ev.names),
                          "stations": list(ev.stations)} for ev in study.schedule],
            "phases": [{"start_s": p.start, "end_s": p.end if np.isfinite(p.end) else None,
                        "held_stations": list(p.held),
                        "elastic_modes_hz": [float(f) for f in p.frequencies]}
                       for p in study.phases],
            "envelope": rows}
    return Output(f"{vehicle} -- launch in a wind (seed 001 sec. 5.2)", tuple(summary),
                  tuple(tables), (), (png,), tuple(files), data)


def release_lines(study: LaunchStudy) -> list[str]:
    """How the supports let go: the release times and supports, and on a rail the
    modes of each phase."""
    L = units_of(study.units).length
    if not study.sequential:
        names = ", ".join(n for ev in study.schedule for n in ev.names)
        return [f"simultaneous release: every support ({names}) lets go at t = 0"]
    acc = study.liftoff_acceleration
    how = (f" at the lift-off acceleration (T - W) / m = {acc:.4g} {L}/s^2, t = "
           "sqrt(2 travel / a)" if acc is not None else "")
    out = [f"sequential release{how}: " + "; ".join(ev.describe(L) for ev in study.schedule)]
    for p in study.phases:
        held = (", ".join(f"x = {x:g}" for x in p.held) if p.held else "none (free-free)")
        end = f"{p.end:.4g} s" if np.isfinite(p.end) else "end"
        out.append(f"phase {p.start:.4g} s to {end}, held at {held}: elastic modes (Hz) "
                   + ", ".join(f"{f:.3g}" for f in p.frequencies))
    return out


def envelope_to_vtu(study: LaunchStudy, path: Path) -> Path:
    """Pre-release moment and the all-mode peak moment of every start and damping as
    point data on the mesh nodes along x (the section just aft of each node), for
    ParaView."""
    ex = study.element_x
    x = np.append(ex[:, 0], ex[-1, 1])
    tag = units_of(study.units).tag("moment")

    def at_nodes(v: np.ndarray) -> np.ndarray:
        return np.append(v[:, 0], v[-1, 1])

    data = {f"pre_release_moment_{tag}": at_nodes(study.starts[0].moment)}
    for (name, z), r in study.responses.items():
        key = name.split(", ")[0].replace(" ", "_").replace("(", "").replace(")", "")
        data[f"peak_moment_{tag}_{key}_zeta{z:g}"] = at_nodes(r.peak_moment[-1])
    points = np.zeros((x.size, 3))
    points[:, 0] = x
    lines = np.column_stack([np.arange(x.size - 1), np.arange(1, x.size)])
    return write_vtu(path, points, lines, data)


def _mode_counts(kinds) -> list[int]:
    """Mode counts worth a column: the first bending mode, the next ones, all."""
    n = len(kinds)
    first = next((i + 1 for i, k in enumerate(kinds) if k == "bending"), 1)
    return sorted({k for k in (max(first - 1, 1), first, first + 1, first + 3, n) if k <= n})


def write_envelope_csv(study: LaunchStudy, path: Path) -> Path:
    """Every element-end station: pre-release moment, expansion, and the peak moment of
    every start and damping with N = 1..n modes."""
    u = units_of(study.units)
    M = u.tag("moment")
    ex = study.element_x
    drag = study.starts[0]
    cols: list[tuple[str, np.ndarray]] = [(f"pre_release_moment_{M}", drag.moment)]
    first = study.response(drag.name, study.dampings[0])
    cols.append((f"expansion_all_modes_{M}", first.expansion_moment[-1]))
    for (name, z), r in study.responses.items():
        for k, p in enumerate(r.peak_moment):
            cols.append((f"peak_{M}[{name}; zeta={z:g}; N={k + 1}]", p))
    rows = [{"element": e, "end": ("fwd", "aft")[end],
             f"station_{u.tag('length')}": float(ex[e, end]),
             **{c: float(v[e, end]) for c, v in cols}}
            for e in range(len(ex)) for end in (0, 1)]
    return write_table_csv(path, rows)


def plot_release(study: LaunchStudy, units: UnitSystem | None = None) -> Figure:
    """Left: pre-release moment, its N-mode expansions and the post-release peaks (seed
    Fig. 19). Right: peak moment vs N at a few stations (seed Fig. 20)."""
    u = units_of(units or study.units)
    fig, ax = figures.new_figure(12, 5.0, 1, 2)
    a, b = ax[0]
    x = study.element_x[:, 1]
    drag = study.starts[0]
    z_lo, z_hi = min(study.dampings), max(study.dampings)
    r_lo = study.response(drag.name, z_lo)
    r_hi = study.response(drag.name, z_hi)
    n = r_lo.peak_moment.shape[0]  # N = 1..n free-free elastic modes
    div, unit = figures.scale_of(u, "moment", drag.moment, r_lo.peak_moment[-1])
    a.plot(x, np.abs(drag.moment[:, 1]) / div, "k", lw=2, label="pre-release |M|")
    kinds = study.free_modes.kind[study.system.elastic]
    for k in _mode_counts(kinds)[1:]:
        a.plot(x, np.abs(r_lo.expansion_moment[k - 1][:, 1]) / div, ":", lw=1,
               label=f"expansion in N={k} modes")
    a.plot(x, r_lo.peak_moment[-1][:, 1] / div, "C3", lw=1.8,
           label=f"peak after release, zeta={z_lo:g}")
    if z_hi != z_lo:
        a.plot(x, r_hi.peak_moment[-1][:, 1] / div, "C0--", lw=1.8,
               label=f"peak after release, zeta={z_hi:g}")
    figures.station_axis(a, u)
    a.set_ylabel(f"bending moment ({unit})")
    a.set_title("before and after release", fontsize=9)
    figures.finish(a)
    picks = np.linspace(0, len(x) - 1, 7).astype(int)[1:-1]
    N = np.arange(1, n + 1)
    for i in picks:
        b.plot(N, r_lo.peak_moment[:, i, 1] / div, "o-", ms=3,
               label=f"x = {x[i]:.1f} {u.length}")
    n_slosh = sum(k == "slosh" for k in kinds)
    b.set_xlabel(f"number of free-free elastic modes N ({n_slosh} of them slosh, at the "
                 "low end)")
    b.set_ylabel(f"peak moment after release ({unit})")
    b.set_title(f"convergence with the modes kept, zeta = {z_lo:g}", fontsize=9)
    figures.finish(b)
    return fig

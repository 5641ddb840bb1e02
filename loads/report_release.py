"""The ``release`` analysis of the command line: launch in a wind, envelope table, CSV
and PNG (seed 001 Figs. 19-20)."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from loads.release import LaunchStudy, launch_in_wind
from loads.vehicle import vehicle_from
from loads.wind import WindProfile

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class ReleaseRun:
    """Result of ``missile-dynamics release``."""

    vehicle: str
    study: LaunchStudy
    files: tuple[Path, ...]

    def header(self) -> dict[str, Any]:
        st = self.study
        md = st.free_modes
        el = st.system.elastic
        return {
            "vehicle": self.vehicle,
            "wind": st.wind.describe() if st.wind is not None else "given loads",
            "drag_coefficient": st.wind.drag_coefficient if st.wind is not None else None,
            "total_drag_N": st.wind.total_drag() if st.wind is not None else None,
            "free_free_modes_hz": [float(f) for f in md.frequency[el]],
            "mode_kinds": list(md.kind[el]),
            "dampings": list(st.dampings),
            "duration_s": st.duration,
            "dt_s": st.dt,
            "starts": [s.name for s in st.starts],
        }

    def as_json(self) -> dict[str, Any]:
        return {**self.header(), "envelope": self.study.envelope_table(),
                "files": [str(f) for f in self.files]}

    def text(self) -> str:
        st, h = self.study, self.header()
        n = len(h["free_free_modes_hz"])
        z_hi = max(st.dampings)
        z_lo = min(st.dampings)
        drag = st.starts[0].name
        modes = ", ".join(f"{f:.2f}{'s' if k == 'slosh' else ''}"
                          for f, k in zip(h["free_free_modes_hz"], h["mode_kinds"]))
        lines = [
            f"{h['vehicle']} -- launch in a wind (seed 001 sec. 5.2)",
            f"  wind: {h['wind']}, C_D {h['drag_coefficient']}, total drag "
            f"{h['total_drag_N'] / 1e3:.2f} kN; released at rest, drag still acting",
            f"  free-free elastic modes kept (Hz, s = slosh): {modes}",
            f"  transient {st.duration:.3f} s at dt = {st.dt:.2e} s; mode acceleration",
            "",
            f"peak bending moment (kN m) after release from the steady-drag state, with N "
            f"elastic modes; zeta = {z_lo:g} unless noted",
        ]
        picks = _mode_counts(h["mode_kinds"])
        head = " ".join(f"{'N=' + str(k):>8}" for k in picks)
        lines.append(f"{'x (m)':>7} {'pre-rel.':>9} {'expans.':>9} {head} "
                     f"{'z=' + format(z_hi, 'g'):>8}")
        rows = st.envelope_table()
        for r in rows:
            lo = r[f"{drag}, zeta={z_lo:g}"]
            hi = r[f"{drag}, zeta={z_hi:g}"]
            vals = " ".join(f"{lo[k - 1] / 1e3:8.1f}" for k in picks)
            lines.append(f"{r['station_m']:7.2f} {abs(r['pre_release_moment_Nm']) / 1e3:9.1f} "
                         f"{abs(r['expansion_moment_Nm']) / 1e3:9.1f} {vals} {hi[-1] / 1e3:8.1f}")
        others = st.starts[1:]
        if others:
            swing = others[0].name.rsplit(", ", 1)[-1] == "swing"
            how = ("each at 3 sigma of its modal response to the vortex-shedding lift of "
                   "the same wind (lift plane, no steady load)" if swing else
                   "each bent so that its base moment equals the steady drag's (scale by "
                   "the real amplitude ratio)")
            lines += ["", f"peak moment (kN m) after release at the top of a constrained-mode "
                      f"swing, N = {n}, zeta = {z_hi:g}; {how}"]
            lines.append(f"{'x (m)':>7} " + " ".join(
                f"{s.name.split(', ')[0].replace('launcher ', ''):>23}" for s in others))
            for r in rows:
                vals = " ".join(f"{r[f'{s.name}, zeta={z_hi:g}'][-1] / 1e3:23.2f}"
                                for s in others)
                lines.append(f"{r['station_m']:7.2f} {vals}")
        lines += ["", "  pre-rel.: moment on the launcher; expans.: its expansion in the "
                  "N free-free modes (poor near the base, where free-free modes carry none)",
                  "  files: " + ", ".join(str(f) for f in self.files)]
        return "\n".join(lines)


def run_release(vehicle_file: Path | None, out: Path, speed: float, exponent: float,
                drag_coefficient: float, zeta: float, n_modes: int,
                constrained_modes: int = 3, duration: float | None = None,
                reference_height: float = 10.0) -> ReleaseRun:
    """Launch-in-a-wind study; writes ``release_envelope.csv`` and ``release.png``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    vehicle = vehicle_from(vehicle_file)
    profile = WindProfile(speed=speed, reference_height=reference_height, exponent=exponent)
    dampings = (0.0, zeta) if zeta > 0 else (0.0,)
    study = launch_in_wind(vehicle, profile, drag_coefficient, n_modes, dampings,
                           constrained_modes, duration)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = [write_envelope_csv(study, out / "release_envelope.csv"),
             envelope_to_vtu(study, out / "release_envelope.vtu")]
    fig = plot_release(study)
    wind = study.wind.describe() if study.wind is not None else "given loads"
    fig.suptitle(f"{vehicle.name}: launch in a wind ({wind})", fontsize=10)
    fig.tight_layout()
    files.append(out / "release.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)
    return ReleaseRun(vehicle.name, study, tuple(files))


def envelope_to_vtu(study: LaunchStudy, path: Path) -> Path:
    """Pre-release moment and the all-mode peak moment of every start and damping as
    point data on the mesh nodes along x (the section just aft of each node), for
    ParaView."""
    from fem.export import write_vtu

    ex = study.element_x
    x = np.append(ex[:, 0], ex[-1, 1])

    def at_nodes(v: np.ndarray) -> np.ndarray:
        return np.append(v[:, 0], v[-1, 1])

    data = {"pre_release_moment_Nm": at_nodes(study.starts[0].moment)}
    for (name, z), r in study.responses.items():
        key = name.split(", ")[0].replace(" ", "_").replace("(", "").replace(")", "")
        data[f"peak_moment_Nm_{key}_zeta{z:g}"] = at_nodes(r.peak_moment[-1])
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
    every start and damping with N = 1..n modes (N m)."""
    ex = study.element_x
    drag = study.starts[0]
    cols: list[tuple[str, np.ndarray]] = [("pre_release_moment_Nm", drag.moment)]
    first = study.response(drag.name, study.dampings[0])
    cols.append(("expansion_all_modes_Nm", first.expansion_moment[-1]))
    for (name, z), r in study.responses.items():
        for k, p in enumerate(r.peak_moment):
            cols.append((f"peak_Nm[{name}; zeta={z:g}; N={k + 1}]", p))
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["element", "end", "station_m"] + [c for c, _ in cols])
        for e in range(len(ex)):
            for end in (0, 1):
                w.writerow([e, ("fwd", "aft")[end], f"{ex[e, end]:.6g}"]
                           + [f"{v[e, end]:.6e}" for _, v in cols])
    return path


def plot_release(study: LaunchStudy) -> Figure:
    """Left: pre-release moment, its N-mode expansions and the post-release peaks
    (seed Fig. 19). Right: peak moment vs N at a few stations (seed Fig. 20)."""
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.8))
    x = study.element_x[:, 1]
    drag = study.starts[0]
    z_lo, z_hi = min(study.dampings), max(study.dampings)
    r_lo = study.response(drag.name, z_lo)
    r_hi = study.response(drag.name, z_hi)
    n = len(r_lo.coefficients)
    a.plot(x, np.abs(drag.moment[:, 1]) / 1e3, "k", lw=2, label="pre-release |M|")
    kinds = study.free_modes.kind[study.system.elastic]
    for k in _mode_counts(kinds)[1:]:
        a.plot(x, np.abs(r_lo.expansion_moment[k - 1][:, 1]) / 1e3, ":", lw=1,
               label=f"expansion in N={k} modes")
    a.plot(x, r_lo.peak_moment[-1][:, 1] / 1e3, "C3", lw=1.8,
           label=f"peak after release, zeta={z_lo:g}")
    if z_hi != z_lo:
        a.plot(x, r_hi.peak_moment[-1][:, 1] / 1e3, "C0--", lw=1.8,
               label=f"peak after release, zeta={z_hi:g}")
    a.set_xlabel("station x (m from nose)")
    a.set_ylabel("bending moment (kN m)")
    a.legend(fontsize=7)
    a.grid(alpha=0.3)
    picks = np.linspace(0, len(x) - 1, 7).astype(int)[1:-1]
    N = np.arange(1, n + 1)
    for i in picks:
        b.plot(N, r_lo.peak_moment[:, i, 1] / 1e3, "o-", ms=3, label=f"x={x[i]:.1f} m")
    n_slosh = sum(k == "slosh" for k in kinds)
    b.set_xlabel(f"number of free-free elastic modes N (zeta={z_lo:g}; {n_slosh} of them "
                 "slosh, at the low end)")
    b.set_ylabel("peak moment after release (kN m)")
    b.legend(fontsize=7)
    b.grid(alpha=0.3)
    return fig

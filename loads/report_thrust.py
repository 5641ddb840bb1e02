"""The ``thrust`` analysis of the command line: the release study table, CSV and PNG."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from loads.thrust_study import ReleaseStudy, release_study
from loads.vehicle import vehicle_from


@dataclass(frozen=True)
class ThrustRun:
    vehicle: str
    study: ReleaseStudy
    files: tuple[Path, ...]

    def as_json(self) -> dict[str, Any]:
        ch = self.study.model.chain
        return {
            "vehicle": self.vehicle,
            "weight_N": ch.weight,
            "full_thrust_N": self.study.model.thrust.full,
            "cases": [{"name": c.name, "description": c.description,
                       "release_time_s": c.transient.release_time,
                       "liftoff_times_s": list(c.transient.liftoff_times)}
                      for c in self.study.cases],
            "table": self.study.table(),
            "files": [str(f) for f in self.files],
        }

    def text(self) -> str:
        st = self.study
        ch = st.model.chain
        lines = [
            f"{self.vehicle} -- thrust build-up and release (longitudinal analog, "
            f"{ch.n} nodes, {len(ch.springs)} springs)",
            f"  weight {ch.weight / 1e3:.1f} kN, full thrust {st.model.thrust.full / 1e3:.1f} kN, "
            f"launcher K0 {ch.launcher_stiffness:.3e} N/m",
        ]
        on = ch.modes("launcher", min(5, ch.n)).frequency
        free = ch.modes("free", min(5, ch.n)).frequency[1:]
        lines.append("  axial modes on the launcher (Hz): " + ", ".join(f"{f:.2f}" for f in on)
                     + "; free-free: " + ", ".join(f"{f:.2f}" for f in free))
        for c in st.cases:
            lift = ", ".join(f"{t:.4f}" for t in c.transient.liftoff_times) or "none"
            t_rel = c.transient.release_time
            lines.append(f"  case {c.name}: {c.description}; release {t_rel:.4f} s,"
                         f" lift-off {lift} s")
        head = "  ".join(f"{c.name:>8}" for c in st.cases)
        lines += ["", "max compression after release (kN; compression +, weight and damping "
                  "included; structure springs by station, then tank models)",
                  f"{'spring':>36} {'x (m)':>6}  {head}  {'step T-W':>8}"]
        rows = st.table()
        order = sorted(range(len(rows)), key=lambda j: (" " in str(rows[j]["spring"]),
                                                       rows[j]["station_m"]))
        for j in order:
            vals = "  ".join(f"{c.max_compression[j] / 1e3:8.1f}" for c in st.cases)
            lines.append(f"{rows[j]['spring']:>36} {rows[j]['station_m']:6.2f}  {vals}  "
                         f"{rows[j]['step_T-W_exact_kN']:8.1f}")
        d, ref = st.cases[-1].max_compression, st.step_reference
        peak = abs(ref).max()
        lines += ["", f"  case D vs the step T - W on the free-free missile: max difference "
                  f"{abs(d - ref).max() / peak:.1e} of the peak load",
                  "  files: " + ", ".join(str(f) for f in self.files)]
        return "\n".join(lines)


def run_thrust(vehicle_file: Path | None, out: Path, dt: float | None = None) -> ThrustRun:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    vehicle = vehicle_from(vehicle_file)
    study = release_study(vehicle, dt=dt)
    out = Path(out)
    files = [study.to_csv(out / "thrust_release_study.csv")]
    fig = study.plot()
    fig.suptitle(f"{vehicle.name}: thrust build-up and release", fontsize=10)
    files.append(out / "thrust_release_study.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)
    return ThrustRun(vehicle.name, study, tuple(files))

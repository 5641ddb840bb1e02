"""The ``modes`` analysis of the command line: table, CSV, PNG and VTU of one configuration."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from beams.modes import Modes
from loads.vehicle import Configuration, vehicle_from


@dataclass(frozen=True)
class ModesRun:
    """Result of ``missile-dynamics modes``."""

    vehicle: str
    configuration: Configuration
    modes: Modes
    files: tuple[Path, ...]

    def header(self) -> dict[str, Any]:
        c = self.configuration
        props = c.model.mass_properties()
        return {
            "vehicle": self.vehicle,
            "configuration": c.label,
            "mass_kg": props.mass,
            "cg_station_m": props.cg,
            "pitch_inertia_kgm2": props.pitch_inertia,
            "axial_acceleration_mps2": c.axial_acceleration,
            "thrust_station_m": c.thrust_station,
            "axial_reaction": "follower thrust" if self.modes.follower else "fixed direction",
            "n_rigid": self.modes.n_rigid,
            "n_nodes": len(self.modes.x),
        }

    def as_json(self) -> dict[str, Any]:
        return {**self.header(), "modes": self.modes.table(),
                "files": [str(f) for f in self.files]}

    def text(self) -> str:
        h = self.header()
        lines = [
            f"{h['vehicle']} -- {h['configuration']}",
            f"  mass {h['mass_kg']:.1f} kg, CG at x = {h['cg_station_m']:.3f} m, "
            f"pitch inertia {h['pitch_inertia_kgm2']:.4e} kg m^2",
            f"  axial acceleration {h['axial_acceleration_mps2']:.3f} m/s^2, "
            f"{h['axial_reaction']} at x = {h['thrust_station_m']:.3f} m; "
            f"{h['n_rigid']} rigid-body mode(s) (from the supports)",
            "",
            f"{'mode':>4} {'freq (Hz)':>10} {'kind':>8} {'Mn tip=1 (kg)':>14} "
            f"{'eff. mass %':>11} {'slosh SE %':>10}",
        ]
        total = sum(r["effective_mass_kg"] for r in self.modes.table())
        r_n = self.modes.n_rigid
        rigid_f = float(self.modes.frequency[:r_n].max()) if r_n else 0.0
        mass = h["mass_kg"]
        for r in self.modes.table():
            f = r["frequency_hz"] if r["kind"] != "rigid" else 0.0
            gm = r["generalized_mass_tip"]
            gm_s = f"{gm:14.1f}" if gm is not None else f"{'(nose node)':>14}"
            eff = 100 * r["effective_mass_kg"] / mass + 0.0  # + 0.0: no "-0.00"
            eff = 0.0 if abs(eff) < 5e-3 else eff
            lines.append(f"{r['mode']:>4} {f:10.4f} {r['kind']:>8} {gm_s} {eff:11.2f} "
                         f"{100 * r['slosh_energy_fraction']:10.1f}")
        lines += [
            "",
            f"  effective mass sums to {100 * total / mass:.2f} % of the total over these modes; "
            f"rigid-body frequencies are zero (round-off {rigid_f:.1e} Hz)",
            "  Mn tip=1: generalized mass with the nose deflection normalized to 1; "
            "slosh SE: share of strain energy in slosh springs",
            "  files: " + ", ".join(str(f) for f in self.files),
        ]
        return "\n".join(lines)


def run_modes(vehicle_file: Path | None, config: str, time: float, n: int,
              out: Path) -> ModesRun:
    """Compute the modes of one configuration and write ``modes.csv``,
    ``mode_shapes.csv``, ``mode_shapes.png`` and ``mode_shapes.vtu`` under ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    vehicle = vehicle_from(vehicle_file)
    cfg = vehicle.configuration(config, time)
    modes = cfg.modes(n)
    stem = f"modes_{config}" + (f"_t{time:g}" if config == "flight" else "")
    out = Path(out)
    files = [modes.to_csv(out / f"{stem}.csv"), modes.shapes_to_csv(out / f"{stem}_shapes.csv")]
    fig = modes.plot()
    fig.suptitle(f"{vehicle.name}: {cfg.label} (orange: slosh masses)", fontsize=10)
    fig.tight_layout()
    files.append(out / f"{stem}.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)
    files.append(modes.to_vtu(out / f"{stem}.vtu"))
    return ModesRun(vehicle=vehicle.name, configuration=cfg, modes=modes, files=tuple(files))

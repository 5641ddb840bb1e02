"""The ``ground-wind`` analysis of the command line: seed Fig. 17-like table, CSV, PNG."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from loads.ground_wind import (
    DEFAULT_MODES,
    DEFAULT_ZETA,
    GroundWindLoads,
    SpeedSweep,
    ground_wind_loads,
    resultant_vs_speed,
)
from loads.spectra import reynolds_number, shedding_frequency
from loads.vehicle import vehicle_from
from loads.wind import SEED_WIND_SPEED, WindProfile

#: Speeds of the resultant-vs-speed sweep (m/s): 2 to 50 m/s by 1 m/s, which crosses
#: the shedding resonance of the default vehicle's first bending mode (~11 m/s).
SWEEP_SPEEDS = np.arange(2.0, 50.5, 1.0)


@dataclass(frozen=True)
class GroundWindRun:
    vehicle: str
    loads: GroundWindLoads
    sweep: SpeedSweep
    files: tuple[Path, ...]

    def as_json(self) -> dict[str, Any]:
        r = self.loads
        return {
            "vehicle": self.vehicle,
            "case": r.label,
            "units": "N m (magnitudes); stations m from the nose",
            "peak": "3-sigma" if np.all(r.lift_factor[r.lift.moment > 0] == 3.0)
                    else "Davenport expected peak",
            "table": [vars(row) for row in r.table()],
            "speed_sweep": {"speed_m_s": self.sweep.speed.tolist(),
                            "base_resultant_N_m": self.sweep.resultant.tolist()},
            "files": [str(f) for f in self.files],
        }

    def text(self) -> str:
        r = self.loads
        f = r.modes.frequency
        u, d = r.reference_speed, r.reference_diameter
        lift_st = r.lift_psd.features[0][0] * d / (2 * np.pi * u)
        lam = r.load.correlation_length
        corr = "full (seed eq. 34)" if np.isinf(lam) else f"exp(-|dx| / {lam:g} m)"
        lines = [
            f"{self.vehicle} -- ground-wind loads on the launcher ({r.label})",
            f"  Re = {reynolds_number(u, d):.2e} at {u:.2f} m/s, d = {d:g} m; lift shedding "
            f"{shedding_frequency(lift_st, u, d):.2f} Hz (S = {lift_st:.3g}), drag band at "
            "twice it",
            "  launcher modes (Hz): " + ", ".join(f"{x:.3g}" for x in f),
            f"  correlation: {corr}",
            "",
            "bending moment (kN m): steady drag, peak oscillatory drag and lift, resultant "
            "(eq. 46)",
            f"{'x (m)':>7} {'from base':>9} {'M_DS':>10} {'k M_OD':>10} {'k M_OL':>10} "
            f"{'M_R':>10}",
        ]
        for row in r.table():
            lines.append(f"{row.station:7.2f} {row.distance_from_base:9.2f} "
                         f"{row.steady_drag / 1e3:10.2f} {row.oscillatory_drag / 1e3:10.2f} "
                         f"{row.oscillatory_lift / 1e3:10.2f} {row.resultant / 1e3:10.2f}")
        sw = self.sweep
        i = int(np.argmax(sw.oscillatory_lift / np.maximum(sw.steady_drag, 1e-300)))
        lines += ["", f"  largest lift/steady ratio at the base over the sweep: "
                  f"{sw.oscillatory_lift[i] / sw.steady_drag[i]:.2f} at {sw.speed[i]:g} m/s",
                  "  files: " + ", ".join(str(p) for p in self.files)]
        return "\n".join(lines)


def run_ground_wind(vehicle_file: Path | None, out: Path, speed: float = SEED_WIND_SPEED,
                    exponent: float = 0.0, zeta: float = DEFAULT_ZETA,
                    method: str = "full", n_modes: int = DEFAULT_MODES,
                    correlation_diameters: float | None = None,
                    exposure_time: float | None = None,
                    reference_height: float = 10.0) -> GroundWindRun:
    """Run the ground-wind analysis and write its CSV and PNG files under ``out``.

    ``speed`` (m/s) applies at ``reference_height`` (m) of a power law with ``exponent``
    (0: uniform); the other options are those of :func:`loads.ground_wind.analyse`.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    vehicle = vehicle_from(vehicle_file)
    profile = WindProfile(speed=speed, reference_height=reference_height, exponent=exponent)
    opts: dict[str, Any] = dict(zeta=zeta, method=method, n_modes=n_modes,
                                correlation_diameters=correlation_diameters,
                                exposure_time=exposure_time)
    res = ground_wind_loads(vehicle, profile, **opts)
    sweep = resultant_vs_speed(vehicle, SWEEP_SPEEDS, exponent=exponent,
                               reference_height=reference_height, **opts)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = [_csv(res, out / "ground_wind_moments.csv"),
             _deflection_csv(res, out / "ground_wind_deflection.csv"),
             _sweep_csv(sweep, out / "ground_wind_speed_sweep.csv")]

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    x = res.element_x.ravel()
    for y, lab in ((res.steady_moment, "steady drag"), (res.drag_peak, "peak osc. drag"),
                   (res.lift_peak, "peak osc. lift"), (res.resultant, "resultant eq. 46")):
        ax[0].plot(res.base_station - x, y.ravel() / 1e3, label=lab)
    ax[0].set_xlabel("distance from base (m)")
    ax[0].set_ylabel("bending moment (kN m)")
    ax[0].set_title(f"{speed:g} m/s", fontsize=9)
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3)
    for y, lab in ((sweep.steady_drag, "steady drag"), (sweep.oscillatory_drag,
                   "peak osc. drag"), (sweep.oscillatory_lift, "peak osc. lift"),
                   (sweep.resultant, "resultant")):
        ax[1].plot(sweep.speed, y / 1e3, label=lab)
    ax[1].set_xlabel("mean wind speed (m/s)")
    ax[1].set_ylabel("base bending moment (kN m)")
    ax[1].legend(fontsize=8)
    ax[1].grid(alpha=0.3)
    fig.suptitle(f"{vehicle.name}: ground-wind moments", fontsize=10)
    fig.tight_layout()
    files.append(out / "ground_wind_moments.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)

    # up to 1.5x the top of the drag band (centre + 4 half-widths), where the input dies
    c, h = res.drag_psd.features[0]
    f_hz = np.linspace(0.01, 1.5 * (c + 4 * h) / (2 * np.pi), 4000)
    d, lift = res.base_moment_psd(2 * np.pi * f_hz)
    fig, ax1 = plt.subplots(figsize=(7, 4))
    # per Hz for reading: G(f) = 2 pi P(omega)
    ax1.semilogy(f_hz, 2 * np.pi * lift, label="lift plane")
    ax1.semilogy(f_hz, 2 * np.pi * d, label="drag plane")
    for fn in res.modes.frequency[res.modes.frequency < f_hz[-1]]:
        ax1.axvline(fn, color="0.7", lw=0.6)
    top = 2 * np.pi * max(lift.max(), d.max())
    ax1.set_ylim(top * 1e-8, top * 3)
    ax1.set_xlabel("frequency (Hz)")
    ax1.set_ylabel("base moment PSD ((N m)^2/Hz)")
    ax1.set_title("base bending-moment PSD (modes: grey lines)", fontsize=9)
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    fig.tight_layout()
    files.append(out / "ground_wind_psd.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)
    return GroundWindRun(vehicle.name, res, sweep, tuple(files))


def _csv(res: GroundWindLoads, path: Path) -> Path:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["station_m", "distance_from_base_m", "steady_drag_Nm", "peak_drag_Nm",
                    "peak_lift_Nm", "resultant_Nm", "rms_drag_Nm", "rms_lift_Nm",
                    "steady_shear_N", "rms_drag_shear_N", "rms_lift_shear_N"])
        for e in range(res.element_x.shape[0]):
            for end in (0, 1):
                x = res.element_x[e, end]
                w.writerow([f"{x:.6g}", f"{res.base_station - x:.6g}",
                            f"{res.steady_moment[e, end]:.6e}", f"{res.drag_peak[e, end]:.6e}",
                            f"{res.lift_peak[e, end]:.6e}", f"{res.resultant[e, end]:.6e}",
                            f"{res.drag.rms_moment[e, end]:.6e}",
                            f"{res.lift.rms_moment[e, end]:.6e}",
                            f"{res.steady.shear[e, end]:.6e}",
                            f"{res.drag.rms_shear[e, end]:.6e}",
                            f"{res.lift.rms_shear[e, end]:.6e}"])
    return path


def _deflection_csv(res: GroundWindLoads, path: Path) -> Path:
    """Deflection at the nodes: steady, rms drag and lift, and seed eq. 46's u_max."""
    k = 3.0
    u_ds = res.steady.deflection
    u_od, u_ol = res.drag.rms_deflection, res.lift.rms_deflection
    u_max = np.hypot(np.abs(u_ds) + k * u_od, k * u_ol)
    data = np.column_stack([res.modes.x, res.base_station - res.modes.x, u_ds, u_od, u_ol,
                            u_max])
    np.savetxt(path, data, delimiter=",", fmt="%.6e", comments="",
               header="station_m,distance_from_base_m,steady_drag_m,rms_drag_m,rms_lift_m,"
                      "u_max_eq46_3sigma_m")
    return path


def _sweep_csv(sweep: SpeedSweep, path: Path) -> Path:
    """Base moments (N m) vs the reference wind speed (m/s)."""
    data = np.column_stack([sweep.speed, sweep.steady_drag, sweep.oscillatory_drag,
                            sweep.oscillatory_lift, sweep.resultant])
    np.savetxt(path, data, delimiter=",", fmt="%.6e", comments="",
               header="speed_m_s,base_steady_drag_Nm,base_peak_drag_Nm,base_peak_lift_Nm,"
                      "base_resultant_Nm")
    return path

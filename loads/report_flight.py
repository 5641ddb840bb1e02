"""The ``flight`` analysis of the command line: stability table and the 1-cosine gust
response of the vehicle at maximum dynamic pressure (seed 001 Figs. 10-14), with CSV
and PNG output."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from loads.flight import FlightModel, flight_model, read_control
from loads.flight_response import (
    DEFAULT_AMPLITUDE,
    DEFAULT_LENGTH,
    GustTimeResponse,
    RandomGustLoads,
    gust_response,
    random_gust_loads,
)
from loads.flight_stability import StabilityTable, stability
from loads.gust import FlightCondition
from loads.vehicle import default_vehicle_path, vehicle_from


@dataclass(frozen=True)
class FlightRun:
    """Result of ``missile-dynamics flight``: model, stability, gust and rms loads.

    station : the node (m) where the gust's total moment peaks (forward of the gimbal);
    files : written CSV and PNG.
    """

    vehicle: str
    model: FlightModel
    stability: StabilityTable
    gust: GustTimeResponse
    random: RandomGustLoads
    station: float
    gust_shape: str
    files: tuple[Path, ...]

    def as_json(self) -> dict[str, Any]:
        return {"vehicle": self.vehicle, **self.stability.as_json(),
                "files": [str(f) for f in self.files]}

    def text(self) -> str:
        m, g = self.model, self.gust
        c = m.condition
        k = g.element_x[:, 0] <= m.gimbal
        pk = g.peak_moment()[:, 0]
        lines = [
            f"{self.vehicle} -- {m.label}: V = {c.velocity:g} m/s, rho = {c.density:g} "
            f"kg/m^3, q = {c.dynamic_pressure / 1e3:.2f} kPa",
            f"  mass {m.mass:.0f} kg, CG x = {m.cg:.3f} m, I = {m.inertia:.4e} kg m^2, "
            f"thrust {m.thrust / 1e3:.0f} kN (a_x = {m.axial_acceleration:.2f} m/s^2)",
            f"  N_alpha = {m.normal_force:.4e} N/rad, center of pressure x = "
            f"{m.center_of_pressure:.3f} m, mu_alpha = {m.mu_alpha:.4f} 1/s^2, "
            f"mu_c = {m.mu_c:.4f} 1/s^2",
            f"  engines: {m.engine.mass:.0f} kg, CG {m.engine.offset:.2f} m aft of the gimbal "
            f"x = {m.gimbal:g} m, I_e = {m.engine.gimbal_inertia:.0f} kg m^2; K0 = "
            f"{m.K0:.4e}, K1 = {m.K1:.4e} (seed eq 11); {m.engine.equation}",
            f"  autopilot: gyro x = {m.control.gyro_station:g} m, K_theta = "
            f"{m.control.attitude_gain:g}, K_R = {m.control.rate_gain:g} s, G_c = "
            f"{list(m.control.compensation[0])}/{list(m.control.compensation[1])}",
            "",
            self.stability.text(),
            "",
            f"{self.gust_shape} gust {DEFAULT_AMPLITUDE:g} m/s over {DEFAULT_LENGTH:g} m: "
            f"peak alpha_T {np.degrees(np.abs(g.alpha_T).max()):.3f} deg, engine "
            f"{np.degrees(np.abs(g.delta).max()):.3f} deg",
            f"  peak total moment {pk[k].max() / 1e3:.1f} kN m at x = {self.station:g} m "
            f"(pseudostatic {np.abs(g.at(self.station, 'moment_static')).max() / 1e3:.1f}, "
            f"dynamic {np.abs(g.at(self.station, 'moment_dynamic')).max() / 1e3:.1f} kN m; "
            "mode acceleration)",
            f"  random gust ({self.random.spectrum.kind}, sigma {self.random.spectrum.sigma:g}"
            f" m/s): rms moment there {self._rms_at(self.station) / 1e3:.1f} kN m, rms "
            f"alpha_T {np.degrees(self.random.rms_alpha_T):.3f} deg",
            "  moments: " + m.system.modes.moment_convention,
            "  files: " + ", ".join(str(f) for f in self.files),
        ]
        return "\n".join(lines)

    def _rms_at(self, station: float) -> float:
        from beams.conventions import node_section

        e, end = node_section(self.random.element_x, station)
        return float(self.random.rms_moment[e, end])


def run_flight(vehicle_file: Path | None, out: Path, time: float = 60.0,
               velocity: float = 350.0, density: float = 0.44, n_modes: int = 10,
               shape: str = "1-cosine") -> FlightRun:
    """Build the model, its stability table, the gust and rms responses; write
    ``flight_poles.csv``, ``flight_gust_peaks.csv``, ``flight_gust.csv``,
    ``flight_gust.png`` and ``flight_loop.png`` under ``out``."""
    vehicle = vehicle_from(vehicle_file)
    control = read_control(default_vehicle_path() if vehicle_file is None else vehicle_file)
    model = flight_model(vehicle, FlightCondition(time, velocity, density), control,
                         n_modes)
    table = stability(model)
    gust = gust_response(model, shape)
    rnd = random_gust_loads(model)
    pk = gust.peak_moment()[:, 0]
    fwd = np.flatnonzero(gust.element_x[:, 0] <= model.gimbal)
    station = float(gust.element_x[fwd[np.argmax(pk[fwd])], 0])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = [_poles_csv(table, out / "flight_poles.csv"),
             _peaks_csv(gust, rnd, out / "flight_gust_peaks.csv"),
             _history_csv(gust, station, out / "flight_gust.csv")]
    files += _plots(model, table, gust, station, shape, out)
    return FlightRun(vehicle.name, model, table, gust, rnd, station, shape, tuple(files))


def _poles_csv(table: StabilityTable, path: Path) -> Path:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["label", "real", "imag", "frequency_hz", "damping"])
        for p in table.poles:
            w.writerow([p.label, p.s.real, p.s.imag, p.frequency_hz, p.damping])
    return path


def _peaks_csv(g: GustTimeResponse, r: RandomGustLoads, path: Path) -> Path:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["x_m", "peak_total_Nm", "peak_pseudostatic_Nm", "peak_dynamic_Nm",
                    "rms_random_Nm"])
        for e in range(g.element_x.shape[0]):
            w.writerow([g.element_x[e, 0], np.abs(g.moment[e, 0]).max(),
                        np.abs(g.moment_static[e, 0]).max(),
                        np.abs(g.moment_dynamic[e, 0]).max(), r.rms_moment[e, 0]])
    return path


def _history_csv(g: GustTimeResponse, station: float, path: Path) -> Path:
    N = g.q.shape[0]
    head = (["t_s", "alpha_g_rad", "alpha_T_rad", "delta_rad", "M_R_Nm", "M_F_Nm",
             "M_T_Nm"] + [f"q{i + 1}_dd" for i in range(N)])
    data = np.column_stack([g.t, g.alpha_g, g.alpha_T, g.delta,
                            g.at(station, "moment_static"), g.at(station, "moment_dynamic"),
                            g.at(station), g.qdd.T])
    np.savetxt(path, data, delimiter=",", header=",".join(head), comments="")
    return path


def _plots(model: FlightModel, table: StabilityTable, g: GustTimeResponse, station: float,
           shape: str, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(7.5, 8), sharex=True)
    ax[0].plot(g.t, np.degrees(g.alpha_g), label="alpha_g (gust)")
    ax[0].plot(g.t, np.degrees(g.alpha_T), label="alpha_T")
    ax[0].plot(g.t, np.degrees(g.delta), label="delta (engine)")
    ax[0].set_ylabel("deg")
    ax[0].legend(fontsize=8)
    for i in range(min(3, g.q.shape[0])):
        j = [k for k in range(len(model.kind)) if model.kind[k] == "bending"]
        if i < len(j):
            ax[1].plot(g.t, g.qdd[j[i]], label=f"q''  bending {i + 1}")
    ax[1].set_ylabel("modal accel.")
    ax[1].legend(fontsize=8)
    ax[2].plot(g.t, g.at(station, "moment_static") / 1e3, label="M_R pseudostatic")
    ax[2].plot(g.t, g.at(station, "moment_dynamic") / 1e3, label="M_F dynamic")
    ax[2].plot(g.t, g.at(station) / 1e3, "k", label="M_T total")
    ax[2].set_ylabel(f"kN m at x = {station:g} m")
    ax[2].set_xlabel("t (s)")
    ax[2].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(f"{model.label}: {shape} gust response (cf. seed Figs. 13-14)", fontsize=10)
    fig.tight_layout()
    p1 = out / "flight_gust.png"
    fig.savefig(p1, dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(2, 1, figsize=(7.5, 6), sharex=True)
    L = table.loop_response
    ax[0].semilogx(table.omega, 20 * np.log10(np.abs(L)))
    ax[0].axhline(0, color="0.5", lw=0.8)
    ax[0].set_ylabel("|L| (dB)")
    ax[1].semilogx(table.omega, np.degrees(np.unwrap(np.angle(L))))
    ax[1].set_ylabel("phase (deg)")
    ax[1].set_xlabel("rad/s")
    for a in ax:
        a.grid(alpha=0.3)
        for w, kd in zip(model.omega, model.kind):
            a.axvline(w, color="C1" if kd == "slosh" else "C2", lw=0.5, ls=":")
    fig.suptitle(f"{model.label}: loop broken at the actuator command", fontsize=10)
    fig.tight_layout()
    p2 = out / "flight_loop.png"
    fig.savefig(p2, dpi=110)
    plt.close(fig)
    return [p1, p2]

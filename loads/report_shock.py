"""The ``shock`` analysis of the command line: the vehicle on its launcher under the
default ground-shock pulse; shock-spectrum bounds of the bending moment against the
exact modal time history; CSV and PNG of the spectrum and of the moment bounds."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fem.export import write_table_csv
from loads import shock
from loads.shock_bounds import (
    DEFAULT_ZETA,
    METHODS,
    Conservatism,
    ExactPeaks,
    G,
    GroundRecord,
    ShockBounds,
    base_participation,
    conservatism,
    default_pulse,
)
from loads.vehicle import vehicle_from

# Spectrum plot: 0.1-200 Hz, 200 log-spaced points (the launcher modes lie in 0.5-60 Hz).
_SPECTRUM_FREQUENCIES = np.geomspace(0.1, 200.0, 200)
_TABLE_ROWS = 12  # stations printed in the text table (the CSV has every element end)


@dataclass(frozen=True)
class ShockRun:
    """Result of ``missile-dynamics shock``."""

    vehicle: str
    configuration: str
    record: GroundRecord
    zeta: float
    kinds: tuple[str, ...]
    bounds: ShockBounds
    exact: ExactPeaks
    summary: Conservatism
    spectrum: shock.ShockSpectrum
    files: tuple[Path, ...]

    def station_rows(self) -> list[dict[str, float]]:
        """Moment at the aft end of every element (and the nose): exact peak and the four
        estimates (N m)."""
        b, e = self.bounds, self.exact
        rows = []
        for j in range(b.element_x.shape[0]):
            row = {"x_m": float(b.element_x[j, 1]), "exact_Nm": float(e.moment[j, 1])}
            for m in METHODS:
                row[f"{m}_Nm"] = float(b.moment.method(m)[j, 1])
            rows.append(row)
        return rows

    def mode_rows(self) -> list[dict[str, Any]]:
        b = self.bounds
        base = int(np.argmax(self.exact.moment[:, 1]))
        return [{"mode": i + 1, "frequency_hz": float(b.frequency[i]), "kind": self.kinds[i],
                 "gamma": float(b.gamma[i]), "sd_m": float(b.displacement_spectrum[i]),
                 "peak_moment_Nm": float(b.modal_moment[base, 1, i])}
                for i in range(len(b.frequency))]

    def as_json(self) -> dict[str, Any]:
        return {
            "vehicle": self.vehicle, "configuration": self.configuration,
            "pulse": self.record.name, "zeta": self.zeta,
            "moment_convention": "beams.conventions.MOMENT_CONVENTION",
            "modes": self.mode_rows(), "stations": self.station_rows(),
            "conservatism": self.summary.row(), "files": [str(f) for f in self.files],
        }

    def text(self) -> str:
        s = self.summary
        lines = [
            f"{self.vehicle} -- {self.configuration}: lateral ground shock",
            f"  input: {self.record.name} horizontal ground acceleration (assumed default), "
            f"zeta = {self.zeta:g} in every mode",
            "",
            f"{'mode':>4} {'f (Hz)':>8} {'kind':>8} {'Gamma':>10} {'SD (m)':>10} "
            f"{'R_n at max (N m)':>17}",
        ]
        for r in self.mode_rows():
            lines.append(f"{r['mode']:>4} {r['frequency_hz']:8.3f} {r['kind']:>8} "
                         f"{r['gamma']:10.3f} {r['sd_m']:10.3e} {r['peak_moment_Nm']:17.4e}")
        lines += ["", f"{'x (m)':>7} {'exact':>11} " + " ".join(f"{m:>11}" for m in METHODS)]
        rows = self.station_rows()
        pick = np.unique(np.linspace(0, len(rows) - 1, _TABLE_ROWS).round().astype(int))
        for j in pick:
            r = rows[j]
            lines.append(f"{r['x_m']:7.2f} {r['exact_Nm']:11.4e} "
                         + " ".join(f"{r[f'{m}_Nm']:11.4e}" for m in METHODS))
        lines += [
            "",
            f"  bending moment (N m): peak over time |M|; exact = modal time history of the "
            f"same {len(self.bounds.frequency)} modes",
            f"  largest exact moment {s.exact_moment:.4e} N m at x = {s.moment_station:g} m; "
            "estimate / exact there: "
            + ", ".join(f"{m} {r:.3f}" for m, r in zip(METHODS, s.moment_ratio)),
            "  nose deflection estimate / exact: "
            + ", ".join(f"{m} {r:.3f}" for m, r in zip(METHODS, s.nose_ratio)),
            "  files: " + ", ".join(str(f) for f in self.files),
        ]
        return "\n".join(lines)


def run_shock(vehicle_file: Path | None, out: Path, n_modes: int = 12,
              zeta: float = DEFAULT_ZETA) -> ShockRun:
    """Launcher configuration at lift-off under :func:`loads.shock_bounds.default_pulse`;
    writes ``shock_spectrum.csv/.png`` and ``shock_moment_bounds.csv/.png`` under
    ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    vehicle = vehicle_from(vehicle_file)
    cfg = vehicle.configuration("launcher", 0.0)
    modes = cfg.modes(n_modes)
    gamma = base_participation(cfg.model, modes, (cfg.thrust_station,))
    rec = default_pulse()
    summary, bounds, exact = conservatism(modes, gamma, rec, zeta)
    spec = {k: shock.srs(rec.acceleration, rec.sample_rate, _SPECTRUM_FREQUENCIES, zeta=zeta,
                         kind=k) for k in shock.KINDS}
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = [_spectrum_csv(out / "shock_spectrum.csv", spec),
             _spectrum_png(out / "shock_spectrum.png", spec, rec, bounds)]
    run = ShockRun(vehicle.name, cfg.label, rec, zeta, modes.kind, bounds, exact, summary,
                   spec["relative_displacement"], ())
    files += [_bounds_csv(out / "shock_moment_bounds.csv", run),
              _bounds_png(out / "shock_moment_bounds.png", run)]
    return ShockRun(vehicle.name, cfg.label, rec, zeta, modes.kind, bounds, exact, summary,
                    spec["relative_displacement"], tuple(files))


def _spectrum_csv(path: Path, spec: dict[str, shock.ShockSpectrum]) -> Path:
    f = spec["relative_displacement"].frequency
    cols = {"frequency_hz": f}
    for k, s in spec.items():
        unit = {"absolute_acceleration": "mps2", "relative_displacement": "m",
                "pseudo_velocity": "mps"}[k]
        cols[f"{k}_maximax_{unit}"] = s.maximax
        cols[f"{k}_primary_{unit}"] = s.primary
        cols[f"{k}_residual_{unit}"] = s.residual
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        w.writerows(np.column_stack(list(cols.values())).tolist())
    return path


def _spectrum_png(path: Path, spec, rec: GroundRecord, bounds: ShockBounds) -> Path:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    aa, sd = spec["absolute_acceleration"], spec["relative_displacement"]
    axes[0].loglog(aa.frequency, aa.maximax / G, "k", lw=1.6, label="maximax")
    axes[0].loglog(aa.frequency, aa.primary / G, "--", color="C0", lw=1, label="primary")
    axes[0].loglog(aa.frequency, aa.residual / G, ":", color="C3", lw=1.2, label="residual")
    axes[0].set_ylabel("absolute acceleration (g)")
    axes[1].loglog(sd.frequency, sd.maximax, "k", lw=1.6, label="SD maximax")
    axes[1].loglog(bounds.frequency, bounds.displacement_spectrum, "o", color="C1", ms=4,
                   label="at the modes")
    axes[1].set_ylabel("relative displacement (m)")
    for ax in axes:
        ax.set_xlabel("natural frequency (Hz)")
        ax.grid(which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"shock spectra of the {rec.name} ground acceleration, "
                 f"zeta = {aa.zeta:g}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _bounds_csv(path: Path, run: ShockRun) -> Path:
    return write_table_csv(path, run.station_rows())


def _bounds_png(path: Path, run: ShockRun) -> Path:
    import matplotlib.pyplot as plt

    rows = run.station_rows()
    x = np.array([r["x_m"] for r in rows])
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    ax.plot(x, [r["exact_Nm"] / 1e6 for r in rows], "k", lw=2.2, label="exact (modal history)")
    for m, style in zip(METHODS, ("-", "--", "-.", ":")):
        ax.plot(x, [r[f"{m}_Nm"] / 1e6 for r in rows], style, lw=1.2, label=m.upper())
    ax.set_xlabel("station x from nose (m)")
    ax.set_ylabel("peak bending moment (MN m)")
    ax.set_title(f"{run.vehicle} on the launcher, {run.record.name}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path

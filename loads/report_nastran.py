"""The ``nastran`` command: the stick model of one configuration as a NASTRAN deck, read
back with pyNastran, its mass properties and section rigidities compared with ours."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from beams.nastran import DeckReadBack, read_back, write_bdf
from beams.properties import MassProperties
from fem.export import write_table_csv
from loads.vehicle import Configuration, vehicle_from


@dataclass(frozen=True)
class NastranRun:
    """Result of ``missile-dynamics nastran``.

    Attributes
    ----------
    vehicle : vehicle name
    configuration : the configuration written
    deck : path of the bulk-data deck
    ours : mass properties of the stick model (:meth:`beams.StickModel.mass_properties`)
    read : the deck read back with pyNastran
    files : every file written (deck, comparison CSV)
    """

    vehicle: str
    configuration: Configuration
    deck: Path
    ours: MassProperties
    read: DeckReadBack
    files: tuple[Path, ...]

    def rows(self) -> list[dict[str, Any]]:
        """Mass properties, ours beside the deck's (SI units as the model)."""
        o, r = self.ours, self.read
        pairs = [("mass", "kg", o.mass, r.mass), ("cg_station", "m", o.cg, r.cg),
                 ("pitch_inertia_about_cg", "kg m^2", o.pitch_inertia, r.pitch_inertia)]
        return [{"quantity": q, "unit": u, "ours": a, "deck": b,
                 "relative_difference": (b - a) / a} for q, u, a, b in pairs]

    def section_differences(self) -> dict[str, float]:
        """Largest relative difference per bay between the deck's rigidities and ours."""
        m, r = self.configuration.model, self.read
        out = {"EI": _max_rel(r.EI, m.EI), "rhoA": _max_rel(r.rhoA, m.rhoA)}
        finite = np.isfinite(m.KAG)
        out["KAG"] = _max_rel(r.KAG[finite], m.KAG[finite]) if finite.any() else 0.0
        if m.EA is not None:
            out["EA"] = _max_rel(r.EA, m.EA)
        return out

    def as_json(self) -> dict[str, Any]:
        r = self.read
        return {
            "vehicle": self.vehicle,
            "configuration": self.configuration.label,
            "deck": str(self.deck),
            "cards": {"GRID": r.n_grids, "CBAR": r.n_bars, "CONM2": r.n_conm2,
                      "CELAS2": r.n_celas2},
            "mass_properties": self.rows(),
            "pynastran_izz_kgm2": r.pynastran_izz,
            "bar_line_inertia_kgm2": r.bar_line_inertia,
            "section_max_relative_difference": self.section_differences(),
            "files": [str(f) for f in self.files],
        }

    def text(self) -> str:
        r = self.read
        lines = [
            f"{self.vehicle} -- {self.configuration.label}: NASTRAN deck {self.deck}",
            f"  {r.n_grids} GRID, {r.n_bars} CBAR, {r.n_conm2} CONM2, {r.n_celas2} CELAS2; "
            "read back with pyNastran read_bdf",
            "",
            f"{'quantity':>24} {'unit':>7} {'ours':>18} {'deck':>18} {'rel. diff':>10}",
        ]
        for row in self.rows():
            lines.append(f"{row['quantity']:>24} {row['unit']:>7} {row['ours']:18.10g} "
                         f"{row['deck']:18.10g} {row['relative_difference']:10.1e}")
        sec = ", ".join(f"{k} {v:.1e}" for k, v in self.section_differences().items())
        lines += [
            "",
            f"  deck pitch inertia = pyNastran Izz {r.pynastran_izz:.10g} + bar line inertia "
            f"sum m L^2/12 = {r.bar_line_inertia:.6g}",
            "    (pyNastran's mass_properties puts each bar's mass at the bar's centre)",
            f"  section rigidities read back, max relative difference per bay: {sec}",
            "  the deck has no axial preload: compare its SOL 103 modes with ours at zero "
            "axial acceleration",
            "  files: " + ", ".join(str(f) for f in self.files),
        ]
        return "\n".join(lines)


def run_nastran(vehicle_file: Path | None, config: str, time: float, out: Path,
                n_modes: int | None = 12, axial: bool = False) -> NastranRun:
    """Write ``nastran_<config>[_t<time>].bdf`` and its mass-property comparison CSV
    under ``out``; read the deck back with pyNastran."""
    vehicle = vehicle_from(vehicle_file)
    cfg = vehicle.configuration(config, time)
    stem = f"nastran_{config}" + (f"_t{time:g}" if config == "flight" else "")
    out = Path(out)
    deck = write_bdf(cfg.model, out / f"{stem}.bdf", title=f"{vehicle.name}: {cfg.label}",
                     n_modes=n_modes, axial=axial, source=str(vehicle.source))
    run = NastranRun(vehicle=vehicle.name, configuration=cfg, deck=deck,
                     ours=cfg.model.mass_properties(), read=read_back(deck), files=(deck,))
    table = write_table_csv(out / f"{stem}_mass_properties.csv", run.rows())
    return NastranRun(vehicle=run.vehicle, configuration=cfg, deck=deck, ours=run.ours,
                      read=run.read, files=(deck, table))


def _max_rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a / b - 1.0)))

"""The ``nastran`` command: the stick model of one configuration as a NASTRAN deck, read
back with pyNastran, its mass properties and section rigidities compared with ours."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from beams.nastran import read_back, write_bdf
from fem.export import write_table_csv
from loads.options import NastranOptions
from loads.report.output import Column, Output, Table
from loads.vehicle import Vehicle


def reference_material(vehicle: Vehicle) -> tuple[float, float]:
    """``(E, G)`` that split the deck's section products: the longitudinal model's wall
    material where the vehicle gives one, else aluminium (72 GPa, 27.5 GPa) in its units.
    Any positive pair reproduces EI, KAG and EA exactly."""
    u = vehicle.units
    lon = vehicle.longitudinal
    if lon is not None:
        return lon.E, lon.E / (2 * (1 + lon.nu))
    return u.from_si(72.0e9, "pressure"), u.from_si(27.5e9, "pressure")


def nastran_output(vehicle: Vehicle, options: NastranOptions, out: Path) -> Output:
    """Write ``nastran_<config>[_t<time>].bdf`` and its mass-property comparison CSV
    under ``out``; read the deck back with pyNastran (the ``[nastran]`` extra)."""
    u = vehicle.units
    cfg = vehicle.configuration(options.config, options.time)
    stem = f"nastran_{cfg.config}" + (f"_t{cfg.time:g}" if cfg.config == "flight" else "")
    out = Path(out)
    E, G = reference_material(vehicle)
    source = str(vehicle.source.path) if vehicle.source else "built in Python"
    deck = write_bdf(cfg.model, out / f"{stem}.bdf", title=f"{vehicle.name}: {cfg.label}",
                     n_modes=options.n_modes or None, axial=options.axial, modulus=E,
                     shear_modulus=G, source=source)
    ours, r = cfg.model.mass_properties(), read_back(deck)
    pairs = [("mass", u.label("mass"), ours.mass, r.mass),
             ("cg_station", u.length, ours.cg, r.cg),
             ("pitch_inertia_about_cg", u.label("inertia"), ours.pitch_inertia,
              r.pitch_inertia)]
    rows = [{"quantity": q, "unit": un, "ours": a, "deck": b,
             "relative_difference": (b - a) / a} for q, un, a, b in pairs]
    table_csv = write_table_csv(out / f"{stem}_mass_properties.csv", rows)
    m = cfg.model
    # the bays' own PBARs come first (ids 1..n); copies with NSM for the elements under
    # line masses follow (beams.nastran.LINE_PBAR0): compared per bay
    n = len(m.EI)
    diffs = {"EI": _max_rel(r.EI[:n], m.EI), "rhoA": _max_rel(r.rhoA[:n], m.rhoA)}
    finite = np.isfinite(m.KAG)
    diffs["KAG"] = _max_rel(r.KAG[:n][finite], m.KAG[finite]) if finite.any() else 0.0
    if m.EA is not None:
        diffs["EA"] = _max_rel(r.EA[:n], m.EA)
    table = Table("mass properties, ours beside the deck's (read back with pyNastran "
                  "read_bdf)",
                  (Column("quantity"), Column("unit"), Column("ours", fmt=".10g"),
                   Column("deck", fmt=".10g"), Column("rel. diff", fmt=".1e")),
                  tuple((q, un, a, b, (b - a) / a) for q, un, a, b in pairs))
    summary = (f"NASTRAN deck {deck}: {r.n_grids} GRID, {r.n_bars} CBAR, {r.n_conm2} "
               f"CONM2, {r.n_celas2} CELAS2",)
    notes = (f"deck pitch inertia = pyNastran Izz {r.pynastran_izz:.10g} + bar line inertia "
             f"sum m L^2/12 = {r.bar_line_inertia:.6g}",
             "  (pyNastran's mass_properties puts each bar's mass at the bar's centre)",
             "section rigidities read back, max relative difference per bay: "
             + ", ".join(f"{k} {v:.1e}" for k, v in diffs.items()),
             "the deck has no axial preload: compare its SOL 103 modes with ours at zero "
             "axial acceleration")
    data = {"vehicle": vehicle.name, "configuration": cfg.label, "deck": str(deck),
            "units": u.name,
            "cards": {"GRID": r.n_grids, "CBAR": r.n_bars, "CONM2": r.n_conm2,
                      "CELAS2": r.n_celas2},
            "mass_properties": rows, "pynastran_izz": r.pynastran_izz,
            "bar_line_inertia": r.bar_line_inertia,
            "section_max_relative_difference": diffs}
    return Output(f"{vehicle.name} -- {cfg.label}: NASTRAN bulk data", summary, (table,),
                  notes, (), (deck, table_csv), data)


def _max_rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a / b - 1.0)))

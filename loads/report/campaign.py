"""Presenting a campaign: the cases table, envelope tables, CSV, VTU and figures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fem.export import write_table_csv, write_vtu
from loads.campaign import CampaignResult, Envelope, envelopes
from loads.report import figures
from loads.report.output import Column, Output, Table


def campaign_output(result: CampaignResult, out: Path) -> Output:
    """Write ``campaign_cases.csv``, one ``envelope_<output>.csv`` and PNG per
    station-wise output, and ``campaign_envelopes.vtu`` under ``out``."""
    out = Path(out)
    camp, u = result.campaign, result.campaign.vehicle.units
    env = envelopes(result)
    scalars = sorted({s.name for r in result.records for s in r.output.scalars})
    kinds = {s.name: s.kind for r in result.records for s in r.output.scalars}

    def head(name: str) -> str:
        k = kinds.get(name)
        return f"{name}_{u.tag(k)}" if k else name

    files = [write_table_csv(out / "campaign_cases.csv", [
        {"name": c.name, "analysis": c.analysis, "status": r.status, "error": r.error,
         "elapsed_s": round(r.elapsed_s, 3), "params": repr(c.parameters),
         **{head(k): _scalar(r, k) for k in scalars}} for c, r in result.entries()])]
    if env:
        files.append(envelopes_to_vtu(env, out / "campaign_envelopes.vtu"))
    figs = []
    tables = [Table(
        f"cases ({len(result.computed)} computed now, {len(result.reused)} read from "
        f"{result.store}, {len(result.failed)} failed"
        + (f", {len(result.pending)} still being computed by another run)"
           if result.pending else ")"),
        (Column("case"), Column("analysis"), Column("time", "s", ".2f"), Column("status")),
        tuple((c.name, c.analysis, r.elapsed_s, _status(r)) for c, r in result.entries()))]
    for name, e in env.items():
        unit = u.label(e.kind)
        files.append(write_table_csv(out / f"envelope_{name}.csv", [
            {f"station_{u.tag('length')}": row.station, f"max_{u.tag(e.kind)}": row.maximum,
             "max_case": row.max_case, f"min_{u.tag(e.kind)}": row.minimum,
             "min_case": row.min_case} for row in e.rows()]))
        figs.append(_envelope_png(result, e, out / f"envelope_{name}.png"))
        files.append(figs[-1].path)
        div, sunit = figures.scale_of(u, e.kind, e.maximum, e.minimum)
        tiny = 1e-9 * float(np.abs(e.maximum).max(initial=0.0))  # round-off -> 0
        tables.append(Table(
            f"envelope of {name} over the {len(e.cases)} cases that compute it",
            (Column("x", u.length, ".2f"), Column("max", sunit, ".4g"), Column("case"),
             Column("min", sunit, ".4g"), Column("case")),
            tuple((row.station, _zero(row.maximum, tiny) / div, row.max_case,
                   _zero(row.minimum, tiny) / div, row.min_case) for row in e.rows()),
            note=f"values in {unit}" if sunit != unit else ""))
    data = {"campaign": camp.name, "vehicle": camp.vehicle.name, "store": str(result.store),
            "units": {"station": u.length} | {n: u.label(e.kind) for n, e in env.items()},
            "cases": [{"name": c.name, "analysis": c.analysis, "status": r.status,
                       "error": r.error, "elapsed_s": r.elapsed_s,
                       "scalars": {s.name: s.value for s in r.output.scalars}}
                      for c, r in result.entries()],
            "computed": list(result.computed), "reused": list(result.reused),
            "failed": list(result.failed), "pending": list(result.pending),
            "envelopes": {k: [vars(row) for row in e.rows()] for k, e in env.items()}}
    summary = (f"vehicle {camp.vehicle.name}; {len(result.records)} cases",)
    return Output(f"campaign: {camp.name}", summary, tuple(tables), (), tuple(figs),
                  tuple(files), data)


def _scalar(record, name: str) -> float | str:
    for s in record.output.scalars:
        if s.name == name:
            return s.value
    return ""


def _zero(v: float, tiny: float) -> float:
    return 0.0 if abs(v) < tiny else v


def _envelope_png(result: CampaignResult, e: Envelope, path: Path) -> figures.SavedFigure:
    u = result.campaign.vehicle.units
    div, unit = figures.scale_of(u, e.kind, e.maximum, e.minimum)
    fig, ax = figures.new_figure(7, 4.2)
    a = ax[0, 0]
    first = True
    for _, rec in result.ok():
        for o in rec.output.stations_outputs:
            if o.name == e.output:
                a.plot(o.stations, np.asarray(o.values) / div, color="0.75", lw=0.8,
                       label="each case" if first else None)
                first = False
    a.plot(e.stations, e.maximum / div, "C3", lw=2, label="max over cases")
    a.plot(e.stations, e.minimum / div, "C0", lw=2, label="min over cases")
    figures.station_axis(a, u)
    a.set_ylabel(f"{e.output.replace('_', ' ')} ({unit})")
    a.set_title(f"{result.campaign.name}: {e.output}", fontsize=9)
    figures.finish(a)
    return figures.save(fig, path, (
        f"{e.output.replace('_', ' ')} along the vehicle for each of the {len(e.cases)} "
        "cases, with their maximum and minimum."))


def envelopes_to_vtu(env: dict[str, Envelope], path: Path) -> Path:
    """The envelopes as point data on a line along the vehicle axis (x = station), one
    ``<output>_max`` / ``<output>_min`` pair per output, for ParaView. Outputs on other
    stations than the first output's are left out (a campaign of one vehicle has one
    station set; its CSV files carry every output regardless)."""
    first = next(iter(env.values()))
    x = first.stations
    data = {}
    for name, e in env.items():
        if e.stations.shape != x.shape or not np.allclose(e.stations, x):
            continue  # envelopes() already refuses mixed stations within one output
        data[f"{name}_max"], data[f"{name}_min"] = e.maximum, e.minimum
    points = np.zeros((x.size, 3))
    points[:, 0] = x
    lines = np.column_stack([np.arange(x.size - 1), np.arange(1, x.size)])
    return write_vtu(path, points, lines, data)


def _status(record) -> str:
    if record.ok:
        return "ok"
    if record.status == "pending":
        return "pending: being computed by another run (run again to read it)"
    return f"FAILED: {record.error}"

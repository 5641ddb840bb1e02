"""Presenting the design loads: the diagrams of every event with their envelope, the line
loads, the margins table and the governing events; CSV and VTU of the envelopes."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from fem.export import write_table_csv, write_vtu
from loads.design.loads import BayMargin, DesignLoads
from loads.report import figures
from loads.report.output import Column, Output, Table

_QUANTITIES = (("moment", "bending moment |M|", "moment"),
               ("shear", "shear |V|", "force"),
               ("compression", "axial compression P", "force"),
               ("tension", "axial tension", "force"))


def design_output(d: DesignLoads, out: Path) -> Output:
    """Write ``design_envelope.csv``, ``design_events.csv``, ``design_margins.csv``,
    ``design_envelope.vtu`` and the diagrams under ``out``."""
    u, out = d.units, Path(out)
    env = d.envelope
    L, F, M, N = (u.tag(k) for k in ("length", "force", "moment", "line_load"))
    rows = []
    for i, x in enumerate(d.stations):
        row: dict[str, Any] = {f"station_{L}": float(x)}
        for q, _, kind in _QUANTITIES:
            g = getattr(env, q)
            tag = u.tag(kind)
            row[f"{q}_{tag}"] = None if g is None else float(g.values[i])
            row[f"{q}_event"] = "" if g is None else g.event[i]
            row[f"{q}_when"] = "" if g is None else g.when[i]
        rows.append(row)
    files = [write_table_csv(out / "design_envelope.csv", rows)]
    ev_rows = []
    for e in d.events:
        ll = d.line_loads[e.name]
        for i, x in enumerate(d.stations):
            ev_rows.append({"event": e.name, f"station_{L}": float(x),
                            f"moment_{M}": float(e.moment[i]),
                            f"shear_{F}": None if e.shear is None else float(e.shear[i]),
                            f"compression_{F}": float(e.compression[i]),
                            f"tension_{F}": float(e.tension[i]),
                            f"line_load_compression_{N}": float(ll.compression[i]),
                            f"line_load_tension_{N}": float(ll.tension[i]),
                            "moment_when": e.moment_when[i]})
    files.append(write_table_csv(out / "design_events.csv", ev_rows))
    files.append(write_table_csv(out / "design_margins.csv",
                                 [_margin_row(m, L, N) for m in d.margins]))
    files.append(_vtu(d, out / "design_envelope.vtu"))
    pngs = (diagrams(d, out / "design_loads.png"), _line_load_plot(d, out / "line_loads.png"))
    files += [p.path for p in pngs]

    tables = (_governing_table(d), _margin_table(d), _events_table(d))
    neg = d.negative
    summary = [f"{len(d.events)} load events on {d.stations.size} stations; factors of "
               f"safety {d.spec.yield_factor:g} (yield), {d.spec.ultimate_factor:g} "
               "(ultimate)"]
    summary += [f"{e.name}: {e.description}" for e in d.events]
    summary += [f"not computed: {n}: {w}" for n, w in d.skipped]
    if neg:
        summary.append("NEGATIVE MARGINS: " + "; ".join(
            f"bay {m.bay + 1} ({m.x_fwd:g}-{m.x_aft:g} {u.length}) in {m.event}: "
            f"MS {m.least:+.3f}" for m in neg))
    elif any(m.least is not None for m in d.margins):
        summary.append("no negative margin")
    else:
        summary.append("no allowables in the station table: line loads only, no margins")
    notes = ("Moment and shear are magnitudes; axial compression positive. Each value is "
             "the event's peak at that station (true peaks between samples where the "
             "analysis computes them), with the time or case it comes from.",
             "Line loads N = P/(2 pi R) + |M|/(pi R^2) -/+ p R/2 with R half the bay's "
             "outer diameter and p the ullage pressure of a tank whose wall the bay is; "
             "margins MS = allowable / (FS x N) - 1, compression at ultimate against "
             "buckling, tension at ultimate and yield.")
    data = {"vehicle": d.vehicle,
            "units": {"station": u.length, "moment": u.label("moment"),
                      "force": u.force, "line_load": u.label("line_load")},
            "factors": {"yield": d.spec.yield_factor, "ultimate": d.spec.ultimate_factor},
            "events": [{"name": e.name, "description": e.description} for e in d.events],
            "skipped": [{"name": n, "why": w} for n, w in d.skipped],
            "governing": {q: [{"from": a, "to": b, "event": ev}
                              for a, b, ev in env.governing_events(q)]
                          for q, _, _ in _QUANTITIES},
            "envelope": rows,
            "margins": [_margin_row(m, L, N) for m in d.governing_margins()],
            "negative_margins": [_margin_row(m, L, N) for m in neg]}
    return Output(f"{d.vehicle} -- design loads", tuple(summary), tables, notes, pngs,
                  tuple(files), data)


def _json_margin(v: float | None) -> float | str | None:
    """A margin as JSON: ``"no load"`` where the bay is not loaded that way (inf)."""
    if v is None:
        return None
    return "no load" if math.isinf(v) else v


def _margin_row(m: BayMargin, L: str, N: str) -> dict[str, Any]:
    return {"bay": m.bay + 1, f"x_fwd_{L}": m.x_fwd, f"x_aft_{L}": m.x_aft,
            "event": m.event, f"line_load_compression_{N}": m.compression,
            f"at_compression_{L}": m.at_compression, f"line_load_tension_{N}": m.tension,
            f"at_tension_{L}": m.at_tension, "pressure_relief": m.pressure,
            "ms_compression_ultimate": _json_margin(m.ms_compression),
            "ms_tension_ultimate": _json_margin(m.ms_tension),
            "ms_tension_yield": _json_margin(m.ms_tension_yield)}


def _ms(v: float | None) -> Any:
    if v is None:
        return "-"
    return "no load" if math.isinf(v) else float(v)


def _governing_table(d: DesignLoads) -> Table:
    u = d.units
    rows = []
    for q, label, _ in _QUANTITIES:
        for a, b, ev in d.envelope.governing_events(q):
            rows.append((label, float(a), float(b), ev))
    return Table("which event governs which part of the vehicle (envelope)",
                 (Column("quantity"), Column("from x", u.length, ".3f"),
                  Column("to x", u.length, ".3f"), Column("governing event")),
                 tuple(rows))


def _margin_table(d: DesignLoads) -> Table:
    u = d.units
    gov = d.governing_margins()
    div, unit = figures.scale_of(u, "line_load", [m.compression for m in gov],
                                 [m.tension for m in gov])
    rows = tuple((m.bay + 1, m.x_fwd, m.x_aft, m.event, m.compression / div,
                  m.tension / div, _ms(m.ms_compression), _ms(m.ms_tension),
                  _ms(m.ms_tension_yield),
                  "NEGATIVE" if m.least is not None and m.least < 0 else "")
                 for m in gov)
    return Table(
        f"margins of safety per bay, governing event (compression at ultimate x"
        f"{d.spec.ultimate_factor:g}, tension at ultimate and yield x"
        f"{d.spec.yield_factor:g}; '-': no allowable given)",
        (Column("bay"), Column("x_fwd", u.length, ".3f"), Column("x_aft", u.length, ".3f"),
         Column("event"), Column("N_c limit", unit, ".4g"), Column("N_t limit", unit, ".4g"),
         Column("MS comp.", "", "+.3f"), Column("MS tens. ult.", "", "+.3f"),
         Column("MS tens. yield", "", "+.3f"), Column("flag")), rows)


def _events_table(d: DesignLoads) -> Table:
    u = d.units
    dm, mu = figures.scale_of(u, "moment", *(e.moment for e in d.events))
    df, fu = figures.scale_of(u, "force", *(e.compression for e in d.events))
    rows = []
    for e in d.events:
        i = int(np.argmax(e.moment))
        j = int(np.argmax(e.compression))
        rows.append((e.name, e.moment[i] / dm, float(d.stations[i]), e.moment_when[i],
                     e.compression[j] / df, float(d.stations[j])))
    return Table("largest moment and compression of each event",
                 (Column("event"), Column("max |M|", mu, ".4g"), Column("at x", u.length, ".3f"),
                  Column("when"), Column("max P", fu, ".4g"), Column("at x ", u.length, ".3f")),
                 tuple(rows))


def _vtu(d: DesignLoads, path: Path) -> Path:
    """Envelopes and each event's loads as point data on the vehicle axis (ParaView)."""
    x = d.stations
    data: dict[str, np.ndarray] = {}
    for q, _, _ in _QUANTITIES:
        g = getattr(d.envelope, q)
        if g is not None:
            data[f"envelope_{q}"] = g.values
    for e in d.events:
        key = e.name.replace(" ", "_")
        data[f"{key}_moment"] = e.moment
        data[f"{key}_compression"] = e.compression
        if e.shear is not None:
            data[f"{key}_shear"] = e.shear
        data[f"{key}_line_load_compression"] = d.line_loads[e.name].compression
    points = np.zeros((x.size, 3))
    points[:, 0] = x
    lines = np.column_stack([np.arange(x.size - 1), np.arange(1, x.size)])
    return write_vtu(path, points, lines, data)


def diagrams(d: DesignLoads, path: Path) -> figures.SavedFigure:
    """M(x), V(x), P(x) of every event (thin) and their envelope (thick black)."""
    u = d.units
    fig, axes = figures.new_figure(12, 9, 3, 1, sharex=True)
    for ax, (q, label, kind) in zip(axes[:, 0], _QUANTITIES[:3]):
        vals = [getattr(e, q) for e in d.events if getattr(e, q) is not None]
        div, unit = figures.scale_of(u, kind, *vals)
        for k, e in enumerate(d.events):
            v = getattr(e, q)
            if v is not None:  # stations the event's stack does not hold: no line
                ax.plot(d.stations, np.where(np.asarray(e.present), v / div, np.nan), lw=1.0,
                        color=f"C{k % 10}", label=e.name)
        g = getattr(d.envelope, q)
        if g is not None:
            ax.plot(d.stations, g.values / div, "k-", lw=2.2, alpha=0.5, label="envelope")
        if q == "compression":
            t = d.envelope.tension
            ax.plot(d.stations, -t.values / div, "k--", lw=1.2, alpha=0.5,
                    label="envelope of tension (as -P)")
            ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_ylabel(f"{label} ({unit})")
        figures.finish(ax)
    axes[0, 0].legend(fontsize=7, ncol=2)
    figures.station_axis(axes[-1, 0], u)
    fig.suptitle(f"{d.vehicle}: design load diagrams", fontsize=10)
    return figures.save(fig, path, (
        "Design load diagrams along the vehicle: bending moment, shear and axial "
        "compression of every load event (thin coloured lines) and their envelope "
        "(thick grey); the axial panel also shows the tension envelope as negative P."))


def _line_load_plot(d: DesignLoads, path: Path) -> figures.SavedFigure:
    """Compression line load of every event, the bays' buckling allowables over the
    ultimate factor (the limit line load each bay may carry)."""
    u = d.units
    fig, axes = figures.new_figure(12, 4.5)
    ax = axes[0, 0]
    vals = [d.line_loads[e.name].compression for e in d.events]
    div, unit = figures.scale_of(u, "line_load", *vals)
    for k, e in enumerate(d.events):
        ax.plot(d.stations, np.where(np.asarray(e.present), d.line_loads[e.name].compression / div,
                                     np.nan), lw=1.0, color=f"C{k % 10}", label=e.name)
    allow = None if d.allowables is None else d.allowables.compression
    if allow is not None:
        b = d.bay_stations
        first = True
        for i, a in enumerate(allow):
            if a is not None:
                ax.plot([b[i], b[i + 1]], [a / d.spec.ultimate_factor / div] * 2, "r-",
                        lw=2, label="buckling allowable / FS_ult" if first else None)
                first = False
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_ylabel(f"compression line load N_c ({unit})")
    figures.station_axis(ax, u)
    figures.finish(ax)
    ax.set_title("equivalent axial line loads (limit), pressure relief included", fontsize=9)
    return figures.save(fig, path, (
        "Compression line load along the vehicle for every event, with each bay's "
        "buckling allowable divided by the ultimate factor of safety where the station "
        "table gives one: a curve above the red bar is a negative margin."))

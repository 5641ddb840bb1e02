"""Presenting a campaign: the cases table, envelope tables, CSV, VTU and figures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fem.export import write_table_csv, write_vtu
from loads.campaign import CampaignResult, Envelope, envelopes
from loads.campaign.envelopes import monte_carlo_statistics
from loads.campaign.statistics import NOT_NORMAL_ALPHA, OutputStatistics, convergence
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
        _case_rows(result),
        note="each Monte-Carlo set is one row (its failed cases listed); every case is in "
             "campaign_cases.csv" if camp.groups() else "")]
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
            note=f"the CSV holds the values in {unit}" if sunit != unit else ""))
    stats = monte_carlo_statistics(result)
    for gi, (group, by_output) in enumerate(stats.items()):
        for name, st in by_output.items():
            files.append(write_table_csv(out / f"statistics_{gi + 1}_{name}.csv",
                                         _statistics_csv(st, u)))
            tables.append(_statistics_table(group, st, u))
        figs.append(_convergence_png(result, group, by_output,
                                     out / f"statistics_{gi + 1}_convergence.png"))
        files.append(figs[-1].path)
    data = {"campaign": camp.name, "vehicle": camp.vehicle.name, "store": str(result.store),
            "units": {"station": u.length} | {n: u.label(e.kind) for n, e in env.items()},
            "cases": [{"name": c.name, "analysis": c.analysis, "status": r.status,
                       "error": r.error, "elapsed_s": r.elapsed_s,
                       "scalars": {s.name: s.value for s in r.output.scalars}}
                      for c, r in result.entries()],
            "computed": list(result.computed), "reused": list(result.reused),
            "failed": list(result.failed), "pending": list(result.pending),
            "envelopes": {k: [vars(row) for row in e.rows()] for k, e in env.items()},
            "statistics": {g: {k: st.rows() for k, st in by.items()}
                           for g, by in stats.items()}}
    summary = (f"vehicle {camp.vehicle.name}; {len(result.records)} cases",)
    return Output(f"campaign: {camp.name}", summary, tuple(tables), (), tuple(figs),
                  tuple(files), data)


def _case_rows(result: CampaignResult) -> tuple[tuple, ...]:
    """One row per case, but one per Monte-Carlo set (with its failures named)."""
    rows: list[tuple] = []
    done: set[str] = set()
    for c, r in result.entries():
        if not c.group:
            rows.append((c.name, c.analysis, r.elapsed_s, _status(r)))
        elif c.group not in done:
            done.add(c.group)
            members = [(k, rec) for k, rec in result.entries() if k.group == c.group]
            bad = [k.name for k, rec in members if not rec.ok]
            status = f"{len(members) - len(bad)} ok" + (
                f", {len(bad)} not: " + ", ".join(bad[:5]) + (" ..." if len(bad) > 5 else "")
                if bad else "")
            rows.append((c.group, c.analysis, sum(rec.elapsed_s for _, rec in members),
                         status))
    return tuple(rows)


def _statistics_csv(st: OutputStatistics, u) -> list[dict]:
    tag = u.tag(st.kind)
    rows = []
    for row in st.rows():
        rows.append({(f"station_{u.tag('length')}" if k == "station" else
                      k if k in ("n", "max_case") else f"{k.replace(' ', '_')}_{tag}"): v
                     for k, v in row.items()})
    return rows


def _statistics_table(group: str, st: OutputStatistics, u) -> Table:
    div, sunit = figures.scale_of(u, st.kind, st.maximum, st.mean)
    cols = [Column("x", u.length, ".2f"), Column("mean", sunit, ".4g"),
            Column("std", sunit, ".3g"), Column("max", sunit, ".4g"), Column("max case")]
    for lim in st.limits:
        cols += [Column(f"{lim.level.label} normal", sunit, ".4g"),
                 Column(f"{lim.level.label} order", sunit, ".4g")]
    rows = []
    for i, x in enumerate(st.stations):
        row: list = [float(x), st.mean[i] / div, st.std[i] / div, st.maximum[i] / div,
                     st.max_case[i]]
        for lim in st.limits:
            row += [lim.normal[i] / div,
                    "-" if lim.order_bound is None else lim.order_bound[i] / div]
        rows.append(tuple(row))
    notes = [f"{lim.level.label}: k = {lim.factor:.4f} (one-sided normal tolerance factor, "
             f"noncentral t, n = {st.n}); order bound: "
             + (_largest(lim.rank) if lim.rank is not None else
                f"needs {lim.cases_needed} cases, {st.n} run") for lim in st.limits]
    for lim in st.limits:
        if lim.not_normal is None or not lim.not_normal.any():
            continue
        notes.append(f"at {int(lim.not_normal.sum())} of {st.stations.size} stations the "
                     f"{lim.level.label} order bound lies too high for a normal population "
                     f"(beyond its {100 * (1 - NOT_NORMAL_ALPHA):g} % range): the loads "
                     "there are skewed to high values, the normal limit is unconservative; "
                     "use the order bound")
    return Table(f"statistical loads: {st.output} over {group}", tuple(cols), tuple(rows),
                 note="; ".join(notes))


def _largest(rank: int | None) -> str:
    """``"the largest case"``, ``"the 3rd largest case"``."""
    assert rank is not None
    if rank == 1:
        return "the largest case"
    suffix = "th" if 10 <= rank % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(rank % 10,
                                                                                 "th")
    return f"the {rank}{suffix} largest case"


def _convergence_png(result: CampaignResult, group: str,
                     by_output: dict[str, OutputStatistics], path: Path
                     ) -> figures.SavedFigure:
    """The normal tolerance limit of the first n cases, against n, for every output and
    level, divided by the limit over all cases (at each output's governing station)."""
    camp = result.campaign
    records = dict(zip((c.name for c in camp.cases), result.records))
    fig, ax = figures.new_figure(7, 4.2)
    a = ax[0, 0]
    for k, (name, st) in enumerate(by_output.items()):
        vals = np.stack([np.asarray(records[c].output.output(name).values, float)
                         for c in st.cases])
        for j, lim in enumerate(st.limits):
            n, limit = convergence(vals, lim.level)
            final = limit[-1] if limit[-1] != 0 else 1.0
            a.semilogx(n, limit / final, color=f"C{k}", ls=("-", "--", ":", "-.")[j % 4],
                       label=f"{name.replace('_', ' ')}, {lim.level.label}")
    a.axhline(1.0, color="0.5", lw=0.8)
    a.set_xlabel("cases")
    a.set_ylabel("normal tolerance limit / limit with all cases")
    a.set_title(f"{camp.name}: {group}", fontsize=9)
    figures.finish(a)
    return figures.save(fig, path, (
        f"Convergence of the tolerance limits of {group}: the limit computed from the "
        "first n cases, divided by the limit from all of them, against n."))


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

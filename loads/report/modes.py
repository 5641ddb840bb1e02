"""Presenting the modes of one configuration: table, CSV, PNG and VTU."""

from __future__ import annotations

from pathlib import Path

from fem.export import write_table_csv
from loads.analyses.modes import ModesResult
from loads.report import figures
from loads.report.output import Column, Output, Table


def modes_output(result: ModesResult, out: Path) -> Output:
    """Write ``modes_<config>.csv`` (table), ``..._shapes.csv``, ``.png`` and ``.vtu``
    (ParaView: *Warp By Vector* on ``mode_NN``) under ``out``."""
    u, c, md = result.units, result.configuration, result.modes
    props = c.model.mass_properties()
    stem = f"modes_{c.config}" + (f"_t{c.time:g}" if c.config == "flight" else "")
    out = Path(out)
    rows = result.rows()
    m, L = u.label("mass"), u.length
    files = [write_table_csv(out / f"{stem}.csv", [
        {"mode": r.mode, "frequency_hz": r.frequency_hz, "kind": r.kind,
         f"generalized_mass_tip_{u.tag('mass')}": r.generalized_mass_tip,
         f"effective_mass_{u.tag('mass')}": r.effective_mass,
         "effective_mass_fraction": r.effective_mass_fraction,
         "slosh_energy_fraction": r.slosh_energy_fraction, "tank": r.tank or ""}
        for r in rows])]
    files.append(md.shapes_to_csv(out / f"{stem}_shapes.csv", u.tag("length")))
    n_plot = min(md.n - md.n_rigid, 12)
    cols = 2 if n_plot > 1 else 1
    fig = md.draw(figures.blank(5.5 * cols, 1.9 * (-(-n_plot // cols)) + 0.9), None, L)
    has_slosh = bool(len(md.slosh_x))
    fig.suptitle(f"{result.vehicle}: {c.label}", fontsize=10)
    shapes = figures.save(fig, out / f"{stem}.png", (
        f"Mode shapes of the {c.label} configuration: the first {n_plot} elastic modes, "
        "beam deflection along the station" + (" and the slosh masses' displacement"
                                               if has_slosh else "")
        + ", each scaled to a unit maximum."))
    files.append(shapes.path)
    files.append(md.to_vtu(out / f"{stem}.vtu"))
    total = sum(r.effective_mass for r in rows)
    rigid_f = float(md.frequency[:md.n_rigid].max()) if md.n_rigid else 0.0
    table = Table(
        f"modes, {c.label}", (
            Column("mode", fmt="d"), Column("frequency", "Hz", ".4f"), Column("kind"),
            Column("Mn tip=1", m, ".6g"), Column("eff. mass", "%", ".2f"),
            Column("slosh SE", "%", ".1f"), Column("tank")),
        tuple((r.mode, 0.0 if r.kind == "rigid" else r.frequency_hz, r.kind,
               r.generalized_mass_tip if r.generalized_mass_tip is not None else "(nose node)",
               _percent(r.effective_mass_fraction), 100 * r.slosh_energy_fraction,
               r.tank or "")
              for r in rows))
    summary = (
        f"mass {props.mass:.6g} {m}, CG at x = {props.cg:.4f} {L}, pitch inertia "
        f"{props.pitch_inertia:.4e} {u.label('inertia')}",
        f"axial acceleration {c.axial_acceleration:.4f} {u.label('acceleration')}, "
        f"{'follower thrust' if md.follower else 'fixed direction'} at x = "
        f"{c.thrust_station:.3f} {L}; {md.n_rigid} rigid-body mode(s) (from the supports)",
    )
    notes = (
        f"effective mass sums to {100 * total / props.mass:.2f} % of the total over these "
        f"modes; rigid-body frequencies are zero (round-off {rigid_f:.1e} Hz)",
        "Mn tip=1: generalized mass with the nose deflection normalized to 1; slosh SE: "
        "share of strain energy in slosh springs; tank: a slosh mode's tank, whose spring "
        "holds most of that energy",
    )
    data = {"vehicle": result.vehicle, "configuration": c.label,
            "units": {"mass": m, "length": L, "acceleration": u.label("acceleration"),
                      "inertia": u.label("inertia")},
            "mass": props.mass, "cg_station": props.cg,
            "pitch_inertia": props.pitch_inertia,
            "axial_acceleration": c.axial_acceleration, "thrust_station": c.thrust_station,
            "axial_reaction": "follower thrust" if md.follower else "fixed direction",
            "n_rigid": md.n_rigid, "n_nodes": len(md.x),
            "modes": [vars(r) for r in rows]}
    return Output(f"{result.vehicle} -- {c.label}", summary, (table,), notes, (shapes,),
                  tuple(files), data)


def _percent(fraction: float) -> float:
    p = 100 * fraction
    return 0.0 if abs(p) < 5e-3 else p

"""``missile-dynamics check``: a vehicle's summary once its files have been read: units,
mass properties per stage and per body, and what each analysis will use."""

from __future__ import annotations

import tomllib
from dataclasses import fields

from loads.analyses.flight import flight_condition, turbulence
from loads.analyses.ground_wind import air_density, wind_profile
from loads.campaign import Campaign, load_campaign
from loads.options import FlightOptions, Options, WindOptions
from loads.report.output import Column, Output, Table
from loads.report.sections import ANALYSES
from loads.vehicle import Vehicle
from loads.vehicle.summary import body_properties, stage_properties


def check_output(vehicle: Vehicle) -> Output:
    u = vehicle.units
    L, m, inertia = u.length, u.label("mass"), u.label("inertia")
    cols = (Column("part"), Column("from", L, ".4g"), Column("to", L, ".4g"),
            Column("mass", m, ".6g"), Column("CG", L, ".4f"),
            Column("pitch inertia", inertia, ".5g"))

    def rows(parts):
        return tuple((p.label, p.x_fwd, p.x_aft, p.properties.mass, p.properties.cg,
                      p.properties.pitch_inertia) for p in parts)

    stages, bodies = stage_properties(vehicle), body_properties(vehicle)
    tables = (
        Table("mass properties per stage (flying stack at ignition, tanks full)", cols,
              rows(stages)),
        Table("mass properties per body at lift-off (bodies between joints)", cols,
              rows(bodies)),
        Table("what each analysis will use", (Column("analysis"), Column("uses")),
              tuple((a.name, _uses(vehicle, a.name, a.options)) for a in ANALYSES.values())),
    )
    src = vehicle.source
    summary = [
        f"file: {src.path if src else 'built in Python'} ({vehicle.table.n_bays} bays, "
        f"{vehicle.elements_per_bay} elements per bay)",
        f"units: {u.name} (length {L}, mass {m}, time s, force {u.force}); gravity "
        f"{vehicle.gravity:.6g} {u.label('acceleration')}",
        f"{len(vehicle.masses)} point masses, {len(vehicle.joints)} joints, "
        f"{len(vehicle.tanks)} tanks, {len(vehicle.motors)} solid motors, "
        f"{len(vehicle.stages)} stages; launcher: " + _launcher_text(vehicle, L),
        "flight conditions: " + (", ".join(
            f"{c.name or 'unnamed'} at {c.time:.4g} s ({c.velocity:.4g} "
            f"{u.label('velocity')}, {c.density:.4g} {u.label('density')})"
            for c in vehicle.flight_conditions) or "none"),
    ]
    campaign = _campaign(vehicle)
    if campaign is not None:
        summary.append(f"campaign '{campaign.name}' in the file: {len(campaign.cases)} "
                       "cases, every case's options checked")
    data = {"vehicle": vehicle.name, "units": u.name, "valid": True,
            "stages": [_part(p) for p in stages], "bodies": [_part(p) for p in bodies],
            "analyses": {a.name: _uses(vehicle, a.name, a.options) for a in ANALYSES.values()}}
    return Output(f"{vehicle.name}: the vehicle file is valid", tuple(summary), tables, (), (), (),
                  data)


def _launcher_text(vehicle: Vehicle, length: str) -> str:
    lau = vehicle.launcher
    if lau is None:
        return "none"
    where = ", ".join(f"{s.name} x = {s.x:g} {length}" for s in lau.supports)
    return f"{where} ({lau.release} release)" if len(lau.supports) > 1 else where


def _campaign(vehicle: Vehicle) -> Campaign | None:
    """The campaign declared in the vehicle's own file, read and checked (None if none)."""
    src = vehicle.source
    if src is None or "campaign" not in tomllib.loads(src.text):
        return None
    return load_campaign(src.path, vehicle)


def _part(p) -> dict:
    return {"label": p.label, "x_fwd": p.x_fwd, "x_aft": p.x_aft, "mass": p.properties.mass,
            "cg": p.properties.cg, "pitch_inertia": p.properties.pitch_inertia}


def _uses(vehicle: Vehicle, name: str, cls: type[Options]) -> str:
    """One line: not applicable and why, or the options the file changes and the
    physical defaults resolved in the vehicle's units."""
    a = ANALYSES[name]
    opts = vehicle.options(cls)
    reason = a.applies(vehicle, opts)
    if reason is not None:
        return f"not applicable: {reason}"
    u = vehicle.units
    parts = [f"{f.name} = {getattr(opts, f.name)}"
             + (f" {u.label(f.metadata['unit'])}" if f.metadata.get("unit") else "")
             for f in fields(opts) if getattr(opts, f.name) != f.default]
    if isinstance(opts, WindOptions):
        parts.append(f"wind {wind_profile(u, opts).describe(u.length)}, air density "
                     f"{air_density(u, opts):.5g} {u.label('density')}")
    if isinstance(opts, FlightOptions):
        c = flight_condition(vehicle, opts)
        t = turbulence(u, opts)
        parts.append(f"{c.label()}, V = {c.velocity:.5g} {u.label('velocity')}, rho = "
                     f"{c.density:.4g} {u.label('density')}; turbulence {t.kind} sigma "
                     f"{t.sigma:.4g} {u.label('velocity')}, L {t.scale_length:.5g} {u.length}")
    return "; ".join(parts) if parts else "package defaults"

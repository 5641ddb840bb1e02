"""Design loads of the default vehicle: every load event's M, V, P along the vehicle and
their envelope, which event governs which part of the vehicle, and the line loads and
margins checked by hand."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from loads.design import design_loads
from loads.report.design import diagrams
from loads.vehicle import default_vehicle
from validation.report import Check, Section, markdown_table

#: The fast version (test suite): the ground-wind and static axial events only.
FAST_EVENTS = ("pad winds", "stage 1 burnout", "stage 2 burnout")


def run(fast: bool = False, figures: Path | None = None) -> Section:
    v = default_vehicle()
    d = design_loads(v, events=FAST_EVENTS if fast else ())
    x = d.stations
    checks = []
    pad = next(e for e in d.events if e.name == "pad winds")
    base = int(np.flatnonzero(np.isclose(x, v.launcher.base))[0])
    cfg = v.configuration("launcher")
    checks.append(Check("pad: compression at the hold-down ring vs weight g m",
                        float(pad.compression[base]), v.gravity * cfg.mass, 1e-12,
                        "round-off of the cumulative mass sum"))
    env = d.envelope
    over = min(float(np.min(np.where(e.present, env.moment.values - e.moment, 0.0)))
               for e in d.events)
    checks.append(Check("envelope of |M| >= every event's |M| (smallest excess)", over,
                        0.0, 0.0, "the envelope is a maximum", kind="min"))
    # the stage-1 LOX tank wall (bay 11) by hand, in its governing event
    b = 10
    m = min((r for r in d.margins if r.bay == b), key=lambda r: r.ms_compression
            if r.ms_compression is not None else math.inf)
    e = next(ev for ev in d.events if ev.name == m.event)
    R = v.table.diameter[b] / 2
    sel = (x >= v.table.stations[b] - 1e-9) & (x <= v.table.stations[b + 1] + 1e-9)
    Nc = e.compression[sel] / (2 * math.pi * R) + e.moment[sel] / (math.pi * R**2) \
        - m.pressure * R / 2
    checks.append(Check(f"bay {b + 1} ({m.event}): N_c = P/2piR + M/piR^2 - pR/2 by hand",
                        m.compression, float(Nc.max()), 1e-14, "round-off"))
    allow = v.allowables.compression[b] if v.allowables else None
    if allow is not None and m.ms_compression is not None and math.isfinite(m.ms_compression):
        checks.append(Check(f"bay {b + 1}: MS = allowable / (1.4 N_c) - 1 by hand",
                            m.ms_compression, allow / (1.4 * float(Nc.max())) - 1, 1e-14,
                            "round-off"))
    gov = [["quantity", "from x (m)", "to x (m)", "governing event"]]
    for q, label in (("moment", "abs M"), ("shear", "abs V"), ("compression", "P comp."),
                     ("tension", "P tension")):
        for a, c, ev in env.governing_events(q):
            gov.append([label, f"{a:.3f}", f"{c:.3f}", ev])
    ms = [["bay", "x_fwd-x_aft (m)", "event", "N_c (kN/m)", "MS comp. (ult.)",
           "MS tens. (ult.)"]]
    for r in d.governing_margins():
        def f(v_):
            return "-" if v_ is None else ("no load" if math.isinf(v_) else f"{v_:+.3f}")
        ms.append([str(r.bay + 1), f"{r.x_fwd:g}-{r.x_aft:g}", r.event,
                   f"{r.compression / 1e3:.4g}", f(r.ms_compression), f(r.ms_tension)])
    fig = None
    if figures is not None:
        fig = diagrams(d, Path(figures) / "design_loads_default.png").path
    events = "; ".join(f"**{e.name}**: {e.description}" for e in d.events)
    text = f"""
The design loads of the default vehicle (`missile-dynamics design-loads`): its load
events as the vehicle file declares them, each computed from its analyses with the
vehicle's options, on the union of every event's element ends ({x.size} stations).
Events: {events}.

The diagrams show every event's bending moment, shear and axial compression and their
envelope; the tables say which event governs which part of the vehicle and give each
bay's least margin of safety (buckling allowables only for the monocoque walls: the
stiffened bays' cells are empty in the station table). The pad's compression at the
hold-down ring must be the weight; the envelope must lie on or above every event; the
line load and margin of the stage-1 oxidizer tank wall are recomputed by hand.
"""
    return Section(title="Design loads of the default vehicle (events, envelope, margins)",
                   text=text, checks=tuple(checks),
                   tables=(markdown_table(gov), markdown_table(ms)), figures=(fig,))

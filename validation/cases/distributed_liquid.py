"""Distributed vs lumped non-sloshing liquid (seed 001 sec. 2.2): convergence to a fine
bay-mass reference, and the default vehicle's first frequencies through the stage-1 burn
with both liquid models."""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from beams import StickModel
from beams.assembly import assemble_model
from beams.liquid import distributed_liquid
from beams.slosh import cylindrical_tank_slosh
from fem import CoarseStepWarning
from loads.analyses.release import launch_in_wind, launch_release
from loads.vehicle import default_vehicle
from validation.report import Check, Section, markdown_table, save

# A uniform free-free beam with one tank (SI): 30 m, EI 1e10 N m^2, 300 kg/m, a 7.5 m
# tank of 1.45 m radius from x = 19.5 to 27 m, LOX at 1141 kg/m^3, at 20 m/s^2.
LENGTH, EI, KAG, RHOA = 30.0, 1.0e10, 2.0e9, 300.0
TOP, BOTTOM, RADIUS, DENSITY, ACCEL = 19.5, 27.0, 1.45, 1141.0, 20.0


def _tank_items(fill: float):
    h = fill * (BOTTOM - TOP)
    an = cylindrical_tank_slosh(RADIUS, h, DENSITY, ACCEL)
    liq = distributed_liquid(an.fixed_mass, BOTTOM - an.fixed_height, an.fixed_inertia,
                             bottom=BOTTOM, surface=BOTTOM - h, top=TOP)
    return an, liq


def _beam(elements_per_bay: int, stations=(0.0, TOP, BOTTOM, LENGTH)) -> StickModel:
    return StickModel(stations=np.asarray(stations, float), EI=EI, KAG=KAG, rhoA=RHOA,
                      rhoI=0.0, elements_per_bay=elements_per_bay)


def line_model(fill: float, elements_per_bay: int) -> StickModel:
    """The beam with the tank's fixed liquid as line masses and its slosh mass."""
    an, liq = _tank_items(fill)
    model = liq.add_to(_beam(elements_per_bay))
    return model.add_slosh(BOTTOM - an.slosh_height[0], an.slosh_mass[0], an.stiffness[0])


def bay_reference(fill: float, bays_per_metre: int = 40) -> StickModel:
    """An independent construction of the same liquid: its line masses written into the
    station table as bay mass and rotary inertia over many short bays."""
    an, liq = _tank_items(fill)
    # the slosh station is a bay end too: no sliver bay beside its node
    cuts = {0.0, LENGTH, BOTTOM - float(an.slosh_height[0]),
            *(x for m in liq.lines for x in (m.x0, m.x1))}
    edges = sorted(cuts)
    st = np.unique(np.concatenate([np.linspace(a, b, max(2, int(np.ceil(
        (b - a) * bays_per_metre)) + 1)) for a, b in zip(edges, edges[1:])]))
    mid = 0.5 * (st[:-1] + st[1:])
    rhoA, rhoI = np.full(mid.size, RHOA), np.zeros(mid.size)
    for m in liq.lines:
        inside = (mid > m.x0) & (mid < m.x1)
        rhoA[inside] += m.mass_per_length
        rhoI[inside] += m.rotary_per_length
    model = StickModel(stations=st, EI=EI, KAG=KAG, rhoA=rhoA, rhoI=rhoI,
                       elements_per_bay=1)
    return model.add_slosh(BOTTOM - an.slosh_height[0], an.slosh_mass[0], an.stiffness[0])


def vehicle_history(times: np.ndarray) -> dict[str, np.ndarray]:
    """First three bending frequencies of the default vehicle in flight (Hz), per liquid
    model, at ``times``."""
    base = default_vehicle()
    out = {}
    for how in ("distributed", "lumped"):
        v = replace(base, liquid=how)
        rows = []
        for t in times:
            cfg = v.configuration("flight", float(t))
            md = cfg.modes(3, kinds="bending")
            rows.append(md.frequency[md.n_rigid:])
        out[how] = np.array(rows)
    return out


def elastic(model: StickModel, n: int = 3) -> np.ndarray:
    """First ``n`` bending frequencies (Hz) of a free-free model."""
    md = model.modes(n, kinds="bending")
    return md.frequency[md.n_rigid:]


def release_truncation(liquid: str, counts=(10, 20, 45)) -> list[float]:
    """Launch in a wind on the default vehicle with ``liquid``: max |peak moment with n
    free-free modes - with all of them| / max peak, stations x <= 20 m, zeta 0.02."""
    v = replace(default_vehicle(), liquid=liquid)
    cfg = v.configuration("launcher")
    study = launch_in_wind(v, n_modes=max(counts), zeta=0.02, constrained_modes=0,
                           duration=0.3, undamped=False)
    drag = study.system.patterns[0]
    n_dof = assemble_model(cfg.model.free(), drag.stations()).n_dof
    with warnings.catch_warnings():
        # every mode at the study's step: the top ones alias, but the modal solution is
        # exact at the samples for the constant drag
        warnings.simplefilter("ignore", CoarseStepWarning)
        full = launch_release(cfg.model, drag, cfg.axial_acceleration, cfg.thrust_station,
                              n_modes=n_dof - 2, dampings=(0.02,), constrained_modes=0,
                              duration=study.duration, dt=study.dt)
    exact = full.response("steady wind", 0.02).peak_moment[-1][:, 1]
    r = study.response("steady wind", 0.02)
    fwd = study.element_x[:, 1] <= 20.0
    return [float(np.abs(r.peak_moment[n - 1][:, 1] - exact)[fwd].max() / exact[fwd].max())
            for n in counts]


def run(fast: bool = False, figures: Path | None = None) -> Section:
    fills = (0.25, 0.6, 1.0)
    epb = (2, 4, 8, 16) if fast else (2, 4, 8, 16, 32)
    conv_rows = [["fill", *[f"{n} el/bay" for n in epb], "bay reference", "lumped"]]
    checks = []
    for fill in fills:
        ref = elastic(bay_reference(fill))[0]
        vals = [elastic(line_model(fill, n))[0] for n in epb]
        an, _ = _tank_items(fill)
        lumped = elastic(_beam(epb[-1]).add_mass(BOTTOM - an.fixed_height, an.fixed_mass,
                                                 an.fixed_inertia)
                         .add_slosh(BOTTOM - an.slosh_height[0], an.slosh_mass[0],
                                    an.stiffness[0]))[0]
        conv_rows.append([f"{fill:.0%}", *[f"{v:.5f}" for v in vals], f"{ref:.5f}",
                          f"{lumped:.5f}"])
        errs = np.abs(np.array(vals) / ref - 1)
        # this Timoshenko element converges at O(h^2) (measured): the finest mesh's
        # error is about 4^-k of the coarsest; the reference's own, at 40 bays/m, is
        # (0.025 / 0.5)^2 smaller than the finest line model's still
        checks.append(Check(f"first bending, {fill:.0%} fill: line masses ({epb[-1]} el/bay) "
                            "vs bay reference (Hz)", vals[-1], ref, 3e-4 if fast else 1e-4,
                            "O(h^2) from 9e-3 at 2 elements per bay: 2e-4 at 16, 5e-5 at "
                            "32, with a factor 1.5-2 margin"))
        order = float(np.log2(errs[0] / errs[-1]) / (len(epb) - 1))
        checks.append(Check(f"observed order of convergence, {fill:.0%} fill", order, 2.0, 0.5,
                            "the element's O(h^2); the tank ends and the line-mass ends "
                            "make the mesh uneven, hence 1.5-2.5", kind="abs"))
    times = np.array([0.0, 60.0, 100.0, 144.0] if fast else
                     [0.0, 20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 144.0])
    hist = vehicle_history(times)
    at100 = int(np.flatnonzero(times == 100.0)[0])
    rise = {k: float(v[at100, 0] / v[0, 0] - 1) for k, v in hist.items()}
    spread = float(np.max(np.abs(hist["distributed"][:, 1:] / hist["lumped"][:, 1:] - 1)))
    rows = [["t (s)", "distributed f1, f2, f3 (Hz)", "lumped f1, f2, f3 (Hz)"]]
    for i, t in enumerate(times):
        rows.append([f"{t:g}", ", ".join(f"{x:.3f}" for x in hist["distributed"][i]),
                     ", ".join(f"{x:.3f}" for x in hist["lumped"][i])])
    tables = [markdown_table(conv_rows), markdown_table(rows)]
    if not fast:
        counts = (10, 20, 45)
        trunc = {how: release_truncation(how, counts) for how in ("lumped", "distributed")}
        tables.append(markdown_table(
            [["liquid", *[f"{n} modes" for n in counts]]]
            + [[how, *[f"{e:.3f}" for e in trunc[how]]] for how in trunc]))
    fig_path = None
    if figures is not None:
        from matplotlib.figure import Figure  # noqa: PLC0415 - only when drawing

        fig = Figure(figsize=(7, 4), layout="constrained")
        ax = fig.add_subplot()
        for how, style in (("distributed", "-"), ("lumped", "--")):
            for k in range(3):
                ax.plot(times, hist[how][:, k], style, color=f"C{k}",
                        label=f"{how}, bending {k + 1}")
        ax.set_xlabel("flight time (s)")
        ax.set_ylabel("frequency (Hz)")
        ax.set_title("Default vehicle, stage-1 burn: bending frequencies")
        ax.legend(fontsize=7, ncol=2)
        fig_path = save(fig, "distributed_liquid_history", figures)
    text = f"""
Seed 001 (sec. 2.2) puts the liquid on the centre line with its rotary inertia adjusted
so that each tank's liquid has the inertia of the capped tank. Each tank's non-sloshing
liquid is now spread along the tank as line masses (`beams.liquid`) with exactly the
mass, CG and pitch inertia of the slosh analog's fixed mass; the lumped form (one point
mass with that inertia) stays available as `[vehicle] liquid = "lumped"`.

Convergence (top table): a uniform 30 m free-free beam (EI 1e10 N m^2, KAG 2e9 N, 300
kg/m) with a 7.5 m LOX tank, first bending frequency (Hz) with the line masses at
increasing elements per bay, against an independent reference that writes the same
liquid into the station table as bay mass over 40 bays per metre; the lumped form in the
last column.

History (bottom table and figure): the default vehicle's first three bending
frequencies through the stage-1 burn. From 0 to 100 s the first rises by
{rise['distributed']:.1%} with the distributed liquid and by {rise['lumped']:.1%} with the
lumped liquid: the form of the liquid hardly touches the first mode (the issue had
expected the distributed form to bring the rise toward the seed's under 10 %; it does
not: the rise follows the mass burnt, 78 of the 109 t at lift-off, whichever way each
tank's liquid sits on the beam). The second and
third modes, which bend the tank sections, move by up to {spread:.0%} between the two
forms.

Modal truncation (third table, full report only): the launch-in-wind release of the
default vehicle, largest difference of the peak moment at x <= 20 m between n free-free
modes and all of them, over the largest peak. The lumped liquid converges by 10 modes
(the seed's six bending modes); the distributed one does not by 45. The cause, traced
mode by mode: the instantaneous release drives 100-900 Hz modes, and in the deep tanks
the spread liquid carries no rotary inertia of its own (the capped tank's pitch inertia
is below the spread's), so those modes pass through the tank sections, where the lumped
liquid's point inertia blocks them; a release spread over 5 ms converges like the lumped
form. It is within the stick model (mesh-converged), at frequencies where neither the
beam nor a rigidly attached slosh mass is credible. The seed's truncation claims are
therefore checked on the lumped liquid in the other cases.
"""
    return Section("Distributed vs lumped liquid (seed 001 sec. 2.2)", text, tuple(checks),
                   tuple(tables), (fig_path,))

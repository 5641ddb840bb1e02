"""Seed 001 sec. 5.2: launch in a wind on the default vehicle -- modal expansion of the
pre-release state (Fig. 19), peak post-release moments vs mode count (Fig. 20), against
the exact direct solution of the whole model."""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from beams.assembly import assemble_model
from fem import CoarseStepWarning
from loads.analyses.release import launch_in_wind, launch_release
from loads.report.release import plot_release
from loads.vehicle import default_vehicle
from validation.reference.state_space import state_space_moments
from validation.report import Check, Section, markdown_table, save

N_MODES = 10     # free-free elastic modes: 4 slosh + 6 bending (seed: six bending modes)
ZETA = 0.02      # seed sec. 5.2.2
FORWARD = 20.0   # m: stations forward of this are "away from the base" (2/3 of the length)


def run(fast: bool = False, figures: Path | None = None) -> Section:
    # The seed's modal-truncation claims are checked on the lumped liquid: with the
    # distributed liquid (the default) the deep tanks' liquid carries no rotary inertia
    # of its own, so an abrupt load (the release, a side-force step) drives 100-900 Hz
    # modes through it and truncation converges far more slowly (validation case
    # "Distributed vs lumped liquid", where both are shown)
    vehicle = replace(default_vehicle(), liquid="lumped")
    cfg = vehicle.configuration("launcher")
    # runs zeta = 0 and ZETA
    study = launch_in_wind(vehicle, n_modes=N_MODES, zeta=ZETA, constrained_modes=2,
                           duration=0.3 if fast else None)
    drag = study.system.patterns[0]
    free = cfg.model.free()
    n_dof = assemble_model(free, drag.stations()).n_dof
    with warnings.catch_warnings():
        # every mode at the study's dt: the top ones alias, but the modal solution is
        # exact at the samples for the constant drag, as the reference is
        warnings.simplefilter("ignore", CoarseStepWarning)
        full = launch_release(cfg.model, drag, cfg.axial_acceleration, cfg.thrust_station,
                              n_modes=n_dof - 2, dampings=(ZETA,), constrained_modes=1,
                              duration=study.duration, dt=study.dt)
    r_all = full.response("steady wind", ZETA)
    md = full.system.modes
    el = full.system.elastic
    exact, _ = state_space_moments(free, drag, np.ones(len(r_all.loads.t)), r_all.loads.t,
                                   md.vectors[:, el], md.omega[el], ZETA,
                                   x0=r_all.start.displacement)
    x = study.element_x[:, 1]
    fwd = x <= FORWARD
    pre = r_all.start.moment[:, 1]
    expansion_err = np.abs(r_all.expansion_moment[-1][:, 1] - pre)[fwd].max() / np.abs(pre).max()
    peak_exact_ends = np.abs(exact).max(axis=-1)
    peak_exact = peak_exact_ends[:, 1]
    r10 = study.response("steady wind", ZETA)
    r10_undamped = study.response("steady wind", 0.0)
    trunc = np.abs(r10.peak_moment[-1][:, 1] / peak_exact - 1)[fwd & (peak_exact > 0)].max()
    mode_start = full.starts[1]
    a = full.response(mode_start.name, ZETA).coefficients
    K = full.system.assembled.stiffness
    energy = 0.5 * np.sum((md.omega[el] * a) ** 2)
    energy_ref = 0.5 * mode_start.displacement @ (K @ mode_start.displacement)
    damping_gain = float((r10.peak_moment[-1][:, 1] - r10_undamped.peak_moment[-1][:, 1])[fwd]
                         .max())
    checks = (
        Check("mode acceleration, all modes, vs direct state-space solution from the same "
              "start (max |dM| / max |M|)",
              float(np.abs(r_all.loads.moment - exact).max() / np.abs(exact).max()), 0.0,
              1e-7, "both exact for the constant drag at the samples: round-off", kind="abs"),
        Check(f"expansion in all {n_dof - 2} free-free modes vs pre-release moment, "
              f"x <= {FORWARD:g} m (/ max |M|)", float(expansion_err), 0.0, 2e-4,
              "differs only by the consistent-mass shares of the vanished base reaction and "
              "of the drag's diameter steps, local terms that decay ~3.7x per element",
              kind="abs"),
        Check(f"peak moment with {N_MODES} modes vs all modes, x <= {FORWARD:g} m, "
              f"zeta = {ZETA:g} (worst relative difference)", float(trunc), 0.0, 0.05,
              "the engineering accuracy seed 001 reports with six bending modes", kind="abs"),
        Check(f"{mode_start.name}: free-free elastic energy sum w^2 a^2 / 2 vs strain "
              "energy of the start", float(energy), float(energy_ref), 1e-9,
              "energy of the released swing (at rest): completeness of the expansion"),
        Check(f"damping {ZETA:g} lowers the peak moment at every station x <= {FORWARD:g} m "
              "(smallest decrease, N m)", -damping_gain, 0.0, 1e-6 * float(peak_exact.max()),
              "damping removes energy: no peak may rise (seed: damped convergence better)",
              kind="min"),
    )
    table = _table(study, peak_exact_ends)
    fig = plot_release(study)
    wind_text = study.wind.describe("m") if study.wind is not None else "given loads"
    fig.suptitle(f"{vehicle.name}: launch in a wind ({wind_text})", fontsize=10)
    path = save(fig, "launch_in_wind", figures, dpi=120)
    w = study.wind
    assert w is not None
    text = f"""
The default vehicle (its tanks' liquid lumped, see the distributed-liquid case) stands
on its launcher in a steady wind ({w.describe("m")}, C_D
{w.drag_coefficient:g}, launcher base {vehicle.launcher.height if vehicle.launcher else 0:g} m
above the ground; total drag {w.total_drag() / 1e3:.2f} kN), bent by the drag with
gravity's beam-column effect. At release it is free-free with the drag still acting and
starts at rest. The start is expanded in the free-free modes (seed eq 55, here
`a_n = phi_n^T M X_0`, equal to the strain-energy form in the discrete model), each mode
follows seed eq 48 in general form (exact modal integration) and the moments come from
mode acceleration. With every one of the {n_dof - 2} elastic modes this reproduces the
direct state-space solution of the whole model to round-off.

Findings. (1) The expansion of the pre-release moment converges slowly everywhere, not
only near the base: free-free modes carry no moment at the base, where the start's moment
is largest, so the truncated series behaves like a sine series of a function that does
not vanish at the boundary, with pointwise error ~1/N (tests/test_release.py fits the
slope on a uniform beam). (2) The peak moments after release do converge quickly with the
mode count forward of the base: with {N_MODES} modes (6 bending, up to
{study.free_modes.frequency[-1]:.0f} Hz) they are within {100 * trunc:.1f} % of the
all-mode answer forward of x = {FORWARD:g} m. Near the base the all-mode peak is the
pre-release moment itself at t = 0, as the seed says: the base is designed before launch.
(3) The release unloading wave raises the moments in the forward half well above their
pre-release values (seed: "these postlaunch moments designed the forward section"): at
x = 5 m the peak is about {table[1]:.0f} times the pre-release moment undamped.
(4) 2 % damping lowers the forward peaks by about 30 %, because they occur a few cycles
after release, when the modes come into phase.

(5) Constrained-mode starts (seed: release at the top of each wind-induced swing): each
launcher bending mode at 3 times its rms modal coordinate under the vortex-shedding lift
of the same wind (loads.analyses.ground_wind, fully correlated), released at rest in the lift
plane, where no steady load acts. For this vehicle they are small beside the drag start
(last columns): the lift shedding frequency at 27 m/s on the 3 m body, about 2.4 Hz
(S = 0.27 at Re = 5.5e6), lies between the rocking mode on the launcher (0.99 Hz) and the
first bending mode (3.8 Hz), so neither is driven at resonance.
"""
    return Section("Launch in a wind (seed sec. 5.2, Figs. 19-20)", text, checks,
                   (table[0],), (path,))


def _table(study, peak_exact):
    rows = [["x (m)", "pre-release |M| (kN m)", f"expansion, {N_MODES} modes",
             "peak, N = 5", "N = 6", "N = 8", f"N = {N_MODES}", f"N = {N_MODES}, "
             f"zeta = {ZETA:g}", f"all modes, zeta = {ZETA:g}"]
            + [f"swing of {s.name.split(', ')[0].replace('launcher ', '')}, zeta = {ZETA:g}"
               for s in study.starts[1:]]]
    r0 = study.response("steady wind", 0.0)
    rz = study.response("steady wind", ZETA)
    x_nodes = study.element_x[:, 0]
    ratio5 = 0.0
    for s in study.system.model.stations[1:-1]:
        e = int(np.argmin(np.abs(x_nodes - s)))
        pre = abs(r0.start.moment[e, 0])
        if abs(s - 5.0) < 1e-9:
            ratio5 = r0.peak_moment[-1][e, 0] / pre
        rows.append([f"{s:g}", f"{pre / 1e3:.1f}",
                     f"{abs(r0.expansion_moment[-1][e, 0]) / 1e3:.1f}"]
                    + [f"{r0.peak_moment[k - 1][e, 0] / 1e3:.1f}" for k in (5, 6, 8, N_MODES)]
                    + [f"{rz.peak_moment[-1][e, 0] / 1e3:.1f}",
                       f"{peak_exact[e, 0] / 1e3:.1f}"]
                    + [f"{study.response(st.name, ZETA).peak_moment[-1][e, 0] / 1e3:.2f}"
                       for st in study.starts[1:]])
    return markdown_table(rows), ratio5

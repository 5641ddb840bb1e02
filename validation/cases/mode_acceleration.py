"""Seed 001 sec. 3.6: mode displacement vs mode acceleration on the free-free default
vehicle under a concentrated engine side force, against the exact direct solution."""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from beams.assembly import assemble_model
from fem import CoarseStepWarning
from loads.response.recovery import integrate, load_case, modal_system, recover
from loads.vehicle import default_vehicle
from validation.reference.state_space import state_space_moments
from validation.report import Check, Section, markdown_table, save

SIDE_FORCE = 1.0e4   # N at the stage-1 gimbal: 0.7 % of the thrust (engine misalignment)
RISE = 0.02          # s, 1 - cos build-up of the side force
ZETA = 0.02
STATIONS = (5.0, 11.0, 18.0, 23.25)   # m; nodes of the default mesh (bay boundaries)
COUNTS = (4, 5, 6, 8, 12, 16, 24)    # elastic modes (the first 4 are slosh)


def run(fast: bool = False, figures: Path | None = None) -> Section:
    # The seed's modal-truncation claims are checked on the lumped liquid: with the
    # distributed liquid (the default) the deep tanks' liquid carries no rotary inertia
    # of its own, so an abrupt load (the release, a side-force step) drives 100-900 Hz
    # modes through it and truncation converges far more slowly (validation case
    # "Distributed vs lumped liquid", where both are shown)
    vehicle = replace(default_vehicle(), liquid="lumped")
    cfg = vehicle.configuration("launcher")
    model = cfg.model.free()   # lift-off stack, no supports, no axial load
    gimbal = vehicle.stage_at(0.0).gimbal
    engine = dict(forces=[(gimbal, SIDE_FORCE)])
    n_dof = assemble_model(model, (gimbal,)).n_dof
    system = modal_system(model, n_dof - model.n_rigid, [engine])  # every mode: exact
    md = system.modes
    duration = 0.25 if fast else 0.6
    t = np.arange(0.0, duration, 2.5e-4)
    g = np.where(t < RISE, 0.5 * (1 - np.cos(np.pi * t / RISE)), 1.0)
    case = load_case(model, [engine], g, t)
    with warnings.catch_warnings():
        # the top modes (kHz) are above Nyquist: exact at the samples for this force,
        # and they respond quasi-statically to a 20 ms rise
        warnings.simplefilter("ignore", CoarseStepWarning)
        hist = integrate(system, case, ZETA)
    ma_all = recover(system, case, hist, "mode_acceleration")
    el = system.elastic
    exact, _ = state_space_moments(model, system.patterns[0], g, t, md.vectors[:, el],
                                   md.omega[el], ZETA)
    scale = np.abs(exact).max()

    def err(r, s):
        ref = _at(exact, md.element_x, s)
        return float(np.abs(_at(r.moment, md.element_x, s) - ref).max() / np.abs(ref).max())

    table = [["N elastic modes (highest Hz)"]
             + [f"x = {s:g} m: MD / MA" for s in STATIONS]]
    e_ma = np.zeros((len(COUNTS), len(STATIONS)))
    e_md = np.zeros_like(e_ma)
    for i, n in enumerate(COUNTS):
        ma = recover(system, case, hist, "mode_acceleration", n)
        mdp = recover(system, case, hist, "mode_displacement", n)
        e_ma[i] = [err(ma, s) for s in STATIONS]
        e_md[i] = [err(mdp, s) for s in STATIONS]
        f_top = md.frequency[el][n - 1]
        table.append([f"{n} ({f_top:.1f})"]
                     + [f"{a:.2e} / {b:.2e}" for a, b in zip(e_md[i], e_ma[i])])
    first_bending = 1 + [k for k in md.kind[el]].index("bending")
    checks = [
        Check("mode acceleration, all modes, vs direct state-space solution (max |dM| / "
              "max |M|)", float(np.abs(ma_all.moment - exact).max() / scale), 0.0, 1e-7,
              "both exact for the sampled force; round-off of the 2n-state exponential",
              kind="abs"),
    ]
    f_el = md.frequency[el]
    for i, n in enumerate(COUNTS):
        # MA's gain is the quasi-static part of the modes left out: claim it only where
        # the first omitted mode is above twice the force's corner frequency 1 / RISE.
        if f_el[n] < 2 / RISE:
            continue
        worst = float((e_ma[i] / e_md[i]).max())
        checks.append(Check(
            f"N = {n}: mode-acceleration error / mode-displacement error, worst station",
            worst, 0.0, 1 / 3, "the static correction removes the quasi-static tail of "
            f"the series (first omitted mode {f_el[n]:.0f} Hz > 2 / rise); "
            "tests/test_recovery.py derives the rates on a uniform beam",
            kind="abs"))
    fig = save(_figure(e_ma, e_md, first_bending), "mode_acceleration_convergence", figures,
               dpi=120)
    text = f"""
A lateral side force of {SIDE_FORCE / 1e3:g} kN at the stage-1 gimbal (x = {gimbal} m),
built up over {RISE * 1e3:g} ms (1 - cos) and then held, acts on the lift-off stack of
the default vehicle (liquid lumped) flying free (no supports, no axial load),
{ZETA:g} damping in every mode. The exact answer is the direct solution of the whole
model: its first-order state space integrated by `scipy.signal.lsim` (no modes;
validation/reference/state_space.py).
Mode acceleration with every one of the {n_dof - 2} elastic modes reproduces it to
round-off, which checks the recovery (static part with inertia relief, modal loads, the
damping term of seed eq 24). Then the moment error with the first N modes, max over time
at each station divided by that station's peak moment, for mode displacement (MD, seed
eq 25) and mode acceleration (MA, seed eq 24). The first {first_bending - 1} elastic
modes are slosh modes (about 0.55 Hz), which carry almost no moment: with four modes
both methods are as bad as their N = 0 forms. Mode acceleration is the more accurate at
every N, but its gain depends on what is left out. While modes that respond
dynamically to the {RISE * 1e3:g} ms build-up are still missing (N = 5 to 8, up to 29 Hz)
it is only 1.2 to 3 times better: no recovery method supplies a missing dynamic
response. Once the omitted modes lie well above the force's bandwidth (N >= 12, next
mode above 100 Hz) they respond quasi-statically, MA's static part holds their response
exactly, and MA is 16 to 190 times more accurate at equal N (checked: at least 3 times).
Mode displacement spreads the concentrated force's quasi-static response over every
mode and is still at 1e-4 of the moment near the engine with 24 modes.
"""
    return Section("Mode acceleration vs mode displacement (seed sec. 3.6)", text,
                   tuple(checks), (markdown_table(table),), (fig,))


def _at(values: np.ndarray, element_x: np.ndarray, station: float) -> np.ndarray:
    """History on the section just aft of the node at ``station``."""
    e = int(np.argmin(np.abs(element_x[:, 0] - station)))
    assert abs(element_x[e, 0] - station) < 1e-9, station
    return values[e, 0]


def _figure(e_ma, e_md, first_bending) -> Figure:
    fig = Figure(figsize=(6.4, 4.2))
    ax = fig.subplots()
    n = np.array(COUNTS)
    for j, s in enumerate(STATIONS):
        ax.loglog(n, e_md[:, j], "o--", color=f"C{j}", ms=4, label=f"MD, x={s:g} m")
        ax.loglog(n, e_ma[:, j], "s-", color=f"C{j}", ms=4, label=f"MA, x={s:g} m")
    ax.axvline(first_bending, color="0.6", lw=0.8)
    ax.set_xlabel("elastic modes N (the first bending mode at the grey line)")
    ax.set_ylabel("max |M_N - M_exact| / max |M_exact|")
    ax.set_title("engine side force on the free-free vehicle", fontsize=9)
    ax.legend(fontsize=6, ncol=2)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    return fig

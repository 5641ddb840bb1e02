"""Longitudinal analog: tank models A-D, lumped-rod convergence, dashpot calibration,
exact vs modal vs solve_ivp transients, and the release study of seed 001 Fig. 22."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from fem import ElementTable, assemble, static_solve
from loads.analyses.thrust import ReleaseStudy, release_study
from loads.vehicle import default_vehicle
from spring_mass import tanks
from spring_mass.chain import Chain
from spring_mass.damping import calibrate_dashpots
from spring_mass.modal import modal_phase
from spring_mass.thrust import Release, ThrustCurve
from spring_mass.transient import simulate
from validation.report import Check, Section, markdown_table, save

R, T_WALL, H, E, NU, RHO = 1.5, 0.004, 8.0, 7.0e10, 0.3, 1140.0
K = 2 * np.pi * R * T_WALL * E / H
K_BH, K_S, K_MB = 2.0e8, 1.5e8, 0.6 * K


def three_node_deflections(s: tanks.TankSprings, F: float, W: float) -> tuple[float, float]:
    """Assemble the three springs with fem, hold the base, load the top with -F and the
    liquid with -W; return (x1 - x0, xp - x0). Node order: base, top, propellant."""
    pairs = np.array([[1, 0], [2, 0], [1, 2]])
    ks = np.array([s.k_top_base, s.k_prop_base, s.k_top_prop])
    unit = np.array([[1.0, -1.0], [-1.0, 1.0]])
    Kmat = assemble(3, [ElementTable(pairs, ks[:, None, None] * unit)])[1:, 1:]
    x = static_solve(Kmat, np.array([-F, -W])).displacement
    return float(x[0]), float(x[1])


def tank_checks() -> tuple[list[Check], list[list[str]]]:
    beta = tanks.FLUID_CG_COEFFICIENT
    models = {
        "A": (
            tanks.simple_cylinder(radius=R, thickness=T_WALL, height=H, E=E, nu=NU, density=RHO),
            (1 / K, NU / K, beta / K),
        ),
        "B": (
            tanks.flexible_bulkhead(
                radius=R,
                thickness=T_WALL,
                height=H,
                E=E,
                nu=NU,
                density=RHO,
                bulkhead_stiffness=K_BH,
            ),
            (1 / K, NU / K, beta / K + 1 / K_BH),
        ),
        "C": (
            tanks.semi_monocoque(
                radius=R, height=H, nu=NU, density=RHO, skin_stiffness=K, stringer_stiffness=K_S
            ),
            None,
        ),
        "D": (
            tanks.buckled_skin(
                radius=R,
                height=H,
                nu=NU,
                density=RHO,
                skin_stiffness=K,
                effective_skin_stiffness=K_MB,
                stringer_stiffness=K_S,
            ),
            None,
        ),
    }
    checks, rows = (
        [],
        [
            [
                "model",
                "k_top_base (MN/m)",
                "k_prop_base",
                "k_top_prop",
                "x1 - x0 under F (defining)",
                "xp - x0 under F (defining)",
            ]
        ],
    )
    F, W = 1.0e6, 5.0e5
    for name, (s, flex) in models.items():
        top_F, prop_F = three_node_deflections(s, F, 0.0)
        if name == "C":
            ref_top, ref_prop = -F / (K + K_S), -NU * F / (K + K_S)  # D with K_MB = K_M
        elif name == "D":
            ref_top = -F / (K_MB + K_S)  # A.22
            ref_prop = -NU * F * K_MB / (K * (K_MB + K_S))  # A.23
        else:
            ref_top, ref_prop = -F * flex[0], -F * flex[1]  # A.10 (a = 0), A.15
        why = "static solve of the assembled three-node model: round-off"
        checks += [
            Check(f"model {name}: x1 - x0 under the top force", top_F, ref_top, 1e-12, why),
            Check(f"model {name}: xp - x0 under the top force", prop_F, ref_prop, 1e-12, why),
        ]
        if flex is not None:
            top_W, prop_W = three_node_deflections(s, 0.0, W)
            checks += [
                Check(
                    f"model {name}: x1 - x0 under the liquid load (A.10)",
                    top_W,
                    -W * flex[1],
                    1e-12,
                    why,
                ),
                Check(
                    f"model {name}: xp - x0 under the liquid load (A.11 corrected)",
                    prop_W,
                    -W * flex[2],
                    1e-12,
                    why,
                ),
            ]
        rows.append(
            [
                name,
                f"{s.k_top_base / 1e6:.2f}",
                f"{s.k_prop_base / 1e6:.2f}",
                f"{s.k_top_prop / 1e6:.2f}",
                f"{top_F:.4e} ({ref_top:.4e})",
                f"{prop_F:.4e} ({ref_prop:.4e})",
            ]
        )
    return checks, rows


def rod(n: int, L: float = 30.0, EA: float = 3e9, rhoA: float = 3000.0) -> Chain:
    h = L / n
    nodes = [(f"n{i}", (i + 0.5) * h, rhoA * h) for i in range(n)]
    springs = [(f"n{i}", f"n{i + 1}", EA / h) for i in range(n - 1)]
    return Chain.build(
        nodes, springs, base=f"n{n - 1}", launcher_stiffness=EA / (h / 2), thrust_node=f"n{n - 1}",
        gravity=9.80665,  # SI example
    )


def three_solutions(ch: Chain) -> tuple[float, float]:
    """Held build-up, release at full thrust (above the weight: lift-off at release),
    free flight, solved three ways: exact propagation, solve_ivp, and modal
    superposition phase by phase (launcher modes, then free-free modes restarted from
    the state at release; seed eqs. 62-63). Returns the max |x| differences of the modal
    and of the ivp solution from the exact one, relative to max |x|."""
    W = ch.weight
    curve = ThrustCurve(np.array([0.0, 0.2, 0.5]), np.array([0.0, 0.5 * W, 1.3 * W]))
    dt, t_rel, t_end = 1e-4, 0.8, 1.4
    ex = simulate(ch, curve, Release(time=t_rel), duration=t_end, dt=dt)
    iv = simulate(ch, curve, Release(time=t_rel), duration=t_end, dt=dt, method="ivp")
    t1 = np.arange(0.0, t_rel + dt / 2, dt)
    f1 = np.zeros((len(t1), ch.n))
    f1[:, ch.thrust_node] = -curve(t1)
    held = modal_phase(ch, "launcher", f1, dt)
    t2 = np.arange(0.0, t_end - t_rel + dt / 2, dt)
    f2 = np.zeros((len(t2), ch.n))
    f2[:, ch.thrust_node] -= curve.full
    f2[:, ch.base] += W  # the thrust node may be the base itself
    free = modal_phase(ch, "free", f2, dt, x0=held.x[-1], v0=held.v[-1])
    modal_x = np.vstack([held.x, free.x[1:]])
    times = np.concatenate([t1, t_rel + t2[1:]])
    ref = np.array([np.interp(times, ex.t, ex.x[:, j]) for j in range(ch.n)]).T
    scale = np.abs(ex.x).max()
    return (float(np.abs(modal_x - ref).max() / scale),
            float(np.abs(iv.x - ex.x).max() / scale))


def run(fast: bool = False, figures: Path | None = None) -> Section:
    checks, tank_rows = tank_checks()
    # Continuum: fixed-free rod, omega_n = (2n - 1) pi c / 2L.
    c = np.sqrt(3e9 / 3000.0)
    exact = np.array([(2 * k - 1) * np.pi * c / 60.0 for k in (1, 2, 3)])
    ns = np.array([10, 20, 40, 80, 160])
    err = np.array([np.abs(rod(n).modes("launcher", 3).omega / exact - 1) for n in ns])
    slopes = -np.polyfit(np.log(ns[-3:]), np.log(err[-3:]), 1)[0]
    rod_rows = [["masses", "mode 1 error", "mode 2 error", "mode 3 error"]] + [
        [str(n), *(f"{e:.2e}" for e in err[i])] for i, n in enumerate(ns)
    ]
    for k in range(3):
        checks.append(
            Check(
                f"lumped rod, mode {k + 1}: convergence rate",
                slopes[k],
                2.0,
                0.05,
                "central-difference (lumped) rod: O(h^2)",
                kind="abs",
            )
        )
    fig = Figure(figsize=(5, 3.6))
    ax = fig.subplots()
    for k in range(3):
        ax.loglog(ns, err[:, k], "o-", label=f"mode {k + 1}")
    ax.loglog(ns, err[0, 2] * (ns[0] / ns) ** 2, "k--", lw=0.8, label="slope -2")
    ax.set_xlabel("masses")
    ax.set_ylabel("|f / f_exact - 1|")
    ax.set_title("lumped rod vs exact fixed-free rod")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig_rod = save(fig, "longitudinal_rod_convergence", figures)

    # Dashpot calibration: eq. 59 alone vs refined by complex modes.
    ch = rod(20)
    pairs = [(i, i + 1) for i in range(19)]
    cal0 = calibrate_dashpots(ch, pairs, [0.02, 0.02, 0.02])
    cal = calibrate_dashpots(ch, pairs, [0.02, 0.02, 0.02], refine=8)
    damp_rows = [
        ["mode", "f (Hz)", "target", "eq. 59 fit, complex modes", "refined, complex modes"]
    ]
    damp_rows += [
        [
            str(k + 1),
            f"{cal.frequency[k]:.3f}",
            "0.0200",
            f"{cal0.achieved[k]:.4f}",
            f"{cal.achieved[k]:.5f}",
        ]
        for k in range(3)
    ]
    for k in range(3):
        checks.append(
            Check(
                f"dashpots refined, mode {k + 1} damping",
                cal.achieved[k],
                0.02,
                1e-4,
                "fixed-point correction by complex modes, 8 iterations",
            )
        )

    # Exact vs solve_ivp vs modal through release (undamped rod with gravity).
    err_modal, err_ivp = three_solutions(rod(10))
    checks += [
        Check("exact vs modal (two phases), max |x| difference / max |x|", err_modal, 0.0, 1e-9,
              "both exact for piecewise-linear thrust: round-off", kind="abs"),
        Check("exact vs solve_ivp (DOP853, rtol 1e-10)", err_ivp, 0.0, 1e-7,
              "integrator tolerance", kind="abs"),
    ]

    # Release study on the default vehicle (its [analysis.thrust]: 2.5 s after release).
    study = release_study(default_vehicle(), dt=2e-4 if fast else None)
    D, step = study.cases[3].max_compression, study.step_reference
    peak = np.abs(step).max()
    checks += [
        Check(
            "case D vs step T - W on the free-free missile (exact), / peak",
            float(np.abs(D - step).max() / peak),
            0.0,
            2e-3 if fast else 5e-4,
            "residual build-up transients (~3e-5) and crest sampling",
            kind="abs",
        ),
    ]
    A, B, C = (c.max_compression for c in study.cases[:3])
    j = int(np.argmax(B))
    checks.append(
        Check(
            "damping lowers the peak (C - B at the most loaded spring, kN)",
            (C[j] - B[j]) / 1e3,
            0.0,
            0.0,
            "seed: effect of damping, cases B and C",
            kind="min",
        )
    )
    checks.append(
        Check(
            "lower release thrust lowers the peak (B - A, kN)",
            (B[j] - A[j]) / 1e3,
            0.0,
            0.0,
            "seed: rigid-body acceleration, cases A and B",
            kind="min",
        )
    )
    rows = study.rows()
    keep = [r for r in rows if " " not in r.spring][::2]
    rel_rows = [
        [
            "spring (stations)",
            "A (kN)",
            "B",
            "C",
            "D",
            "step T - W (exact)",
            "step T - W (modal, uncoupled damping)",
        ]
    ]
    rel_rows += [
        [
            r.spring,
            *(f"{r.max_compression[n] / 1e3:.1f}" for n in "ABCD"),
            f"{r.step_exact / 1e3:.1f}",
            f"{r.step_modal / 1e3:.1f}",
        ]
        for r in keep
    ]
    fig_rel = save(_release_figure(study), "release_study", figures)
    modal_gap = float(np.abs(study.step_modal - step).max() / peak)
    case_lines = "\n".join(
        f"- **{c.name}**: {c.description}; release at "
        f"{c.transient.release_time:.3f} s, lift-off at "
        f"{c.transient.liftoff_times[0]:.3f} s"
        for c in study.cases
    )
    text = f"""
**Tank models.** Each of the appendix's models A-D is a function returning three springs
(tank top to base, propellant to base, top to propellant). Assembled with `fem` into the
three-node model with its base held, each reproduces the static deflections it is
defined by. The derivation (`spring_mass/tanks.py`) corrects the OCR'd eq. A.11: the
liquid's centre of gravity drops by (4/3) M_p a / K under its own weight, not 3/2 (the
appendix integrates the hydrostatic bulge only to h/2, exact only for a uniform bulge);
the appendix's K5-K7 are the same inversion with 3/2. Example tank: R = 1.5 m,
t = 4 mm, h = 8 m, E = 70 GPa, nu = 0.3; bulkhead 2e8 N/m, stringers 1.5e8 N/m,
buckled skin at 0.6 of the skin.

**Continuum check.** A uniform rod as lumped masses converges to the exact fixed-free
frequencies (2n - 1) pi c / 2L at O(h^2).

**Dashpot calibration** (seed eq. 59). Targets of 2 % on the first three modes of a
20-mass rod: eq. 59 alone misses the complex-mode damping by up to 23 % (it is first
order in damping and ignores modal coupling by non-proportional dashpots); correcting
the targets with the complex modes converges in a few iterations.

**Transient solutions.** The default solver propagates each linear phase exactly
(matrix exponential, first-order hold) and finds contact events by root-finding on the
exact solution. It agrees with `solve_ivp` to its tolerance and with the modal solution
(seed eqs. 62-63), phase by phase, to round-off.

**Release study** (seed Fig. 22) on the default vehicle's longitudinal model
({study.model.chain.n} nodes; thrust {study.model.thrust.full / 1e3:.0f} kN, weight
{study.model.chain.weight / 1e3:.0f} kN):

{case_lines}

As the seed says, case D equals a step T - W applied to the free-free missile (here to
{np.abs(D - step).max() / peak:.1e} of the peak load). The uncoupled modal solution of
that step, with the complex-mode damping ratios, is {modal_gap:.1%} of the peak off:
the error of neglecting the damping coupling. Loads are the maximum post-release
compression including the weight preload and the dashpot forces (`missile-dynamics
thrust` prints every spring).
"""
    return Section(
        "Longitudinal analog: tanks A-D, convergence, damping, release study",
        text,
        tuple(checks),
        (
            markdown_table(tank_rows),
            markdown_table(rod_rows),
            markdown_table(damp_rows),
            markdown_table(rel_rows),
        ),
        (fig_rod, fig_rel),
    )


def _release_figure(study: ReleaseStudy) -> Figure:
    """Left: max post-release compression along the vehicle (structure springs as
    lines, tank-model springs as markers). Right: the most loaded spring's load
    against time after release, for every case (kN, m: the default vehicle is SI)."""
    fig = Figure(figsize=(12, 4.5))
    ax1, ax2 = fig.subplots(1, 2)
    tank = np.array([" " in n for n in study.spring_names])
    structure = np.flatnonzero(~tank)
    order = structure[np.argsort(study.stations[structure])]
    x = study.stations[order]
    for k, c in enumerate(study.cases):
        color = f"C{k}"
        ax1.plot(x, c.max_compression[order] / 1e3, "o-", ms=3, color=color,
                 label=f"{c.name}: {c.description}")
        ax1.plot(study.stations[tank], c.max_compression[tank] / 1e3, "x", ms=5, color=color)
    ax1.plot(x, study.step_reference[order] / 1e3, "k--", lw=1,
             label="step T - W on the free missile (exact)")
    ax1.set_xlabel("station (m)")
    ax1.set_ylabel("max compression after release (kN)")
    ax1.set_title("post-launch axial loads (x: tank-model springs)")
    ax1.legend(fontsize=7)
    ax1.grid(alpha=0.3)
    j = int(np.argmax(study.cases[1].max_compression))
    for k, c in enumerate(study.cases):
        tr = c.transient
        keep = (tr.t >= tr.release_time - 0.2) & (tr.t <= tr.release_time + 1.0)
        ax2.plot(tr.t[keep] - tr.release_time, tr.spring_load[keep, j] / 1e3,
                 lw=0.6 if c.name == "C" else 1.2, color=f"C{k}",
                 zorder=1 if c.name == "C" else 2, label=c.name)
    ax2.axvline(0.0, color="0.5", lw=0.8, ls=":")
    ax2.set_xlabel("time after release (s)")
    ax2.set_ylabel("axial load (kN, compression +)")
    ax2.set_title(f"spring {study.spring_names[j]} m")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    return fig

"""Axial load: the heavy standing cantilever (Greenhill) and Beal's free-free beam under a
follower end thrust, against independent spectral solutions; and what the symmetric
approximation of the thrust gets wrong."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from scipy import linalg

from beams import StickModel
from beams.assembly import assemble_model
from beams.axial import axial_state
from fem import ModelError, eigensolve
from validation.reference import (
    beal_flutter_thrust,
    follower_free_free_frequencies,
    greenhill_critical_weight,
    heavy_cantilever_frequencies,
)
from validation.report import Check, Section, markdown_table, save

L, EI, RHOA = 20.0, 1.0e8, 100.0


def column(n: int) -> StickModel:
    """Euler-Bernoulli column standing on a clamp at its base (station L, aft end)."""
    return StickModel.uniform(length=L, n_elements=n, EI=EI, KAG=np.inf, rhoA=RHOA).clamp(L)


def free_beam(n: int) -> StickModel:
    return StickModel.uniform(length=L, n_elements=n, EI=EI, KAG=np.inf, rhoA=RHOA)


def critical_gravity(n: int) -> float:
    """Buckling gravity of the FE column: linear buckling eigenproblem
    K_e x = g (-K_G(g = 1)) x, -K_G positive semi-definite under compression."""
    m = column(n)
    asm = assemble_model(m)
    kg = axial_state(asm, asm.rhoA, 1.0, L, follower=False).stiffness
    free = asm.supports.free_dofs(asm.n_dof)
    sol = eigensolve(asm.stiffness[free][:, free], -kg[free][:, free], 1)
    return float(sol.eigenvalues[0])


def follower_flutter(n: int) -> float:
    """Thrust parameter T L^2 / EI at which the FE model first reports flutter, by
    bisection on the solver's complex-eigenvalue error."""
    m = free_beam(n)
    lo, hi = 100.0, 120.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        try:
            m.modes(4, axial_acceleration=mid * EI / L**2 / (RHOA * L), thrust_station=L)
            lo = mid
        except ModelError:
            hi = mid
    return 0.5 * (lo + hi)


def symmetric_approximation(tau: float, n: int) -> tuple[int, float, float]:
    """Symmetric geometric stiffness only (no follower term). The translation is deflated
    exactly (spectrum on the complement R_t^T M x = 0); returns the number of negative
    eigenvalues (divergences), the most negative one and the lowest positive one."""
    m = free_beam(n)
    asm = assemble_model(m, (L,))
    a = tau * EI / L**2 / (RHOA * L)
    K = (asm.stiffness + axial_state(asm, asm.rhoA, a, L, False).stiffness).toarray()
    M = asm.mass.toarray()
    Q, _ = np.linalg.qr(M @ asm.rigid_body[:, :1], mode="complete")
    Z = Q[:, 1:]
    lam = linalg.eigh(Z.T @ K @ Z, Z.T @ M @ Z, eigvals_only=True)
    neg = lam[lam < 0]
    return len(neg), float(lam[0]), float(lam[lam > 0][0])


def run(fast: bool = False, figures: Path | None = None) -> Section:
    n = 40 if fast else 80
    checks, saved = [], []
    # --- heavy column -------------------------------------------------------------
    w_cr = greenhill_critical_weight(L, EI)
    g_cr = w_cr / (RHOA * L)
    g_fe = critical_gravity(n)
    checks.append(
        Check(
            f"Greenhill buckling gravity, n={n}",
            g_fe,
            g_cr,
            1e-7,
            "O(h^4) Hermite elements at this mesh; measured ~1e-9",
        )
    )
    rows = [["weight / critical", "FE f1, f2, f3 (Hz)", "reference (Hz)", "max error"]]
    fractions = (0.0, 0.25, 0.5, 0.75, 0.9, 0.99)
    f1_fe, f1_ref = [], []
    for frac in fractions:
        g = frac * g_cr
        fe = column(n).modes(3, axial_acceleration=g).omega
        ref = heavy_cantilever_frequencies(L, EI, RHOA, g, 3)
        err = np.abs(fe / ref - 1)
        rows.append(
            [
                f"{frac:g}",
                ", ".join(f"{w / 2 / np.pi:.5f}" for w in fe),
                ", ".join(f"{w / 2 / np.pi:.5f}" for w in ref),
                f"{err.max():.1e}",
            ]
        )
        # Near buckling omega_1 -> 0 and its relative error grows like 1/(1 - frac).
        tol = 1e-6 / (1.0 - frac)
        checks.append(
            Check(
                f"heavy column, W/W_cr = {frac:g}: f1",
                fe[0],
                ref[0],
                tol,
                "mesh error 1e-7, amplified by 1/(1 - W/W_cr) near buckling",
            )
        )
        f1_fe.append(fe[0])
        f1_ref.append(ref[0])
    try:
        column(n).modes(1, axial_acceleration=1.001 * g_fe)
        raised = 0.0
    except ModelError:
        raised = 1.0
    checks.append(
        Check(
            "modes() past the FE buckling load raises ModelError",
            raised,
            1.0,
            0.0,
            "a negative eigenvalue is never returned",
            kind="abs",
        )
    )

    # --- Beal's problem -----------------------------------------------------------
    tau_ref = beal_flutter_thrust(L, EI) * L**2 / EI
    tau_fe = follower_flutter(n)
    checks.append(
        Check(
            f"follower flutter thrust T L^2/EI, n={n}",
            tau_fe,
            tau_ref,
            1e-5,
            "coalescence is a square-root singularity: mesh error 1e-7 in "
            "eigenvalues moves it ~1e-6",
        )
    )
    beal_rows = [
        [
            "T L^2/EI",
            "FE w1, w2 (rad/s)",
            "reference",
            "max error",
            "rigid |lambda| / lambda_1",
            "symmetric approx.: divergences (most negative lambda, 1/s^2), lowest positive omega",
        ]
    ]
    taus = (0.0, 20.0, 40.0, 60.0, 80.0, 100.0)
    curves = []
    for tau in taus:
        a = tau * EI / L**2 / (RHOA * L)
        md = free_beam(n).modes(4, axial_acceleration=a, thrust_station=L)
        fe = md.omega[2:4]
        ref = follower_free_free_frequencies(L, EI, RHOA, tau * EI / L**2, 2)
        err = np.abs(fe / ref - 1)
        rigid = float(np.abs(md.eigenvalue[:2]).max() / md.eigenvalue[2])
        if tau > 0:
            n_neg, lam_min, lam_pos = symmetric_approximation(tau, n)
            sym = f"{n_neg} ({lam_min:.3g}), {np.sqrt(lam_pos):.4f}"
        else:
            sym = "(pitch is a rigid-body mode), " + f"{fe[0]:.4f}"
        beal_rows.append(
            [
                f"{tau:g}",
                f"{fe[0]:.4f}, {fe[1]:.4f}",
                f"{ref[0]:.4f}, {ref[1]:.4f}",
                f"{err.max():.1e}",
                f"{rigid:.1e}",
                sym,
            ]
        )
        checks.append(
            Check(
                f"follower T L^2/EI = {tau:g}: w1, w2",
                float(err.max()),
                0.0,
                1e-5,
                "O(h^4) at n elements; coalescence near 110 amplifies",
                kind="abs",
            )
        )
        checks.append(
            Check(
                f"follower T L^2/EI = {tau:g}: rigid-body pair at zero",
                rigid,
                0.0,
                1e-9,
                "defective pair computed exactly from the model",
                kind="abs",
            )
        )
        curves.append((fe, ref))
    fig = Figure(figsize=(11, 4))
    a1, a2 = fig.subplots(1, 2)
    a1.plot(fractions, np.array(f1_ref) / (2 * np.pi), "k-", label="spectral reference")
    a1.plot(fractions, np.array(f1_fe) / (2 * np.pi), "o", label=f"FE, {n} elements")
    a1.set_xlabel("weight / Greenhill critical weight")
    a1.set_ylabel("first frequency (Hz)")
    a1.set_title("heavy standing cantilever")
    a1.legend()
    a1.grid(alpha=0.3)
    ref_tau = np.linspace(0, 109.5, 30 if fast else 80)
    ref_w = np.array(
        [follower_free_free_frequencies(L, EI, RHOA, t * EI / L**2, 2) for t in ref_tau]
    )
    a2.plot(ref_tau, ref_w[:, 0], "k-", lw=1, label="reference")
    a2.plot(ref_tau, ref_w[:, 1], "k-", lw=1)
    a2.plot(taus, [c[0][0] for c in curves], "o", color="C0", label="FE mode 1")
    a2.plot(taus, [c[0][1] for c in curves], "s", color="C1", label="FE mode 2")
    a2.axvline(tau_ref, color="C3", lw=0.8, ls="--", label=f"flutter {tau_ref:.2f}")
    a2.set_xlabel("follower thrust T L^2 / EI")
    a2.set_ylabel("omega (rad/s)")
    a2.set_title("free-free beam under follower end thrust (Beal)")
    a2.legend(fontsize=8)
    a2.grid(alpha=0.3)
    fig.tight_layout()
    saved.append(save(fig, "axial_heavy_column_beal", figures))
    text = f"""
**Heavy standing cantilever.** A uniform Euler-Bernoulli column clamped at its base and
free at its top, loaded by its own weight: the compression grows linearly from the top.
The reference is an independent Chebyshev spectral solution (`validation/reference/axial.py`),
Greenhill's buckling load q L^3/EI = 7.83735 from the Bessel-function condition. The FE
model applies gravity as a fixed-direction axial acceleration with the reaction at the
clamp; its buckling gravity comes from the linear buckling eigenproblem. As the weight
approaches the critical value the first frequency falls to zero, and past it `modes()`
refuses with a buckling error.

**Beal's problem.** A free-free uniform beam accelerating under a follower thrust at its
aft end (inertial compression P = T x / L). The problem is non-self-adjoint; its two
rigid-body modes stay at zero frequency (a defective pair: rotation drives lateral
translation) and the first two elastic frequencies approach each other and coalesce at
flutter. The first frequency falls before it rises (minimum near T L^2/EI = 83); the
second falls throughout. The independent spectral reference puts flutter at
T L^2/EI = {tau_ref:.4f}; the FE model at {tau_fe:.4f}. (Beal 1965 is often quoted as
about 109.9; two independent methods here agree on {tau_ref:.2f}.)

**Symmetric approximation.** With the symmetric geometric stiffness alone, a rigid pitch
rotation stores the energy -(T L / 2) theta^2: the free vehicle shows a spurious pitch
divergence (last column: the number of negative eigenvalues and the most negative one),
and at larger thrust the first elastic mode diverges too, so the approximation is not
merely inaccurate but qualitatively wrong for a free vehicle. The follower term removes
all of it; `beams` always uses it for a free vehicle and reports left eigenvectors for
the non-symmetric problem. (On the launcher gravity keeps its direction and the
symmetric form is exact.)
"""
    return Section(
        "Axial load: heavy cantilever (Greenhill) and follower thrust (Beal)",
        text,
        tuple(checks),
        (markdown_table(rows), markdown_table(beal_rows)),
        tuple(saved),
    )

"""Static closed forms: Timoshenko cantilever tip deflection, the beam-column
amplification, and inertia relief of a free beam."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from beams import StickModel
from validation.report import Check, Section, markdown_table

EI, KAG, L = 2.0e7, 5.0e6, 4.0


def run(fast: bool = False, figures: Path | None = None) -> Section:
    P = 1500.0
    exact = P * L**3 / (3 * EI) + P * L / KAG
    checks, rows = [], [["case", "elements", "computed", "exact", "error"]]
    for n in (1, 4, 16):
        s = StickModel.uniform(length=L, n_elements=n, EI=EI, KAG=KAG, rhoA=10.0).clamp(0.0)
        d = s.static(forces=[(L, P)]).deflection[-1]
        rows.append(["tip load, delta = PL^3/3EI + PL/KAG", n, f"{d:.10g}", f"{exact:.10g}",
                     f"{abs(d / exact - 1):.1e}"])
        checks.append(Check(f"Timoshenko cantilever tip deflection, n={n}", d, exact, 1e-12,
                            "element exact under nodal loads: round-off only"))
    # Beam-column: nose mass under axial acceleration gives constant compression P_ax.
    P_ax = 0.5 * (np.pi / 2) ** 2 * EI / L**2
    k = np.sqrt(P_ax / EI)
    F = 100.0
    bc_exact = F * (np.tan(k * L) - k * L) / (k**3 * EI)
    errs = []
    for n in (4, 8, 16, 32):
        m = (StickModel.uniform(length=L, n_elements=n, EI=EI, KAG=np.inf, rhoA=1e-9)
             .add_mass(0.0, 1000.0).clamp(L))
        d = m.static(forces=[(0.0, F)], axial_acceleration=P_ax / 1000.0).deflection[0]
        errs.append(abs(d / bc_exact - 1))
        rows.append(["beam-column at P = P_cr/2, delta = F (tan kL - kL)/(k^3 EI)", n,
                     f"{d:.10g}", f"{bc_exact:.10g}", f"{errs[-1]:.1e}"])
    rate = -np.polyfit(np.log([4, 8, 16, 32]), np.log(errs), 1)[0]
    checks.append(Check("beam-column convergence rate", rate, 4.0, 0.2,
                        "consistent geometric stiffness of cubic elements: O(h^4)", kind="abs"))
    # Inertia relief: free uniform beam, force F at the nose.
    rhoA = 50.0
    s = StickModel.uniform(length=L, n_elements=8, EI=EI, KAG=KAG, rhoA=rhoA).static(
        forces=[(0.0, 800.0)])
    alpha = -6 * 800.0 / (rhoA * L**2)
    checks.append(Check("inertia relief: pitch acceleration", s.pitch_acceleration, alpha, 1e-10,
                        "rigid-body balance, round-off only"))
    mid = s.moment_at(L / 2)
    # M(x) = x F - int_0^x (xi - x) q, q = -rhoA (a + alpha (xi - L/2)).
    a = 800.0 / (rhoA * L)
    x = L / 2
    c0, c1 = -rhoA * (a - alpha * L / 2), -rhoA * alpha
    m_exact = x * 800.0 - (c0 * (-x**2 / 2) + c1 * (-x**3 / 6))
    checks.append(Check("inertia relief: moment at mid-length", mid, m_exact, 1e-10,
                        "consistent inertia loads are exact for a linear acceleration field"))
    text = """
The interdependent-interpolation element is exact for a uniform beam under nodal loads,
so the Timoshenko tip deflection P L^3/3EI + P L/KAG comes out to round-off with one
element. Under axial compression (a heavy nose mass under axial acceleration, clamped at
the aft end) the lateral deflection converges to the exact beam-column amplification at
O(h^4). A free beam under a nose force is solved with inertia relief: the rigid-body
accelerations balance the load, and the section loads equal those of the force plus the
inertia field.
"""
    return Section("Static closed forms: shear deflection, beam-column, inertia relief", text,
                   tuple(checks), (markdown_table(rows),))

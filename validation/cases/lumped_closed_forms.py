"""Full FE model vs closed-form lumped systems: a rigid vehicle with one slosh
spring-mass, and two rigid bodies joined by a rotational spring."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from beams import StickModel
from validation.report import Check, Section, markdown_table


def slosh_on_rigid_body(EI: float) -> tuple[float, float]:
    """(FE, closed-form) omega^2 of the slosh mode of a stiff free beam."""
    L, rhoA, ms, ks, xs = 10.0, 100.0, 500.0, 2.0e4, 3.0
    m = StickModel.uniform(length=L, n_elements=8, EI=EI, KAG=EI, rhoA=rhoA)
    md = m.add_slosh(x=xs, mass=ms, stiffness=ks).modes(n=3)
    Mb, Ib, l = rhoA * L, rhoA * L**3 / 12, xs - L / 2
    return md.eigenvalue[2], ks * (1 / ms + 1 / Mb + l**2 / Ib)


def hinged_bodies(EI: float) -> tuple[float, float]:
    """(FE, closed-form) omega^2 of two stiff bodies joined by a rotational spring."""
    L, xj, rhoA, k = 10.0, 4.0, 100.0, 3.4e5
    m = StickModel.uniform(length=L, n_elements=20, EI=EI, KAG=EI, rhoA=rhoA)
    md = m.add_joint(x=xj, stiffness=k).modes(n=3)
    m1, c1, m2, c2 = rhoA * xj, xj / 2, rhoA * (L - xj), (L - xj) / 2
    J1, J2 = m1 * xj**2 / 12, m2 * (L - xj) ** 2 / 12
    M = np.array([[m1 + m2, -m1 * c1, m2 * c2], [-m1 * c1, m1 * c1**2 + J1, 0.0],
                  [m2 * c2, 0.0, m2 * c2**2 + J2]])
    e = np.array([0.0, -1.0, 1.0])
    return md.eigenvalue[2], k * e @ np.linalg.solve(M, e)


def run(fast: bool = False, figures: Path | None = None) -> Section:
    rows = [["EI (N m^2)", "slosh: FE / exact - 1", "joint: FE / exact - 1"]]
    slosh, joint = [], []
    for EI in (1e9, 1e10, 1e11):
        fe, ex = slosh_on_rigid_body(EI)
        fj, ej = hinged_bodies(EI)
        slosh.append((fe, ex))
        joint.append((fj, ej))
        rows.append([f"{EI:.0e}", f"{fe / ex - 1:+.3e}", f"{fj / ej - 1:+.3e}"])
    # Flexibility perturbs the rigid-body result by c/EI; Richardson-extrapolate the
    # last two points to remove it.
    rich = (10 * slosh[2][0] - slosh[1][0]) / 9
    rich_j = (10 * joint[2][0] - joint[1][0]) / 9
    checks = (
        Check("slosh omega^2, Richardson limit EI -> inf", rich, slosh[2][1], 1e-8,
              "O(1/EI^2) remainder ~1e-11 and round-off ~1e-10 at these EI"),
        Check("joint omega^2, Richardson limit EI -> inf", rich_j, joint[2][1], 1e-8,
              "same argument (joint compliance 2.9e-6 rad/N m)"),
        Check("slosh error ratio for a tenfold EI", (slosh[0][0] - slosh[0][1])
              / (slosh[1][0] - slosh[1][1]), 10.0, 0.05,
              "beam flexibility enters as c/EI: the ratio must be 10 to O(1/EI)"),
    )
    text = """
A beam made very stiff must reproduce rigid-body closed forms. (1) A free rigid body
(M = 1000 kg, I about its CG) with a slosh spring-mass (m = 500 kg, k = 2e4 N/m) 2 m
forward of the CG: the stiffness is rank one, k e e^T, so the only flexible eigenvalue
is omega^2 = k e^T M^-1 e = k (1/m + 1/M + l^2/I). (2) Two rigid bodies (4 m and 6 m of
100 kg/m) joined by a rotational spring k = 3.4e5 N m/rad: a 3-DOF lumped model (hinge
translation and the two rotations) gives omega^2 = k e^T M^-1 e with e = (0, -1, 1).
The FE results approach both as EI grows, like 1/EI.
"""
    return Section("Lumped closed forms: rigid body + slosh mass, hinged bodies", text,
                   checks, (markdown_table(rows),))

"""Seed 000: the Nike-Tomahawk payload and burned-out motor (Table 1) as a two-body stick
model joined by the measured joint flexibility."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from beams import StickModel
from validation.report import Check, Section, markdown_table

G0_FT = 32.174  # ft/s^2: lb -> slug
PAYLOAD = dict(weight=125.0, cg=3.1670, inertia=9.00)  # lb, ft, slug ft^2
MOTOR = dict(weight=143.0, cg=14.0993, inertia=63.2)
JOINT_X = 6.5  # ft; not given in Table 1 (it does not enter the mass properties)
AFT_END = 19.0  # ft; likewise an assumption for the stick's extent
K_BEFORE, K_AFTER = 2.91e-6, 3.17e-6  # rad/(ft lb), measured flexibility


def model(flexibility: float = K_BEFORE) -> StickModel:
    """Stiff, near-massless bays carry the two sections as point masses with pitch
    inertia; the joint is a rotational spring 1/K. Units: ft, slug, lbf, s."""
    x = np.array([0.0, JOINT_X, AFT_END])
    m = StickModel(stations=x, EI=1e12, KAG=1e12, rhoA=1e-6, rhoI=0.0, elements_per_bay=4)
    for part in (PAYLOAD, MOTOR):
        m = m.add_mass(part["cg"], part["weight"] / G0_FT, part["inertia"])
    return m.add_joint(JOINT_X, 1.0 / flexibility)


def joint_frequency(flexibility: float) -> tuple[float, float]:
    """(FE, closed form) frequency in Hz of the bending mode from the joint alone."""
    md = model(flexibility).modes(n=3)
    mp, mm = PAYLOAD["weight"] / G0_FT, MOTOR["weight"] / G0_FT
    c1, c2 = JOINT_X - PAYLOAD["cg"], MOTOR["cg"] - JOINT_X
    M = np.array(
        [
            [mp + mm, -mp * c1, mm * c2],
            [-mp * c1, mp * c1**2 + PAYLOAD["inertia"], 0.0],
            [mm * c2, 0.0, mm * c2**2 + MOTOR["inertia"]],
        ]
    )
    e = np.array([0.0, -1.0, 1.0])
    exact = np.sqrt(e @ np.linalg.solve(M, e) / flexibility) / (2 * np.pi)
    return float(md.frequency[2]), float(exact)


def section_inertia_about(part: dict, cg: float) -> float:
    """Pitch inertia of one section about the assembly CG, from a model of that section
    alone (its mass properties) and the parallel-axis theorem."""
    alone = StickModel(stations=[0.0, AFT_END], EI=1e10, KAG=1e10, rhoA=1e-6, rhoI=0.0)
    p = alone.add_mass(part["cg"], part["weight"] / G0_FT, part["inertia"]).mass_properties()
    return p.pitch_inertia + p.mass * (p.cg - cg) ** 2


def run(fast: bool = False, figures: Path | None = None) -> Section:
    props = model().mass_properties()
    i_pay = section_inertia_about(PAYLOAD, props.cg)
    i_mot = section_inertia_about(MOTOR, props.cg)
    f_before, ex_before = joint_frequency(K_BEFORE)
    f_after, ex_after = joint_frequency(K_AFTER)
    tiny = 1e-6 * AFT_END  # slug: the near-massless bays
    checks = (
        Check(
            "combined CG (ft aft of tip)",
            props.cg,
            9.00,
            0.005,
            "Table 1 footnote gives 3 significant digits",
            kind="abs",
        ),
        Check(
            "payload pitch inertia about assembly CG (slug ft^2)",
            i_pay,
            141.20,
            0.01,
            "Table 1 prints 2 decimals",
            kind="abs",
        ),
        Check(
            "motor pitch inertia about assembly CG (slug ft^2)",
            i_mot,
            178.76,
            0.01,
            "Table 1 prints 2 decimals",
            kind="abs",
        ),
        Check(
            "total mass (slug)",
            props.mass,
            (125 + 143) / G0_FT,
            tiny / 8.3,
            "bays carry 1e-6 slug/ft",
            kind="rel",
        ),
        Check(
            "joint mode before burnout (Hz): FE vs 3-DOF lumped",
            f_before,
            ex_before,
            1e-5,
            "bays' compliance (19 ft / 1e12 lb ft^2) is 7e-6 of the joint's",
        ),
        Check(
            "joint mode after burnout (Hz): FE vs 3-DOF lumped", f_after, ex_after, 1e-5, "as above"
        ),
    )
    rows = [
        ["quantity", "model", "seed 000 Table 1"],
        ["CG, ft aft of tip", f"{props.cg:.4f}", "9.00"],
        ["payload I about assembly CG, slug ft^2", f"{i_pay:.2f}", "141.20"],
        ["motor I about assembly CG, slug ft^2", f"{i_mot:.2f}", "178.76"],
        ["total pitch inertia about CG, slug ft^2", f"{props.pitch_inertia:.2f}", "319.96 (sum)"],
        [
            "joint bending mode, Hz (K = 2.91e-6 / 3.17e-6)",
            f"{f_before:.2f} / {f_after:.2f}",
            "not reported",
        ],
    ]
    text = f"""
Seed 000 gives measured weights, CGs and pitch inertias of the Nike-Tomahawk payload and
burned-out motor (Table 1) and a payload-motor joint flexibility K = 2.91e-6 rad/ft-lb
(3.17e-6 after burnout). The stick model: two point masses with their own pitch inertia
on stiff near-massless bays, joined by a rotational spring 1/K at x = {JOINT_X} ft (the
joint station and the aft end are assumptions; neither affects the mass properties).
Units are the source's: ft, slug, lbf. The model's mass properties reproduce Table 1,
and its single flexible mode is the two-body joint mode of the 3-DOF lumped model.
"""
    return Section(
        "Seed 000: Nike-Tomahawk mass properties and joint mode",
        text,
        checks,
        (markdown_table(rows),),
    )

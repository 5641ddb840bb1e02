"""Seed 000: the Nike-Tomahawk payload and burned-out motor (Table 1) as a two-body stick
model joined by the measured joint flexibility; and the shipped example vehicle
``nike_tomahawk`` (``loads/vehicle/data/examples``) checked against the same table.

The joint mode's closed form (both models): two rigid bodies hinged at ``x_J``, with the
hinge's lateral displacement ``y`` and the rotations ``theta_1``, ``theta_2`` of payload
and motor as coordinates. The payload's CG lies ``c_1 = x_J - x_1`` forward of the hinge
and moves ``y - c_1 theta_1``; the motor's lies ``c_2 = x_2 - x_J`` aft and moves
``y + c_2 theta_2``. The kinetic energy ``T = 1/2 q^T M q`` gives

    M = [[m_1 + m_2, -m_1 c_1, m_2 c_2],
         [-m_1 c_1, m_1 c_1^2 + I_1, 0],
         [m_2 c_2, 0, m_2 c_2^2 + I_2]]

(``I_k`` about each body's own CG), and the hinge spring ``V = 1/2 k (theta_2 -
theta_1)^2 = 1/2 k (e^T q)^2`` with ``e = (0, -1, 1)``, ``k = 1/K``. ``K_s = k e e^T`` has
rank one, so ``M^-1 K_s`` has one non-zero eigenvalue, its trace:
``omega^2 = k e^T M^-1 e`` (the two zero roots are the free pair's rigid-body modes).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from beams import StickModel
from loads.vehicle.examples import example_vehicle
from loads.vehicle.summary import body_properties, stack_properties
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
    exact = closed_form_joint_frequency(
        [(p["weight"] / G0_FT, p["cg"], p["inertia"]) for p in (PAYLOAD, MOTOR)],
        JOINT_X, 1.0 / flexibility)
    return float(md.frequency[2]), float(exact)


def section_inertia_about(part: dict, cg: float) -> float:
    """Pitch inertia of one section about the assembly CG, from a model of that section
    alone (its mass properties) and the parallel-axis theorem."""
    alone = StickModel(stations=[0.0, AFT_END], EI=1e10, KAG=1e10, rhoA=1e-6, rhoI=0.0)
    p = alone.add_mass(part["cg"], part["weight"] / G0_FT, part["inertia"]).mass_properties()
    return p.pitch_inertia + p.mass * (p.cg - cg) ** 2


def closed_form_joint_frequency(bodies, x_joint: float, stiffness: float) -> float:
    """Joint-mode frequency (Hz) of two rigid bodies (each ``(mass, cg, inertia about its
    CG)``) hinged at ``x_joint`` by a rotational spring ``stiffness`` (module docstring)."""
    (m1, x1, i1), (m2, x2, i2) = bodies
    c1, c2 = x_joint - x1, x2 - x_joint
    M = np.array([[m1 + m2, -m1 * c1, m2 * c2],
                  [-m1 * c1, m1 * c1**2 + i1, 0.0],
                  [m2 * c2, 0.0, m2 * c2**2 + i2]])
    e = np.array([0.0, -1.0, 1.0])
    return float(np.sqrt(stiffness * (e @ np.linalg.solve(M, e))) / (2 * np.pi))


#: Flight time of the example's Table 1 configuration: after stage-2 burnout (24.9 s).
EXAMPLE_TIME = 30.0


def example_checks() -> tuple[tuple[Check, ...], list[list[str]]]:
    """Table 1 and the joint mode of the shipped example vehicle at :data:`EXAMPLE_TIME`:
    its checks and the rows of its table."""
    v = example_vehicle("nike_tomahawk")
    g = v.g
    pay, mot = body_properties(v, EXAMPLE_TIME)
    stack = stack_properties(v, EXAMPLE_TIME).properties
    joint = next(j for j in v.joints if j.x == pay.x_aft)
    cfg = v.configuration("flight", EXAMPLE_TIME)
    md = cfg.modes(4)
    f_fe = float(md.frequency[md.n_rigid])
    f_cf = closed_form_joint_frequency(
        [(b.properties.mass, b.properties.cg, b.properties.pitch_inertia) for b in (pay, mot)],
        joint.x, joint.stiffness)
    # The bays add the compliance int dx/EI (at most, where the mode's moment is the hinge
    # moment) in series with 1/k: the frequency drops by at most k int dx/EI / 2.
    m = cfg.model
    bay_compliance = float(np.sum(np.diff(m.stations) / m.EI))
    tol = 0.5 * joint.stiffness * bay_compliance
    table_row = (("payload", pay, PAYLOAD, 141.20), ("motor", mot, MOTOR, 178.76))
    checks: list[Check] = []
    rows = [["example at 30 s", "weight, lb", "CG, ft", "I own CG", "I assembly CG"]]
    for name, b, ref, i_asm in table_row:
        p = b.properties
        ia = b.inertia_about(stack.cg)
        checks += [
            Check(f"example {name} weight (lb)", p.mass * g, ref["weight"], 0.5,
                  "Table 1 prints whole pounds", kind="abs"),
            Check(f"example {name} CG (ft aft of tip)", p.cg, ref["cg"], 5e-5,
                  "Table 1 prints 4 decimals", kind="abs"),
            Check(f"example {name} pitch inertia about own CG (slug ft^2)", p.pitch_inertia,
                  ref["inertia"], 0.005 if name == "payload" else 0.05,
                  "Table 1 prints 9.00 and 63.2", kind="abs"),
            Check(f"example {name} pitch inertia about assembly CG (slug ft^2)", ia, i_asm,
                  0.005, "Table 1 prints 2 decimals", kind="abs"),
        ]
        rows.append([name, f"{p.mass * g:.3f}", f"{p.cg:.5f}", f"{p.pitch_inertia:.4f}",
                     f"{ia:.3f}"])
    checks += [
        Check("example assembly CG (ft aft of tip)", stack.cg, 9.00, 0.005,
              "Table 1 footnote gives 3 significant digits", kind="abs"),
        Check("example joint mode after burnout (Hz): FE vs two rigid bodies", f_fe, f_cf,
              tol, f"bays' compliance int dx/EI = {bay_compliance:.3g} rad/(ft lb) is "
              f"{joint.stiffness * bay_compliance:.3g} of the joint's 1/k: at most half "
              "that in frequency"),
    ]
    rows.append(["joint mode, Hz (FE / closed form)", f"{f_fe:.3f} / {f_cf:.3f}", "", "", ""])
    return tuple(checks), rows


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
    ex_checks, ex_rows = example_checks()
    checks = checks + ex_checks
    text = f"""
Seed 000 gives measured weights, CGs and pitch inertias of the Nike-Tomahawk payload and
burned-out motor (Table 1) and a payload-motor joint flexibility K = 2.91e-6 rad/ft-lb
(3.17e-6 after burnout). The stick model: two point masses with their own pitch inertia
on stiff near-massless bays, joined by a rotational spring 1/K at x = {JOINT_X} ft (the
joint station and the aft end are assumptions; neither affects the mass properties).
Units are the source's: ft, slug, lbf. The model's mass properties reproduce Table 1,
and its single flexible mode is the two-body joint mode of the 3-DOF lumped model.

The shipped example vehicle `nike_tomahawk` (a full vehicle file: Nike booster, grains,
fins, rail launcher, computed trajectory) is checked the same way at 30 s, after
second-stage burnout: its payload and burned-out motor (bodies either side of the joint,
from `loads.vehicle.summary`) against Table 1 to its printed digits, and its first
elastic free-free mode against the two-rigid-body closed form, to the bound that the
bays' own compliance (100 times stiffer than the shells, so that the joint carries the
measured flexibility) sets.
"""
    return Section(
        "Seed 000: Nike-Tomahawk mass properties and joint mode",
        text,
        checks,
        (markdown_table(rows), markdown_table(ex_rows)),
    )

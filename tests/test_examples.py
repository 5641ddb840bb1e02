"""The gallery of example vehicles (``loads/vehicle/data/examples``).

Every example runs the whole loads report with no failing section (the sections that
do not apply say why); the Nike-Tomahawk reproduces seed 000's Table 1 and its joint
mode matches the two-rigid-body closed form; every example's ``check`` names its unit
system, and the US-ft Nike-Tomahawk rewritten in SI gives the same frequencies and mass
properties.

Cost: the four reports run with fewer modes and shorter transients than the examples'
own options (:func:`reduced`), 10-25 s each on one idle core; the rest is a few seconds.
The full reports (``missile-dynamics report --vehicle <example>``) take 25-50 s each.
"""

import json
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fem.errors import InputError
from loads.cli import main
from loads.options import (
    FlightOptions,
    GroundWindOptions,
    ModesOptions,
    ReleaseOptions,
    ShockOptions,
    ThrustOptions,
)
from loads.report.html import run_report
from loads.vehicle import load_vehicle
from loads.vehicle.examples import EXAMPLES, example_path, example_vehicle
from loads.vehicle.summary import body_properties, stack_properties
from tests.conftest import vehicle_in_units

UNITS = {"nike_tomahawk": "US-ft", "single_stage_liquid": "SI", "three_stage": "US-in",
         "tactical": "SI"}

NO_LONGITUDINAL = "the vehicle has no [longitudinal] table (wall material, damping, rise time)"
#: Sections each example cannot run, with the one line the report gives.
NO_MONTE_CARLO = ("the vehicle file declares no [[monte_carlo]] set (give --campaign, or "
                  "add a [campaign] with [[monte_carlo]] tables to the file)")
NOT_APPLICABLE = {
    "nike_tomahawk": {"thrust": NO_LONGITUDINAL},   # a rail holds nothing axially
    "single_stage_liquid": {"statistics": NO_MONTE_CARLO},
    "three_stage": {"statistics": NO_MONTE_CARLO},
    "tactical": {"thrust": NO_LONGITUDINAL, "statistics": NO_MONTE_CARLO},
}
#: Which flight model the in-flight section builds: fixed nozzles and no [control] fly
#: open loop (fin-stabilized), a gimballed nozzle with [control] closed loop.
LOOP = {"nike_tomahawk": "open loop", "single_stage_liquid": "closed loop",
        "three_stage": "closed loop", "tactical": "closed loop"}


def test_the_registry_lists_every_shipped_file():
    folder = example_path("tactical").parent
    assert set(EXAMPLES) == set(UNITS) == {p.stem for p in folder.glob("*.toml")}
    for name, line in EXAMPLES.items():
        doc = tomllib.loads(example_path(name).read_text())
        assert (folder / doc["vehicle"]["stations"]).is_file()
        assert line and "\n" not in line
    with pytest.raises(InputError, match="nike_tomahawk, single_stage_liquid, three_stage, "
                                         "tactical"):
        example_path("saturn_v")


def reduced(v) -> dict:
    """The examples' own analysis options with fewer modes and shorter transients: every
    section still runs its whole method (CI budget: the full options take ~2x longer,
    most of it drawing the mode-shape figures)."""
    return {
        "modes": replace(v.options(ModesOptions), n_modes=4),
        "ground-wind": replace(v.options(GroundWindOptions), n_modes=4, sweep_points=8),
        "release": replace(v.options(ReleaseOptions), n_modes=4, constrained_modes=1),
        "thrust": replace(v.options(ThrustOptions), post_release=0.3),
        "shock": replace(v.options(ShockOptions), n_modes=4),
        "flight": replace(v.options(FlightOptions), n_modes=3),
    }


@pytest.fixture(scope="module", params=sorted(EXAMPLES))
def report(request, tmp_path_factory):
    name = request.param
    v = example_vehicle(name)
    return name, run_report(v, tmp_path_factory.mktemp(name), options=reduced(v))


def test_every_section_runs_or_says_why_not(report):
    name, run = report
    failed = {s.section.key: s.error for s in run.sections if s.status == "failed"}
    assert not failed, failed
    na = {s.section.key: s.reason for s in run.sections if s.status == "n/a"}
    assert na == NOT_APPLICABLE[name]
    keys = {s.section.key for s in run.sections}
    v = example_vehicle(name)
    assert {f"modes_flight_t{t:g}" for t in v.flight_times} | {"modes_launcher"} <= keys
    flight = next(s for s in run.sections if s.section.key == "flight")
    assert flight.status == "ok" and any(LOOP[name] in line for line in flight.output.summary)
    # every example flies: the poles at its flight condition are all stable (an autopilot
    # tuned per example; the Nike-Tomahawk weathercock-stable on its fins)
    (poles,) = [t for t in flight.output.tables if "poles" in t.caption]
    assert poles.caption.endswith("STABLE") and not poles.caption.endswith("UNSTABLE")
    assert run.html.is_file() and v.name in run.html.read_text()


# --- Nike-Tomahawk: seed 000 ------------------------------------------------------------

#: Seed 000 Table 1, burned-out configuration: weight (lb), CG (ft aft of the tip), pitch
#: inertia about the body's own CG and about the assembly CG (slug ft^2), each with half
#: a unit of its last printed digit (the table's precision).
TABLE_1 = {
    "payload": dict(weight=(125.0, 0.5), cg=(3.1670, 5e-5), own=(9.00, 0.005),
                    assembly=(141.20, 0.005)),
    "motor": dict(weight=(143.0, 0.5), cg=(14.0993, 5e-5), own=(63.2, 0.05),
                  assembly=(178.76, 0.005)),
}
ASSEMBLY_CG = (9.00, 0.005)  # ft, Table 1's footnote
AFTER_BURNOUT = 30.0  # s: stage 2 burns out at 24.9 s


@pytest.fixture(scope="module")
def nike():
    return example_vehicle("nike_tomahawk")


def test_nike_tomahawk_reproduces_table_1_after_burnout(nike):
    bodies = body_properties(nike, AFTER_BURNOUT)
    stack = stack_properties(nike, AFTER_BURNOUT).properties
    assert [(b.x_fwd, b.x_aft) for b in bodies] == [(0.0, 7.5), (7.5, 18.5)]
    for b, name in zip(bodies, ("payload", "motor")):
        ref, p = TABLE_1[name], b.properties
        for key, value in (("weight", p.mass * nike.g), ("cg", p.cg),
                           ("own", p.pitch_inertia), ("assembly", b.inertia_about(stack.cg))):
            assert value == pytest.approx(ref[key][0], abs=ref[key][1]), (name, key)
    assert stack.cg == pytest.approx(ASSEMBLY_CG[0], abs=ASSEMBLY_CG[1])
    assert stack.mass * nike.g == pytest.approx(268.0, abs=1.0)
    # the bodies add up to the stack (the stick model's consistent mass matrix): round-off
    total = nike.configuration("flight", AFTER_BURNOUT).model.mass_properties()
    np.testing.assert_allclose([stack.mass, stack.cg, stack.pitch_inertia],
                               [total.mass, total.cg, total.pitch_inertia], rtol=1e-12)


def test_nike_tomahawk_lift_off_bodies_count_the_grains(nike):
    # before ignition the grains are line masses (both aft of the joint): the bodies add
    # up to the stick model's mass, and the motor body carries exactly the two grains
    bodies = body_properties(nike)
    total = nike.configuration("flight", 0.0).model.mass_properties().mass
    assert sum(b.properties.mass for b in bodies) == pytest.approx(total, rel=1e-12)
    empty = body_properties(replace(nike, motors=(), trajectory=None, flight_conditions=()))
    grains = sum(m.propellant_mass for m in nike.motors)
    assert bodies[0].properties == empty[0].properties
    assert bodies[1].properties.mass - empty[1].properties.mass == pytest.approx(grains,
                                                                                rel=1e-12)


def two_body_joint_frequency(bodies, x_joint: float, k: float) -> float:
    """Joint mode (Hz) of two rigid bodies hinged at ``x_joint`` by a spring ``k``.

    Coordinates ``q = (y, theta_1, theta_2)``: the hinge's lateral displacement and the
    bodies' rotations. Body 1 (forward, mass ``m_1``, inertia ``I_1`` about its CG ``c_1 =
    x_joint - x_1`` forward of the hinge) moves at its CG by ``y - c_1 theta_1``; body 2
    (CG ``c_2 = x_2 - x_joint`` aft) by ``y + c_2 theta_2``. So ``2T = q^T M q`` with
    ``M = [[m_1 + m_2, -m_1 c_1, m_2 c_2], [-m_1 c_1, m_1 c_1^2 + I_1, 0],
    [m_2 c_2, 0, m_2 c_2^2 + I_2]]``, and ``2V = k (theta_2 - theta_1)^2 = q^T (k e e^T) q``
    with ``e = (0, -1, 1)``. The stiffness has rank one, so ``M^-1 k e e^T`` has a single
    non-zero eigenvalue, its trace: ``omega^2 = k e^T M^-1 e`` (the other two are the free
    pair's rigid-body modes).
    """
    (m1, x1, i1), (m2, x2, i2) = bodies
    c1, c2 = x_joint - x1, x2 - x_joint
    M = np.array([[m1 + m2, -m1 * c1, m2 * c2], [-m1 * c1, m1 * c1**2 + i1, 0.0],
                  [m2 * c2, 0.0, m2 * c2**2 + i2]])
    e = np.array([0.0, -1.0, 1.0])
    return float(np.sqrt(k * e @ np.linalg.solve(M, e)) / (2 * np.pi))


def test_nike_tomahawk_joint_mode_is_the_two_rigid_body_mode(nike):
    """The first elastic free-free mode after burnout against the closed form.

    One-sided bound: the closed form is the stick model restricted to piecewise-rigid
    motions (its consistent mass matrix is exact on them and the joint spring is the
    same), a Ritz reduction, so the stick model's frequency is not above it. The bays add
    the compliance ``int dx/EI`` at most (where the mode's moment equals the hinge
    moment; it falls to zero at the free ends) in series with ``1/k``, which lowers
    ``omega^2`` by at most the fraction ``k int dx/EI`` and ``omega`` by half that: 1.1 %
    for bays 100 times stiffer than the shells (shear adds ~1e-10 rad/(ft lb), nothing).
    """
    cfg = nike.configuration("flight", AFTER_BURNOUT)
    md = cfg.modes(4)
    f_fe = md.frequency[md.n_rigid]
    bodies = body_properties(nike, AFTER_BURNOUT)
    (joint,) = [j for j in nike.joints if j.x == bodies[0].x_aft]
    assert joint.stiffness == pytest.approx(1 / 3.17e-6, rel=1e-7)  # seed: after burnout
    f_cf = two_body_joint_frequency(
        [(b.properties.mass, b.properties.cg, b.properties.pitch_inertia) for b in bodies],
        joint.x, joint.stiffness)
    bound = 0.5 * joint.stiffness * np.sum(np.diff(cfg.model.stations) / cfg.model.EI)
    assert 0.005 < bound < 0.02
    assert f_cf * (1 - bound) <= f_fe <= f_cf * (1 + 1e-9)
    # the next mode is a bay's own bending, far above: the joint mode is well separated
    assert md.frequency[md.n_rigid + 1] > 10 * f_fe


# --- unit systems -----------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_check_reports_the_units(name, capsys):
    assert main(["check", "--vehicle", str(example_path(name)), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["valid"] and data["units"] == UNITS[name]


def write_in_si(toml: Path, folder: Path) -> Path:
    """``toml`` and its station CSV rewritten in SI (:func:`tests.conftest.vehicle_in_units`)."""
    return vehicle_in_units(toml, folder, "SI")


def test_nike_tomahawk_in_si_has_the_same_physics(nike, tmp_path):
    """Tolerance 1e-7 of each result's scale, as in tests/test_units.py: the same
    equations scaled by exact factors, so only round-off (amplified by the conditioning
    of the eigenproblems) separates them; the computed ascent (``rtol`` 1e-10, absolute
    tolerances scaled to the problem) gives its flight conditions to the same."""
    si = load_vehicle(write_in_si(example_path("nike_tomahawk"), tmp_path))
    us = nike.units
    assert si.units.name == "SI" and si.gravity == pytest.approx(9.80665, rel=1e-12)
    for config, t in [("launcher", 0.0)] + [("flight", t) for t in nike.flight_times]:
        a, b = nike.configuration(config, t).modes(6), si.configuration(config, t).modes(6)
        r = a.n_rigid
        assert b.n_rigid == r
        np.testing.assert_allclose(b.frequency[r:], a.frequency[r:], rtol=1e-7)
    for ba, bb in zip(body_properties(nike, AFTER_BURNOUT), body_properties(si, AFTER_BURNOUT)):
        pa, pb = ba.properties, bb.properties
        np.testing.assert_allclose(
            [pb.mass, pb.cg, pb.pitch_inertia],
            [us.to_si(pa.mass, "mass"), us.to_si(pa.cg, "length"),
             us.to_si(pa.pitch_inertia, "inertia")], rtol=1e-7)
    for ca, cb in zip(nike.flight_conditions, si.flight_conditions):
        assert cb.time == ca.time
        np.testing.assert_allclose([cb.velocity, cb.density],
                                   [us.to_si(ca.velocity, "velocity"),
                                    us.to_si(ca.density, "density")], rtol=1e-7)

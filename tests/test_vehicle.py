"""Vehicle files, the default vehicle and its configurations."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from beams.slosh import cylindrical_tank_slosh
from fem import InputError
from loads.vehicle import default_vehicle, load_vehicle
from tests.conftest import vehicle_copy


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


def test_default_vehicle_is_realistic_size(vehicle):
    c = vehicle.configuration("launcher")
    assert 29.0 <= vehicle.table.stations[-1] <= 31.0
    assert np.max(vehicle.table.diameter) == pytest.approx(3.0)
    assert 100e3 <= c.mass <= 150e3
    # Lift-off mass = structure + point masses + propellant, exactly.
    tb = vehicle.table
    dry = np.sum(tb.rhoA * np.diff(tb.stations)) + sum(m.mass for m in vehicle.masses)
    prop = sum(t.propellant_mass for t in vehicle.tanks)
    assert c.mass == pytest.approx(dry + prop, rel=1e-12)


def test_flight_mass_and_acceleration_follow_the_burn(vehicle):
    s1 = vehicle.stages[0]
    c0, c60 = vehicle.configuration("flight", 0.0), vehicle.configuration("flight", 60.0)
    burnt = sum(t.propellant_mass for t in vehicle.tanks if t.stage == 1) * 60 / s1.burn_time
    assert c0.mass - c60.mass == pytest.approx(burnt, rel=1e-12)
    assert c60.axial_acceleration == pytest.approx(s1.thrust / c60.mass, rel=1e-12)
    assert c60.thrust_station == s1.gimbal


def test_slosh_attachments_come_from_the_tank_analog(vehicle):
    """Each tank adds its fixed liquid mass (with I_0) and its first slosh mass at the
    analog's heights above the tank bottom, with the spring for the current a."""
    c = vehicle.configuration("flight", 60.0)
    tank = next(t for t in vehicle.tanks if t.name.startswith("stage-1 oxidizer"))
    left = vehicle.propellant(60.0)[tank.name]
    an = cylindrical_tank_slosh(tank.radius, left / (tank.density * np.pi * tank.radius**2),
                                tank.density, c.axial_acceleration)
    sl = next(s for s in c.model.slosh if s.name == tank.name)
    assert sl.x == pytest.approx(tank.bottom - an.slosh_height[0], rel=1e-12)
    assert sl.mass == pytest.approx(an.slosh_mass[0], rel=1e-12)
    assert sl.stiffness == pytest.approx(an.stiffness[0], rel=1e-12)
    # the fixed liquid, spread along the tank (the default): its line masses carry the
    # analog's fixed mass, CG and pitch inertia about that CG
    lines = [m for m in c.model.line_masses if m.name.startswith(f"{tank.name} fixed liquid")]
    m0 = sum(m.mass for m in lines)
    cg = sum(m.mass * (m.x0 + m.x1) / 2 for m in lines) / m0
    inertia = sum(m.mass * (m.length**2 / 12 + ((m.x0 + m.x1) / 2 - cg) ** 2)
                  + m.rotary_per_length * m.length for m in lines)
    assert m0 + sl.mass == pytest.approx(left, rel=1e-12)
    assert cg == pytest.approx(tank.bottom - an.fixed_height, rel=1e-12)
    assert inertia == pytest.approx(an.fixed_inertia, rel=1e-12)
    # lumped: one point mass with that inertia
    lumped = replace(vehicle, liquid="lumped").configuration("flight", 60.0)
    fixed = next(m for m in lumped.model.masses if m.name == f"{tank.name} fixed liquid")
    assert fixed.inertia == pytest.approx(an.fixed_inertia, rel=1e-12)
    assert fixed.mass + sl.mass == pytest.approx(left, rel=1e-12)


def test_configurations_give_the_expected_mode_kinds(vehicle):
    pad = vehicle.configuration("launcher").modes(8)
    assert pad.n_rigid == 0 and not pad.follower
    assert pad.kind.count("slosh") == 4  # one per tank
    flight = vehicle.configuration("flight", 0.0).modes(8)
    assert flight.n_rigid == 2 and flight.follower
    assert flight.kind[:2] == ("rigid", "rigid") and flight.kind.count("slosh") == 4
    # Stage-2 flight: only the upper stage's two tanks remain.
    upper = vehicle.configuration("flight", 200.0).modes(6)
    assert upper.kind.count("slosh") == 2


def test_configuration_bad_inputs(vehicle):
    with pytest.raises(InputError, match="config"):
        vehicle.configuration("orbit")
    with pytest.raises(InputError, match="time"):
        vehicle.configuration("flight", -1.0)
    with pytest.raises(InputError, match="time"):
        vehicle.configuration("launcher", 10.0)


def _copy(tmp_path: Path) -> Path:
    return vehicle_copy(tmp_path)


def test_copied_vehicle_files_load_identically(tmp_path, vehicle):
    copy = load_vehicle(_copy(tmp_path))
    assert copy == vehicle and copy.digest() == vehicle.digest()
    assert np.array_equal(copy.table.EI, vehicle.table.EI)
    assert copy.configuration("flight", 0.0).mass == vehicle.configuration("flight", 0.0).mass


@pytest.mark.parametrize(
    "old, new, match",
    [
        ("radius = 1.45           # inner radius (m)", "radius = -1.45",
         r'v.toml \[\[tank\]\] #1 "stage-2 fuel \(RP-1\)" radius = -1.45: must be finite and > 0'),
        ("propellant_mass = 6150.0", "propellant_mass = 61500.0", "capacity"),
        ("stiffness = 2.0e10", "stiffness = 0.0",
         r'\[\[joint\]\] #1 "stage separation plane" stiffness = 0.0'),
        ("x = 1.9 ", "x = 31.9 ", r'\[\[mass\]\] #1 "re-entry vehicle internals" x = 31.9'),
        ("thrust = 1.44e6", "thrust = \"big\"",
         r"\[\[stage\]\] #1 \"stage 1\" thrust = 'big': must be a number, not text"),
        ("[vehicle]", "[vehicl]", r"\[vehicl\].*unknown table; did you mean \[vehicle\]"),
    ],
)
def test_bad_vehicle_files_name_the_key(tmp_path, old, new, match):
    path = _copy(tmp_path)
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(InputError, match=match):
        load_vehicle(path)


@pytest.mark.parametrize(
    "old, new, match",
    [
        # gap between bays 4 and 5 (file lines 10 and 11)
        ("5.000,6.500,", "5.000,6.400,", "default_stations.csv line 16 x_fwd = 6.5: leaves a gap"),
        ("0.000,1.500,1.6965e+08", "0.000,1.500,abc", "default_stations.csv line 12 EI = 'abc'"),
    ],
)
def test_bad_station_tables_name_row_and_column(tmp_path, old, new, match):
    path = _copy(tmp_path)
    csv = tmp_path / "default_stations.csv"
    text = csv.read_text()
    assert old in text
    csv.write_text(text.replace(old, new, 1))
    with pytest.raises(InputError, match=match):
        load_vehicle(path)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_vehicle(tmp_path / "nope.toml")


def test_near_burnout_tank_becomes_a_point_mass(vehicle):
    """Seconds before burnout the stage-1 tanks hold < 1e-4 of their load: no slosh
    analog (it would sit a fraction of a millimetre from the bottom station), the liquid
    is a point mass at the tank bottom, and the modes solve cleanly."""
    c = vehicle.configuration("flight", 144.999)
    names = {s.name for s in c.model.slosh}
    assert not any(n.startswith("stage-1") for n in names)
    lumps = [m for m in c.model.masses if m.name.endswith("residual liquid")]
    assert len(lumps) == 2
    md = c.modes(8)
    assert md.n_rigid == 2 and np.all(md.frequency[2:] > 0.1)

"""Vehicles other than the default: phases (burn, coast, separation), solid motors,
launchers of several supports, flight conditions from a trajectory, and the one-line
errors of their keys."""

from dataclasses import replace

import numpy as np
import pytest

from fem.errors import InputError
from loads.vehicle import default_vehicle, load_vehicle
from loads.vehicle.model import Launcher, Motor, Stage, Support
from tests.conftest import vehicle_copy

MOTOR = """
[[motor]]
name = "kick motor"
stage = 2
fwd = 9.3
aft = 10.0
propellant_mass = 300.0
outer_radius = 0.5
port_radius = 0.2
"""

SUPPORTS = """
[launcher]
height = 3.0
release = "sequential"
[[launcher.support]]
name = "forward shoe"
x = 20.0
lateral = 5.0e8
travel = 2.0
[[launcher.support]]
name = "aft shoe"
x = 30.0
lateral = 1.0e9
rotational = 2.0e9
axial = 1.76e9
travel = 12.0
"""


def _launcher_block(text: str) -> str:
    """The default file without its [launcher] table."""
    a = text.index("[launcher]")
    b = text.index("# Longitudinal spring-mass analog")
    return text[:a] + text[b:]


def edited(tmp_path, old, new):
    def swap(text):
        assert old in text, old
        return text.replace(old, new, 1)
    return vehicle_copy(tmp_path, edit=swap)


def appended(tmp_path, block, drop_launcher=False):
    return vehicle_copy(tmp_path, edit=lambda t: (_launcher_block(t) if drop_launcher
                                                  else t) + block)


# --- phases --------------------------------------------------------------------------


def test_phases_burn_coast_and_separation_follow_the_stage_times():
    v = default_vehicle()  # stage 1 burns 0-145 s, stage 2 147-312 s
    assert v.phase(100.0).burning and v.phase(100.0).stage.number == 1
    coast = v.phase(146.0)
    assert coast.kind == "coast" and coast.thrust == 0.0 and coast.stage.number == 1
    assert v.phase(147.0).stage.number == 2 and v.phase(147.0).burning
    after = v.phase(400.0)
    assert after.stage.number == 2 and not after.burning
    # propellant: stage 1's tanks empty during the coast, stage 2's full until ignition
    left = v.propellant(146.0)
    assert left["stage-1 fuel (RP-1)"] == 0.0 and left["stage-2 fuel (RP-1)"] == 6150.0
    assert "stage-1 fuel (RP-1)" not in v.propellant(147.0)


def test_a_coasting_stack_has_no_axial_load_and_no_slosh():
    v = default_vehicle()
    burn, coast = v.configuration("flight", 145.0), v.configuration("flight", 146.0)
    assert coast.axial_acceleration == 0.0 and coast.slosh_frequency == {}
    assert "(coast)" in coast.label
    assert not coast.model.slosh
    # the frozen liquid keeps the tank's mass: the stack weighs what it weighed at burnout
    assert coast.mass == pytest.approx(burn.mass, rel=1e-12)


def test_a_separation_time_holds_the_spent_stage_until_then():
    v = default_vehicle()
    s1, s2 = v.stages
    late = replace(v, stages=(replace(s1, separation=146.5), s2))
    assert late.phase(146.6).stage.number == 2
    assert late.phase(146.4).stage.number == 1
    with pytest.raises(InputError, match=r"separation = 148.0: must not follow the "
                                         r"ignition of stage 2 at 147 s"):
        replace(v, stages=(replace(s1, separation=148.0), s2))
    with pytest.raises(InputError, match="separation = 100.0: must not precede the burnout"):
        replace(s1, separation=100.0)


# --- solid motors --------------------------------------------------------------------


@pytest.mark.parametrize("burn", ["radial", "end"])
def test_a_grain_keeps_its_mass_and_inertia_integrals(burn):
    """Mass per length times length is the propellant left; the rotary inertia per
    length is the hollow disc's mu (R_o^2 + R_i^2) / 4 with R_i growing so that the area
    burnt matches the mass burnt (radial), or the initial one (end burning)."""
    m = Motor("m", 1, 2.0, 6.0, 1000.0, outer_radius=0.5, port_radius=0.2, burn=burn)
    for f in (1.0, 0.6, 0.1):
        x0, x1, mu, rot = m.grain(f)
        assert mu * (x1 - x0) == pytest.approx(1000.0 * f, rel=1e-14)
        ri2 = 0.25 - f * (0.25 - 0.04) if burn == "radial" else 0.04
        assert rot == pytest.approx(mu * (0.25 + ri2) / 4, rel=1e-14)
        if burn == "end":
            assert x0 == 2.0 and x1 == pytest.approx(2.0 + 4.0 * f)


def test_a_motor_burns_with_its_stage(tmp_path):
    v = load_vehicle(appended(tmp_path, MOTOR))
    assert v.propellant(0.0)["kick motor"] == 300.0
    assert v.propellant(147.0 + 82.5)["kick motor"] == pytest.approx(150.0)
    full = v.configuration("flight", 147.0).model.mass_properties().mass
    half = v.configuration("flight", 147.0 + 82.5).model.mass_properties().mass
    base = default_vehicle()
    drop = (base.configuration("flight", 147.0).model.mass_properties().mass
            - base.configuration("flight", 147.0 + 82.5).model.mass_properties().mass)
    assert full - half == pytest.approx(drop + 150.0, rel=1e-9)


# --- launchers -----------------------------------------------------------------------


def test_one_support_reads_like_the_original_launcher_table(tmp_path):
    v = default_vehicle()
    assert v.launcher == Launcher.single(30.0, 1.0e9, 2.0e9, 1.76e9, 3.0)
    assert v.launcher.base == v.launcher.x == 30.0 and v.launcher.axial == 1.76e9


def test_several_supports_put_a_spring_at_each(tmp_path):
    v = load_vehicle(appended(tmp_path, SUPPORTS, drop_launcher=True))
    lau = v.launcher
    assert [s.name for s in lau.supports] == ["forward shoe", "aft shoe"]
    assert lau.base == 30.0 and lau.release == "sequential"
    assert [d for d, _ in lau.release_order()] == [2.0, 12.0]
    springs = v.configuration("launcher").model.springs
    assert sorted((s.x, s.lateral) for s in springs) == [(20.0, 5.0e8), (30.0, 1.0e9)]


# --- one-line errors of the new keys -------------------------------------------------

BAD = [
    (MOTOR.replace("port_radius = 0.2", "port_radius = 0.6"),
     '[[motor]] #1 "kick motor" port_radius = 0.6: must be smaller than outer_radius'),
    (MOTOR.replace("aft = 10.0", "aft = 9.0"), '[[motor]] #1 "kick motor" aft = 9.0: must '
                                               'lie aft of fwd'),
    (MOTOR + 'burn = "progressive"\n', "burn = 'progressive': must be one of"),
    (MOTOR.replace("stage = 2", "stage = 4"), "stage = 4: names no [[stage]]"),
    (MOTOR.replace("fwd = 9.3", "fwd = 9.0"), '[[motor]] #1 "kick motor" fwd = 9.0: '
                                              'overlaps [[tank]] #2'),
    (MOTOR.replace("propellant_mass = 300.0", "propellant_mass = 0.0"),
     "propellant_mass = 0.0: must be finite and > 0"),
]


@pytest.mark.parametrize(("block", "message"), BAD)
def test_bad_motor_keys(tmp_path, block, message):
    with pytest.raises(InputError) as err:
        load_vehicle(appended(tmp_path, block))
    assert message in str(err.value) and "\n" not in str(err.value)


EDITS = [
    ("aft_station = 30.0", 'aft_station = 30.0\nnozzle = "gimbaled"',
     "nozzle = 'gimbaled': must be one of \"gimballed\", \"fixed\"; did you mean "
     "\"gimballed\"?"),
    ("aft_station = 30.0", "aft_station = 30.0\nseparation = 140.0",
     "separation = 140.0: must not precede the burnout at 145 s"),
    ("aft_station = 11.0", "aft_station = 11.0\nseparation = 400.0",
     "the last stage is never dropped"),
    ("rise_time = 0.8", 'rise_time = 0.8\ndamping_model = "viscous"',
     "damping_model = 'viscous': must be one of \"dashpots\", \"modal\""),
    ("gravity = 9.80665 ", 'liquid = "distribute"\ngravity = 9.80665 ',
     'did you mean "distributed"?'),
    ("x = 30.0\nlateral", "x = 30.0\nrelease = \"sequential\"\nlateral",
     "[launcher] release = 'sequential': needs two supports or more"),
    ("lateral = 1.0e9 ", "lateral = 0.0 ", None),
    ("velocity = 350.0 ", "", "[[flight_condition]] #1 \"max q\" velocity: needs a "
                              "[trajectory] to take it from"),
    ("time = 60.0  ", 'at = "max q"  ', "[[flight_condition]] #1 \"max q\" at = 'max q': "
                                        "needs a [trajectory]"),
    ("time = 60.0  ", 'time = 60.0\nat = "max q"  ', "give a time or an event"),
    ("ignition = 0.0 ", "ignition = 1.0 ", "ignition = 1.0: must be 0 for a vehicle on a "
                                           "launcher"),
]


@pytest.mark.parametrize(("old", "new", "message"), EDITS)
def test_bad_phase_launcher_and_condition_keys(tmp_path, old, new, message):
    if message is None:  # no lateral spring and no rotational one
        path = edited(tmp_path, "rotational = 2.0e9 ", "rotational = 0.0 ")
        new = path.read_text().replace(old, new, 1)
        path.write_text(new)
        old = new = ""
        message = "[launcher] lateral = 0.0: a launcher needs a lateral or rotational"
    with pytest.raises(InputError) as err:
        load_vehicle(edited(tmp_path, old, new) if old else path)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_launcher_keys_and_support_tables_do_not_mix(tmp_path):
    block = SUPPORTS.replace("height = 3.0", "height = 3.0\nx = 30.0")
    with pytest.raises(InputError, match=r"\[launcher\] x = 30.0: give the springs in each "
                                         r"\[\[launcher.support\]\]"):
        load_vehicle(appended(tmp_path, block, drop_launcher=True))


@pytest.mark.parametrize(("change", "message"), [
    ("travel = 2.0", "travel = -2.0"),
    ("lateral = 5.0e8", "lateral = 0.0"),
])
def test_bad_support_keys(tmp_path, change, message):
    block = SUPPORTS.replace(change, message)
    with pytest.raises(InputError) as err:
        load_vehicle(appended(tmp_path, block, drop_launcher=True))
    where = '[[launcher.support]] #1'
    assert where in str(err.value) and "\n" not in str(err.value)


def test_supports_in_python_are_checked():
    with pytest.raises(InputError, match="a launcher needs at least one support"):
        Launcher(())
    with pytest.raises(InputError, match="two supports at one station"):
        Launcher((Support(3.0, 1.0), Support(3.0, 2.0)))
    with pytest.raises(InputError, match="thrust = 0.0: must be finite and > 0"):
        Stage(1, 0.0, 10.0, 0.0, 1.0, 2.0)


def test_the_trajectory_table_is_read_strictly(tmp_path):
    path = appended(tmp_path, '\n[trajectory]\nfile = "traj.csv"\n')
    (tmp_path / "traj.csv").write_text("time,velocity,altitude\n0,1,0\n50,300,9000\n"
                                       "40,400,12000\n")
    with pytest.raises(InputError, match=r"traj.csv line 4 time = 40.0: must increase"):
        load_vehicle(path)
    (tmp_path / "traj.csv").write_text("time,velocty,altitude\n0,1,0\n")
    with pytest.raises(InputError, match="unknown; did you mean 'velocity'"):
        load_vehicle(path)
    path = appended(tmp_path, '\n[trajectory]\nfile = "traj.csv"\nlaunch_angle = 80.0\n')
    with pytest.raises(InputError, match="launch_angle = 80.0: applies to a computed "
                                         "trajectory"):
        load_vehicle(path)


def test_the_flight_conditions_come_from_a_given_trajectory(tmp_path):
    text = lambda t: t.replace("velocity = 350.0 ", "").replace("density = 0.44 ", "") + \
        '\n[trajectory]\nfile = "traj.csv"\n'
    path = vehicle_copy(tmp_path, edit=text)
    (tmp_path / "traj.csv").write_text(
        "time,velocity,density,mach\n0,0.1,1.2,0.0003\n50,300,0.5,0.9\n70,400,0.35,1.3\n")
    v = load_vehicle(path)
    c = v.flight_condition()
    # linear interpolation of the table at 60 s (halfway)
    assert c.time == 60.0 and c.velocity == pytest.approx(350.0)
    assert c.density == pytest.approx(0.425)
    assert np.isfinite(c.velocity)


# --- fins ----------------------------------------------------------------------------


def test_fins_add_their_normal_force_at_their_station():
    """The fin set's q C_N_alpha A joins the slender-body normal force: N_alpha grows by
    exactly that, and the centre of pressure moves to the force-weighted mean station
    (both sums over the same terms: round-off only, 1e-12)."""
    from loads.flight.model import flight_model
    from loads.vehicle import Fin

    v = default_vehicle()
    s1, s2 = v.stages
    bare = replace(v, control=None, stages=(replace(s1, nozzle="fixed"), s2))
    finned = replace(bare, fins=(Fin("tail fins", 29.5, 6.0),))
    a, b = flight_model(bare), flight_model(finned)
    qA = v.flight_condition().dynamic_pressure * 6.0
    assert b.normal_force == pytest.approx(a.normal_force + qA, rel=1e-12)
    cp = (a.normal_force * a.center_of_pressure + qA * 29.5) / (a.normal_force + qA)
    assert b.center_of_pressure == pytest.approx(cp, rel=1e-12)
    assert b.mu_alpha < a.mu_alpha  # the tail fins pull the centre of pressure aft
    with pytest.raises(InputError, match=r"\[\[fin\]\] #1 \"tail fins\" x = 31.0: must lie "
                                         r"on the vehicle"):
        replace(bare, fins=(Fin("tail fins", 31.0, 6.0),))


# --- the trajectory of a vehicle -----------------------------------------------------


def test_the_ascent_phases_of_the_default_vehicle():
    """The stages as the point-mass ascent sees them (validated in test_trajectory.py on
    these very numbers): the propellant of each stage's tanks, and the mass dropped at
    stage-2 ignition = the structure aft of the stage-2 stack (exact integral of the
    station table) plus the point masses on it (the separation ring at 11 m stays)."""
    from loads.vehicle.flight_path import ascent_phases
    from tests.test_trajectory import M0, PHASES

    v = default_vehicle()
    got = ascent_phases(v)
    tb = v.table
    aft = tb.stations[1:] > 11.0
    dropped = float(np.sum(tb.rhoA[aft] * np.diff(tb.stations)[aft])) + sum(
        m.mass for m in v.masses if m.x > 11.0)
    assert got[0].dropped_mass == pytest.approx(dropped, rel=1e-12)
    assert got[0].dropped_mass == pytest.approx(PHASES[0].dropped_mass, abs=0.5)
    for a, b in zip(got, PHASES):
        assert (a.ignition, a.burn_time, a.thrust, a.propellant_mass) == (
            b.ignition, b.burn_time, b.thrust, b.propellant_mass)
    assert v.configuration("flight", 0.0).mass == pytest.approx(M0, abs=0.5)
    assert got[1].dropped_mass == 0.0 and got[1].separation is None


def test_a_computed_trajectory_gives_the_max_q_condition():
    """No [[flight_condition]] and a computed [trajectory]: the flight analyses run at
    its maximum dynamic pressure (C_D 0.4, vertical: 27.3 kPa near 65 s by the
    trajectory module's own check), and a kick that dives into the ground is refused
    before any analysis."""
    from loads.vehicle import TrajectoryInput
    from loads.vehicle.flight_path import trajectory, with_conditions

    v = replace(default_vehicle(), flight_conditions=(),
                trajectory=TrajectoryInput(drag_coefficient=0.4))
    v = with_conditions(v, ())
    c = v.flight_condition()
    assert c.name == "max q"
    # the condition interpolates velocity and density linearly between the 0.1 s
    # samples, max_q fits a parabola to q: they agree to O(dt^2) ~ 1e-7
    assert c.dynamic_pressure == pytest.approx(trajectory(v).max_q().dynamic_pressure,
                                               rel=1e-6)
    assert 60.0 < c.time < 70.0 and 25e3 < c.dynamic_pressure < 30e3
    dive = replace(v, trajectory=TrajectoryInput(pitch_over_time=10.0, pitch_over_angle=2.0))
    with pytest.raises(InputError, match="falls back to the ground before the last burnout"):
        trajectory(dive)

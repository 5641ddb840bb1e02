"""Vehicle variants built in code (:mod:`loads.vehicle.builder`) and vehicles written back
to files.

A variant is refused with the message the reader gives for the same value written in
the file (less the file name); what is derived from the vehicle follows it (the flight
``a_x = T / m``, the slosh analogs, the mass properties), checked against closed forms;
``to_files`` reads back equal for the default vehicle and every example, in their own
units, and for a vehicle built in Python with the format's odd corners.
"""

import doctest
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fem.errors import InputError
from loads.campaign.spec import load_campaign
from loads.campaign.variants import Region, variant
from loads.design.spec import Allowables, DesignSpec, EventSpec
from loads.options import ModesOptions, ReleaseOptions
from loads.vehicle import (
    Launcher,
    Support,
    TrajectoryInput,
    builder,
    default_vehicle,
    default_vehicle_path,
    load_vehicle,
)
from loads.vehicle.examples import EXAMPLES, example_vehicle
from tests.conftest import vehicle_copy, without_campaign

VEHICLE = default_vehicle()
FUEL = VEHICLE.tanks[0]  # stage-2 fuel, the first [[tank]] of the file
XI_1 = 1.841183781  # first root of J1'(xi) = 0: the first slosh mode of a cylinder


# --- a variant's error is the reader's ------------------------------------------------


def mass_table(name, x, mass, inertia=0.0):
    return f'\n[[mass]]\nname = "{name}"\nx = {x!r}\nmass = {mass!r}\ninertia = {inertia!r}\n'


def joint_table(name, x, stiffness):
    return f'\n[[joint]]\nname = "{name}"\nx = {x!r}\nstiffness = {stiffness!r}\n'


def swap(old, new):
    def edit(text):
        assert old in text, old
        return text.replace(old, new, 1)
    return edit


def campaign(params, regions=""):
    """The default vehicle's file with its own campaign replaced by one case of
    ``params`` (TOML lines), on ``regions``."""
    return lambda text: (without_campaign(text) + '\n[campaign]\nname = "c"\n' + regions
                         + '[[case]]\nname = "c"\nanalysis = "modes"\n' + params + "\n")


def fill(fraction):
    return swap("propellant_mass = 6150.0", f"propellant_mass = {fraction * FUEL.capacity!r}")


# (what is wrong, the variant, the same value in the default vehicle's file, the prefix
# the reader puts before the variant's message); the last three are read as campaigns
CASES = [
    ("mass off the vehicle", lambda v: v.with_mass("ballast", 40.0, 100.0),
     lambda t: t + mass_table("ballast", 40.0, 100.0), "v.toml "),
    ("negative mass", lambda v: v.with_mass("ballast", 5.0, -100.0),
     lambda t: t + mass_table("ballast", 5.0, -100.0), "v.toml "),
    ("negative inertia", lambda v: v.with_mass("ballast", 5.0, 100.0, -1.0),
     lambda t: t + mass_table("ballast", 5.0, 100.0, -1.0), "v.toml "),
    ("mass moved off the nose", lambda v: v.moved_mass("re-entry vehicle internals", -1.0),
     swap("x = 1.9 ", "x = -1.0 "), "v.toml "),
    ("fill above 1", lambda v: v.with_fill(FUEL.name, 1.2), fill(1.2), "v.toml "),
    ("negative fill", lambda v: v.with_fill(FUEL.name, -0.1), fill(-0.1), "v.toml "),
    ("joint at the aft end", lambda v: v.with_joint("hinge", 30.0, 1e9),
     lambda t: t + joint_table("hinge", 30.0, 1e9), "v.toml "),
    ("negative joint rigidity", lambda v: v.with_joint("hinge", 20.0, -1e9),
     lambda t: t + joint_table("hinge", 20.0, -1e9), "v.toml "),
    ("zero joint rigidity", lambda v: v.joint_stiffness("stage separation plane", 0.0),
     swap("stiffness = 2.0e10", "stiffness = 0.0"), "v.toml "),
    # a stiffness factor is written in a campaign file (a case's stiffness_scale)
    ("zero stiffness factor", lambda v: v.scaled_stiffness(0.0),
     campaign("stiffness_scale = 0.0"), "v.toml case 'c' "),
    ("stiffness region holding no bay", lambda v: v.scaled_stiffness(1.1, (40.0, 50.0)),
     campaign('"stiffness_scale.region" = 1.1', "[regions]\nregion = [40.0, 50.0]\n"),
     "v.toml "),
    ("stiffness region reversed", lambda v: v.scaled_stiffness(1.1, (20.0, 10.0)),
     campaign('"stiffness_scale.region" = 1.1', "[regions]\nregion = [20.0, 10.0]\n"),
     "v.toml "),
]


@pytest.mark.parametrize("what, vary, edit, prefix", CASES, ids=[c[0] for c in CASES])
def test_every_variant_refuses_what_the_file_reader_refuses(tmp_path, what, vary, edit,
                                                            prefix):
    path = vehicle_copy(tmp_path, edit=edit)
    read = load_campaign if "stiffness" in what else load_vehicle
    with pytest.raises(InputError) as from_file:
        read(path)
    with pytest.raises(InputError) as from_code:
        vary(VEHICLE)
    assert str(from_file.value).startswith(prefix), str(from_file.value)
    assert str(from_code.value) == str(from_file.value).removeprefix(prefix)


def test_variants_name_what_they_cannot_find():
    with pytest.raises(InputError, match=r"\[\[tank\]\] name = 'stage-2 fuell': names no "
                       r"\[\[tank\]\] of the vehicle; did you mean 'stage-2 fuel \(RP-1\)'"):
        VEHICLE.with_fill("stage-2 fuell", 0.5)
    with pytest.raises(InputError, match=r"names no \[\[joint\]\] of the vehicle \(it has "
                       r"no \[\[joint\]\]\)"):
        replace(VEHICLE, joints=()).joint_stiffness("stage separation plane", 1e9)
    with pytest.raises(InputError, match=r"\[\[mass\]\] name = 'ballast': names no"):
        VEHICLE.without_mass("ballast")
    # a new item's name must be new: the variants find items by name
    with pytest.raises(InputError, match=r'\[\[mass\]\] #7 "guidance and control" name = '
                       r"'guidance and control': is the name of another mass"):
        VEHICLE.with_mass("guidance and control", 5.0, 10.0)
    twice = replace(VEHICLE, masses=VEHICLE.masses + (VEHICLE.masses[1],))
    with pytest.raises(InputError, match=r"names 2 of the vehicle's \[\[mass\]\] items "
                       r"\(#2, #7\)"):
        twice.moved_mass("guidance and control", 5.0)
    with pytest.raises(InputError, match="fraction = 'full': must be a number"):
        VEHICLE.with_fill(FUEL.name, "full")
    with pytest.raises(InputError, match=r"\[regions\] region = 5.0: must be \[x_fwd, x_aft\]"):
        VEHICLE.scaled_stiffness(1.1, 5.0)


def test_parts_varied_with_replace_pass_the_same_checks():
    """The user's report: ``replace(tank, propellant_mass=1.2 * capacity)`` put a slosh
    mass above the tank top, and a negative propellant mass was taken. Both are refused
    by the tank now, and replacing a vehicle's parts re-runs its cross-checks."""
    with pytest.raises(InputError, match="propellant_mass = .*: exceeds the tank's capacity"):
        replace(FUEL, propellant_mass=1.2 * FUEL.capacity)
    with pytest.raises(InputError, match="propellant_mass = -1.0: must be finite and >= 0"):
        replace(FUEL, propellant_mass=-1.0)
    moved = replace(FUEL, top=29.0, bottom=31.0)
    with pytest.raises(InputError, match=r'\[\[tank\]\] #1 "stage-2 fuel \(RP-1\)" bottom = '
                       r"31.0: must lie on the vehicle"):
        replace(VEHICLE, tanks=(moved,) + VEHICLE.tanks[1:])


# --- what is derived follows the variant ---------------------------------------------


def test_a_mass_added_to_the_vehicle_reaches_the_axial_acceleration_and_the_slosh():
    """Added to the Vehicle, a mass lowers the flight ``a_x = T / m`` and with it every
    slosh frequency, ``f ~ sqrt(a_x)`` at a fixed fill; added to a configuration's stick
    model (the user's trap) it makes the beam heavier under the old ``a_x``."""
    thrust = VEHICLE.stages[0].thrust
    before = VEHICLE.configuration("flight", 0.0)
    heavy = builder.with_mass(VEHICLE, "ballast", 5.0, 1000.0)
    assert heavy == VEHICLE.with_mass("ballast", 5.0, 1000.0)  # the method delegates
    after = heavy.configuration("flight", 0.0)
    assert after.mass == pytest.approx(before.mass + 1000.0, rel=1e-14)
    assert after.axial_acceleration == pytest.approx(thrust / after.mass, rel=1e-14)
    assert after.axial_acceleration < before.axial_acceleration
    ratio = np.sqrt(after.axial_acceleration / before.axial_acceleration)
    assert set(after.slosh_frequency) == {t.name for t in VEHICLE.tanks}
    for name, f in after.slosh_frequency.items():
        assert f == pytest.approx(ratio * before.slosh_frequency[name], rel=1e-12)
    on_beam = before.model.add_mass(5.0, 1000.0, 0.0, "ballast")
    assert on_beam.mass_properties().mass == pytest.approx(after.mass, rel=1e-14)
    assert before.axial_acceleration == pytest.approx(thrust / (after.mass - 1000.0))
    # on the launcher the axial acceleration is g whatever the mass; the weight grows
    pad = heavy.configuration("launcher")
    assert pad.axial_acceleration == VEHICLE.g
    assert pad.mass == pytest.approx(VEHICLE.configuration("launcher").mass + 1000.0,
                                     rel=1e-14)
    assert heavy.source is None and VEHICLE.source is not None


def test_a_fill_level_sets_the_propellant_and_the_slosh_analog():
    """Half a tank: half its capacity loaded, the lift-off mass down by what was taken
    out, and the slosh frequency on the pad that of the shallower liquid,
    ``omega^2 = (xi_1 g / R) tanh(xi_1 h / R)``."""
    half = VEHICLE.with_fill(FUEL.name, 0.5)
    tank = half.tanks[0]
    assert tank.propellant_mass == 0.5 * FUEL.capacity and half.tanks[1:] == VEHICLE.tanks[1:]
    pad = half.configuration("launcher")
    taken = FUEL.propellant_mass - tank.propellant_mass
    assert pad.mass == pytest.approx(VEHICLE.configuration("launcher").mass - taken,
                                     rel=1e-13)
    h = 0.5 * (FUEL.bottom - FUEL.top)
    omega2 = XI_1 * VEHICLE.g / FUEL.radius * np.tanh(XI_1 * h / FUEL.radius)
    assert pad.slosh_frequency[FUEL.name] == pytest.approx(np.sqrt(omega2) / (2 * np.pi),
                                                           rel=1e-9)
    assert VEHICLE.with_fill(FUEL.name, 1.0).tanks[0].propellant_mass == FUEL.capacity
    empty = VEHICLE.with_fill(FUEL.name, 0.0)
    assert FUEL.name not in empty.configuration("launcher").slosh_frequency


def test_moved_and_removed_masses():
    """Moving a mass ``m`` by ``dx`` moves the vehicle's CG by ``m dx / M``; removing it
    takes its mass off; the other masses keep their order."""
    m = VEHICLE.masses[1]
    moved = VEHICLE.moved_mass(m.name, m.x + 2.0)
    assert moved.masses[1] == replace(m, x=m.x + 2.0)
    assert moved.masses[:1] + moved.masses[2:] == VEHICLE.masses[:1] + VEHICLE.masses[2:]
    a = VEHICLE.configuration("launcher").model.mass_properties()
    b = moved.configuration("launcher").model.mass_properties()
    assert b.cg - a.cg == pytest.approx(m.mass * 2.0 / a.mass, rel=1e-10)
    gone = VEHICLE.without_mass(m.name)
    assert [x.name for x in gone.masses] == [x.name for x in VEHICLE.masses if x != m]
    assert gone.configuration("launcher").mass == pytest.approx(a.mass - m.mass, rel=1e-13)


def test_scaled_stiffness_is_the_campaigns_stiffness_scale():
    region = (12.0, 20.0)
    stiff = VEHICLE.scaled_stiffness(1.5, region)
    same = variant(VEHICLE, {"stiffness_scale.r": 1.5}, (Region("r", *region),))
    assert stiff == same and stiff.source is None
    tb, t0 = stiff.table, VEHICLE.table
    mid = 0.5 * (t0.stations[1:] + t0.stations[:-1])
    inside = (mid >= region[0]) & (mid <= region[1])
    assert 0 < inside.sum() < t0.n_bays
    for col in ("EI", "KAG", "EA"):
        np.testing.assert_array_equal(getattr(tb, col),
                                      np.where(inside, 1.5, 1.0) * getattr(t0, col))
    np.testing.assert_array_equal(tb.rhoA, t0.rhoA)
    everywhere = VEHICLE.scaled_stiffness(0.9)
    np.testing.assert_array_equal(everywhere.table.EI, 0.9 * t0.EI)
    assert everywhere.joints == VEHICLE.joints  # joints: joint_stiffness
    assert VEHICLE.scaled_stiffness(1.0) is VEHICLE


def test_joints_added_and_stiffened():
    hinge = VEHICLE.with_joint("hinge", 20.0, 3e9)
    assert [j.name for j in hinge.joints] == ["stage separation plane", "hinge"]
    assert hinge.joints[1].x == 20.0 and hinge.joints[1].stiffness == 3e9
    soft = hinge.joint_stiffness("stage separation plane", 1e9)
    assert soft.joints[0].stiffness == 1e9 and soft.joints[1] == hinge.joints[1]


# --- to_files reads back equal -------------------------------------------------------


@pytest.mark.parametrize("name", ["default", *EXAMPLES])
def test_to_files_reads_back_equal(tmp_path, name):
    v = VEHICLE if name == "default" else example_vehicle(name)
    path = v.to_files(tmp_path)
    back = load_vehicle(path)
    assert back == v and back.digest() == v.digest()
    assert back.units == v.units and back.source is not None
    assert path.name == f"{v.source.path.stem}.toml"
    header = (tmp_path / f"{path.stem}_stations.csv").read_text().splitlines()[1]
    assert ("allowable_compression" in header) == (v.allowables is not None)
    # writing what was read gives the same files again
    again = builder.to_files(back, tmp_path / "again", path.stem)
    assert again.read_text() == path.read_text()


def test_to_files_of_a_vehicle_built_in_python(tmp_path):
    """No source, and the format's corners: text to escape, a shear-rigid bay, empty
    allowable cells, a note with a comma and quotes, a sequential launcher, a trajectory
    table, a stage separation, declared design events, options tables."""
    t0 = VEHICLE.table
    table = replace(t0, KAG=np.where(np.arange(t0.n_bays) == 0, np.inf, t0.KAG),
                    notes=('nose, "cone"\tA\u00e9\u2713',) + t0.notes[1:])
    n = t0.n_bays
    stage_1 = replace(VEHICLE.stages[0], separation=146.0)
    v = replace(
        VEHICLE, source=None, name='GTS "variant" \\ \u00fc\u007f\U0001F680',
        table=table, allowables=Allowables((None,) * n, (1e6,) * n, (None,) * (n - 1) + (2e6,)),
        stages=(stage_1, VEHICLE.stages[1]), control=None,
        longitudinal=replace(VEHICLE.longitudinal, damping_model="modal", damping=()),
        launcher=Launcher((Support(20.0, lateral=1e8, name="forward shoe"),
                           Support(30.0, lateral=1e8, axial=1e9, travel=2.5, name="aft shoe")),
                          height=1.0, release="sequential"),
        trajectory=TrajectoryInput(time=(0.0, 60.0, 120.0), velocity=(1.0, 350.0, 900.0),
                                   density=(1.225, 0.44, 0.05), mach=(0.003, 1.1, 3.0)),
        flight_times=(0.0, 12.5), design=DesignSpec(1.25, 1.5, (EventSpec(
            "gust", "max-q", condition="max q", drag=1000.0),)),
        settings=(ModesOptions(config="launcher", n_modes=5), ReleaseOptions(undamped=False)))
    path = builder.to_files(v, tmp_path)
    assert path.name == "gts_variant.toml"
    assert (tmp_path / "gts_variant_trajectory.csv").is_file()
    assert load_vehicle(path) == v


def test_to_files_refuses_what_the_format_cannot_hold(tmp_path):
    # a trajectory and no flight condition: the reader would add one at max q
    bare = replace(VEHICLE, flight_conditions=(), trajectory=TrajectoryInput(
        time=(0.0, 60.0), velocity=(1.0, 350.0), density=(1.225, 0.44)))
    with pytest.raises(InputError, match=r"flight_conditions = \(\): reads back from the "
                       "files written as .*max q.*cannot hold it"):
        bare.to_files(tmp_path)
    # never over the files the vehicle was read from (its campaign would be lost)
    own = default_vehicle_path()
    text = own.read_text()
    with pytest.raises(InputError, match="is a file this vehicle was read from"):
        VEHICLE.to_files(own.parent)
    assert own.read_text() == text
    with pytest.raises(InputError, match="must be a file name, without folders"):
        VEHICLE.to_files(tmp_path, "sub/v")
    assert not Path(tmp_path / "sub").exists()


def test_the_module_example_runs():
    assert doctest.testmod(builder).failed == 0

"""Strict reading of vehicle files: every bad input is one line naming the file, the
table or row, the key and the value (and the nearest valid name for a misspelling),
raised before anything is computed; ``missile-dynamics check`` reports it with exit code
2 and prints the summary of a good file."""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from beams import StickModel
from fem.errors import InputError
from loads.cli import main
from loads.options import ModesOptions, merged
from loads.vehicle import Tank, default_vehicle, load_vehicle
from loads.vehicle.summary import body_properties, stage_properties
from tests.conftest import vehicle_copy, without_campaign

LEGACY = Path(__file__).parent / "data" / "legacy" / "vehicle_before_format_key.toml"


def edited(tmp_path, old, new, csv=False):
    """The default vehicle copied with ``old`` replaced by ``new`` (in the CSV if
    ``csv``); ``old`` must occur in the file."""
    def swap(text):
        assert old in text, old
        return text.replace(old, new, 1)

    return vehicle_copy(tmp_path, edit=(lambda t: t) if csv else swap,
                        csv_edit=swap if csv else (lambda t: t))


# (old text, new text, the message the error must contain), TOML edits
TOML_CASES = [
    # unknown tables and keys, with the nearest valid name
    ("[[joint]]", "[[joints]]", "v.toml [[joints]] = 1 table(s): unknown table; did you "
                                "mean [[joint]]?"),
    ("[[joint]]", "[joint]", "v.toml [[joint]] = {name, x, stiffness}: must be an array of "
                             "tables, written [[joint]]"),
    ("lateral = 1.0e9", "lateal = 1.0e9", "v.toml [launcher] lateal = 1000000000.0: "
                                          "unknown key; did you mean 'lateral'?"),
    ("[analysis.thrust]", "[analysis.thrusts]", "[analysis] thrusts"),
    ("gust_dt = 0.002", "gust_dtt = 0.002", "v.toml [analysis.flight] gust_dtt = 0.002: "
                                            "unknown key; did you mean 'gust_dt'?"),
    ("[launcher]", "[[launcher]]", "v.toml [launcher] = 1 table(s): must be a table"),
    # wrong types
    ("elements_per_bay = 6 ", "elements_per_bay = 6.0 ", "[vehicle] elements_per_bay = "
                                                         "6.0: must be an integer"),
    ('name = "GTS-2', 'name = 2 # "GTS-2', "[vehicle] name = 2: must be text"),
    ("x = 1.9 ", "x = true ", "x = True: must be a number, not true/false"),
    ("flight_times = [0.0, 60.0, 100.0]", 'flight_times = "0"', "must be a list of numbers"),
    ('units = "SI"', 'units = "SI-mm"', 'units = \'SI-mm\': must be one of "SI", "US-ft", '
                                        '"US-in"'),
    ('swivel_equation = "eq23"', 'swivel_equation = "eq24"', 'did you mean "eq23"?'),
    # non-finite and out-of-range numbers
    ("mass = 1400.0", "mass = inf", '[[mass]] #1 "re-entry vehicle internals" mass = inf: '
                                    "must be finite"),
    ("nu = 0.33", "nu = 0.6", "[longitudinal] nu = 0.6: must lie in (0, 0.5)"),
    ("propellant_mass = 6150.0", "propellant_mass = -1.0", "propellant_mass = -1.0: must be"),
    ("aft_station = 30.0", "aft_station = 29.0", '[[stage]] #1 "stage 1" aft_station = '
                                                 "29.0: must be a station of the station"),
    ("gimbal = 27.8", "gimbal = 30.5", "gimbal = 30.5: must lie on the flying stack"),
    ("density = 0.44", "density = -0.44", "density = -0.44"),
    ("time = 60.0  ", "time = -1.0  ", '[[flight_condition]] #1 "max q" time = -1.0: must be'),
    ("sample_rate = 2000.0", "sample_rate = 0.0", "[analysis.shock] sample_rate = 0.0: must"),
    # parts that do not fit together
    ("stage = 2\ntop = 5.0", "stage = 3\ntop = 5.0", "stage = 3: names no [[stage]]"),
    ("x = 1.9 ", "x = 31.9 ", 'x = 31.9: must lie on the vehicle, within [0, 30]'),
    ("top = 7.0", "top = 6.0", "overlaps"),
    ("ignition = 147.0", "ignition = 140.0", "must follow the burnout of stage 1"),
    ("gyro_station = 15.0", "gyro_station = 45.0", "[control] gyro_station = 45.0"),
    ('name = "stage-2 oxidizer (LOX)"', 'name = "stage-2 fuel (RP-1)"',
     'name = \'stage-2 fuel (RP-1)\': is the name of another tank'),
    # a stage-2 flight condition: the gyros at 15 m are not on the 11 m stack then
    ('name = "max q"\ntime = 60.0', 'name = "max q"\ntime = 200.0',
     '[control] gyro_station = 15.0: lies aft of the stack flying at [[flight_condition]] '
     '#1 "max q" (stage 2, aft end 11)'),
    ("gravity = 9.80665 ", "gravity = 0.0 ", "v.toml [vehicle] gravity = 0.0: must be"),
    ("elements_per_bay = 6 ", "elements_per_bay = 0 ", "[vehicle] elements_per_bay = 0"),
    ("flight_times = [0.0, 60.0, 100.0]", "flight_times = [-1.0]",
     "[analysis] flight_times[0] = -1.0"),
    ("number = 1\n", "number = -2\n", "number = -2: must be an integer >= 1"),
    ("attitude_gain = 1.5", "attitude_gain = -1.5", "attitude_gain = -1.5: must be"),
    ("swivel_equation =", "accept_unstable_compensation = \"yes\"\nswivel_equation =",
     "accept_unstable_compensation = 'yes': must be true or false"),
    # missing keys and tables, the format version
    ("thrust = 1.44e6", "# thrust", "[[stage]] #1 \"stage 1\" thrust: is required"),
    ("[control.actuator]", "[control.actuators]", "[control] actuators"),
    ("format = 1 ", "format = 2 ", "[vehicle] format = 2: this package reads format 1"),
    ('stations = "default_stations.csv"', 'stations = "nope.csv"', "does not exist"),
]


@pytest.mark.parametrize("old, new, message", TOML_CASES,
                         ids=[f"{i}-{c[1][:20]}" for i, c in enumerate(TOML_CASES)])
def test_bad_vehicle_file_is_one_line_naming_file_key_and_value(tmp_path, old, new, message):
    with pytest.raises(InputError) as err:
        load_vehicle(edited(tmp_path, old, new))
    text = str(err.value)
    assert message in text
    assert "\n" not in text


CSV_CASES = [
    ("0.000,1.500,1.6965e+08", "0.000,1.500,1.6965e+08x", "line 12 EI = '1.6965e+08x': must "
                                                          "be a number"),
    ("0.000,1.500,1.6965e+08", "0.000,1.500,nan", "line 12 EI = 'nan': must be finite"),
    ("0.000,1.500,1.6965e+08,2.5918e+08", "0.000,1.500,1.6965e+08,inf", None),  # KAG = inf ok
    ("0.000,1.500,1.6965e+08", "0.000,1.500,-1.6965e+08", "line 12 EI = -169650000.0: must "
                                                          "be > 0"),
    ("1.500,3.500,", "1.400,3.500,", "line 13 x_fwd = 1.4: overlaps the previous bay"),
    ("1.500,3.500,", "3.600,3.500,", "line 13 x_aft = 3.5: must lie aft of x_fwd 3.6"),
    ("x_fwd,x_aft,EI,KAG,EA,rhoA,rhoI,diameter,", "x_fwd,x_aft,EI,KAG,EA,rhoA,diameter,",
     "missing rhoI"),
    ("x_fwd,x_aft,EI,KAG,EA,rhoA,rhoI,diameter,", "x_fwd,x_aft,EIx,KAG,EA,rhoA,rhoI,"
     "diameter,", "column = 'EIx': unknown; did you mean 'EI'?"),
    ("0.000,1.500,1.6965e+08,2.5918e+08,1.3572e+09,90.0,11.25,1.000,",
     "0.000,1.500,1.6965e+08,2.5918e+08,1.3572e+09,90.0,11.25,", "line 12 = '11 fields'"),
    # a bay aft of the first stage's aft station would belong to no stage
    ('engines are point masses"', 'engines are point masses"\n30.000,31.000,4.5804e+09,'
     '7.7754e+08,4.0715e+09,230.0,258.75,3.000,,,,"extra"', "aft_station = 30.0: must be the "
                                                          "aft end of the station table (31)"),
    ("diameter,allowable", "diameter,EI,allowable", "line 11 column = 'EI': is given "
     "twice"),
]


@pytest.mark.parametrize("old, new, message", CSV_CASES,
                         ids=[f"csv{i}" for i in range(len(CSV_CASES))])
def test_bad_station_table_names_file_line_and_column(tmp_path, old, new, message):
    path = edited(tmp_path, old, new, csv=True)
    if message is None:
        v = load_vehicle(path)
        assert np.isinf(v.table.KAG[0])
        return
    with pytest.raises(InputError) as err:
        load_vehicle(path)
    assert message in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("content, message", [
    (b"", "is empty"), (b"  \n\n", "is empty"), (b"\x89PNG\r\n\x1a\n\0\0\0", "binary"),
    (b"\xff\xfe[vehicle]", "not UTF-8"), (b"[vehicle\nname = 1", "not valid TOML")])
def test_empty_binary_or_broken_files(tmp_path, content, message):
    p = tmp_path / "v.toml"
    p.write_bytes(content)
    with pytest.raises(InputError, match=message):
        load_vehicle(p)
    csv = vehicle_copy(tmp_path, name="w.toml")
    (tmp_path / "default_stations.csv").write_bytes(content or b" ")
    if message != "not valid TOML":
        with pytest.raises(InputError, match=message if content.strip() else "empty"):
            load_vehicle(csv)


def test_a_byte_order_mark_is_read_as_text(tmp_path):
    path = vehicle_copy(tmp_path)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    assert load_vehicle(path) == default_vehicle()


def test_a_folder_is_not_a_vehicle_file(tmp_path):
    with pytest.raises(InputError, match="is not a file"):
        load_vehicle(tmp_path)


def test_text_is_not_a_number_in_the_api():
    with pytest.raises(InputError, match="EI = '2e9': must be a number, not str"):
        StickModel.uniform(length=10.0, n_elements=4, EI="2e9", KAG=1e8, rhoA=1.0)
    with pytest.raises(InputError, match=r"EI = \['2e9', 1.0\]: must be an array of real "
                                         "numbers, not text"):
        StickModel(stations=[0.0, 1.0, 2.0], EI=["2e9", 1.0], KAG=1.0, rhoA=1.0, rhoI=0.0)
    tank = default_vehicle().tanks[0]
    with pytest.raises(InputError, match="radius = '1.45'"):
        replace(tank, radius="1.45")
    with pytest.raises(InputError, match="propellant_mass"):
        replace(tank, propellant_mass=-1.0)
    with pytest.raises(InputError, match="capacity"):
        replace(tank, propellant_mass=1.2 * tank.capacity)
    assert isinstance(tank, Tank)


@pytest.mark.parametrize("change, message", [
    (dict(flight_times=60.0), "flight_times = 'float': must be a tuple"),
    (dict(settings=ModesOptions()), "settings = 'ModesOptions': must be a tuple"),
    (dict(stages="stage 1"), "stages = 'str': must be a tuple"),
])
def test_vehicle_parts_of_the_wrong_type_are_named(change, message):
    with pytest.raises(InputError, match=message):
        replace(default_vehicle(), **change)


def test_lists_of_text_are_not_lists_of_numbers():
    lon = default_vehicle().longitudinal
    with pytest.raises(InputError, match="damping = 'float': must be a tuple"):
        replace(lon, damping=0.02)
    with pytest.raises(InputError, match="damping"):
        replace(lon, damping="0.02")
    with pytest.raises(InputError, match="must be a mapping"):
        merged(ModesOptions(), [("n_modes", 3)])


def test_variants_built_in_code_pass_the_reader_checks():
    v = default_vehicle()
    # the same cross-checks as a file: a mass off the vehicle, a tank naming no stage
    with pytest.raises(InputError, match="must lie on the vehicle"):
        replace(v, masses=(replace(v.masses[0], x=40.0),) + v.masses[1:])
    with pytest.raises(InputError, match="names no"):
        replace(v, tanks=(replace(v.tanks[0], stage=7),) + v.tanks[1:])
    with pytest.raises(InputError, match="gravity"):
        replace(v, gravity=-9.8)


def test_files_of_the_format_before_the_version_key_load_with_the_same_results():
    old, new = load_vehicle(LEGACY), default_vehicle()
    assert old.units.name == "SI" and old.gravity == new.gravity
    # the default file has grown design data since (ullage pressures, allowables)
    bare = [replace(t, ullage_pressure=0.0, pressure_times=(), pressure_values=())
            for t in new.tanks]
    assert old.table == new.table and old.masses == new.masses and list(old.tanks) == bare
    assert old.control == new.control and old.launcher == new.launcher
    for config, t in (("launcher", 0.0), ("flight", 60.0)):
        a, b = old.configuration(config, t).modes(10), new.configuration(config, t).modes(10)
        np.testing.assert_array_equal(a.frequency, b.frequency)


def test_mass_properties_per_body_add_up_to_the_vehicle():
    v = default_vehicle()
    bodies = body_properties(v)
    assert len(bodies) == len(v.joints) + 1
    total = v.configuration("flight", 0.0).model.mass_properties()
    m = sum(b.properties.mass for b in bodies)
    cg = sum(b.properties.mass * b.properties.cg for b in bodies) / m
    inertia = sum(b.properties.pitch_inertia + b.properties.mass * (b.properties.cg - cg) ** 2
                  for b in bodies)
    # exact integrals against the consistent mass matrix's: round-off
    np.testing.assert_allclose([m, cg, inertia],
                               [total.mass, total.cg, total.pitch_inertia], rtol=1e-12)
    stages = stage_properties(v)
    assert [s.properties.mass for s in stages][0] == pytest.approx(total.mass, rel=1e-12)
    upper = v.configuration("flight", v.stages[1].ignition).model.mass_properties()
    assert stages[1].properties.mass == pytest.approx(upper.mass, rel=1e-12)
    # the separation ring sits at the joint (x = 11): it belongs to the forward body, as
    # in the stick model, so body 1 is the upper stage's stack (full tanks either way)
    assert bodies[0].x_aft == 11.0 and any(m.x == 11.0 for m in v.masses)
    np.testing.assert_allclose([bodies[0].properties.mass, bodies[0].properties.cg],
                               [upper.mass, upper.cg], rtol=1e-12)


def test_check_prints_the_summary(capsys):
    assert main(["check"]) == 0
    out = capsys.readouterr().out
    assert "the vehicle file is valid" in out and "units: SI" in out
    assert "mass properties per stage" in out and "per body" in out
    assert "ground-wind" in out and "uniform 26.82 m/s" in out
    assert main(["check", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["valid"] and len(data["stages"]) == 2 and len(data["bodies"]) == 2


def test_check_validates_a_campaign_in_the_vehicle_file(tmp_path, capsys):
    good = '\n[campaign]\nname = "c"\n[[case]]\nanalysis = "modes"\nn_modes = 3\n'
    path = vehicle_copy(tmp_path, lambda t: without_campaign(t) + good)
    assert main(["check", "--vehicle", str(path)]) == 0
    assert "campaign 'c' in the file: 1 cases" in capsys.readouterr().out
    path = vehicle_copy(tmp_path, lambda t: without_campaign(t)
                        + good.replace("n_modes", "n_mode"))
    assert main(["check", "--vehicle", str(path)]) == 2
    assert "modes option n_mode = 3: unknown; did you mean 'n_modes'?" in \
        capsys.readouterr().err


@pytest.mark.parametrize("case", [TOML_CASES[0], TOML_CASES[2], TOML_CASES[13],
                                  TOML_CASES[-2]], ids=lambda c: c[1][:16])
def test_check_exits_2_with_one_line(tmp_path, capsys, case):
    old, new, message = case
    assert main(["check", "--vehicle", str(edited(tmp_path, old, new))]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err and err.count("\n") == 1


def test_readme_documents_every_table_and_key():
    """The README's vehicle-format section is the schema's own rendering."""
    from loads.vehicle.schema import reference

    readme = (Path(__file__).parents[1] / "README.md").read_text()
    begin = readme.index("<!-- vehicle-format: generated")
    body = readme[readme.index("\n", begin) + 1:readme.index("<!-- vehicle-format: end -->")]
    assert body == reference()


def test_errors_print_numbers_as_they_are_whatever_the_print_options():
    # pyyeti (a test dependency) switches numpy to its legacy 1.13 repr on import
    old = np.get_printoptions()
    try:
        np.set_printoptions(legacy="1.13")
        assert str(InputError("x", np.float64(1.4), "bad")) == "x = 1.4: bad"
    finally:
        np.set_printoptions(**old)

"""Load-case campaigns: execution back-ends, the resumable store, envelopes."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from fem.errors import InputError, ModelError
from loads.campaign import (
    Campaign,
    CaseOutput,
    Record,
    StationOutput,
    case_key,
    envelopes,
    grid,
    load_campaign,
    make_case,
    read_record,
    run_campaign,
)
from loads.vehicle import default_vehicle, load_vehicle
from tests.conftest import vehicle_copy, without_campaign

VEHICLE = default_vehicle()


def small_campaign() -> Campaign:
    cases = grid("modes", "modes {config} n={n_modes}", config=["launcher", "flight"],
                 n_modes=[3, 4])
    cases.append(make_case("release 20 m/s", "release", speed=20.0, n_modes=5,
                           duration=0.2))
    return Campaign("small", tuple(cases))


def results_of(res):
    return [json.dumps(r.output.as_dict(), sort_keys=True) for r in res.records]


def test_serial_processes_and_dask_give_identical_results(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    c = small_campaign()
    serial = run_campaign(c, tmp_path / "a", progress=False)
    procs = run_campaign(c, tmp_path / "b", workers=2, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        on_dask = run_campaign(c, tmp_path / "c", scheduler=client, progress=False)
    assert serial.failed == () and len(serial.computed) == len(c.cases)
    # bit-identical: each case is a pure function of its inputs
    assert results_of(serial) == results_of(procs) == results_of(on_dask)
    assert [r.name for r in on_dask.records] == [x.name for x in c.cases]


def test_second_run_reuses_everything(tmp_path):
    c = Campaign("two", tuple(grid("modes", "m{n_modes}", config="launcher", n_modes=[2, 3])))
    first = run_campaign(c, tmp_path, progress=False)
    again = run_campaign(c, tmp_path, progress=False)
    assert first.computed == ("m2", "m3") and again.computed == ()
    assert again.reused == ("m2", "m3")
    assert results_of(first) == results_of(again)


def test_failing_case_is_recorded_and_the_others_finish(tmp_path):
    cases = (make_case("good", "modes", config="launcher", n_modes=2),
             make_case("off the launcher", "modes", config="launcher", time=10.0, n_modes=2),
             make_case("also good", "modes", config="flight", n_modes=2))
    res = run_campaign(Campaign("bad", cases), tmp_path, progress=False)
    assert res.failed == ("off the launcher",)
    bad = res.records[1]
    assert bad.status == "error" and "time = 10.0" in bad.error
    assert [r.status for r in res.records] == ["ok", "error", "ok"]
    # the failure is stored: a rerun does not redo it unless asked
    assert run_campaign(Campaign("bad", cases), tmp_path, progress=False).computed == ()
    retry = run_campaign(Campaign("bad", cases), tmp_path, progress=False, retry_failed=True)
    assert retry.computed == ("off the launcher",)


@pytest.mark.parametrize("damage", ["truncate", "garbage", "edit", "empty"])
def test_corrupted_or_partial_record_is_recomputed(tmp_path, damage):
    c = Campaign("one", (make_case("m", "modes", config="launcher", n_modes=2),))
    first = run_campaign(c, tmp_path, progress=False)
    key = case_key(c.cases[0], VEHICLE)
    path = tmp_path / f"{key}.json"
    text = path.read_text()
    if damage == "truncate":
        path.write_text(text[: len(text) // 2])
    elif damage == "garbage":
        path.write_bytes(os.urandom(64))
    elif damage == "edit":   # valid JSON, wrong content: the checksum catches it
        rec = json.loads(text)
        rec["output"]["scalars"][0]["value"] *= 1.01
        path.write_text(json.dumps(rec))
    else:
        path.write_text("")
    assert read_record(tmp_path, key) is None
    second = run_campaign(c, tmp_path, progress=False)
    assert second.computed == ("m",)
    assert results_of(second) == results_of(first)


def test_key_follows_inputs_not_the_label(tmp_path):
    a = make_case("a", "modes", config="launcher", n_modes=2)
    b = make_case("b", "modes", config="launcher", n_modes=2)
    c = make_case("a", "modes", config="launcher", n_modes=3)
    v = VEHICLE
    assert case_key(a, v) == case_key(b, v) != case_key(c, v)
    assert case_key(a, v, version="0.1.0") != case_key(a, v, version="0.2.0")
    # the vehicle's content enters, not its file: a copy (comments changed) has the same
    # key, an edited value a new one
    copy = load_vehicle(vehicle_copy(tmp_path, lambda t: "# a copy\n" + t))
    assert case_key(a, copy) == case_key(a, v)
    edited = load_vehicle(vehicle_copy(tmp_path, csv_edit=lambda t: t.replace(
        "1.6965e+08", "1.6966e+08")))
    assert case_key(a, edited) != case_key(a, v)


def test_killed_campaign_resumes_without_losing_or_redoing_work(tmp_path):
    """A campaign killed with SIGKILL mid-run: every record written before is intact and
    reused, nothing finished is recomputed, and the rest is computed on resume."""
    ns = list(range(2, 14))
    file = tmp_path / "c.toml"
    file.write_text('[campaign]\nname = "kill"\nvehicle = "default"\n\n[[grid]]\n'
                    'analysis = "modes"\nname = "n{n_modes}"\nconfig = "launcher"\n'
                    f"n_modes = {ns}\n")
    store = tmp_path / "store"
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "loads.cli", "campaign", str(file),
                             "--store", str(store), "--out", str(tmp_path / "out")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                            cwd=Path(__file__).parents[1])
    deadline = time.time() + 120
    while time.time() < deadline and len(list(store.glob("*.json"))) < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = {p.name: p.read_bytes() for p in store.glob("*.json")}
    assert 3 <= len(done) < len(ns), "the kill must land mid-run"
    res = run_campaign(load_campaign(file), store, progress=False)
    assert len(res.reused) == len(done) and len(res.computed) == len(ns) - len(done)
    assert set(res.reused).isdisjoint(res.computed)
    for name, blob in done.items():     # untouched by the resume
        assert (store / name).read_bytes() == blob
    assert res.failed == () and len(res.records) == len(ns)


def _entry(name, values, status="ok", stations=(0.0, 1.0, 2.0)):
    out = CaseOutput((StationOutput("M", "moment", tuple(stations), tuple(values)),))
    case = make_case(name, "modes")
    return case, Record("k", "stored label", "modes", {}, "", status, "", out, 0.0)


def test_envelope_bookkeeping_on_hand_made_records():
    entries = [_entry("A", [1.0, -5.0, 3.0]), _entry("B", [2.0, 4.0, -1.0]),
               _entry("C", [0.5, 0.0, 9.0]), _entry("failed", [99.0, 99.0, 99.0], "error")]
    e = envelopes(entries)["M"]
    np.testing.assert_array_equal(e.maximum, [2.0, 4.0, 9.0])
    np.testing.assert_array_equal(e.minimum, [0.5, -5.0, -1.0])
    # the cases are named by the campaign, not by the label stored with the record
    assert e.max_case == ("B", "B", "C") and e.min_case == ("C", "A", "B")
    assert e.kind == "moment" and e.cases == ("A", "B", "C")
    mismatched = entries[:1] + [_entry("D", [1.0, 1.0], stations=(0.0, 2.0))]
    with pytest.raises(ModelError, match="'D'"):
        envelopes(mismatched)


@pytest.mark.parametrize("body, field", [
    ('[campaign]\nname = "x"\n', "declares no case"),
    ('name = "x"\n[[case]]\nanalysis = "modes"\n', r"\[campaign\]"),
    ('[campaign]\n[[case]]\nanalysis = "flutter"\n', "analysis"),
    ('[campaign]\n[[case]]\nname = "a"\nanalysis = "modes"\n[[case]]\nname = "a"\n'
     'analysis = "modes"\n', "unique"),
    ('[campaign]\n[[grid]]\nanalysis = "modes"\nname = "{speed}"\nn_modes = [2, 3]\n',
     "speed"),
    # every case's options are checked before anything runs
    ('[campaign]\n[[case]]\nanalysis = "modes"\nn = 3\n', "case 'case 1' modes option n "
                                                        "= 3: unknown; valid: config, time"),
    ('[campaign]\n[[case]]\nanalysis = "release"\nspeed = -1.0\n', "release option speed"),
    ('[campaign]\nvehicles = "x"\n[[case]]\nanalysis = "modes"\n', "did you mean 'vehicle'"),
    ('[campaign]\nvehicle = "nowhere.toml"\n[[case]]\nanalysis = "modes"\n', "vehicle"),
    ('[campaign\n', "TOML"),
])
def test_bad_campaign_file_is_a_clear_error(tmp_path, body, field):
    f = tmp_path / "c.toml"
    f.write_text(body)
    with pytest.raises(InputError, match=field):
        load_campaign(f)


def test_bad_workers_is_refused(tmp_path):
    with pytest.raises(InputError, match="workers"):
        run_campaign(small_campaign(), tmp_path, workers=0, progress=False)


def test_cli_campaign_default_file_json(tmp_path, capsys):
    from loads.cli import main

    file = tmp_path / "c.toml"
    file.write_text('[campaign]\nname = "cli"\n[[grid]]\nanalysis = "release"\n'
                    'name = "r{speed}"\nspeed = [10.0, 20.0]\nn_modes = 5\n'
                    'duration = 0.2\n')
    assert main(["campaign", str(file), "--out", str(tmp_path / "o"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    env = {r["station"]: r for r in data["envelopes"]["pre_release_moment"]}
    base = env[30.0]
    # the 20 m/s case governs the max, and the drag moment scales with U^2
    assert base["max_case"] == "r20.0" and base["min_case"] == "r10.0"
    assert base["maximum"] == pytest.approx(4 * base["minimum"], rel=1e-9)
    assert data["units"]["pre_release_moment"] == "N m"
    assert (tmp_path / "o" / "envelope_release_peak_moment.png").stat().st_size > 0
    head = (tmp_path / "o" / "envelope_pre_release_moment.csv").read_text().splitlines()[0]
    assert head == "station_m,max_N_m,max_case,min_N_m,min_case"
    import meshio

    mesh = meshio.read(tmp_path / "o" / "campaign_envelopes.vtu")
    np.testing.assert_allclose(mesh.points[:, 0], [r["station"] for r in
                                                   data["envelopes"]["pre_release_moment"]])
    np.testing.assert_allclose(mesh.point_data["pre_release_moment_max"],
                               [r["maximum"] for r in data["envelopes"]["pre_release_moment"]])


def test_shock_and_gust_cases_keep_their_physics(tmp_path):
    """Through the campaign: the absolute-sum shock bound is never below the exact peak,
    and the linear flight model's gust moments scale with the gust amplitude."""
    cases = (make_case("shock", "shock", duration=0.05),
             make_case("gust 9", "gust", gust_amplitude=9.0, gust_length=60.0),
             make_case("gust 3", "gust", gust_amplitude=3.0, gust_length=60.0))
    res = run_campaign(Campaign("phys", cases), tmp_path, progress=False)
    assert res.failed == ()
    shock, g9, g3 = (r.output for r in res.records)
    bound = np.array(shock.output("shock_abs_moment").values)
    exact = np.array(shock.output("shock_exact_moment").values)
    assert np.all(bound >= exact * (1 - 1e-9))
    m9 = np.array(g9.output("gust_peak_moment").values)
    m3 = np.array(g3.output("gust_peak_moment").values)
    np.testing.assert_allclose(m9, 3 * m3, rtol=1e-9, atol=1e-9 * m9.max())


def test_campaign_declared_in_the_vehicle_file(tmp_path):
    """A [campaign] table in a vehicle TOML runs on that vehicle: here a copy of the
    default vehicle with its stage-1 launcher 4 times stiffer in rotation."""
    vfile = vehicle_copy(tmp_path, lambda t: without_campaign(t).replace(
                         "rotational = 2.0e9", "rotational = 8.0e9")
                         + '\n[campaign]\nname = "own vehicle"\n\n[[case]]\nname = "pad modes"\n'
                         'analysis = "modes"\nconfig = "launcher"\nn_modes = 6\n')
    c = load_campaign(vfile)
    assert c.vehicle.launcher.supports[0].rotational == 8.0e9 and c.vehicle.source.path == vfile
    own = run_campaign(c, tmp_path / "s", progress=False).records[0]
    ref = run_campaign(Campaign("default", (make_case("pad modes", "modes", config="launcher",
                                                      n_modes=6),)), tmp_path / "d",
                       progress=False).records[0]
    # a stiffer support can lower no frequency (Rayleigh); the rocking mode (mode 5,
    # the first bending mode on the pad) rises measurably
    f_own, f_ref = (np.array([s.value for s in r.output.scalars]) for r in (own, ref))
    assert np.all(f_own >= f_ref * (1 - 1e-12))
    assert f_own[4] > f_ref[4] * 1.01


def test_campaign_gust_case_and_the_flight_cli_see_the_vehicles_control(tmp_path, capsys):
    """A vehicle whose [control] differs from the default's: the campaign's gust case and
    the flight command line give the same engine angle (both read the vehicle once)."""
    from loads.cli import main

    vfile = vehicle_copy(tmp_path, lambda t: t.replace("attitude_gain = 1.5",
                                                       "attitude_gain = 2.5"))
    v = load_vehicle(vfile)
    assert v.control.attitude_gain == 2.5
    res = run_campaign(Campaign("gust", (make_case("g", "gust", n_modes=4),), v),
                       tmp_path / "s", progress=False)
    case_angle = res.records[0].output.scalar("peak_engine_angle_deg")
    assert main(["flight", "--vehicle", str(vfile), "-n", "4", "--out", str(tmp_path / "f"),
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    cli_angle = data["peak_engine_angle_deg"]
    assert case_angle == pytest.approx(cli_angle, rel=1e-12)
    # and it differs from the default control's (1.5): the gain reaches the model
    ref = run_campaign(Campaign("gust", (make_case("g", "gust", n_modes=4),)),
                       tmp_path / "d", progress=False)
    assert abs(case_angle / ref.records[0].output.scalar("peak_engine_angle_deg") - 1) > 0.05


def test_campaign_vehicle_option_replaces_the_files(tmp_path, capsys):
    from loads.cli import main

    vfile = vehicle_copy(tmp_path, lambda t: t.replace("rotational = 2.0e9", "rotational = 8.0e9"))
    file = tmp_path / "c.toml"
    file.write_text('[campaign]\nname = "v"\n[[case]]\nname = "pad"\nanalysis = "modes"\n'
                    'config = "launcher"\nn_modes = 6\n')
    assert main(["campaign", str(file), "--vehicle", str(vfile), "--out", str(tmp_path / "o"),
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["vehicle"] == load_vehicle(vfile).name
    f5 = data["cases"][0]["scalars"]["f5_Hz"]
    ref = load_vehicle(vfile).configuration("launcher").modes(6).frequency[4]
    assert f5 == pytest.approx(ref, rel=1e-12)


def test_the_default_campaign_file_reads_with_every_case_checked():
    from loads.campaign import default_campaign_path

    c = load_campaign(default_campaign_path())
    assert len(c.cases) == 8 + 8 + 2 + 3 + 3
    gust = next(x for x in c.cases if x.analysis == "gust")
    assert gust.options(c.vehicle).gust_amplitude == 9.0


def test_a_campaign_in_other_units_than_its_vehicle_is_refused(tmp_path):
    from loads.campaign import default_campaign_path

    us = load_vehicle(vehicle_copy(tmp_path, lambda t: t.replace('units = "SI"',
                                                                 'units = "US-ft"')))
    with pytest.raises(InputError, match="units = 'SI': the campaign's numbers are in these "
                                         "units, the vehicle"):
        load_campaign(default_campaign_path(), us)


@pytest.mark.parametrize("body, message", [
    ('[campaign]\nname = "x"\n[[cases]]\nanalysis = "modes"\n', "[cases] = 'table': unknown "
                                                               "table; did you mean 'case'?"),
    ('[campaign]\n[[grid]]\nanalysis = "modes"\nname = "{n_modes"\nn_modes = [2, 3]\n',
     "grid name = '{n_modes': is not a valid format string"),
])
def test_campaign_file_typos_are_one_line(tmp_path, body, message):
    f = tmp_path / "c.toml"
    f.write_text(body)
    with pytest.raises(InputError) as err:
        load_campaign(f)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_envelopes_take_the_result_and_label_its_units(tmp_path):
    c = Campaign("gw", tuple(grid("ground-wind", "gw{speed}", speed=[10.0, 20.0],
                                  n_modes=6)))
    res = run_campaign(c, tmp_path, progress=False)
    e = envelopes(res)["ground_wind_resultant_moment"]
    assert e.unit == "N m"
    with pytest.raises(InputError, match="entries"):
        envelopes(res.records)

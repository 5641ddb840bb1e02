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
    case_key,
    envelopes,
    grid,
    load_campaign,
    make_case,
    read_record,
    run_campaign,
)


def small_campaign() -> Campaign:
    cases = grid("modes", "modes {config} n={n}", config=["launcher", "flight"], n=[3, 4])
    cases.append(make_case("release 20 m/s", "release", speed=20.0, n_modes=5,
                           duration=0.2))
    return Campaign("small", tuple(cases))


def results_of(res):
    return [json.dumps(r["result"], sort_keys=True) for r in res.records]


def test_serial_processes_and_dask_give_identical_results(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    c = small_campaign()
    serial = run_campaign(c, tmp_path / "a", progress=False)
    procs = run_campaign(c, tmp_path / "b", workers=2, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        on_dask = run_campaign(c, tmp_path / "c", scheduler=client, progress=False)
    assert serial.failed == () and len(serial.computed) == len(c.cases)
    # bit-identical: each case is a pure function of its inputs
    assert results_of(serial) == results_of(procs) == results_of(on_dask)
    assert [r["name"] for r in on_dask.records] == [x.name for x in c.cases]


def test_second_run_reuses_everything(tmp_path):
    c = Campaign("two", tuple(grid("modes", "m{n}", config="launcher", n=[2, 3])))
    first = run_campaign(c, tmp_path, progress=False)
    again = run_campaign(c, tmp_path, progress=False)
    assert first.computed == ("m2", "m3") and again.computed == ()
    assert again.reused == ("m2", "m3")
    assert results_of(first) == results_of(again)


def test_failing_case_is_recorded_and_the_others_finish(tmp_path):
    cases = (make_case("good", "modes", config="launcher", n=2),
             make_case("no stage burning", "modes", config="flight", time=500.0, n=2),
             make_case("also good", "modes", config="flight", n=2))
    res = run_campaign(Campaign("bad", cases), tmp_path, progress=False)
    assert res.failed == ("no stage burning",)
    bad = res.records[1]
    assert bad["status"] == "error" and "time = 500.0" in bad["error"]
    assert [r["status"] for r in res.records] == ["ok", "error", "ok"]
    # the failure is stored: a rerun does not redo it unless asked
    assert run_campaign(Campaign("bad", cases), tmp_path, progress=False).computed == ()
    retry = run_campaign(Campaign("bad", cases), tmp_path, progress=False, retry_failed=True)
    assert retry.computed == ("no stage burning",)


@pytest.mark.parametrize("damage", ["truncate", "garbage", "edit", "empty"])
def test_corrupted_or_partial_record_is_recomputed(tmp_path, damage):
    c = Campaign("one", (make_case("m", "modes", config="launcher", n=2),))
    first = run_campaign(c, tmp_path, progress=False)
    key = case_key(c.cases[0])
    path = tmp_path / f"{key}.json"
    text = path.read_text()
    if damage == "truncate":
        path.write_text(text[: len(text) // 2])
    elif damage == "garbage":
        path.write_bytes(os.urandom(64))
    elif damage == "edit":   # valid JSON, wrong content: the checksum catches it
        rec = json.loads(text)
        rec["result"]["scalars"]["f1_Hz"] *= 1.01
        path.write_text(json.dumps(rec))
    else:
        path.write_text("")
    assert read_record(tmp_path, key) is None
    second = run_campaign(c, tmp_path, progress=False)
    assert second.computed == ("m",)
    assert results_of(second) == results_of(first)


def test_key_follows_inputs_not_the_label(tmp_path):
    a = make_case("a", "modes", config="launcher", n=2)
    b = make_case("b", "modes", config="launcher", n=2)
    c = make_case("a", "modes", config="launcher", n=3)
    assert case_key(a) == case_key(b) != case_key(c)
    assert case_key(a, version="0.1.0") != case_key(a, version="0.2.0")
    # the vehicle's content enters: an edited copy of the vehicle gets a new key
    from loads.vehicle import default_vehicle_path

    src = default_vehicle_path()
    for f in (src, src.parent / "default_stations.csv"):
        (tmp_path / f.name).write_bytes(f.read_bytes())
    copy = tmp_path / src.name
    same = make_case("a", "modes", vehicle=copy, config="launcher", n=2)
    assert case_key(same) == case_key(a)
    csv = tmp_path / "default_stations.csv"
    csv.write_text(csv.read_text().replace("1.6965e+08", "1.6966e+08"))
    assert case_key(same) != case_key(a)


def test_killed_campaign_resumes_without_losing_or_redoing_work(tmp_path):
    """A campaign killed with SIGKILL mid-run: every record written before is intact and
    reused, nothing finished is recomputed, and the rest is computed on resume."""
    ns = list(range(2, 14))
    file = tmp_path / "c.toml"
    file.write_text('[campaign]\nname = "kill"\nvehicle = "default"\n\n[[grid]]\n'
                    'analysis = "modes"\nname = "n{n}"\nconfig = "launcher"\n'
                    f"n = {ns}\n")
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


def test_envelope_bookkeeping_on_hand_made_records():
    def rec(name, values, status="ok"):
        return {"name": name, "status": status,
                "result": {"stations_outputs": {"M": {"stations": [0.0, 1.0, 2.0],
                                                      "values": values}}}}
    records = [rec("A", [1.0, -5.0, 3.0]), rec("B", [2.0, 4.0, -1.0]),
               rec("C", [0.5, 0.0, 9.0]), rec("failed", [99.0, 99.0, 99.0], "error")]
    e = envelopes(records)["M"]
    np.testing.assert_array_equal(e.maximum, [2.0, 4.0, 9.0])
    np.testing.assert_array_equal(e.minimum, [0.5, -5.0, -1.0])
    assert e.max_case == ("B", "B", "C") and e.min_case == ("C", "A", "B")
    mismatched = records[:1] + [{"name": "D", "status": "ok", "result": {
        "stations_outputs": {"M": {"stations": [0.0, 2.0], "values": [1.0, 1.0]}}}}]
    with pytest.raises(ModelError, match="'D'"):
        envelopes(mismatched)


@pytest.mark.parametrize("body, field", [
    ('[campaign]\nname = "x"\n', "declares no case"),
    ('name = "x"\n[[case]]\nanalysis = "modes"\n', r"\[campaign\]"),
    ('[campaign]\n[[case]]\nanalysis = "flutter"\n', "analysis"),
    ('[campaign]\n[[case]]\nname = "a"\nanalysis = "modes"\n[[case]]\nname = "a"\n'
     'analysis = "modes"\n', "unique"),
    ('[campaign]\n[[grid]]\nanalysis = "modes"\nname = "{speed}"\nn = [2, 3]\n', "speed"),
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
    env = {r["station_m"]: r for r in data["envelopes"]["pre_release_moment_Nm"]}
    base = env[30.0]
    # the 20 m/s case governs the max, and the drag moment scales with U^2
    assert base["max_case"] == "r20.0" and base["min_case"] == "r10.0"
    assert base["max"] == pytest.approx(4 * base["min"], rel=1e-9)
    assert (tmp_path / "o" / "envelope_release_peak_moment_Nm.png").stat().st_size > 0
    import meshio

    mesh = meshio.read(tmp_path / "o" / "campaign_envelopes.vtu")
    np.testing.assert_allclose(mesh.points[:, 0], [r["station_m"] for r in
                                                   data["envelopes"]["pre_release_moment_Nm"]])
    np.testing.assert_allclose(mesh.point_data["pre_release_moment_Nm_max"],
                               [r["max"] for r in data["envelopes"]["pre_release_moment_Nm"]])


def test_shock_and_gust_cases_keep_their_physics(tmp_path):
    """Through the campaign: the absolute-sum shock bound is never below the exact peak,
    and the linear flight model's gust moments scale with the gust amplitude."""
    cases = (make_case("shock", "shock", duration=0.05),
             make_case("gust 9", "gust", amplitude=9.0, length=60.0),
             make_case("gust 3", "gust", amplitude=3.0, length=60.0))
    res = run_campaign(Campaign("phys", cases), tmp_path, progress=False)
    assert res.failed == ()
    shock, g9, g3 = (r["result"]["stations_outputs"] for r in res.records)
    bound = np.array(shock["shock_abs_moment_Nm"]["values"])
    exact = np.array(shock["shock_exact_moment_Nm"]["values"])
    assert np.all(bound >= exact * (1 - 1e-9))
    m9 = np.array(g9["gust_peak_moment_Nm"]["values"])
    m3 = np.array(g3["gust_peak_moment_Nm"]["values"])
    np.testing.assert_allclose(m9, 3 * m3, rtol=1e-9, atol=1e-9 * m9.max())


def test_campaign_declared_in_the_vehicle_file(tmp_path):
    """A [campaign] table in a vehicle TOML runs on that vehicle: here a copy of the
    default vehicle with its stage-1 launcher 4 times stiffer in rotation."""
    from loads.vehicle import default_vehicle_path

    src = default_vehicle_path()
    (tmp_path / "default_stations.csv").write_bytes(
        (src.parent / "default_stations.csv").read_bytes())
    text = src.read_text().replace("rotational = 2.0e9", "rotational = 8.0e9")
    text += '\n[campaign]\nname = "own vehicle"\n\n[[case]]\nname = "pad modes"\n' \
            'analysis = "modes"\nconfig = "launcher"\nn = 6\n'
    vfile = tmp_path / "vehicle.toml"
    vfile.write_text(text)
    c = load_campaign(vfile)
    assert c.cases[0].vehicle == str(vfile)
    own = run_campaign(c, tmp_path / "s", progress=False).records[0]
    ref = run_campaign(Campaign("default", (make_case("pad modes", "modes", config="launcher",
                                                      n=6),)), tmp_path / "d",
                       progress=False).records[0]
    # a stiffer support can lower no frequency (Rayleigh); the rocking mode (mode 5,
    # the first bending mode on the pad) rises measurably
    f_own, f_ref = (np.array(list(r["result"]["scalars"].values())) for r in (own, ref))
    assert np.all(f_own >= f_ref * (1 - 1e-12))
    assert f_own[4] > f_ref[4] * 1.01

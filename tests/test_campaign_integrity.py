"""Campaign store integrity (issue 14, items 4-7): names from the campaign, records
checked against their case, non-finite outputs, store errors, exit status and parameter
checks before anything runs."""

import json

import numpy as np
import pytest

from fem.errors import InputError
from loads.campaign import (
    Campaign,
    CaseOutput,
    Record,
    StationOutput,
    case_key,
    envelopes,
    make_case,
    read_record,
    run_campaign,
)
from loads.campaign import cases as cases_module
from loads.campaign import store as store_module
from loads.campaign.store import _checksum
from loads.cli import main
from loads.vehicle import default_vehicle

VEHICLE = default_vehicle()


def modes(name: str, n: int = 2) -> object:
    return make_case(name, "modes", config="launcher", n_modes=n)


def test_a_renamed_case_shows_its_new_name_when_reused(tmp_path):
    run_campaign(Campaign("c", (modes("old name"), modes("other", 3))), tmp_path,
                 progress=False)
    again = run_campaign(Campaign("c", (modes("new name"), modes("other", 3))), tmp_path,
                         progress=False)
    assert again.computed == () and again.reused == ("new name", "other")
    assert [r.name for r in again.records] == ["new name", "other"]
    assert list(again.to_frame()["case"]) == ["new name", "other"]


def test_two_cases_of_one_key_keep_their_own_names(tmp_path):
    run_campaign(Campaign("c", (modes("first"),)), tmp_path, progress=False)
    res = run_campaign(Campaign("c", (modes("a"), modes("b"))), tmp_path, progress=False)
    assert res.reused == ("a", "b")
    assert [r.name for r in res.records] == ["a", "b"]


def test_envelope_of_a_reused_renamed_case_names_the_new_case(tmp_path):
    def campaign(name):
        return Campaign("r", (make_case(name, "release", speed=20.0, n_modes=5,
                                        duration=0.2),
                              make_case("slow", "release", speed=10.0, n_modes=5,
                                        duration=0.2)))
    run_campaign(campaign("fast"), tmp_path, progress=False)
    again = run_campaign(campaign("renamed fast"), tmp_path, progress=False)
    assert again.computed == ()
    env = envelopes(again)["pre_release_moment"]
    assert env.max_case[-1] == "renamed fast" and "fast" not in env.cases


def test_a_record_copied_under_another_key_is_rejected_with_a_warning(tmp_path):
    a, b = modes("a", 2), modes("b", 3)
    run_campaign(Campaign("c", (a,)), tmp_path, progress=False)
    ka, kb = case_key(a, VEHICLE), case_key(b, VEHICLE)
    body = json.loads((tmp_path / f"{ka}.json").read_text())
    body["key"] = kb
    body["checksum"] = _checksum(body)
    forged = tmp_path / f"{kb}.json"
    forged.write_text(json.dumps(body))
    # the file itself is sound: only asking for the case shows it is not b's
    assert read_record(tmp_path, kb) is not None
    with pytest.warns(UserWarning, match=str(forged)):
        assert read_record(tmp_path, kb, b, VEHICLE.digest()) is None
    with pytest.warns(UserWarning, match=f"{kb}.json"):
        res = run_campaign(Campaign("c", (b,)), tmp_path, progress=False)
    assert res.computed == ("b",)
    assert len(res.records[0].output.scalars) == 3  # b's three modes, not a's two


def test_a_record_of_another_vehicle_is_rejected(tmp_path):
    a = modes("a")
    run_campaign(Campaign("c", (a,)), tmp_path, progress=False)
    key = case_key(a, VEHICLE)
    path = tmp_path / f"{key}.json"
    body = json.loads(path.read_text())
    body["vehicle"] = "0" * 64
    body["checksum"] = _checksum(body)
    path.write_text(json.dumps(body))
    with pytest.warns(UserWarning, match="not a record of case 'a'"):
        assert read_record(tmp_path, key, a, VEHICLE.digest()) is None


def test_a_nan_output_is_an_error_naming_it(tmp_path, monkeypatch):
    def nan_case(vehicle, options):
        return CaseOutput((StationOutput("moment", "moment", (0.0, 1.0), (1.0, np.nan)),))
    monkeypatch.setitem(cases_module.ANALYSES, "modes", nan_case)
    res = run_campaign(Campaign("c", (modes("a"),)), tmp_path, progress=False)
    assert res.failed == ("a",)
    assert "'moment'" in res.records[0].error and "not finite" in res.records[0].error
    assert envelopes(res) == {}


def test_envelopes_skip_a_nan_record():
    def rec(values):
        return Record("k", "x", "modes", {}, "", "ok", "",
                      CaseOutput((StationOutput("m", "moment", (0.0, 1.0), values),)), 0.0)
    entries = [(modes("nan"), rec((np.nan, np.nan))), (modes("low"), rec((1.0, 2.0))),
               (modes("high"), rec((3.0, 4.0)))]
    env = envelopes(entries)["m"]
    assert env.cases == ("low", "high")
    assert env.max_case == ("high", "high") and env.min_case == ("low", "low")
    np.testing.assert_array_equal(env.maximum, [3.0, 4.0])


def test_a_file_as_store_is_refused_before_any_case_runs(tmp_path, monkeypatch):
    store = tmp_path / "store"
    store.write_text("not a folder")
    ran = []
    monkeypatch.setitem(cases_module.ANALYSES, "modes",
                        lambda v, o: ran.append(1) or CaseOutput())
    with pytest.raises(InputError, match="is a file, not a folder") as err:
        run_campaign(Campaign("c", (modes("a"),)), store, progress=False)
    assert "\n" not in str(err.value) and ran == []


def test_an_unwritable_store_is_refused_before_any_case_runs(tmp_path, monkeypatch):
    store = tmp_path / "ro"
    store.mkdir()
    ran = []
    monkeypatch.setitem(cases_module.ANALYSES, "modes",
                        lambda v, o: ran.append(1) or CaseOutput())

    def refused(*args, **kwargs):
        # what a read-only folder does to a user (root writes anyway, so the suite,
        # which may run as root, makes the probe's creation fail as the OS would)
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(store_module.tempfile, "mkstemp", refused)
    with pytest.raises(InputError, match=r"not a writable folder \(Permission denied\)") as err:
        run_campaign(Campaign("c", (modes("a"),)), store, progress=False)
    assert "\n" not in str(err.value) and ran == []


def test_a_folder_where_a_record_goes_fails_that_case_only(tmp_path):
    a, b = modes("a", 2), modes("b", 3)
    (tmp_path / f"{case_key(a, VEHICLE)}.json").mkdir()
    res = run_campaign(Campaign("c", (a, b)), tmp_path, progress=False)
    assert res.failed == ("a",) and res.records[1].ok
    assert "cannot write" in res.records[0].error
    assert read_record(tmp_path, case_key(b, VEHICLE), b) is not None
    assert [p.name for p in tmp_path.glob(".*.tmp")] == []  # no temporary left behind


def test_cli_exits_1_naming_the_failed_cases(tmp_path, capsys):
    file = tmp_path / "c.toml"
    file.write_text('[campaign]\nname = "f"\n'
                    '[[case]]\nname = "good"\nanalysis = "modes"\nconfig = "launcher"\n'
                    'n_modes = 2\n'
                    '[[case]]\nname = "off the launcher"\nanalysis = "modes"\n'
                    'config = "launcher"\ntime = 10.0\nn_modes = 2\n')
    assert main(["campaign", str(file), "--out", str(tmp_path / "o"), "--json"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["error: 1 of 2 cases failed: off the launcher"]


def test_cli_unknown_parameter_is_one_line_before_anything_runs(tmp_path, capsys):
    file = tmp_path / "c.toml"
    file.write_text('[campaign]\nname = "t"\n[[case]]\nname = "fast"\n'
                    'analysis = "release"\nspede = 20.0\n')
    assert main(["campaign", str(file), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "fast" in err[0] and "spede" in err[0]
    assert "did you mean 'speed'" in err[0]
    assert not (tmp_path / "o" / "store").exists()


def test_a_campaign_built_in_python_checks_its_parameters():
    with pytest.raises(InputError, match=r"case 'fast'.*spede.*did you mean 'speed'"):
        Campaign("c", (make_case("fast", "release", spede=20.0),))
    with pytest.raises(InputError, match="case 'neg'.*n_modes"):
        Campaign("c", (make_case("neg", "modes", n_modes=-1),))

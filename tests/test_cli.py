"""The command line on the default vehicle."""

import csv
import json
import subprocess
import sys

import numpy as np

from loads.cli import main
from loads.vehicle import default_vehicle


def test_modes_without_arguments_writes_table_and_files(tmp_path, capsys):
    assert main(["modes", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "flight t=0 s" in out and "rigid" in out and "slosh" in out
    for name in (
        "modes_flight_t0.csv",
        "modes_flight_t0_shapes.csv",
        "modes_flight_t0.png",
        "modes_flight_t0.vtu",
    ):
        assert (tmp_path / name).stat().st_size > 0
    # The CSV carries the same frequencies as the API.
    with (tmp_path / "modes_flight_t0.csv").open() as fh:
        hz = [float(r["frequency_hz"]) for r in csv.DictReader(fh)]
    api = default_vehicle().configuration("flight", 0.0).modes(12).frequency
    np.testing.assert_allclose(hz, api, rtol=1e-12)


def test_modes_json_is_machine_readable(tmp_path, capsys):
    assert main(["modes", "--config", "launcher", "-n", "6", "--json", "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["configuration"] == "launcher (lift-off)" and data["n_rigid"] == 0
    assert len(data["modes"]) == 6
    assert all(
        a["frequency_hz"] < b["frequency_hz"] for a, b in zip(data["modes"], data["modes"][1:])
    )


def test_vtu_reads_back_with_meshio(tmp_path):
    import meshio

    main(["modes", "--time", "60", "-n", "4", "--out", str(tmp_path)])
    mesh = meshio.read(tmp_path / "modes_flight_t60.vtu")
    assert {"mode_01", "mode_04"} <= set(mesh.point_data)
    assert mesh.point_data["mode_04"].shape[1] == 3


def test_bad_option_is_a_clear_error(tmp_path, capsys):
    assert main(["modes", "--config", "launcher", "--time", "10", "--out", str(tmp_path)]) == 2
    assert "time = 10.0" in capsys.readouterr().err


def test_console_script_entry_point_runs(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "loads.cli", "modes", "-n", "3", "--json", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    kinds = [m["kind"] for m in json.loads(proc.stdout)["modes"]]
    # -n counts elastic modes: three, after the free-free rigid pair
    assert kinds[:2] == ["rigid", "rigid"] and len(kinds) == 5 and "rigid" not in kinds[2:]

"""One vehicle written in SI, US-ft and US-in gives the same physics in every analysis.

The default vehicle's files are rewritten in each unit system by converting every key
and CSV column by the quantity kind the format declares for it
(:mod:`loads.vehicle.schema`); the analyses then run in those units, with every constant
they need (g, sea-level air, the reference wind, turbulence) from the vehicle's system.
Results must agree after conversion to SI: frequencies and dimensionless results
directly, masses, moments and forces through the unit factors. A wrong unit kind in the
schema, or an SI constant left in an analysis, breaks the agreement.

Tolerance 1e-7 relative to each result's scale: the computations are the same equations
scaled by exact factors, so only round-off separates them, amplified by the conditioning
of the eigenproblems (slosh and bending frequencies four decades apart) and of the
transient recurrences; 1e-7 leaves two orders of margin over the largest difference seen
(~1e-9).
"""

import json
from pathlib import Path

import numpy as np
import pytest

from loads.analyses.flight import flight_analysis
from loads.analyses.ground_wind import ground_wind_loads
from loads.analyses.modes import modes_analysis
from loads.analyses.release import launch_in_wind
from loads.analyses.shock import shock_analysis
from loads.analyses.thrust import release_study
from loads.cli import main
from loads.units import unit_system
from loads.vehicle import default_vehicle_path, load_vehicle
from tests.conftest import vehicle_in_units

RTOL = 1e-7


def write_in(system: str, folder: Path) -> Path:
    """The default vehicle's TOML and CSV rewritten in ``system``
    (:func:`tests.conftest.vehicle_in_units`)."""
    return vehicle_in_units(default_vehicle_path(), folder, system)


SYSTEMS = ("SI", "US-ft", "US-in")


@pytest.fixture(scope="module")
def vehicles(tmp_path_factory):
    return {s: load_vehicle(write_in(s, tmp_path_factory.mktemp(s))) for s in SYSTEMS}


def same(values: dict, what: str, kind: str | None = None):
    """``values[system]`` converted to SI agree with SI's to RTOL of their scale."""
    ref = np.asarray(values["SI"], float)
    for s in SYSTEMS[1:]:
        f = 1.0 if kind is None else unit_system(s).factor(kind)
        got = np.asarray(values[s], float) * f
        scale = np.max(np.abs(ref))
        err = np.max(np.abs(got - ref)) / scale
        assert err <= RTOL, f"{what} in {s}: {err:.2e} of the scale"


def test_the_files_really_are_in_other_units(vehicles):
    si, ft = vehicles["SI"], vehicles["US-ft"]
    assert ft.units.name == "US-ft" and vehicles["US-in"].units.length == "in"
    np.testing.assert_allclose(ft.table.stations[-1], 30.0 / 0.3048, rtol=1e-14)
    np.testing.assert_allclose(ft.gravity, 32.174048556, rtol=1e-10)
    assert si.table.stations[-1] == 30.0


@pytest.mark.parametrize("config, t", [("launcher", 0.0), ("flight", 0.0), ("flight", 60.0)])
def test_modes_and_mass_properties(vehicles, config, t):
    res = {s: modes_analysis(v, config=config, time=t) for s, v in vehicles.items()}
    n_rigid = res["SI"].modes.n_rigid
    same({s: r.modes.frequency[n_rigid:] for s, r in res.items()}, "frequencies")
    props = {s: r.configuration.model.mass_properties() for s, r in res.items()}
    same({s: p.mass for s, p in props.items()}, "mass", "mass")
    same({s: p.cg for s, p in props.items()}, "cg", "length")
    same({s: p.pitch_inertia for s, p in props.items()}, "inertia", "inertia")
    same({s: r.configuration.axial_acceleration for s, r in res.items()}, "a_x",
         "acceleration")


def test_ground_winds(vehicles):
    res = {s: ground_wind_loads(v) for s, v in vehicles.items()}
    for field in ("steady_drag", "oscillatory_drag", "oscillatory_lift", "resultant"):
        same({s: [getattr(x, field) for x in r.table()] for s, r in res.items()}, field,
             "moment")
    same({s: r.reference_speed for s, r in res.items()}, "wind speed", "velocity")


def test_release(vehicles):
    res = {s: launch_in_wind(v, n_modes=8, constrained_modes=2) for s, v in vehicles.items()}
    keys = [k for k in res["SI"].envelope_table()[0] if k != "station"]
    for k in keys:
        same({s: [row[k] for row in r.envelope_table()] for s, r in res.items()}, k, "moment")
    same({s: r.dt for s, r in res.items()}, "time step")


# the coarse step aliases the highest axial modes (warned), the same way in every system
@pytest.mark.filterwarnings("ignore::fem.CoarseStepWarning")
def test_thrust_build_up(vehicles):
    # a coarse output step and a short run: the comparison holds at any step
    res = {s: release_study(v, dt=5e-4, post_release=1.0) for s, v in vehicles.items()}
    for case in "ABCD":
        same({s: [x.max_compression[case] for x in r.rows()] for s, r in res.items()},
             f"case {case}", "force")


def test_shock(vehicles):
    res = {s: shock_analysis(v) for s, v in vehicles.items()}
    same({s: [x.exact for x in r.station_rows()] for s, r in res.items()}, "exact", "moment")
    same({s: [x.estimates["cqc"] for x in r.station_rows()] for s, r in res.items()}, "cqc",
         "moment")
    same({s: r.record.acceleration for s, r in res.items()}, "record", "acceleration")


def test_flight(vehicles):
    res = {s: flight_analysis(v, n_modes=5) for s, v in vehicles.items()}
    same({s: [[p.s.real, p.s.imag] for p in r.stability.poles] for s, r in res.items()},
         "closed-loop poles")
    same({s: r.gust.peak_moment()[:, 0] for s, r in res.items()}, "gust moments", "moment")
    same({s: r.random.rms_moment[:, 0] for s, r in res.items()}, "rms moments", "moment")
    same({s: r.model.normal_force for s, r in res.items()}, "N_alpha", "force")


def test_outputs_name_the_users_units(vehicles, tmp_path, capsys):
    path = vehicles["US-ft"].source.path
    assert main(["ground-wind", "--vehicle", str(path), "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "lbf ft" in text and "ft/s" in text and "N m" not in text
    head = (tmp_path / "ground_wind_moments.csv").read_text().splitlines()[0]
    assert "station_ft" in head and "resultant_lbf_ft" in head
    assert main(["modes", "--vehicle", str(vehicles["US-in"].source.path), "--json",
                 "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["units"]["mass"] == "lbf s^2/in" and data["units"]["length"] == "in"

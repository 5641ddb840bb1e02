"""Result tables convert to pandas DataFrames with the same numbers and their units."""

import numpy as np
import pytest

from loads.analyses.ground_wind import ground_wind_loads
from loads.analyses.modes import modes_analysis
from loads.analyses.release import launch_in_wind
from loads.campaign import Campaign, envelopes, grid, run_campaign
from loads.vehicle import default_vehicle

pd = pytest.importorskip("pandas")


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


def test_modes_frame(vehicle):
    r = modes_analysis(vehicle, config="launcher", n_modes=6)
    f = r.to_frame()
    assert isinstance(f, pd.DataFrame) and len(f) == 6
    np.testing.assert_array_equal(f["frequency_hz"], [x.frequency_hz for x in r.rows()])
    assert f.attrs["units"]["effective_mass"] == "kg"


def test_ground_wind_frame(vehicle):
    gw = ground_wind_loads(vehicle, n_modes=8)
    f = gw.to_frame()
    np.testing.assert_array_equal(f["resultant"], [x.resultant for x in gw.table()])
    assert f.attrs["units"]["resultant"] == "N m" and f.attrs["units"]["station"] == "m"


def test_release_frame_has_one_column_per_start_damping_and_mode_count(vehicle):
    st = launch_in_wind(vehicle, n_modes=4, constrained_modes=1, duration=0.1)
    f = st.to_frame()
    rows = st.envelope_table()
    key = "steady wind, zeta=0.02"
    np.testing.assert_array_equal(f[f"{key}, N=4"], [r[key][3] for r in rows])
    assert len(f) == len(rows) and f.attrs["units"][f"{key}, N=1"] == "N m"


def test_campaign_frames(vehicle, tmp_path):
    c = Campaign("m", tuple(grid("modes", "n{n_modes}", config="launcher", n_modes=[2, 3])),
                 vehicle)
    res = run_campaign(c, tmp_path, progress=False)
    f = res.to_frame()
    assert list(f["case"]) == ["n2", "n3"] and list(f["n_modes"]) == [2, 3]
    assert f.loc[1, "f3_Hz"] == res.records[1].output.scalar("f3_Hz")
    r = run_campaign(Campaign("r", tuple(grid("ground-wind", "gw{speed}", speed=[10.0, 20.0],
                                              n_modes=6)), vehicle), tmp_path / "r",
                     progress=False)
    e = envelopes(r.entries())["ground_wind_resultant_moment"]
    ef = e.to_frame()
    np.testing.assert_array_equal(ef["maximum"], e.maximum)
    assert set(ef["max_case"]) <= {"gw10.0", "gw20.0"}


# --- every table-like result has a frame (issue 16, item 7) -------------------------

def _table_classes():
    """Public classes of the packages with a table (``table``, ``rows``, ``to_csv``);
    fem.peaks.OutputMap's ``rows`` is a slice of a linear map, not a table."""
    from fem.peaks import OutputMap
    from tests.conftest import public_classes

    return [c for c in public_classes() if c is not OutputMap
            and any(hasattr(c, a) for a in ("table", "rows", "to_csv"))]


def test_every_table_like_result_has_to_frame():
    missing = [f"{c.__module__}.{c.__name__}" for c in _table_classes()
               if not callable(getattr(c, "to_frame", None))]
    assert not missing, missing


def test_mode_tables_and_correlations_frame_their_rows(vehicle):
    from beams import track_modes

    cfgs = [vehicle.configuration("flight", t) for t in (0.0, 60.0)]
    a, b = (c.modes(4) for c in cfgs)
    f = a.to_frame()
    assert list(f["mode"]) == list(range(1, a.n + 1)) and f.attrs["units"]["frequency_hz"] == "Hz"
    np.testing.assert_array_equal(f["frequency_hz"], a.frequency)
    assert [t if isinstance(t, str) else None for t in f["tank"]] == list(a.tank)
    x = a.cross_orthogonality(b, cfgs[0].model, cfgs[1].model)
    assert x.to_frame().to_dict("records") == x.table()
    tracks = track_modes([a, b], [c.model for c in cfgs], [0.0, 60.0])
    assert len(tracks.to_frame()) == len(tracks.table())


def test_shock_spectrum_thrust_transient_and_statistics_frames():
    from loads.campaign.statistics import output_statistics
    from loads.response.shock_spectra import srs
    from spring_mass.chain import Chain
    from spring_mass.thrust import Release, ThrustCurve
    from spring_mass.transient import simulate

    s = srs(np.sin(np.linspace(0.0, 20.0, 400)), 200.0, [5.0, 10.0, 20.0])
    fs = s.to_frame()
    np.testing.assert_array_equal(fs["maximax"], s.maximax)
    chain = Chain.build([("f", 0.0, 300.0), ("a", 1.0, 700.0)], [("f", "a", 1e6)],
                        base="a", launcher_stiffness=1e8, thrust_node="a", gravity=0.0)
    curve = ThrustCurve(np.array([0.0, 0.05]), np.array([0.0, 5e4]))
    tr = simulate(chain, curve, Release(time=0.0), duration=0.2, dt=1e-3)
    ft = tr.to_frame()
    assert len(ft) == tr.t.size and ft.attrs["units"]["t"] == "s"
    np.testing.assert_array_equal(ft[f"P[{tr.spring_names[0]}]"], tr.spring_load[:, 0])
    np.testing.assert_array_equal(ft["launcher_force"], tr.launcher_force)
    v = np.arange(12.0).reshape(4, 3)
    st = output_statistics("m", "moment", np.arange(3.0), v, ("a", "b", "c", "d"), unit="N m")
    fo = st.to_frame()
    np.testing.assert_array_equal(fo["maximum"], [9.0, 10.0, 11.0])
    assert fo.attrs["units"]["mean"] == "N m" and "station" not in fo.attrs["units"]

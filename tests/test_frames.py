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

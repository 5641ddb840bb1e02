"""Ground-wind loads on the default vehicle: projections, combination, CLI."""

import json

import numpy as np
import pytest

from beams import element
from beams.assembly import assemble_model
from fem.errors import InputError
from loads.analyses.ground_wind import analyse, ground_wind_loads
from loads.cli import main
from loads.environment.spectra import StrouhalSpectrum
from loads.environment.wind import WindProfile, wind_loading
from loads.response.random_response import modal_load
from loads.units import SI
from loads.vehicle import default_vehicle

SEED_WIND_SPEED = SI.seed_wind_speed  # 60 mph, seed 001 Fig. 17
SEED_WIND = WindProfile.uniform(SEED_WIND_SPEED)
OPEN_TERRAIN = WindProfile(speed=SEED_WIND_SPEED, reference_height=10.0, exponent=1 / 7)


@pytest.fixture(scope="module")
def setup():
    v = default_vehicle()
    cfg = v.configuration("launcher")
    modes = cfg.modes(12)
    res = analyse(cfg, modes, v.launcher.base, v.launcher.height, SEED_WIND, SI)
    return v, cfg, modes, res


def test_projection_equals_left_vectors_times_consistent_load(setup):
    _, cfg, modes, res = setup
    asm = assemble_model(cfg.model, (cfg.thrust_station,))
    assert np.allclose(asm.mesh.x, modes.x, rtol=0, atol=1e-12)
    q = np.interp(asm.mesh.x, res.wind.x, res.wind.pressure_width)
    f_el = element.consistent_load(q[:-1], q[1:], asm.mesh.length, asm.phi)
    F = np.zeros(asm.n_dof)
    np.add.at(F, asm.mesh.element_dofs, f_el)
    W = modes.left_vectors.T @ F
    # same integrand, same Gauss rule, summed in another order: round-off only
    assert np.allclose(res.load.modal_force, W, rtol=1e-12, atol=1e-12 * np.abs(W).max())


def test_steady_drag_through_the_modes_matches_the_static_solve(setup):
    # static = omega -> 0 limit of the modal sum: sum_n m_n W_n / w_n^2 (mode displacement);
    # 12 modes leave 5e-4 of truncation at the base (measured; 30 modes: 7e-5)
    _, _, modes, res = setup
    m = (modes.moment[-1, 1] * res.load.modal_force / modes.omega**2).sum() * 0.55
    assert m == pytest.approx(res.steady.moment[-1, 1], rel=2e-3)


def test_long_correlation_length_tends_to_full_correlation(setup):
    v, cfg, modes, res = setup
    G = res.load.matrix
    long = modal_load(modes, cfg.model, res.wind.x, res.wind.pressure_width, 3e4,
                      cfg.thrust_station).matrix
    # rho = exp(-dx / lambda) = 1 - dx / lambda: 30 m / 3e4 m -> 1e-3 relative
    assert np.allclose(long, G, rtol=0, atol=2e-3 * np.abs(G).max())
    short = ground_wind_loads(v, correlation_diameters=1.0).load.matrix
    # a one-diameter correlation cuts the generalized force of the first bending mode
    # (index 4, 0.99 Hz; measured 0.26), but raises that of bending mode 2 (index 5,
    # whose fully correlated force nearly cancels; measured 26x): partial correlation
    # is not conservative for every mode
    assert short[4, 4] < 0.5 * G[4, 4]
    assert short[5, 5] > 2.0 * G[5, 5]


def test_resultant_is_seed_eq_46(setup):
    _, _, _, res = setup
    e = (-1, 1)
    expect = np.hypot(abs(res.steady.moment[e]) + 3 * np.sqrt(res.drag.moment[e]),
                      3 * np.sqrt(res.lift.moment[e]))
    assert res.resultant[e] == pytest.approx(expect, rel=1e-14)
    row = res.table()[0]
    assert row.station == 30.0 and row.distance_from_base == 0.0
    assert row.resultant == pytest.approx(res.resultant[e], rel=1e-14)


def test_plane_moment_projects_the_eq_46_parts_and_never_exceeds_the_resultant(setup):
    _, _, _, res = setup
    along = np.abs(res.steady.moment) + res.drag_peak
    assert np.array_equal(res.plane_moment(0.0), along)
    # cos(pi/2) is 6e-17 in floating point, not 0: an absolute round-off of the drag part
    assert np.allclose(res.plane_moment(90.0), res.lift_peak, rtol=1e-15,
                       atol=1e-15 * along.max())
    assert np.allclose(res.plane_moment(-30.0), res.plane_moment(30.0), rtol=1e-15)
    # |D cos a| + |L sin a| <= hypot(D, L), with equality at tan a = L / D (per section)
    az = np.linspace(0.0, 90.0, 181)
    worst = np.max([res.plane_moment(a) for a in az], axis=0)
    assert np.all(worst <= res.resultant * (1 + 1e-14))
    e = (-1, 1)
    best = np.degrees(np.arctan2(res.lift_peak[e], along[e]))
    assert res.plane_moment(best)[e] == pytest.approx(res.resultant[e], rel=1e-14)
    with pytest.raises(InputError, match="azimuth"):
        res.plane_moment(float("nan"))


def test_lift_scales_with_the_mean_square_coefficient(setup):
    v, cfg, modes, res = setup
    r2 = analyse(cfg, modes, v.launcher.base, v.launcher.height, SEED_WIND, SI,
                 lift=StrouhalSpectrum(rms=0.2))
    # linear response: mean square proportional to C_L rms^2 (0.2 / 0.1)^2 = 4
    assert np.allclose(r2.lift.moment, 4 * res.lift.moment, rtol=1e-12, atol=0)


def test_exposure_time_peak_factor(setup):
    v, cfg, modes, res = setup
    r = analyse(cfg, modes, v.launcher.base, v.launcher.height, SEED_WIND, SI,
                exposure_time=600.0)
    k = r.lift_factor[-1, 1]
    nu_t = res.lift.moment_rate()[-1, 1] * 600.0
    a = np.sqrt(2 * np.log(nu_t))
    assert k == pytest.approx(a + 0.5772156649 / a, rel=1e-9)
    assert 3.0 < k < 5.0


def test_bad_ground_wind_input():
    v = default_vehicle()
    with pytest.raises(InputError, match="ground-wind option speed = 0.0"):
        ground_wind_loads(v, speed=0.0)
    with pytest.raises(InputError, match="ground-wind option speeed = 10.0: unknown; did "
                                         "you mean 'speed'"):
        ground_wind_loads(v, speeed=10.0)
    with pytest.raises(InputError, match="zeta"):
        ground_wind_loads(v, zeta=0.0, method="miles")
    with pytest.raises(InputError, match="correlation"):
        ground_wind_loads(v, correlation_diameters=0.01)  # shorter than an element


def test_cli_ground_wind(tmp_path, capsys):
    assert main(["ground-wind", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "ground-wind loads" in text
    for name in ("ground_wind_moments.csv", "ground_wind_deflection.csv",
                 "ground_wind_speed_sweep.csv",
                 "ground_wind_moments.png", "ground_wind_psd.png"):
        assert (tmp_path / name).exists()
    assert main(["ground-wind", "--out", str(tmp_path), "--json", "--method", "miles"]) == 0
    data = json.loads(capsys.readouterr().out)
    base = data["table"][0]
    api = ground_wind_loads(default_vehicle(), speed=SEED_WIND_SPEED, method="miles"
                            ).table()[0]
    assert base["station"] == 30.0
    for key in ("steady_drag", "oscillatory_drag", "oscillatory_lift", "resultant"):
        assert base[key] == pytest.approx(getattr(api, key), rel=1e-12)
    assert main(["ground-wind", "--out", str(tmp_path), "--speed", "0"]) == 2
    # a power law at 1/7 with its reference height: the nose (30 m up) sees more wind
    assert main(["ground-wind", "--out", str(tmp_path), "--json", "--exponent", "0.142857",
                 "--reference-height", "10"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["table"][0]["steady_drag"] > base["steady_drag"]


def test_miles_is_seed_eq_43_term_by_term(setup):
    # seed eq. 43 with M_n = 1: u^2(x) = d C_L^2 / (8 U) sum_n W_n^2 phi_n(x)^2 F(S_n) /
    # (zeta_n w_n^3), S_n = f_n d / U -- written out from the modes, no library call
    v, cfg, modes, _ = setup
    r = analyse(cfg, modes, v.launcher.base, v.launcher.height, SEED_WIND, SI, method="miles")
    lift = StrouhalSpectrum.lift()
    U, d = SEED_WIND_SPEED, 3.0
    W = r.load.modal_force
    F = lift.normalized(modes.frequency * d / U)
    nose = d * lift.rms**2 / (8 * U) * np.sum(
        W**2 * modes.deflection[0] ** 2 * F / (0.01 * modes.omega**3))
    assert r.lift.deflection[0] == pytest.approx(nose, rel=1e-12)


def test_random_response_refuses_unnormalized_modes(setup):
    v, cfg, modes, _ = setup
    with pytest.raises(InputError, match="normalization"):
        analyse(cfg, modes.normalized("tip"), v.launcher.base, v.launcher.height, SEED_WIND, SI)


@pytest.mark.parametrize("stations", [[0.0], [0.0, 5.0, 5.0], [-1.0, 10.0], [0.0, 31.0]])
def test_wind_loading_bad_sample_stations_name_the_field(stations):
    model = default_vehicle().configuration("launcher").model
    with pytest.raises(InputError, match="stations"):
        wind_loading(model, OPEN_TERRAIN, 30.0, 3.0, 0.55, 1.225, stations=stations)


def test_wind_loading_at_given_stations_matches_the_default_sampling_on_its_nodes():
    model = default_vehicle().configuration("launcher").model
    own = wind_loading(model, OPEN_TERRAIN, 30.0, 3.0, 0.55, 1.225)
    given = wind_loading(model, OPEN_TERRAIN, 30.0, 3.0, 0.55, 1.225, stations=own.x[::2])
    np.testing.assert_array_equal(given.drag, own.drag[::2])


# --- a launcher with several supports ----------------------------------------------


@pytest.fixture(scope="module")
def rail():
    """The default vehicle on two shoes, the forward one taking the axial load, so that
    the axial reaction station (launcher.x = 12) is not the wind datum (launcher.base =
    30, the aft-most support); an open-terrain power law, where the datum matters."""
    from dataclasses import replace

    from loads.vehicle.model import Launcher, Support

    launcher = Launcher((Support(12.0, lateral=2.0e8, axial=1.76e9, name="forward shoe"),
                         Support(30.0, lateral=1.0e9, name="aft shoe")), height=3.0)
    v = replace(default_vehicle(), launcher=launcher)
    return v, ground_wind_loads(v, exponent=1 / 7, reference_height=10.0)


def test_rail_wind_datum_is_the_aft_most_support(rail):
    v, res = rail
    assert v.launcher.x == 12.0 and v.launcher.base == res.base_station == 30.0
    # z = h + (x_base - x): 3 m at the aft shoe, 33 m at the nose
    assert np.interp(30.0, res.wind.x, res.wind.height) == pytest.approx(3.0, rel=1e-14)
    assert res.wind.height[0] == pytest.approx(33.0, rel=1e-14)
    assert res.wind.speed[0] == pytest.approx(SEED_WIND_SPEED * 3.3 ** (1 / 7), rel=1e-12)


def test_rail_shoes_carry_the_whole_drag(rail):
    """Both shoes are springs of the launcher model: their reactions k u sum to the
    total drag (gravity's geometric stiffness has no lateral resultant, and the
    consistent load of the linear samples is the trapezoidal total: round-off)."""
    v, res = rail
    x = res.modes.x
    u = res.steady.deflection
    react = sum(s.lateral * u[int(np.argmin(np.abs(x - s.x)))] for s in v.launcher.supports)
    assert react == pytest.approx(res.wind.total_drag(), rel=1e-9)
    assert res.modes.n_rigid == 0


def test_rail_moments_are_reported_at_each_support(rail, tmp_path):
    """One row per support, base first, named; the default table includes the forward
    shoe's station (not a bay boundary); the speed sweep's base moment is the row of
    the aft-most support; the report tables the supports and says where the base is."""
    from loads.analyses.ground_wind import resultant_vs_speed
    from loads.report.ground_wind import ground_wind_output

    v, res = rail
    rows = res.support_table()
    assert [r.station for r in rows] == [30.0, 12.0]
    assert res.support_names == ("forward shoe", "aft shoe")
    assert rows[1].distance_from_base == 18.0
    assert 12.0 in [r.station for r in res.table()]
    # the overhang's root carries the larger steady moment on this rail
    assert rows[1].steady_drag > rows[0].steady_drag > 0
    sweep = resultant_vs_speed(v, np.array([SEED_WIND_SPEED]), res.options, modes=res.modes)
    assert sweep.resultant[0] == pytest.approx(rows[0].resultant, rel=1e-12)
    out = ground_wind_output(res, sweep, "rail", tmp_path)
    assert "at each support" in out.tables[1].caption
    assert [r[0] for r in out.tables[1].rows] == ["aft shoe", "forward shoe"]
    assert any("aft-most support, x = 30" in n for n in out.notes)
    assert [s["name"] for s in out.data["supports"]] == ["aft shoe", "forward shoe"]

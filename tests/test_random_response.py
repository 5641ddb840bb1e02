"""Random response: closed forms, method convergence, Monte-Carlo, peak factors, in-flight
gust, bad input."""

import numpy as np
import pytest
from scipy.integrate import quad

from fem.errors import InputError
from loads.environment.aerodynamics import normal_force_slope, outer_diameter
from loads.environment.flight_condition import FlightCondition
from loads.environment.spectra import GustSpectrum, StrouhalSpectrum, white_noise
from loads.response.open_loop_gust import open_loop_gust
from loads.response.random_response import (
    InputPSD,
    frequency_grid,
    lagged_covariance,
    modal_covariance,
    peak_factor,
    quadrature_projection,
    response_psd,
    upcrossing_rate,
)
from loads.vehicle import default_vehicle
from validation.cases.ground_winds import (
    miles_error_single,
    monte_carlo,
    two_mode_white,
)

MAX_Q = FlightCondition(60.0, 350.0, 0.44, "max q")  # the default vehicle's
DRYDEN = GustSpectrum("dryden", 3.0, 533.4)  # MIL-F-8785C at altitude, sigma 3 m/s


@pytest.mark.parametrize("zeta", [0.002, 0.01, 0.05, 0.3])
@pytest.mark.parametrize("method", ["full", "diagonal", "miles"])
def test_white_noise_single_mode_is_exact(zeta, method):
    # q'' + 2 zeta w q' + w^2 q = W T(t), T white with one-sided PSD P (rad/s):
    # E[q^2] = W^2 pi P / (4 zeta w^3) (seed eq. 42 with M_n = 1, i.e. the issue's
    # pi w_n P / (4 zeta) times the static flexibility squared 1 / w_n^4). Exact for all
    # three methods; the tolerance is the grid's quadrature error (measured < 1e-12).
    w, W, P = 2 * np.pi * 0.7, 3.0, 0.25
    c = modal_covariance(np.array([w]), np.array([zeta]), np.array([[W * W]]),
                         white_noise(P), method)
    assert c.c0[0, 0] == pytest.approx(W * W * np.pi * P / (4 * zeta * w**3), rel=1e-10)
    # velocity: int omega^2 |H|^2 = pi / (4 zeta w) -> m2 = w^2 m0
    assert c.c2[0, 0] == pytest.approx(w**2 * c.c0[0, 0], rel=1e-10)


@pytest.mark.parametrize("sep", [0.02, 0.1, 0.5])
def test_two_modes_white_noise_cross_term_matches_cqc(sep):
    # Der Kiureghian's white-noise correlation is exact; quadrature tolerance 1e-9
    full, miles, exact = two_mode_white(0.02, sep)
    assert full == pytest.approx(exact, rel=1e-9)
    assert miles != pytest.approx(full, rel=1e-3)  # the cross term is really there


def test_miles_converges_to_full_as_damping_falls():
    zetas = np.array([0.04, 0.02, 0.01, 0.005])
    err = miles_error_single(zetas)
    assert np.all(np.diff(err) < 0)
    slope = np.polyfit(np.log(zetas), np.log(err), 1)[0]
    assert 0.9 < slope < 1.1  # O(zeta) frozen-P error (measured 1.004)


def test_miles_cross_term_error_falls_as_modes_separate():
    err = [abs(m / f - 1) for f, m, _ in (two_mode_white(0.01, s) for s in
                                          (0.05, 0.1, 0.2, 0.4, 0.8))]
    assert np.all(np.diff(err) < 0)
    assert err[-1] < 1e-3 and err[0] > 0.1


def test_full_integration_against_monte_carlo():
    # Periodic Gaussian sample of the PSD, exact modal solver; tolerance: 4 standard
    # errors of the one-record estimate (its variance sum g_k^2 is exact for the periodic
    # sample), so a false failure has probability ~6e-5 per response; the seed is fixed.
    mc = monte_carlo(4000.0, 0.01, seed=7)
    assert np.all(np.abs(mc.estimate - mc.full) < 4 * mc.std_error)
    # deterministic part: the exact modal solver vs the exact periodic response of the
    # same record; linear interpolation of the samples loses (omega dt)^2 / 6 of the
    # power, 4e-3 at the 2.5 Hz mode (measured 8e-4)
    assert np.allclose(mc.estimate, mc.periodic, rtol=4e-3, atol=0)
    # the test can fail: the diagonal approximation is off by >> 4 standard errors here
    assert np.any(np.abs(mc.diagonal - mc.estimate) > 4 * mc.std_error)


def test_full_diagonal_agree_for_one_mode_and_grid_resolves_peak():
    psd = StrouhalSpectrum().psd(20.0, 3.0)
    w, z = np.array([2 * np.pi * 1.8]), np.array([0.005])
    a = modal_covariance(w, z, np.eye(1), psd, "full").c0
    b = modal_covariance(w, z, np.eye(1), psd, "diagonal").c0
    assert a[0, 0] == pytest.approx(b[0, 0], rel=1e-13)
    # doubling the Gauss order changes nothing: the grid is converged (rel 1e-9)
    fine = modal_covariance(w, z, np.eye(1), psd, "full",
                            grid=frequency_grid(w, z, psd.features, order=16)).c0
    assert fine[0, 0] == pytest.approx(a[0, 0], rel=1e-9)


def test_response_psd_integrates_to_the_mean_square():
    psd = StrouhalSpectrum(rms=1, strouhal=0.3, bandwidth=0.3).psd(10.6, 3.0)
    w, z = 2 * np.pi * np.array([1.0, 1.12, 2.5]), np.full(3, 0.04)
    W = np.array([1.0, -0.8, 0.5])
    G, R = np.outer(W, W), np.array([[1.0, -1.0, 0.5]])
    nodes, weights = frequency_grid(w, z, psd.features)
    s = response_psd(nodes, w, z, G, psd, R)[:, 0]
    ms = modal_covariance(w, z, G, psd, "full").mean_square(R)[0]
    assert weights @ s == pytest.approx(ms[0], rel=1e-12)  # same quadrature, two routes


def test_peak_factors_match_tabulated_values():
    # REFERENCES.md [checked]: nu T = 1e3 gives 3.72 (Rice) and 3.87 (Davenport)
    assert peak_factor(10.0, 100.0, "rice") == pytest.approx(3.717, abs=5e-4)
    assert peak_factor(10.0, 100.0) == pytest.approx(3.872, abs=5e-4)
    assert upcrossing_rate(np.array([4.0]), np.array([4.0 * 25.0]))[0] == pytest.approx(
        5.0 / (2 * np.pi))


def test_bad_inputs():
    w = np.array([5.0])
    G = np.eye(1)
    with pytest.raises(InputError, match="zeta"):
        modal_covariance(w, np.array([0.0]), G, white_noise(1.0), "miles")
    with pytest.raises(InputError, match="zeta"):
        modal_covariance(w, np.array([0.0]), G, white_noise(1.0), "full")
    with pytest.raises(InputError, match="method"):
        modal_covariance(w, np.array([0.01]), G, white_noise(1.0), "exact")
    negative = InputPSD(lambda x: -np.ones_like(x), (), 1.0, "negative")
    with pytest.raises(InputError, match="PSD"):
        modal_covariance(w, np.array([0.01]), G, negative, "full")
    with pytest.raises(InputError, match="omega_n"):
        modal_covariance(np.array([0.0]), np.array([0.01]), G, white_noise(1.0))
    with pytest.raises(InputError, match="load"):
        modal_covariance(w, np.array([0.01]), np.eye(2), white_noise(1.0))
    with pytest.raises(InputError):
        white_noise(-1.0)
    with pytest.raises(InputError, match="exposure"):
        peak_factor(1.0, 0.0)
    with pytest.raises(InputError):
        peak_factor(1.0, 1.0)  # nu T = 1 < e: asymptotic formula invalid


# --- in-flight gust ---------------------------------------------------------------------

@pytest.fixture(scope="module")
def flight():
    cfg = default_vehicle().configuration("flight", 60.0)
    return cfg, cfg.modes(6)


def test_slender_body_normal_force_sums_to_2_q_s_max(flight):
    cfg, _ = flight
    q = 2.7e4
    st = np.asarray(cfg.model.stations)
    breaks = np.concatenate([[0.0], 0.5 * (st[:-1] + st[1:])])
    total = quad(lambda x: normal_force_slope(cfg.model, np.array([x]), q)[0], 0, st[-1],
                 points=breaks, limit=200)[0]
    s_max = np.pi * np.max(cfg.model.diameter) ** 2 / 4
    assert total == pytest.approx(2 * q * s_max, rel=1e-10)  # C_N_alpha = 2 on S_max
    assert outer_diameter(cfg.model, np.array([0.0]))[0] == 0.0
    assert normal_force_slope(cfg.model, np.array([20.0]), q)[0] == 0.0  # cylinder


def test_gust_without_lag_is_the_fully_correlated_double_sum(flight):
    cfg, modes = flight
    cond, g = MAX_Q, DRYDEN
    r = open_loop_gust(cfg.model, modes, cfg.thrust_station, cond, g, 0.01, penetration=False)
    xq, _, B = quadrature_projection(modes, cfg.model, cfg.thrust_station)
    W = (B * normal_force_slope(cfg.model, xq, cond.dynamic_pressure)).sum(axis=1)[2:]
    ref = modal_covariance(modes.omega[2:], np.full(W.size, 0.01), np.outer(W, W),
                           g.angle_of_attack(cond.velocity), "full")
    assert np.allclose(r.covariance.c0, ref.c0, rtol=1e-12, atol=1e-12 * np.abs(ref.c0).max())
    # the Gauss rule integrates the stepwise n_alpha to 1e-3 (steps inside elements)
    assert r.normal_force_total == pytest.approx(2 * cond.dynamic_pressure * np.pi * 9 / 4,
                                                 rel=1e-3)
    # free ends carry no moment; response is linear in sigma
    assert r.rms_moment[0, 0] < 1e-8 * r.rms_moment.max()
    r2 = open_loop_gust(cfg.model, modes, cfg.thrust_station, cond,
                        GustSpectrum("dryden", 6.0, 533.4), 0.01, penetration=False)
    assert np.allclose(r2.rms_moment, 2 * r.rms_moment, rtol=1e-12, atol=0)


def test_lag_of_a_single_point_force_changes_nothing():
    # one point: |W e^{-i omega x / V}|^2 = |W|^2, so the lag must drop out exactly
    w, z = 2 * np.pi * np.array([1.0, 3.0]), np.full(2, 0.02)
    forces = np.array([[0.0, 2.0, 0.0], [0.0, -1.0, 0.0]])
    x = np.array([1.0, 7.0, 20.0])
    psd = GustSpectrum("dryden", 1.0, 533.4).angle_of_attack(100.0)
    a = lagged_covariance(w, z, forces, x, 100.0, psd, penetration=True).c0
    b = lagged_covariance(w, z, forces, x, 100.0, psd, penetration=False).c0
    assert np.allclose(a, b, rtol=1e-12, atol=0)
    # two unit forces tau apart on one mode under white noise P: exactly
    # C = 2 s^2 (1 + R(tau) / s^2), with the SDOF autocorrelation
    # R(tau) / s^2 = e^{-zeta w tau} (cos w_d tau + zeta / sqrt(1 - zeta^2) sin w_d tau),
    # s^2 = pi P / (4 zeta w^3). Tolerance 1e-5 (measured 1.6e-6): the mapped tail above
    # 10 w (7e-6 of the total here) carries the oscillating cos(omega tau) factor, which
    # its 8 Gauss points integrate only roughly
    w1, z1, tau, V = np.array([2 * np.pi]), np.array([0.02]), 0.23, 100.0
    a2 = lagged_covariance(w1, z1, np.array([[1.0, 1.0]]), np.array([0.0, tau * V]), V,
                           white_noise(0.5), penetration=True).c0[0, 0]
    s2 = np.pi * 0.5 / (4 * z1[0] * w1[0] ** 3)
    wd = w1[0] * np.sqrt(1 - z1[0] ** 2)
    rho = np.exp(-z1[0] * w1[0] * tau) * (np.cos(wd * tau) + z1[0] / np.sqrt(1 - z1[0] ** 2)
                                          * np.sin(wd * tau))
    assert a2 == pytest.approx(2 * s2 * (1 + rho), rel=1e-5)


def test_bad_gust_input(flight):
    cfg, modes = flight
    with pytest.raises(InputError, match="velocity"):
        FlightCondition(60.0, 0.0, 0.44)
    with pytest.raises(InputError, match="zeta"):
        open_loop_gust(cfg.model, modes, cfg.thrust_station, MAX_Q, DRYDEN, zeta=0.0)

"""Input spectra: Strouhal normalization, gust PSD areas and conversions, bad input."""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import gamma

from fem.errors import InputError
from loads.environment.spectra import (
    KARMAN_A,
    GustSpectrum,
    StrouhalSpectrum,
    reynolds_number,
    shedding_frequency,
)


@pytest.mark.parametrize("b", [0.1, 0.2, 0.3, 1.0])
def test_strouhal_shape_has_unit_area(b):
    # the Gaussian is renormalized on S >= 0, so the area is 1 to quadrature accuracy
    # (quad's default 1.5e-8 relative) even for the wide B = 1 band truncated at S = 0
    s = StrouhalSpectrum(bandwidth=b)
    area = quad(s.normalized, 0, 20 * s.strouhal, points=[s.strouhal], limit=200)[0]
    assert area == pytest.approx(1.0, rel=1e-8)


def test_strouhal_peak_value_is_the_vickery_basu_form():
    # F(S0) = 1 / (sqrt(pi) B S0) up to the erf renormalization (1 - 8e-13 at B = 0.2)
    s = StrouhalSpectrum(strouhal=0.27, bandwidth=0.2)
    assert s.normalized(np.array([0.27]))[0] == pytest.approx(
        1 / (np.sqrt(np.pi) * 0.2 * 0.27), rel=1e-11)


def test_coefficient_psd_integrates_to_the_mean_square():
    # seed eq. 29-30: int_0^inf P(omega) d omega = C_rms^2 at any speed and diameter
    s = StrouhalSpectrum(rms=0.13)
    for u, d in ((26.8, 3.0), (5.0, 1.0)):
        p = s.psd(u, d)
        c = p.features[0][0]
        assert c == pytest.approx(2 * np.pi * 0.27 * u / d, rel=1e-14)  # omega_s
        area = quad(p, 0, 10 * c, points=[c], limit=200)[0]
        assert area == pytest.approx(0.13**2, rel=1e-8)


def test_table_is_rescaled_to_unit_area():
    s = StrouhalSpectrum(table_s=(0.0, 0.1, 0.3, 0.5), table_f=(0.0, 2.0, 2.0, 0.0))
    # trapezoid area of the raw table: 0.1 + 0.4 + 0.2 = 0.7; linear interpolant exact
    assert quad(s.normalized, 0, 0.5, points=[0.1, 0.3])[0] == pytest.approx(1.0, rel=1e-12)
    assert s.normalized(np.array([0.2]))[0] == pytest.approx(2.0 / 0.7, rel=1e-14)


def test_drag_band_sits_at_twice_the_shedding_frequency():
    assert StrouhalSpectrum.drag().strouhal == pytest.approx(2 * StrouhalSpectrum.lift().strouhal)


def test_default_vehicle_reynolds_number_is_above_roshko_transition():
    # 3 m at 26.8 m/s in sea-level air: Re ~ 5.5e6 > 3.5e6 (Roshko 1961: S = 0.27 there),
    # the same in every unit system
    from loads.units import unit_system

    for name, L in (("SI", 1.0), ("US-ft", 0.3048), ("US-in", 0.0254)):
        u = unit_system(name)
        re = reynolds_number(26.8224 / L, 3.0 / L, u.air_kinematic_viscosity)
        assert re == pytest.approx(26.8224 * 3.0 / 1.46e-5, rel=1e-12) and re > 3.5e6
    assert shedding_frequency(0.27, 26.8224, 3.0) == pytest.approx(0.27 * 26.8224 / 3.0)


@pytest.mark.parametrize("kind", ["dryden", "von_karman"])
@pytest.mark.parametrize("component", ["transverse", "longitudinal"])
def test_gust_spectra_integrate_to_sigma_squared(kind, component):
    g = GustSpectrum(kind, sigma=2.0, scale_length=500.0, component=component)
    # substitution Omega = tan(t) / L maps [0, inf) onto [0, pi/2) with a smooth integrand
    f = lambda t: g.spatial(np.tan(t) / 500.0) / 500.0 / np.cos(t) ** 2
    area = quad(f, 0, np.pi / 2, limit=200, epsabs=0, epsrel=1e-12)[0]
    if kind == "dryden":
        assert area == pytest.approx(4.0, rel=1e-10)
    else:
        # int_0^inf (1 + s^2)^(-5/6) ds = sqrt(pi) Gamma(1/3) / (2 Gamma(5/6)), so the
        # area is sigma^2 a_exact / a with a_exact = (2 / pi) times that (both
        # components): the rounded a = 1.339 of MIL-F-8785C leaves a 1.6e-5 deficit
        a_exact = 2 / np.pi * np.sqrt(np.pi) * gamma(1 / 3) / (2 * gamma(5 / 6))
        assert area == pytest.approx(4.0 * a_exact / KARMAN_A, rel=1e-9)
        assert abs(area / 4.0 - 1) < 2e-5


def test_gust_temporal_conversion_keeps_the_mean_square():
    g = GustSpectrum("dryden", sigma=1.5, scale_length=533.4)
    p = g.temporal(400.0)
    f = lambda t: p(np.tan(t) * 400 / 533.4) * 400 / 533.4 / np.cos(t) ** 2
    assert quad(f, 0, np.pi / 2, limit=200)[0] == pytest.approx(1.5**2, rel=1e-9)
    a = g.angle_of_attack(400.0)
    assert a(np.array([0.3]))[0] == pytest.approx(p(np.array([0.3]))[0] / 400.0**2)


@pytest.mark.parametrize("kwargs", [
    dict(rms=0.0), dict(strouhal=-0.2), dict(bandwidth=np.nan),
    dict(table_s=(0.0, 0.2, 0.1), table_f=(0.0, 1.0, 0.0)),   # non-increasing S
    dict(table_s=(0.0, 0.1, 0.2), table_f=(0.0, -1.0, 1.0)),  # negative PSD value
    dict(table_s=(0.0, 0.1), table_f=(1.0,)),
])
def test_bad_strouhal_input(kwargs):
    with pytest.raises(InputError):
        StrouhalSpectrum(**kwargs)


def test_zero_wind_speed_is_refused():
    with pytest.raises(InputError, match="speed"):
        StrouhalSpectrum().psd(0.0, 3.0)


@pytest.mark.parametrize("kwargs", [dict(kind="kaimal"), dict(sigma=0.0),
                                    dict(scale_length=-1.0), dict(component="up")])
def test_bad_gust_input(kwargs):
    good = dict(kind="dryden", sigma=3.0, scale_length=533.4)
    with pytest.raises(InputError, match=next(iter(kwargs))):
        GustSpectrum(**(good | kwargs))

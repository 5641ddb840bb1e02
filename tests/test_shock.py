"""Shock response spectra: filter coefficients, closed-form pulses, an independent
closed-form reference of the sampled pulse, solve_ivp, pyyeti, bad input; the pulse
shapes of the ground-shock records; the under-sampling warning and the band-limited
reading against the closed-form response to a sum of sines."""

import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from fem.errors import InputError
from loads.environment import ground_shock as gs
from loads.response import shock_spectra as shock
from validation.cases.shock_spectra import half_sine_samples, ramp_reference

RATE = 10_000.0
G = 9.80665

# Most records here are piecewise linear by construction (ramps, steps, interpolated
# noise) or sampled pulses taken as the reference themselves, which the spectra read
# exactly at any samples per cycle: the under-sampling warning is tested on its own.
pytestmark = pytest.mark.filterwarnings(
    "ignore::loads.response.shock_spectra.UndersampledWarning")


def smallwood(f, rate, zeta, kind):
    """Closed-form ramp-invariant coefficients of REFERENCES.md (Smallwood)."""
    w, dt = 2 * np.pi * f, 1 / rate
    E = np.exp(-zeta * w * dt)
    B = w * np.sqrt(1 - zeta**2) * dt
    C, S, Q = E * np.cos(B), E * np.sin(B), 1 / (2 * zeta)
    den = np.column_stack([np.ones_like(f), -2 * C, E**2])
    if kind == "absolute_acceleration":
        return np.column_stack([1 - S / B, 2 * (S / B - C), E**2 - S / B]), den
    q, ff = (2 * zeta**2 - 1) / np.sqrt(1 - zeta**2), dt * w**3
    return np.column_stack([((1 - C) / Q - q * S - w * dt) / ff,
                            (2 * C * w * dt - (1 - E**2) / Q + 2 * q * S) / ff,
                            (-(E**2) * (w * dt + 1 / Q) + C / Q - q * S) / ff]), den


@pytest.mark.parametrize("kind", ["absolute_acceleration", "relative_displacement"])
def test_filter_is_smallwoods(kind):
    # Ours come from the exact step recurrence (expm), Smallwood's from closed forms;
    # 10 Hz - 4 kHz at 10 kHz, where the closed forms lose < 1e-11 to cancellation
    # (their relative-displacement terms cancel like eps / (w h)^3).
    f = np.geomspace(10.0, 4000.0, 25)
    b, a = shock.filter_coefficients(f, RATE, 0.05, kind)
    b_ref, a_ref = smallwood(f, RATE, 0.05, kind)
    np.testing.assert_allclose(a, a_ref, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(b, b_ref, rtol=1e-9, atol=0)


@pytest.mark.parametrize("kind", ["absolute_acceleration", "relative_displacement"])
def test_sampled_half_sine_matches_closed_form(kind):
    # The accuracy target: 1 g 11 ms half-sine at 10 kHz, Q = 10, every
    # frequency up to 2 kHz within 1e-5 of the closed form of the sampled pulse (sum of
    # ramp responses, no filter). All four parts, relative to the maximax.
    a = half_sine_samples(RATE)
    f = np.geomspace(1.0, 2000.0, 16)
    s = shock.srs(a, RATE, f, Q=10.0, kind=kind)
    mine = np.stack([s.primary_positive, s.primary_negative, s.residual_positive,
                     s.residual_negative], axis=1)
    for i, fi in enumerate(f):
        ref = ramp_reference(a, RATE, fi, 0.05, kind)
        np.testing.assert_allclose(mine[i], ref.parts(), rtol=0, atol=1e-5 * ref.maximax)
        assert s.maximax[i] == pytest.approx(ref.maximax, rel=1e-5)


def test_pseudo_velocity_is_w_times_displacement():
    a = half_sine_samples(RATE)
    f = np.geomspace(5.0, 1000.0, 9)
    sd = shock.srs(a, RATE, f, kind="relative_displacement")
    pv = shock.srs(a, RATE, f, kind="pseudo_velocity")
    np.testing.assert_allclose(pv.maximax, 2 * np.pi * f * sd.maximax, rtol=1e-14)


def test_terminal_peak_sawtooth_undamped_closed_form():
    # A linear ramp is represented exactly by its samples, so the spectrum must equal
    # the continuous closed form to round-off (undamped, abs. acceleration = w^2 x):
    # y = (A/T)(t - sin(w t)/w) rises monotonically to A (1 - sin(th)/th) at the end,
    # th = w T; the residual amplitude is A sqrt((1 - sin th/th)^2 + ((1 - cos th)/th)^2).
    T, A = 0.010, 3.0
    a = A * np.arange(101) / 100  # 10 ms at 10 kHz, ends on the peak
    f = np.geomspace(2.0, 3000.0, 30)
    s = shock.srs(a, RATE, f, zeta=0.0)
    th = 2 * np.pi * f * T
    np.testing.assert_allclose(s.primary_positive, A * (1 - np.sin(th) / th), rtol=1e-9)
    assert np.all(s.primary_negative < 1e-12 * A)
    res = A * np.hypot(1 - np.sin(th) / th, (1 - np.cos(th)) / th)
    np.testing.assert_allclose(s.residual_positive, res, rtol=1e-9)
    np.testing.assert_allclose(s.residual_negative, res, rtol=1e-9)


def test_terminal_peak_sawtooth_damped_against_ramp_closed_form():
    A = 1.0  # 10 ms ramp at 10 kHz
    a = A * np.arange(101) / 100
    f = np.geomspace(2.0, 3000.0, 6)
    for kind in ("absolute_acceleration", "relative_displacement"):
        s = shock.srs(a, RATE, f, Q=5.0, kind=kind)
        for i, fi in enumerate(f):
            ref = ramp_reference(a, RATE, fi, 0.1, kind)
            # Closed form on both sides: only round-off and the polish tolerance remain.
            np.testing.assert_allclose(
                [s.primary_positive[i], s.primary_negative[i], s.residual_positive[i],
                 s.residual_negative[i]], ref.parts(), rtol=0, atol=1e-9 * ref.maximax)


def test_half_sine_residual_converges_to_continuous_closed_form():
    # Continuous undamped half-sine (duration T, Omega = pi/T): residual abs.
    # acceleration 2 Omega w |cos(w T / 2)| / |w^2 - Omega^2|. The sampled pulse
    # differs by O(h^2): the error must fall with slope 2 as the rate doubles.
    T = 0.011
    f = np.array([7.0, 33.0, 120.0])
    w, Om = 2 * np.pi * f, np.pi / T
    exact = 2 * Om * w * np.abs(np.cos(w * T / 2)) / np.abs(w**2 - Om**2)
    errors = []
    for rate in (2000.0, 4000.0, 8000.0, 16000.0):
        s = shock.srs(half_sine_samples(rate, T), rate, f, zeta=0.0)
        errors.append(np.abs(s.residual / exact - 1))
    slopes = -np.diff(np.log2(np.array(errors)), axis=0)
    assert np.all((slopes > 1.9) & (slopes < 2.1)), slopes
    assert np.all(errors[-1] < 1e-4)


def test_step_input_starts_from_rest():
    # A non-zero first sample is a step of the base at t0: undamped abs. acceleration
    # a0 (1 - cos w t) peaks at 2 a0 (the record covers more than half a period).
    a = np.full(2001, 0.7)
    f = np.array([5.0, 50.0, 500.0])
    s = shock.srs(a, RATE, f, zeta=0.0)
    # Round-off of the recursive filter grows like eps / (w h)^2: 1e-11 at 5 Hz.
    np.testing.assert_allclose(s.primary_positive, 1.4, rtol=1e-10)
    force = shock.force_srs(np.full(2001, 250.0), RATE, f, zeta=0.0)
    # Step force on an undamped oscillator: dynamic load factor 2.
    np.testing.assert_allclose(force.primary_positive, 500.0, rtol=1e-10)


def test_force_spectrum_is_displacement_spectrum_of_minus_force():
    rng = np.random.default_rng(3)
    F = np.cumsum(rng.standard_normal(3000))
    F -= F[0]
    f = np.geomspace(2.0, 2000.0, 12)
    esf = shock.force_srs(F, RATE, f, Q=20.0)
    sd = shock.srs(-F, RATE, f, Q=20.0, kind="relative_displacement")
    np.testing.assert_allclose(esf.maximax, (2 * np.pi * f) ** 2 * sd.maximax, rtol=1e-14)
    assert esf.kind == "equivalent_static_force"


def ivp_peaks(a, rate, f, zeta):
    """Primary peaks of the absolute acceleration by DOP853 at rtol 1e-12 through the
    interpolated input, integrated step by step (the input has kinks at samples)."""
    w = 2 * np.pi * f
    h = 1 / rate
    x = np.zeros(2)
    best_hi, best_lo = 0.0, 0.0
    for k in range(a.size - 1):
        slope = (a[k + 1] - a[k]) / h

        def rhs(s, y, k=k, slope=slope):
            return [y[1], -(a[k] + slope * s) - 2 * zeta * w * y[1] - w**2 * y[0]]

        sol = solve_ivp(rhs, (0, h), x, method="DOP853", rtol=1e-12, atol=1e-16,
                        dense_output=True)

        def yabs(s, sol=sol):
            q, v = sol.sol(s)
            return -(2 * zeta * w * v + w**2 * q)

        grid = np.linspace(0, h, 9)
        vals = np.array([yabs(s) for s in grid])
        for sign in (1, -1):
            j = int(np.argmax(sign * vals))
            r = minimize_scalar(lambda s, sign=sign: -sign * yabs(s),
                                bounds=(grid[max(j - 1, 0)], grid[min(j + 1, 8)]),
                                method="bounded", options={"xatol": 1e-15})
            peak = max(sign * vals[j], -r.fun)
            if sign > 0:
                best_hi = max(best_hi, peak)
            else:
                best_lo = max(best_lo, peak)
        x = sol.y[:, -1]
    return best_hi, best_lo


def test_against_solve_ivp():
    a = half_sine_samples(RATE, 0.004)  # 4 ms: 40 steps keep the integration short
    f = np.array([30.0, 700.0, 2000.0])
    s = shock.srs(a, RATE, f, Q=10.0)
    for i, fi in enumerate(f):
        hi, lo = ivp_peaks(a, RATE, fi, 0.05)
        # solve_ivp at rtol 1e-12 and the polish: agreement to ~1e-10; 1e-8 allowed.
        assert s.primary_positive[i] == pytest.approx(hi, rel=1e-8)
        assert s.primary_negative[i] == pytest.approx(lo, rel=1e-8, abs=1e-10)


def test_true_peak_between_samples_against_fine_sampling():
    # The same piecewise-linear input resampled 32 times finer (np.interp) and filtered
    # at the fine rate gives exact samples of the same continuous response: our peak
    # must lie between the coarse and the fine sample maxima, and above the fine one by
    # no more than its crest loss h_f^2 max|y''| / 8, with (equation of motion)
    # |y''| <= w^2 (|y| + |a|) + 2 zeta w (|y'| + |a'|) <~ 2 (w^2 (|y| + |a|) + 2 zeta w |a'|).
    from scipy import signal as sps

    rng = np.random.default_rng(7)
    x = rng.standard_normal(2000)
    x[0] = 0.0
    up = 32
    fine = np.interp(np.arange((x.size - 1) * up + 1) / up, np.arange(x.size), x)
    f = np.geomspace(10.0, 3000.0, 12)
    s = shock.srs(x, RATE, f, Q=10.0)
    b, a = shock.filter_coefficients(f, RATE, 0.05)
    bf, af = shock.filter_coefficients(f, RATE * up, 0.05)
    for i in range(f.size):
        y = sps.lfilter(b[i], a[i], x)
        yf = sps.lfilter(bf[i], af[i], fine)
        coarse, dense = np.abs(y).max(), np.abs(yf).max()
        w, h_f = 2 * np.pi * f[i], 1 / (RATE * up)
        curvature = 2 * (w**2 * (dense + np.abs(x).max())
                         + 2 * 0.05 * w * np.abs(np.diff(x)).max() * RATE)
        loss = h_f**2 * curvature / 8 / dense
        assert coarse * (1 - 1e-12) <= s.primary[i]
        assert dense * (1 - 1e-11) <= s.primary[i] <= dense * (1 + loss)


def test_screening_misses_no_step(monkeypatch):
    # Searching every step (screening margin made huge) must give the same peaks.
    rng = np.random.default_rng(11)
    x = np.cumsum(rng.standard_normal(5000))
    x -= x[0]
    f = np.geomspace(1.0, 3000.0, 20)
    for kind in ("absolute_acceleration", "relative_displacement"):
        fast = shock.srs(x, RATE, f, Q=25.0, kind=kind)
        monkeypatch.setattr(shock, "_SAFETY", 1e12)
        full = shock.srs(x, RATE, f, Q=25.0, kind=kind)
        monkeypatch.undo()
        np.testing.assert_allclose(fast.maximax, full.maximax, rtol=1e-13)
        np.testing.assert_allclose(fast.primary_negative, full.primary_negative, rtol=1e-13)


def test_blocks_change_nothing(monkeypatch):
    # The extremes are searched block by block; block boundaries every 97 samples must
    # give what one block gives.
    rng = np.random.default_rng(5)
    x = 0.3 + np.cumsum(rng.standard_normal(20_000))  # non-zero start: a step at t0
    f = np.geomspace(1.0, 3000.0, 15)
    for kind in shock.KINDS:
        ref = shock.srs(x, RATE, f, Q=8.0, kind=kind)
        monkeypatch.setattr(shock, "_BLOCK", 97)
        small = shock.srs(x, RATE, f, Q=8.0, kind=kind)
        monkeypatch.undo()
        for part in ("primary_positive", "primary_negative", "residual_positive",
                     "residual_negative"):
            np.testing.assert_array_equal(getattr(small, part), getattr(ref, part))


def test_against_pyyeti():
    # pyyeti (independent implementation) on the same piecewise-linear input resampled
    # 10 times finer with np.interp, without its own resampling (which changes the
    # input near the record's end): it samples the same continuous response at 100 kHz,
    # missing crests by at most 1 - cos(pi f / 1e5) = 4.9e-4 at 1 kHz. Below, its
    # round-off: eps / (w h)^2 for the recursion (3e-8 at 2 Hz), and eps / (w h)^3 for
    # the cancellation in Smallwood's relative-displacement coefficients (hence >= 20 Hz).
    pyyeti_srs = pytest.importorskip("pyyeti.srs")
    a = half_sine_samples(RATE)
    up = 10
    fine = np.interp(np.arange((a.size - 1) * up + 1) / up, np.arange(a.size), a)
    for kind, stype, f_low, below in (("absolute_acceleration", "absacce", 2.0, 1e-7),
                                      ("relative_displacement", "reldisp", 20.0, 1e-6)):
        f = np.geomspace(f_low, 1000.0, 20)
        ours = shock.srs(a, RATE, f, Q=10.0, kind=kind).primary
        theirs = pyyeti_srs.srs(fine, RATE * up, f, 10.0, stype=stype, rolloff="none",
                                parallel="no")
        assert np.all(ours >= theirs * (1 - below))
        assert np.all(ours <= theirs * (1 + 4.9e-4))


def test_table_csv_and_plot(tmp_path):
    s = shock.srs(half_sine_samples(RATE), RATE, [10.0, 100.0], Q=10.0)
    rows = s.table()
    assert rows[1]["maximax"] == s.maximax[1] and s.Q == pytest.approx(10.0)
    assert s.to_csv(tmp_path / "s.csv").read_text().startswith("frequency_hz,maximax")
    import matplotlib

    matplotlib.use("Agg")
    s.plot().savefig(tmp_path / "s.png")
    assert shock.srs([0.0, 1.0], RATE, [10.0], zeta=0.0).Q == np.inf


@pytest.mark.parametrize("kwargs, field", [
    ({"signal": [0.0]}, "signal"),
    ({"signal": [0.0, np.nan, 1.0]}, "signal"),
    ({"signal": np.zeros((3, 2))}, "signal"),
    ({"sample_rate": 0.0}, "sample_rate"),
    ({"sample_rate": -5.0}, "sample_rate"),
    ({"frequencies": [0.0, 10.0]}, "frequencies"),
    ({"frequencies": [-1.0]}, "frequencies"),
    ({"frequencies": [5000.0]}, "frequencies"),  # at Nyquist
    ({"frequencies": [7000.0]}, "frequencies"),  # above
    ({"Q": 0.5}, "Q"),
    ({"Q": -2.0}, "Q"),
    ({"Q": np.nan}, "Q"),
    ({"zeta": 1.0}, "zeta"),
    ({"zeta": -0.1}, "zeta"),
    ({"kind": "velocity"}, "kind"),
])
def test_bad_input(kwargs, field):
    args = {"signal": np.zeros(10), "sample_rate": RATE, "frequencies": [10.0]} | kwargs
    with pytest.raises(InputError) as err:
        shock.srs(**args)
    assert err.value.field == field


def test_non_uniform_time_steps_rejected():
    t = np.arange(100) / RATE
    a = np.sin(t * 300)
    t_bad = t.copy()
    t_bad[50] += 0.3 / RATE
    with pytest.raises(InputError, match="uniformly spaced"):
        shock.srs_of_history(t_bad, a, [10.0])
    with pytest.raises(InputError, match="signal's length"):
        shock.srs_of_history(t[:-1], a, [10.0])
    s1 = shock.srs_of_history(t, a, [10.0, 100.0])
    s2 = shock.srs(a, RATE, [10.0, 100.0])
    np.testing.assert_allclose(s1.maximax, s2.maximax, rtol=1e-9)


def test_sample_rate_given_as_text_is_refused():
    with pytest.raises(InputError, match="sample_rate = '2000': must be a number, not str"):
        shock.srs(np.zeros(10), "2000", [10.0])


# --- pulse shapes --------------------------------------------------------------------


@pytest.mark.parametrize("shape, first, middle, last", [
    ("half-sine", 0.0, 1.0, 0.0), ("haversine", 0.0, 1.0, 0.0),
    ("terminal-peak-sawtooth", 0.0, 0.5, 1.0), ("initial-peak-sawtooth", 1.0, 0.5, 0.0),
    ("triangle", 0.0, 1.0, 0.0), ("square", 1.0, 1.0, 1.0)])
def test_pulse_shapes(shape, first, middle, last):
    # 0.8 g, 10 ms at 2 kHz: 20 steps, the middle sample at t = T/2; values in g.
    rec = gs.pulse(shape, 0.8, 0.01, 2000.0, G)
    a = rec.acceleration / (0.8 * G)
    assert a.size == 21 and rec.family == shape and rec.duration == pytest.approx(0.01)
    np.testing.assert_allclose([a[0], a[10], a[-1]], [first, middle, last], atol=1e-15)
    assert a.max() == pytest.approx(1.0, rel=1e-15)  # the peak lies on a sample
    u = np.arange(21) / 20
    if shape == "haversine":  # the same as sin^2 written as (1 - cos) / 2
        np.testing.assert_allclose(a, (1 - np.cos(2 * np.pi * u)) / 2, atol=1e-15)
    if shape == "triangle":
        np.testing.assert_allclose(a, np.minimum(2 * u, 2 - 2 * u), atol=1e-15)


def test_square_pulse_undamped_closed_form():
    # Rectangular pulse A over T (steps at both ends, which the samples carry exactly):
    # undamped absolute acceleration A (1 - cos w t) in the pulse, so the primary peak
    # is 2 A once w T >= pi, else A (1 - cos w T); after it the free vibration has
    # amplitude 2 A |sin(w T / 2)|. Exact on both sides: round-off only.
    T, A = 0.01, 0.8 * G
    rec = gs.pulse("square", 0.8, T, RATE, G)
    f = np.geomspace(5.0, 3000.0, 25)
    s = shock.srs(rec.acceleration, RATE, f, zeta=0.0)
    wT = 2 * np.pi * f * T
    primary = np.where(wT >= np.pi, 2 * A, A * (1 - np.cos(wT)))
    np.testing.assert_allclose(s.primary_positive, primary, rtol=1e-9)
    assert np.all(s.primary_negative <= 1e-9 * A)
    np.testing.assert_allclose(s.residual, 2 * A * np.abs(np.sin(wT / 2)), rtol=1e-8,
                               atol=1e-9 * A)


@pytest.mark.parametrize("shape", ["initial-peak-sawtooth", "triangle"])
def test_piecewise_linear_pulses_are_exact(shape):
    # The samples of these shapes are the pulse: the spectrum equals the independent
    # closed form of the sampled record (sum of step and ramp responses) to round-off.
    rec = gs.pulse(shape, 1.0, 0.01, RATE, 1.0)
    f = np.array([20.0, 150.0, 900.0])
    s = shock.srs(rec.acceleration, RATE, f, Q=10.0)
    for i, fi in enumerate(f):
        ref = ramp_reference(rec.acceleration, RATE, fi, 0.05)
        np.testing.assert_allclose(
            [s.primary_positive[i], s.primary_negative[i], s.residual_positive[i],
             s.residual_negative[i]], ref.parts(), rtol=0, atol=1e-9 * ref.maximax)


def sine_sum_response(amp, omega, phase, f, zeta, t):
    """Closed-form relative displacement, velocity and absolute acceleration of the
    oscillator ``q'' + 2 zeta w q' + w^2 q = -a`` at rest at ``t = 0`` under
    ``a = sum amp_k sin(omega_k t + phase_k)`` (any real ``omega_k``, 0 included).

    Each term's steady state is ``Im(C_k e^{i omega_k t})`` with
    ``C_k = -amp_k e^{i phase_k} / (w^2 - omega_k^2 + 2 i zeta w omega_k)`` (substitute:
    the operator multiplies ``e^{i omega t}`` by that denominator). The free part
    ``e^{-zeta w t} (P cos w_d t + R sin w_d t)`` cancels the steady state's
    displacement and velocity at 0: ``P = -sum Im C_k``,
    ``R = (zeta w P - sum omega_k Re C_k) / w_d``.
    """
    w = 2 * np.pi * f
    sigma, wd = zeta * w, w * np.sqrt(1 - zeta**2)
    C = -amp * np.exp(1j * phase) / (w**2 - omega**2 + 2j * zeta * w * omega)
    e = np.exp(1j * np.outer(t, omega))
    q, qd = (e * C).imag.sum(axis=1), (e * (1j * omega * C)).imag.sum(axis=1)
    P = -C.imag.sum()
    R = (sigma * P - (omega * C).real.sum()) / wd
    decay, co, si = np.exp(-sigma * t), np.cos(wd * t), np.sin(wd * t)
    q = q + decay * (P * co + R * si)
    qd = qd + decay * ((-sigma * P + wd * R) * co + (-sigma * R - wd * P) * si)
    return q, qd, -(2 * zeta * w * qd + w**2 * q)


def hann_sine_sum(B, f, T):
    """``sin^2(pi t / T) sum B_j sin(2 pi f_j t)`` as a plain sum of sines (amplitudes,
    angular frequencies, phases): ``sin^2 = (1 - cos mu t) / 2``, ``mu = 2 pi / T``, and
    ``sin(nu t) cos(mu t) = (sin((nu + mu) t) + sin((nu - mu) t)) / 2``. The window
    makes the record start and end at rest, as a band-limited record does."""
    nu, mu = 2 * np.pi * np.asarray(f), 2 * np.pi / T
    amp = np.concatenate([B / 2, -B / 4, -B / 4])
    return amp, np.concatenate([nu, nu + mu, nu - mu]), np.zeros(3 * len(B))


def half_sine_as_sines(T):
    """A half-sine over ``[0, T]`` is, inside the pulse, the sine of ``pi / T``."""
    return np.array([1.0]), np.array([np.pi / T]), np.array([0.0])


def haversine_as_sines(T):
    """``sin^2(pi t / T) = 1/2 - cos(2 pi t / T) / 2``: a constant (frequency 0, phase
    pi/2) and a cosine (phase pi/2)."""
    return np.array([0.5, -0.5]), np.array([0.0, 2 * np.pi / T]), np.full(2, np.pi / 2)


def closed_form_primary(parts, f, zeta, T, per_cycle=4000):
    """Largest |absolute acceleration| over ``[0, T]`` of the closed form, on a grid of
    ``per_cycle`` points per cycle at ``f`` (crest missed by ``1 - cos(pi/4000)`` =
    3e-7 at most) polished by a bounded scalar search."""
    n = int(per_cycle * max(f * T, 1.0)) + 1
    t = np.linspace(0.0, T, n)
    y = np.abs(sine_sum_response(*parts, f, zeta, t)[2])
    j = int(np.argmax(y))
    lo, hi = t[max(j - 1, 0)], t[min(j + 1, n - 1)]
    r = minimize_scalar(lambda s: -abs(sine_sum_response(*parts, f, zeta, np.array([s]))[2][0]),
                        bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
    return max(y[j], -r.fun)


def test_sine_sum_closed_form_against_fine_filtering():
    # The reference itself, against our exact filter of the same signal sampled at
    # 200 kHz (piecewise linear there: ~1e-6 from the smooth one, sinc^2 at 1000+
    # samples per cycle); 1e-5 allowed.
    parts = hann_sine_sum(np.array([1.0, 0.7]), [60.0, 175.0], 0.3)
    t = np.arange(60_001) / 2e5
    a = (parts[0] * np.sin(np.outer(t, parts[1]) + parts[2])).sum(axis=1)
    f = np.array([60.0, 175.0])
    s = shock.srs(a, 2e5, f, zeta=0.05)
    ref = [closed_form_primary(parts, fi, 0.05, 0.3) for fi in f]
    np.testing.assert_allclose(s.primary, ref, rtol=1e-5)


@pytest.mark.parametrize("shape, parts, omega", [
    ("half-sine", half_sine_as_sines, np.pi), ("haversine", haversine_as_sines, 2 * np.pi)])
def test_smooth_pulses_converge_to_closed_form(shape, parts, omega):
    # The sampled pulse is the smooth one up to the linear-interpolation error, at most
    # (Omega h)^2 / 8 of a sinusoid of angular frequency Omega (pi/T for the half-sine,
    # 2 pi/T for the haversine): the primary spectrum's error must fall with slope 2 as
    # the rate doubles (in (1.9, 2.1)) and stay below that bound (measured ~1/2 of it).
    T, zeta = 0.01, 0.05
    f = np.array([30.0, 140.0, 400.0])
    ref = np.array([closed_form_primary(parts(T), fi, zeta, T) for fi in f])
    errors = []
    for rate in (1600.0, 3200.0, 6400.0, 12800.0):
        rec = gs.pulse(shape, 1.0, T, rate, 1.0)
        errors.append(np.abs(shock.srs(rec.acceleration, rate, f, zeta=zeta).primary
                             / ref - 1))
    slopes = -np.diff(np.log2(np.array(errors)), axis=0)
    assert np.all((slopes > 1.9) & (slopes < 2.1)), slopes
    assert np.all(errors[-1] < (omega / T / 12800.0) ** 2 / 8), errors[-1]


@pytest.mark.parametrize("kwargs, message", [
    ({"shape": "sine"}, "shape = 'sine': must be one of 'half-sine', "),
    ({"duration": 0.0}, "duration = 0.0: must be finite and > 0"),
    ({"duration": -1.0}, "duration = -1.0: must be finite and > 0"),
    ({"duration": 1e-6}, "duration = 1e-06: spans 0.002 samples at 2000 samples/s"),
    ({"duration": np.nan}, "duration = nan: must be finite"),
    ({"duration": np.inf}, "duration = inf: must be finite"),
    ({"duration": 0.0503}, "duration = 0.0503: is not a whole number of samples"),
    ({"peak_g": -0.5}, "peak_g = -0.5: must be finite and > 0"),
    ({"sample_rate": 0.0}, "sample_rate = 0.0: must be finite and > 0"),
])
def test_pulse_bad_input_one_line(kwargs, message):
    args = {"shape": "half-sine", "peak_g": 0.5, "duration": 0.05,
            "sample_rate": 2000.0, "gravity": G} | kwargs
    with pytest.raises(InputError) as err:
        gs.pulse(**args)
    text = str(err.value)
    assert text.startswith(message) and "\n" not in text


def test_pulse_not_whole_suggests_rates():
    with pytest.raises(InputError) as err:
        gs.pulse("square", 0.5, 0.0503, 2000.0, G)
    # 100.6 samples: the two rates that make it 100 or 101 samples, or the duration
    # of 101 samples at 2000 samples/s.
    assert "1988.0716 or 2007.9523 samples/s" in str(err.value)
    assert "0.0505 s" in str(err.value)


# --- samples per cycle: the warning and the band-limited reading -------------------


def sampled(parts, T, rate):
    t = np.arange(int(round(T * rate)) + 1) / rate
    return (parts[0] * np.sin(np.outer(t, parts[1]) + parts[2])).sum(axis=1)


def test_undersampled_record_warns_with_the_remedy():
    a = sampled(hann_sine_sum(np.array([1.0]), [100.0], 0.2), 0.2, 1000.0)
    with pytest.warns(shock.UndersampledWarning) as record:
        shock.srs(a, 1000.0, [50.0, 175.0], zeta=0.05)
    (w,) = record
    text = str(w.message)
    assert isinstance(w.message, UserWarning)
    assert "5.71 samples per cycle at 175 Hz" in text
    assert ">= 1750 samples/s" in text and "band_limited=True" in text
    # 1 - sinc^2(1/5.71): the largest loss of the linear reading there.
    assert f"{1 - np.sinc(175 / 1000) ** 2:.1%} low" in text
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # 10 per cycle, or band-limited: silent
        shock.srs(a, 1000.0, [50.0, 100.0], zeta=0.05)
        shock.srs(a, 1000.0, [50.0, 175.0], zeta=0.05, band_limited=True)
        shock.force_srs(a, 1000.0, [50.0, 175.0], zeta=0.05, band_limited=True)


def test_band_limited_reading_against_sine_sum_closed_form():
    # A Hann-windowed sum of sines at 60, 110 and 175 Hz sampled at 1 kHz (5.7 samples
    # per cycle at 175 Hz), Q = 10, against the closed-form transient response (no
    # sampling at all). Read as linear between samples the spectrum is low by up to
    # 1 - sinc^2(f / f_s) (10 % at 175 Hz for content there; 7.5 % measured with the
    # window's side bands below it). band_limited resamples by 4 (22.9 per cycle), which
    # leaves at most 1 - sinc^2(175 / 4000) = 0.63 % of that reading, plus 1e-3 for
    # resample_poly's Kaiser FIR (its passband ripple and edge ringing): measured 0.44 %.
    T, rate, zeta = 1.0, 1000.0, 0.05
    parts = hann_sine_sum(np.array([1.0, 0.7, 0.5]), [60.0, 110.0, 175.0], T)
    a = sampled(parts, T, rate)
    f = np.array([40.0, 60.0, 85.0, 110.0, 140.0, 175.0])
    ref = np.array([closed_form_primary(parts, fi, zeta, T, per_cycle=400) for fi in f])
    with pytest.warns(shock.UndersampledWarning):
        linear = shock.srs(a, rate, f, zeta=zeta).primary
    band = shock.srs(a, rate, f, zeta=zeta, band_limited=True)
    assert band.sample_rate == 4 * rate
    tol = 1 - np.sinc(f.max() / band.sample_rate) ** 2 + 1e-3
    assert np.all(np.abs(band.primary / ref - 1) <= tol), band.primary / ref - 1
    assert linear[-1] / ref[-1] - 1 < -0.05  # what the option fixes
    # Independent second check: pyyeti's srs with its own (Lanczos) resampling to 80
    # points per cycle, within its sinc^2 loss there (5e-4) plus 1e-3 of the reference.
    pyyeti_srs = pytest.importorskip("pyyeti.srs")
    theirs = pyyeti_srs.srs(a, rate, f, 1 / (2 * zeta), ppc=80, parallel="no")
    np.testing.assert_allclose(theirs, ref, rtol=1.5e-3)
    np.testing.assert_allclose(band.primary, theirs, rtol=tol + 1.5e-3)


def test_band_limited_resample():
    rng = np.random.default_rng(2)
    a = np.convolve(rng.standard_normal(400), np.hanning(25), mode="same")
    fine, rate = shock.band_limited_resample(a, 1000.0, 175.0)
    # ceil(20 * 175 / 1000) = 4: same duration, every original sample time kept.
    assert rate == 4000.0 and fine.size == 4 * (a.size - 1) + 1
    # Not exact (a FIR; the record taken as zero outside, here non-zero at its ends):
    # measured 6e-4 of the peak, at the ends.
    assert np.max(np.abs(fine[::4] - a)) < 2e-3 * np.abs(a).max()
    same, r = shock.band_limited_resample(a, 1000.0, 50.0)  # 20 per cycle already
    assert r == 1000.0 and np.array_equal(same, a)
    with pytest.raises(InputError, match="band_limited = 1: must be true or false"):
        shock.srs(a, 1000.0, [10.0], band_limited=1)

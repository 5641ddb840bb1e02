"""True peaks between samples (fem.peaks) and the transient analyses that report them:
release, in-flight gust, thrust build-up's modal step reference, ground-shock history.

Closed-form cases first: oscillators whose peak value and time are known exactly and
fall between coarse samples; each checks the value to 1e-9 relative (what the issue
asks; the method gives round-off, ~1e-15) and shows that the largest sample misses it by
more than 1e-4, so that a sampled maximum would fail the test. Then every analysis on
the default vehicle: its peaks are never below its samples (round-off aside) and equal
the samples of the same exact solution on a much finer grid, within that grid's own
sampling error.
"""

import warnings

import numpy as np
import pytest
from scipy.linalg import expm

import fem.peaks as fp
from beams import StickModel
from beams.conventions import node_section
from beams.loading import checked
from fem import CoarseStepWarning
from fem.errors import InputError
from fem.peaks import (
    Extremes,
    FirstOrderHold,
    HeldHistory,
    OutputMap,
    combine,
    sampled_extremes,
)
from fem.transient import ModalTransient
from loads.analyses.release import SupportRelease, launch_in_wind, launch_release
from loads.analyses.shock import shock_analysis
from loads.analyses.thrust import step_modal
from loads.flight.model import flight_model
from loads.flight.response import first_bending_period, gust_response, response_to
from loads.response.recovery import LoadCase, integrate, recover
from loads.response.shock_bounds import exact_peaks as sampled_exact_peaks
from loads.vehicle import default_vehicle
from loads.vehicle.longitudinal import longitudinal_model
from spring_mass.modal import held_static_loads, step_response_loads
from spring_mass.transient import resolving_step

# The criterion for a closed-form peak between samples.
EXACT = 1e-9
# A sampled maximum misses the closed-form crests below by more than this (the test
# would fail with one).
VISIBLE = 1e-4


def oscillator(w: float, zeta: float, h: float, force: np.ndarray,
               q0: float = 0.0, v0: float = 0.0) -> HeldHistory:
    """One mode ``q'' + 2 zeta w q' + w^2 q = force(t)`` (unit input, force linear
    between samples ``h`` apart) solved exactly at the samples, as a held history."""
    f = np.asarray(force, float)[None, :]
    res = ModalTransient(np.array([w]), np.array([zeta]), h).solve(
        f, np.array([q0]), np.array([v0]))
    sys = FirstOrderHold.modal(np.array([w]), np.array([zeta]), np.ones((1, 1)), h)
    return HeldHistory(sys, np.vstack([res.q, res.qd]), f)


def rel(a, b):
    return np.abs(np.asarray(a) - b) / np.abs(b)


# --- closed forms -------------------------------------------------------------------


def test_undamped_free_vibration_peak_and_time_between_samples():
    """``q = A cos wt + (v0 / w) sin wt`` peaks at ``R = sqrt(A^2 + (v0/w)^2)`` when
    ``w t = atan2(v0 / w, A)`` (+ 2 pi k): 7.3 samples per period, crests mid-step."""
    w, A, v0 = 2 * np.pi * 1.7, 0.8, 5.0
    h = 2 * np.pi / w / 7.3
    hist = oscillator(w, 0.0, h, np.zeros(20), A, v0)     # 2.7 periods
    e = hist.extremes(OutputMap(np.array([1.0, 0.0])))
    R, phase = np.hypot(A, v0 / w), np.arctan2(v0 / w, A)
    assert rel(e.maximum, R) < EXACT and rel(e.minimum, -R) < EXACT
    # the crests and troughs are equal: the earliest is reported
    assert e.time_of_maximum == pytest.approx(phase / w, abs=EXACT / w)
    assert e.time_of_minimum == pytest.approx((phase + np.pi) / w, abs=EXACT / w)
    sampled = sampled_extremes(hist.values(OutputMap(np.array([1.0, 0.0]))), hist.t)
    assert rel(sampled.maximum, R) > VISIBLE and sampled.maximum < e.maximum


def test_damped_step_response_overshoot():
    """Unit step on ``w^2 q`` (zeta 0.05): the first overshoot ``1 + e^{-zeta w t_p}`` at
    ``t_p = pi / w_d`` (Chopra eq. 4.11), between samples of a 0.037 s grid."""
    w, zeta, h = 2 * np.pi * 1.3, 0.05, 0.037
    hist = oscillator(w, zeta, h, np.ones(200))
    e = hist.extremes(OutputMap(np.array([w * w, 0.0])))
    wd = w * np.sqrt(1 - zeta**2)
    t_p = np.pi / wd
    peak = 1 + np.exp(-zeta * w * t_p)
    assert rel(e.maximum, peak) < EXACT
    assert e.time_of_maximum == pytest.approx(t_p, abs=EXACT * t_p)
    samples = w * w * hist.x[0]
    assert rel(samples.max(), peak) > VISIBLE


def test_mode_acceleration_output_of_a_ramp_between_samples():
    """Ramp force ``p = b t``: ``q = (b / w^2)(t - sin(wt) / w)``; the mode-acceleration
    output ``q - p / w^2 = -b sin(wt) / w^3`` (state and input, the input's slope
    between samples included) has its trough ``-b / w^3`` at ``w t = pi / 2``."""
    w, b, h = 3.0, 2.0, 0.31
    t = np.arange(40) * h
    hist = oscillator(w, 0.0, h, b * t)
    out = OutputMap(np.array([1.0, 0.0]), np.array([-1.0 / w**2]))
    e = hist.extremes(out)
    assert rel(e.minimum, -b / w**3) < EXACT
    assert e.time_of_minimum == pytest.approx(np.pi / (2 * w), abs=EXACT)
    assert rel(hist.values(out).min(), -b / w**3) > VISIBLE
    # and at any time, exactly
    tt = np.array([0.05, 1.234, 9.0])
    got = hist.at(OutputMap(np.tile([1.0, 0.0], (3, 1)), np.full((3, 1), -1 / w**2)), tt)
    np.testing.assert_allclose(got, -b * np.sin(w * tt) / w**3, rtol=0, atol=1e-14)


def test_coupled_state_space_on_a_coarse_step():
    """The oscillator of the first test in coordinates mixed by a random basis (a full
    ``A``, as a control system's), on a step of 0.9 rad of the mode (two pieces per
    step): the same closed-form peak."""
    w, A0, v0 = 2.0, 1.0, 3.0
    h = 0.9 / w
    hist0 = oscillator(w, 0.0, h, np.zeros(40), A0, v0)
    T = np.random.default_rng(3).standard_normal((2, 2)) + 2 * np.eye(2)
    Ti = np.linalg.inv(T)
    Am = np.array([[0.0, 1.0], [-w * w, 0.0]])
    sys = FirstOrderHold(T @ Am @ Ti, np.zeros((2, 0)), h)
    assert sys.expansion().pieces == 2
    hist = HeldHistory(sys, T @ hist0.x, np.zeros((0, 40)))
    e = hist.extremes(OutputMap(np.array([1.0, 0.0]) @ Ti))        # q again
    assert rel(e.maximum, np.hypot(A0, v0 / w)) < EXACT


def test_crests_between_samples_that_are_all_zero():
    """``sin wt`` sampled at its zero crossings: every sample is 0, the peaks +-1 lie
    mid-step; the screening bounds the curvature, it does not look for sampled crests."""
    w = 2.0
    h = np.pi / w
    t = np.arange(9) * h
    sys = FirstOrderHold.modal(np.array([w]), np.array([0.0]), np.zeros((1, 0)), h)
    hist = HeldHistory(sys, np.vstack([np.sin(w * t), w * np.cos(w * t)]), np.zeros((0, 9)))
    e = hist.extremes(OutputMap(np.array([1.0, 0.0])))
    assert np.abs(hist.values(OutputMap(np.array([1.0, 0.0])))).max() < 1e-15
    assert rel(e.maximum, 1.0) < EXACT and rel(e.minimum, -1.0) < EXACT
    assert e.time_of_maximum == pytest.approx(np.pi / (2 * w), abs=EXACT)


def test_random_systems_against_brute_force_sub_sampling():
    """Modes of every kind (rigid, underdamped, critically and over-damped), ramps on
    several inputs, outputs mixing states and inputs: never below 2000 exact sub-samples
    per step (round-off: 1e-13 of the output allowed) and above them by no more than
    their own miss, ``(w h / 2000)^2 / 8`` of the output (bounded by 1e-7 here)."""
    rng = np.random.default_rng(7)
    for _ in range(6):
        n, nu, h, T = 3, 2, 0.3, 25
        w = np.array([0.0, rng.uniform(1, 8), rng.uniform(1, 8)])
        zeta = np.array([0.0, rng.uniform(0, 0.3), rng.choice([1.0, 1.7])])
        sys = FirstOrderHold.modal(w, zeta, rng.standard_normal((n, nu)), h)
        u = rng.standard_normal((nu, T)).cumsum(axis=1)
        x = np.zeros((2 * n, T))
        x[:, 0] = rng.standard_normal(2 * n)
        step = expm(sys.generator * h)
        for k in range(T - 1):
            x[:, k + 1] = (step @ np.concatenate([x[:, k], u[:, k],
                                                  (u[:, k + 1] - u[:, k]) / h]))[:2 * n]
        out = OutputMap(rng.standard_normal((4, 2 * n)), rng.standard_normal((4, nu)))
        e = HeldHistory(sys, x, u).extremes(out)
        s = np.arange(2000) * h / 2000
        sub = expm(sys.generator[None] * s[:, None, None])
        z = np.vstack([x[:, :-1], u[:, :-1], np.diff(u, axis=1) / h])
        y = np.einsum("ya,sab,bk->yks", np.hstack([out.C, out.D, 0 * out.D]), sub, z)
        y = np.hstack([y.reshape(4, -1), out.C @ x[:, -1:] + out.D @ u[:, -1:]])
        top, bottom = y.max(axis=1), y.min(axis=1)                  # the last sample too
        scale = np.abs(y).max(axis=1)
        assert np.all(e.maximum >= top - 1e-13 * scale)
        assert np.all(e.minimum <= bottom + 1e-13 * scale)
        assert np.all(e.maximum - top <= 1e-7 * scale)
        assert np.all(bottom - e.minimum <= 1e-7 * scale)


# --- a step far too coarse for one stiff mode ------------------------------------------


def stiff_modal_system():
    """60 modes of 1 to 30 rad/s and a stiff one at 1000 rad/s (zeta 0.05), one input
    (the stiff mode's modal force ``w_f^2`` per unit), on a 0.02 s step: 0.6 rad of the
    slowest modes' phase a step and 20 rad of the stiff mode's (40 pieces). The old
    expansion, one per piece, would have held 7.4e6 numbers (over MAX_EXPANSION)."""
    rng = np.random.default_rng(11)
    n, h = 60, 0.02
    w = np.concatenate([np.sort(rng.uniform(1.0, 30.0, n)), [1000.0]])
    zeta = np.concatenate([rng.uniform(0.0, 0.05, n), [0.05]])
    force = np.concatenate([rng.standard_normal(n), [1000.0**2]])
    q0 = np.concatenate([rng.standard_normal(n) / w[:n] ** 2, [0.0]])
    v0 = np.concatenate([rng.standard_normal(n) / w[:n], [0.0]])
    return FirstOrderHold.modal(w, zeta, force[:, None], h), w, zeta, force, q0, v0


def modal_step_response(w, zeta, force, q0, v0, t):
    """Closed form of ``q'' + 2 zeta w q' + w^2 q = force`` (constant) from ``q0, v0``:
    ``q``, ``q'`` (n_modes, n_t) and the amplitude ``R`` (n_modes,) of the decaying
    oscillation about ``force / w^2``."""
    wd, sig = w * np.sqrt(1 - zeta**2), zeta * w
    a = q0 - force / w**2
    b = (v0 + sig * a) / wd
    e = np.exp(-np.outer(sig, t))
    c, s = np.cos(np.outer(wd, t)), np.sin(np.outer(wd, t))
    q = (force / w**2)[:, None] + e * (a[:, None] * c + b[:, None] * s)
    qd = e * ((b * wd - sig * a)[:, None] * c - (a * wd + sig * b)[:, None] * s)
    return q, qd, np.hypot(a, b)


def test_peaks_of_a_step_far_too_coarse_for_a_stiff_mode():
    """The stiff system above under a unit step, from random initial conditions of the
    slow modes, its samples from the closed form. Its peaks come without a warning:

    - the stiff mode's deflection (static 1) overshoots to ``1 + e^{-zeta w_f t_p}`` at
      ``t_p = pi / w_d`` (Chopra eq. 4.11), inside the first step: 1e-9 relative (the
      closed forms' criterion), where the samples miss it by more than 1e-4;
    - three random mixes of all the modes' ``q`` and ``q'`` are never below the closed
      form sampled 10000 times a step (round-off: 1e-12 of the output's size) and above
      it by no more than that sampling's miss, ``h_f^2 max|y''| / 8``, with ``|y''| <=
      sum_m R_m w_m^2 (|c_m| + w_m |d_m|)`` (an oscillation of amplitude ``R e^{-sigma
      t}`` has ``|q''| <= R w^2``); at their times the exact solution is their value.
    """
    sys, w, zeta, force, q0, v0 = stiff_modal_system()
    assert sys.expansion().pieces == 40
    nz = sys.generator.shape[0]
    assert 40 * fp.NODES * nz * nz > fp.MAX_EXPANSION       # the old expansion did not fit
    n_t, h = 41, sys.dt
    t = np.arange(n_t) * h
    q, qd, R = modal_step_response(w, zeta, force, q0, v0, t)
    hist = HeldHistory(sys, np.vstack([q, qd]), np.ones((1, n_t)))
    rng = np.random.default_rng(12)
    n = w.size
    C = np.zeros((4, 2 * n))
    C[0, n - 1] = 1.0                      # the stiff mode's deflection (static 1)
    size = np.concatenate([w[:-1] ** 2, [1.0]])      # every mode's share of order 1
    C[1:, :n] = rng.standard_normal((3, n)) * size
    C[1:, n:] = rng.standard_normal((3, n)) * size / w
    out = OutputMap(C)
    with warnings.catch_warnings():
        warnings.simplefilter("error", fp.CoarsePeaksWarning)
        e = hist.extremes(out)
    wd = w[-1] * np.sqrt(1 - zeta[-1] ** 2)
    t_p = np.pi / wd
    overshoot = 1 + np.exp(-zeta[-1] * w[-1] * t_p)
    assert rel(e.maximum[0], overshoot) < EXACT
    assert e.time_of_maximum[0] == pytest.approx(t_p, abs=EXACT * t_p)
    samples = hist.values(out)
    assert rel(samples[0].max(), overshoot) > VISIBLE
    # the mixes against the closed form on a grid 10000 times finer, a step at a time
    fine = 10000
    parts = []
    for k in range(n_t - 1):
        qf, qdf, _ = modal_step_response(w, zeta, force, q0, v0,
                                         (k + np.arange(fine + 1) / fine) * h)
        y = C[1:, :n] @ qf + C[1:, n:] @ qdf
        parts.append(np.stack([y.max(axis=1), y.min(axis=1), np.abs(y).max(axis=1)]))
    top, bottom, scale = np.max(parts, axis=0)[0], np.min(parts, axis=0)[1], \
        np.max(parts, axis=0)[2]
    curvature = (np.abs(C[1:, :n]) + np.abs(C[1:, n:]) * w) @ (R * w**2)
    miss = (h / fine) ** 2 * curvature / 8            # 1.5e-8 to 3e-8 of the scale
    # round-off of the outputs' terms, 1e-12 of the scale (found 4e-12 to 1e-10 above
    # the grid: its own miss)
    assert np.all(e.maximum[1:] >= top - 1e-12 * scale)
    assert np.all(e.minimum[1:] <= bottom + 1e-12 * scale)
    assert np.all(e.maximum[1:] - top <= miss + 1e-12 * scale)
    assert np.all(bottom - e.minimum[1:] <= miss + 1e-12 * scale)
    assert np.all(e.maximum >= samples.max(axis=1)) and np.all(e.minimum <= samples.min(axis=1))
    at = hist.at(out, e.time_of_maximum)
    # the same polynomial evaluated again: round-off (measured 3e-15)
    np.testing.assert_allclose(at, e.maximum, rtol=0, atol=1e-12 * np.abs(e.maximum).max())


def test_factorized_expansion_is_the_exponential():
    """``sum_c E_c T_c(sigma) P^j`` against ``scipy.linalg.expm(Z s)`` at 30 random ``s``
    in random pieces of the stiff system's 40: 1e-13 of the largest entry, in the
    balanced coordinates whose entries are of one size (measured 3e-15: both carry the
    rounding of the phase, ``eps w_f s`` <= 2e-15, and ``P^j`` adds ~``j eps``); and
    ``|e^{Zs}| <= S`` on the step, but for round-off (1e-14 of the largest entry)."""
    from numpy.polynomial import chebyshev as cheb
    from scipy.linalg import matrix_balance

    sys = stiff_modal_system()[0]
    ex = sys.expansion()
    E, P, S, end = ex.matrices
    Z = sys.generator
    _, (scale, _) = matrix_balance(Z, permute=False, separate=True)

    def balanced(M):
        return M / scale[:, None] * scale[None, :]

    rng = np.random.default_rng(5)
    for _ in range(30):
        j, sigma = int(rng.integers(ex.pieces)), rng.uniform(-1.0, 1.0)
        s = (j + 0.5 * (sigma + 1.0)) * ex.delta
        T = cheb.chebvander(np.array([sigma]), fp.NODES - 1)[0]
        got = np.tensordot(T, E, 1) @ np.linalg.matrix_power(P, j)
        ref = expm(Z * s)
        size = np.abs(balanced(ref)).max()
        # the phase's rounding and j products (measured 3.4e-15)
        assert np.abs(balanced(got - ref)).max() <= 1e-13 * size
        # S bounds |e^{Zs}| but for the round-off of both (measured 1.7e-15)
        assert np.all(balanced(np.abs(ref) - S) <= 1e-14 * size)
    ref = expm(Z * sys.dt)
    # e^{Zh} = (sum_c E_c) P^39: as the expansion (measured 1.2e-15)
    assert np.abs(balanced(end - ref)).max() <= 1e-13 * np.abs(balanced(ref)).max()


def test_what_does_not_fit_falls_back_to_the_samples(monkeypatch):
    """An expansion over MAX_EXPANSION numbers, or a search over MAX_SEARCH pieces
    (pieces per step times outputs), warns and gives the samples' extremes, exactly."""
    sys, w, zeta, force, q0, v0 = stiff_modal_system()
    t = np.arange(11) * sys.dt
    q, qd, _ = modal_step_response(w, zeta, force, q0, v0, t)
    hist = HeldHistory(sys, np.vstack([q, qd]), np.ones((1, t.size)))
    out = OutputMap(np.eye(2 * w.size)[[w.size - 1, 3]])
    sampled = sampled_extremes(hist.values(out), hist.t)
    for name, value, message in (("MAX_EXPANSION", 100, "too many"),
                                 ("MAX_SEARCH", 79, "too coarse")):
        with monkeypatch.context() as m:
            m.setattr(fp, name, value)
            with pytest.warns(fp.CoarsePeaksWarning, match=message):
                e = hist.extremes(out)
        for a, b in zip((e.maximum, e.minimum, e.time_of_maximum, e.time_of_minimum),
                        (sampled.maximum, sampled.minimum, sampled.time_of_maximum,
                         sampled.time_of_minimum)):
            np.testing.assert_array_equal(a, b)
    # at 80 = 40 pieces x 2 outputs the search is made, and finds more than the samples
    monkeypatch.setattr(fp, "MAX_SEARCH", 80)
    with warnings.catch_warnings():
        warnings.simplefilter("error", fp.CoarsePeaksWarning)
        e = hist.extremes(out)
    assert e.maximum[0] > sampled.maximum[0]


def test_combine_sampled_and_input_checks():
    a = Extremes(np.array([1.0, 5.0]), np.array([-1.0, 0.0]), np.array([0.1, 0.2]),
                 np.array([0.3, 0.4]))
    b = Extremes(np.array([2.0, 4.0]), np.array([-3.0, 1.0]), np.array([1.1, 1.2]),
                 np.array([1.3, 1.4]))
    c = combine([a, b])
    np.testing.assert_array_equal(c.maximum, [2.0, 5.0])
    np.testing.assert_array_equal(c.time_of_maximum, [1.1, 0.2])
    np.testing.assert_array_equal(c.peak, [3.0, 5.0])
    np.testing.assert_array_equal(c.time_of_peak, [1.3, 0.2])
    s = sampled_extremes(np.array([[0.0, 2.0, -1.0]]), np.array([0.0, 1.0, 2.0]))
    assert s.maximum[0] == 2.0 and s.time_of_minimum[0] == 2.0
    sys = FirstOrderHold.modal(np.array([1.0]), np.array([0.0]), np.zeros((1, 0)), 0.1)
    with pytest.raises(InputError, match="x"):
        HeldHistory(sys, np.zeros((3, 5)), np.zeros((0, 5)))
    with pytest.raises(InputError, match="dt"):
        FirstOrderHold(np.eye(2), np.zeros((2, 0)), 0.0)


# --- the analyses on the default vehicle ----------------------------------------------


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


def test_release_peaks_are_the_continuous_solutions(vehicle, monkeypatch):
    """The default vehicle's release in the wind (the drag start, zeta 0.02): the true
    peak moment of every section (all modes) is at least the largest sample and equals
    the samples of the same modal solution at a 32 times finer step within that step's
    miss, ``(w_10 dt / 32)^2 / 8`` = 1.2e-5 of the highest mode's share (1e-5 of the
    largest moment allowed; measured 1.0e-6); somewhere it is above the largest sample by
    more than 1e-4 (measured 9.5e-4: the sampled reading missed crests). The screening
    searches fewer than 1 % of the steps (measured 0.08 %). Round-off: 1e-12 of the
    largest moment (measured 3e-13)."""
    searched = []
    original = fp._search

    def counting(sys, ex, RE, z, sign, rows, steps, *args):
        searched.append(rows.size)
        return original(sys, ex, RE, z, sign, rows, steps, *args)

    monkeypatch.setattr(fp, "_search", counting)
    st = launch_in_wind(vehicle, constrained_modes=0, undamped=False)
    monkeypatch.undo()
    (key, r), = st.responses.items()
    n_steps = r.loads.t.size
    outputs = 2 * r.peak_moment.size                      # moment and shear, every N
    assert sum(searched) < 0.01 * 2 * outputs * (n_steps - 1)   # both signs
    sampled = np.abs(r.loads.moment).max(axis=-1)
    peak = r.peak_moment[-1]
    scale = peak.max()
    assert np.all(peak >= sampled - 1e-12 * scale)
    assert np.max(peak - sampled) > 1e-4 * scale
    fine_case = LoadCase(st.system.patterns, np.ones((1, 32 * (n_steps - 1) + 1)),
                         st.dt / 32)
    fine = recover(st.system, fine_case, integrate(st.system, fine_case, r.zeta,
                                                   q0=r.coefficients))
    ref = np.abs(fine.moment).max(axis=-1)
    assert np.all(peak >= ref - 1e-12 * scale)
    assert np.max(peak - ref) <= 1e-5 * scale
    # the times: the exact moment there is the peak; the loads' own extremes agree
    at, _ = r.loads.section_loads_at(r.peak_moment_time[-1])
    np.testing.assert_allclose(np.abs(at), peak, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(r.loads.peak_moment(), peak, rtol=0, atol=1e-12 * scale)


def test_sequential_release_peaks_cross_the_phases():
    """A beam on two shoes let go at 0.0513 and 0.1027 s (between samples of the 3 ms
    grid, 5 per period of the highest mode, 506 rad/s): the phased solution's true
    peaks are never below the coarse samples, above them by > 1e-4, and equal the
    samples of a 128 times finer grid within that grid's miss, ``(w_max dt / 128)^2 / 8``
    of the largest moment (1.7e-5; measured 1.1e-6). The true peaks from both grids
    agree to round-off (1e-9 allowed; measured 1e-15)."""
    model = (StickModel.uniform(10.0, 6, 1.0e7, 1.0e12, 100.0, 25.0)
             .add_spring(3.0, 1.0e7).add_spring(8.0, 1.0e7))
    ld = checked(model, distributed=([0.0, 10.0], [100.0, 100.0]))
    sched = (SupportRelease(0.0513, (3.0,)), SupportRelease(0.1027, (8.0,)))
    kw = dict(n_modes=4, dampings=(0.02,), constrained_modes=0, duration=0.3,
              schedule=sched)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)
        study = launch_release(model, ld, dt=3e-3, **kw)
        fine = launch_release(model, ld, dt=3e-3 / 128, **kw).response("steady wind", 0.02)
    coarse = study.response("steady wind", 0.02)
    w_max = max(float(p.system.modes.omega.max()) for p in study.phases)
    scale = coarse.peak_moment.max()
    sampled = np.abs(coarse.loads.moment).max(axis=-1)
    ref = np.abs(fine.loads.moment).max(axis=-1)
    assert np.all(coarse.peak_moment[-1] >= sampled - 1e-12 * scale)
    assert np.max(coarse.peak_moment[-1] - sampled) > 1e-4 * scale
    assert np.all(coarse.peak_moment[-1] >= ref - 1e-10 * scale)
    assert np.max(coarse.peak_moment[-1] - ref) <= (w_max * 3e-3 / 128) ** 2 / 8 * scale
    np.testing.assert_allclose(coarse.peak_moment, fine.peak_moment, rtol=0,
                               atol=1e-9 * scale)


def test_gust_peaks_are_the_continuous_solutions(vehicle):
    """The default vehicle's 1-cosine gust through the closed loop: the true peak of
    ``M_T`` is at least the largest sample and equals the samples of the same system
    driven by the same piecewise-linear gust on a 16 times finer grid within their miss
    (1e-5 of the largest moment allowed, measured 4.4e-7), and lies above the samples by
    > 1e-5 (measured 1.0e-4). The true peaks from both grids agree to 1e-9 (measured
    2e-11: the two propagations' round-off over 1900 and 30000 steps)."""
    model = flight_model(vehicle)
    g = gust_response(model, "1-cosine", vehicle.units.design_gust_speed,
                      model.condition.velocity * first_bending_period(model))
    peak = g.peak_moment()
    sampled = np.abs(g.moment).max(axis=-1)
    scale = peak.max()
    assert np.all(peak >= sampled - 1e-12 * scale)
    assert np.max(peak - sampled) > 1e-5 * scale
    t = np.linspace(g.t[0], g.t[-1], 16 * (g.t.size - 1) + 1)
    fine = response_to(model, t, np.interp(t, g.t, g.alpha_g))
    ref = np.abs(fine.moment).max(axis=-1)
    assert np.all(peak >= ref - 1e-10 * scale)
    assert np.max(peak - ref) <= 1e-5 * scale
    np.testing.assert_allclose(fine.peak_moment(), peak, rtol=0, atol=1e-9 * scale)


def test_thrust_step_reference_peaks(vehicle):
    """Case D's modal step reference (free missile, step T - W; 0.2 s): the true largest
    compression is never below the samples and equals the samples at 32 times the step
    within their miss (1e-6 of the largest load allowed, measured 6e-9; the sampled
    reading misses by 6e-5)."""
    m = longitudinal_model(vehicle)
    chain, full = m.chain, m.thrust.full
    dt, duration = resolving_step(chain), 0.2
    peak = step_modal(chain, full, dt, duration)
    static = held_static_loads(chain, full)
    sampled = np.max(static + step_response_loads(chain, full - chain.weight, dt,
                                                  duration), axis=0)
    ref = np.max(static + step_response_loads(chain, full - chain.weight, dt / 32,
                                              duration), axis=0)
    scale = np.abs(peak).max()
    assert np.all(peak >= sampled - 1e-12 * scale)
    assert np.all(peak >= ref - 1e-12 * scale)
    assert np.max(peak - ref) <= 1e-6 * scale
    assert np.max(peak - sampled) > 10 * np.max(peak - ref)


def test_shock_exact_history_peaks(vehicle):
    """The ground-shock exact history: its true moment peaks against the history
    sampled at 800 points per period of the highest mode (miss ``1 - cos(pi / 800)`` =
    7.7e-6 of a crest: 1e-5 of the largest moment allowed), and never below 100 points
    per period (the reading before, 5e-4 low at most)."""
    r = shock_analysis(vehicle, n_modes=6)
    ring = 3.0 / float(r.modes.frequency.min())
    ref = sampled_exact_peaks(r.modes, r.bounds.gamma, r.record.acceleration,
                              r.record.sample_rate, r.options.zeta, points_per_period=800,
                              ring_down=2 * ring)
    scale = r.exact.moment.max()
    assert np.all(r.exact.moment >= ref.moment - 1e-12 * scale)
    assert np.max(r.exact.moment - ref.moment) <= 1e-5 * scale
    coarse = sampled_exact_peaks(r.modes, r.bounds.gamma, r.record.acceleration,
                                 r.record.sample_rate, r.options.zeta, ring_down=2 * ring)
    assert np.all(r.exact.moment >= coarse.moment - 1e-12 * scale)
    i = np.unravel_index(np.argmax(r.exact.moment), r.exact.moment.shape)
    assert r.summary.exact_moment == r.exact.moment[i]
    e = node_section(r.modes.element_x, float(r.modes.element_x[i[0], i[1]]))
    assert r.exact.time_of_moment[e] >= 0.0


def test_gust_shear_is_the_mode_acceleration_shear_and_its_peak_is_true():
    """The gust's shear history is the patterns' pseudostatic shear minus the modes'
    acceleration terms, as the moment is; its exact map reproduces the samples, and its
    true peak is never below them; the shear at the moment's peak time equals the
    history there (taken at a sample time: the map reproduces the samples to round-off
    of the C x + D u products)."""
    from loads.analyses.flight import flight_analysis
    from loads.vehicle import default_vehicle

    g = flight_analysis(default_vehicle(), n_modes=4).gust
    scale = np.abs(g.shear).max()
    e = g.shear_extremes()
    # never below a sample but for the round-off of the step's Chebyshev expansion and
    # the C x + D u sums over ~100 states (2.8e-12 of the scale measured)
    assert np.all(e.peak >= np.abs(g.shear).max(axis=-1) - 1e-10 * scale)
    k = np.argmax(np.abs(g.moment), axis=-1)
    t_k = g.t[k]
    _, v = g.section_loads_at(t_k)
    v_samples = np.take_along_axis(g.shear, k[..., None], -1)[..., 0]
    np.testing.assert_allclose(v, v_samples, rtol=0, atol=1e-9 * scale)

"""Longitudinal chain: modes, static state, dashpot calibration, thrust transient."""

import numpy as np
import pytest

from fem import InputError, ModelError
from spring_mass.chain import Chain
from spring_mass.damping import calibrate_dashpots, complex_damping
from spring_mass.thrust import Release, ThrustCurve
from spring_mass.transient import simulate

G = 9.80665  # the examples are SI: standard gravity, m/s^2


def rod(n, L=30.0, EA=3e9, rhoA=3000.0, gravity=G, k0=None):
    """Uniform rod as n lumped masses at element centres, the aft one on the launcher
    spring. With k0 = EA/(h/2) the launcher spring is the half element to a fixed end."""
    h = L / n
    nodes = [(f"n{i}", (i + 0.5) * h, rhoA * h) for i in range(n)]
    springs = [(f"n{i}", f"n{i + 1}", EA / h) for i in range(n - 1)]
    return Chain.build(nodes, springs, base=f"n{n - 1}",
                       launcher_stiffness=EA / (h / 2) if k0 is None else k0,
                       thrust_node=f"n{n - 1}", gravity=gravity)


def test_lumped_rod_converges_to_fixed_free_frequencies_at_second_order():
    """Fixed-free rod: omega_n = (2n - 1) pi c / 2L. Lumped masses converge at O(h^2):
    the fitted slope of the first three modes lies in (1.95, 2.05)."""
    L, EA, rhoA = 30.0, 3e9, 3000.0
    c = np.sqrt(EA / rhoA)
    exact = np.array([(2 * k - 1) * np.pi * c / (2 * L) for k in (1, 2, 3)])
    ns = np.array([20, 40, 80, 160])
    err = np.array([np.abs(rod(n).modes("launcher", 3).omega / exact - 1) for n in ns])
    slopes = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert np.all((slopes > 1.95) & (slopes < 2.05)), slopes


def test_free_free_rod_has_one_rigid_mode_and_the_exact_spectrum_limit():
    md = rod(200).modes("free", 3)
    assert md.n_rigid == 1 and md.frequency[0] < 1e-6 * md.frequency[1]
    assert md.frequency[1] == pytest.approx(np.sqrt(3e9 / 3000.0) / 60.0, rel=1e-4)


def test_static_state_carries_the_weight():
    ch = rod(10)
    st = ch.static_state()
    assert st.launcher_force == pytest.approx(ch.weight, rel=1e-12)
    # Each spring carries the weight of the masses forward of it.
    above = np.cumsum(ch.mass * ch.gravity)[:-1]
    np.testing.assert_allclose(st.spring_preload, above, rtol=1e-12)


def test_two_mass_free_free_step_response_peak():
    """Free two-mass system under a step F on the aft mass: the spring peaks at
    2 F m_fwd / (m_fwd + m_aft) (dynamic factor 2 on the inertia share). The step is a
    1e-7 s ramp, whose effect on the peak is (w t_r)^2 / 24 ~ 1e-11; sampling the output
    every 1e-5 s can miss the crest by at most (w dt)^2 / 2 = 2.4e-7 (w = 69 rad/s)."""
    mf, ma, k, F = 300.0, 700.0, 1e6, 5e4
    ch = Chain.build([("f", 0.0, mf), ("a", 1.0, ma)], [("f", "a", k)], base="a",
                     launcher_stiffness=1e8, thrust_node="a", gravity=0.0)
    tr = simulate(ch, ThrustCurve(np.array([0.0, 1e-7]), np.array([0.0, F])),
                  Release(time=0.0), duration=0.2, dt=1e-5)
    assert tr.liftoff_times == (0.0,)
    peak, _ = tr.max_compression()
    # Compression of the spring = force pushing the forward mass: F is thrust forward on
    # the aft mass, so the spring is compressed.
    assert peak[0] == pytest.approx(2 * F * mf / (mf + ma), rel=1e-6)


def test_undamped_transient_conserves_energy():
    """Held phase without damping: the work of the thrust equals kinetic + strain energy
    at every output instant (DOP853 at rtol 1e-10: energy error ~1e-9 relative)."""
    ch = rod(12)
    curve = ThrustCurve.raised_cosine(0.8 * ch.weight, 0.3)
    tr = simulate(ch, curve, Release(time=1.5), duration=1.5, dt=1e-3)  # held throughout
    K = ch.stiffness(launcher=True)
    x, v = tr.x, tr.v
    energy = 0.5 * np.einsum("ti,i,ti->t", v, ch.mass, v) + 0.5 * np.einsum(
        "ti,ij,tj->t", x, K.toarray(), x)
    # Work of the thrust: integral of (-T) v_thrust dt, trapezoid on the fine output.
    power = -tr.thrust * v[:, ch.thrust_node]
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(tr.t))])
    scale = np.abs(energy).max()
    # Trapezoidal work on a 1 ms grid is the limiting error, O((w dt)^2) (measured
    # 1.1e-5 of the peak energy); the integrator's own error is ~1e-9.
    assert np.max(np.abs(energy - work)) < 1e-4 * scale


def test_release_below_weight_stays_then_lifts_off_exactly_when_launcher_unloads():
    ch = rod(8)
    curve = ThrustCurve.raised_cosine(1.5 * ch.weight, 1.0)
    tr = simulate(ch, curve, Release(thrust=0.5 * ch.weight), duration=1.5, dt=1e-3)
    assert tr.release_time == pytest.approx(curve.time_at(0.5 * ch.weight))
    assert len(tr.liftoff_times) >= 1
    t_lift = tr.liftoff_times[0]
    i = np.searchsorted(tr.t, t_lift)
    # The launcher force is zero at the lift-off event and never negative after release.
    assert abs(tr.launcher_force[i]) < 1e-6 * ch.weight
    after = tr.t > tr.release_time
    assert np.all(tr.launcher_force[after] >= -1e-6 * ch.weight)


def test_dashpot_calibration_light_damping_is_accurate():
    """A single light target (0.5 %): eq. 59 is first order in c, so the complex-mode
    ratio must match to O(zeta^2) ~ 1e-5 relative... measured 2e-6."""
    cal = calibrate_dashpots(rod(20), [(i, i + 1) for i in range(19)], [0.005])
    assert cal.achieved[0] == pytest.approx(0.005, rel=1e-4)
    assert np.all(cal.constants >= 0)


def test_dashpot_calibration_refinement_reaches_targets():
    cal0 = calibrate_dashpots(rod(20), [(i, i + 1) for i in range(19)], [0.02] * 3)
    assert np.max(np.abs(cal0.approximation_error)) > 1e-3  # eq. 59 alone is off
    cal = calibrate_dashpots(rod(20), [(i, i + 1) for i in range(19)], [0.02] * 3, refine=8)
    np.testing.assert_allclose(cal.achieved, 0.02, rtol=1e-4)
    np.testing.assert_allclose(complex_damping(cal.chain)[:3], cal.achieved, rtol=1e-12)


def test_bad_inputs():
    with pytest.raises(InputError, match="mass"):
        Chain.build([("a", 0.0, -1.0), ("b", 1.0, 1.0)], [("a", "b", 1.0)], "b", 1.0, "b",
                    gravity=G)
    with pytest.raises(InputError, match="spring"):
        Chain.build([("a", 0.0, 1.0), ("b", 1.0, 1.0)], [("a", "b", 0.0)], "b", 1.0, "b",
                    gravity=G)
    with pytest.raises(InputError, match="launcher_stiffness"):
        Chain.build([("a", 0.0, 1.0), ("b", 1.0, 1.0)], [("a", "b", 1.0)], "b", -1.0, "b",
                    gravity=G)
    with pytest.raises(ModelError, match="not connected"):
        Chain.build([("a", 0.0, 1.0), ("b", 1.0, 1.0), ("c", 2.0, 1.0)], [("a", "b", 1.0)],
                    "b", 1.0, "b", gravity=G)
    with pytest.raises(InputError, match="increase"):
        ThrustCurve(np.array([0.0, 1.0, 0.5]), np.array([0.0, 1.0, 2.0]))
    with pytest.raises(InputError, match="never reached"):
        Release(thrust=1e9).instant(ThrustCurve.raised_cosine(1e6, 1.0))
    with pytest.raises(InputError, match="exactly one"):
        Release(thrust=1.0, time=1.0)
    with pytest.raises(InputError, match="more modes"):
        calibrate_dashpots(rod(4), [(0, 1)], [0.01] * 5)
    with pytest.raises(InputError, match="pairs"):
        calibrate_dashpots(rod(4), [], [0.01])
    with pytest.raises(InputError, match="zeta"):
        calibrate_dashpots(rod(4), [(0, 1)], [1.5])
    with pytest.raises(InputError, match="release"):
        simulate(rod(4), ThrustCurve.raised_cosine(1e6, 1.0), Release(time=5.0), duration=1.0)


def test_direct_exact_ivp_and_modal_agree_through_release():
    """Held build-up, release at full thrust (lift-off at release), free flight, three
    independent solutions (validation.cases.longitudinal.three_solutions). Undamped, so
    the modal solution is exact: exact vs modal to 1e-9 of max |x| (round-off of ~10^4
    steps); solve_ivp (DOP853, rtol 1e-10) to 1e-7."""
    from validation.cases.longitudinal import three_solutions

    err_modal, err_ivp = three_solutions(rod(10))
    assert err_modal < 1e-9
    assert err_ivp < 1e-7


def test_release_from_hold_is_the_free_free_step_response():
    """A missile held in static equilibrium at full thrust and released behaves as a
    free-free missile under a step T - W at the base (seed sec. 5.3.2, case D): the
    exact propagation from the held state equals the modal step response added to the
    held static loads (undamped: exact, round-off 1e-9 of the peak)."""
    from spring_mass.modal import held_static_loads, step_response_loads
    from spring_mass.transient import release_from_hold

    ch = rod(10)
    T = 1.4 * ch.weight
    tr = release_from_hold(ch, T, duration=0.5, dt=1e-4)
    modal = held_static_loads(ch, T)[None, :] + step_response_loads(ch, T - ch.weight, 1e-4, 0.5)
    peak = np.abs(tr.spring_load).max()
    np.testing.assert_allclose(modal, tr.spring_load, atol=1e-9 * peak)


def test_lift_off_and_touch_down_are_located_exactly():
    """Thrust rises above the weight for a moment and falls back: the missile lifts off,
    falls and lands on the launcher again. The exact and solve_ivp solutions agree on
    both event times (to the ivp tolerance) and the launcher force is zero at each."""
    ch = rod(8)
    W = ch.weight
    curve = ThrustCurve(np.array([0.0, 0.3, 0.5, 0.7]), np.array([0.0, 1.3 * W, 1.3 * W, 0.0]))
    kw = dict(duration=2.0, dt=1e-3)
    exact = simulate(ch, curve, Release(time=0.1), **kw)
    ivp = simulate(ch, curve, Release(time=0.1), method="ivp", **kw)
    assert len(exact.liftoff_times) >= 1 and len(exact.touchdown_times) >= 1
    assert exact.touchdown_times[0] > exact.liftoff_times[0]
    np.testing.assert_allclose(exact.liftoff_times[0], ivp.liftoff_times[0], atol=1e-8)
    np.testing.assert_allclose(exact.touchdown_times[0], ivp.touchdown_times[0], atol=1e-7)
    for t_ev in (exact.liftoff_times[0], exact.touchdown_times[0]):
        i = np.searchsorted(exact.t, t_ev)
        assert abs(exact.launcher_force[i]) < 1e-6 * W
    # Airborne between the two events: no launcher force.
    air = (exact.t > exact.liftoff_times[0] + 1e-6) & (exact.t < exact.touchdown_times[0] - 1e-6)
    assert air.any() and np.all(exact.launcher_force[air] == 0.0)


def two_mass(c, k=1e6, m1=300.0, m2=700.0):
    return Chain.build([("f", 0.0, m1), ("a", 1.0, m2)], [("f", "a", k)], base="a",
                       launcher_stiffness=1e8, thrust_node="a", dashpots=[("f", "a", c)],
                       gravity=G)


@pytest.mark.parametrize("zeta", [0.05, 0.5, 2.5])
def test_complex_damping_of_a_two_mass_oscillator_matches_closed_form(zeta):
    """Free two-mass system with a dashpot across its spring: one relative mode,
    zeta = c / (2 sqrt(k mu)), mu = m1 m2 / (m1 + m2), under- or overdamped (a real
    pole pair). Round-off only."""
    k, m1, m2 = 1e6, 300.0, 700.0
    mu = m1 * m2 / (m1 + m2)
    z = complex_damping(two_mass(2 * zeta * np.sqrt(k * mu)), "free")
    assert z[0] == 0.0
    assert z[1] == pytest.approx(zeta, rel=1e-9)


def test_complex_damping_assigns_each_pole_once():
    """On the default vehicle's calibrated chain no two modes share a pole (the review
    found duplicated ratios before the assignment)."""
    from loads.vehicle import default_vehicle
    from loads.vehicle.longitudinal import longitudinal_model

    chain = longitudinal_model(default_vehicle()).chain
    z = complex_damping(chain, "launcher")
    assert len(np.unique(np.round(z, 12))) == chain.n


def test_dashpot_calibration_refuses_unreachable_targets():
    with pytest.raises(ModelError, match="cannot give"):
        calibrate_dashpots(rod(20), [(i, i + 1) for i in range(19)], [0.02, 0.0])


def test_dashpot_refinement_keeps_its_best_and_warns_when_it_stalls():
    with pytest.warns(UserWarning, match="too heavy"):
        cal = calibrate_dashpots(rod(6), [(i, i + 1) for i in range(5)], [0.6], refine=20)
    first = calibrate_dashpots(rod(6), [(i, i + 1) for i in range(5)], [0.6])
    assert abs(cal.achieved[0] - 0.6) <= abs(first.achieved[0] - 0.6)


def test_chain_orientation_and_dashpot_rules():
    with pytest.raises(InputError, match="fwd node"):
        Chain.build([("f", 0.0, 1.0), ("a", 1.0, 1.0)], [("a", "f", 1.0)], "a", 1.0, "a",
                    gravity=G)
    with pytest.raises(InputError, match="parallel"):
        Chain.build([("f", 0.0, 1.0), ("m", 0.5, 1.0), ("a", 1.0, 1.0)],
                    [("f", "m", 1.0), ("m", "a", 1.0)], "a", 1.0, "a",
                    dashpots=[("f", "a", 1.0)], gravity=G)
    with pytest.raises(InputError, match="thrust\\[0\\]"):
        ThrustCurve(np.array([0.05, 0.3]), np.array([1e5, 2e5]))


def test_short_bounce_is_found_with_a_coarse_output_step():
    """The same lift-off/touch-down history with output every 1 ms and every 20 ms: the
    coarse run finds the same events (root-finding inside the step on the exact
    solution, including the turn of the base velocity)."""
    ch = rod(8)
    W = ch.weight
    curve = ThrustCurve(np.array([0.0, 0.3, 0.5, 0.7]), np.array([0.0, 1.3 * W, 1.3 * W, 0.0]))
    fine = simulate(ch, curve, Release(time=0.1), duration=1.5, dt=1e-3)
    coarse = simulate(ch, curve, Release(time=0.1), duration=1.5, dt=2e-2)
    np.testing.assert_allclose(coarse.liftoff_times, fine.liftoff_times, atol=1e-9)
    np.testing.assert_allclose(coarse.touchdown_times, fine.touchdown_times, atol=1e-9)


def test_default_output_step_resolves_the_highest_mode():
    from spring_mass.transient import resolving_step

    ch = rod(10)
    f_max = max(ch.modes("launcher").frequency.max(), ch.modes("free").frequency.max())
    assert resolving_step(ch) == pytest.approx(1 / (20 * f_max))
    tr = simulate(ch, ThrustCurve.raised_cosine(1.2 * ch.weight, 0.2), Release(time=0.3), 0.4)
    assert np.median(np.diff(tr.t)) == pytest.approx(resolving_step(ch), rel=1e-6)
    np.testing.assert_allclose(tr.load_factor[0], 1.0)  # at rest on the pad


# --- method "peaks": coarse output, exact peaks between samples (issue 13) ---------------


def calibrated_rod(n=10, targets=3):
    return calibrate_dashpots(rod(n), [(i, i + 1) for i in range(n - 1)], [0.02] * targets,
                              refine=6).chain


@pytest.mark.parametrize("damping", ["dashpots", "modal"])
@pytest.mark.parametrize("level", [0.5, 1.2])
def test_peaks_method_matches_the_fine_stepping_method(damping, level):
    """Release below the weight (lift-off later) and above it (lift-off at release).
    Reference: today's stepping method at 1/64 of its default step (1280 samples per
    period of the highest mode), whose sampled crests read low by at most
    1 - cos(pi / 1280) = 3e-6 of a crest carried by the highest mode alone (measured
    2e-8 here, the lower modes carrying the peaks). Hence 1e-6 of the peak; and the
    exact peaks can never lie below a sample of the same solution (1e-12: round-off)."""
    from spring_mass.damping import calibrate_modal_damping
    from spring_mass.transient import resolving_step

    ch = (calibrated_rod() if damping == "dashpots"
          else calibrate_modal_damping(rod(10), [0.02] * 3).chain)
    curve = ThrustCurve.raised_cosine(1.4 * ch.weight, 0.3)
    release = Release(thrust=level * ch.weight)
    new = simulate(ch, curve, release, 1.0, method="peaks")
    ref = simulate(ch, curve, release, 1.0, dt=resolving_step(ch) / 64)
    assert new.liftoff_times[0] == pytest.approx(ref.liftoff_times[0], abs=1e-12)
    comp, _ = ref.max_compression(after=ref.release_time)
    tens, _ = ref.max_tension(after=ref.release_time)
    peak = np.abs(comp).max()
    assert np.max(np.abs(new.peaks.compression - comp)) < 1e-6 * peak
    assert np.max(np.abs(new.peaks.tension - tens)) < 1e-6 * peak
    assert np.all(new.peaks.compression >= comp - 1e-12 * peak)
    assert np.all(new.peaks.tension >= tens - 1e-12 * peak)
    # the output is coarse: 4 samples per period of the highest mode instead of 20
    assert len(new.t) < 0.3 * len(simulate(ch, curve, release, 1.0).t)


def test_peaks_of_a_two_mass_missile_under_a_raised_cosine_build_up():
    """Free two-mass missile (m_f fwd, m_a aft, spring k; no gravity, released at t = 0)
    with a thrust T(t) = T0 (1 - cos(Omega t)) / 2 on the aft mass up to t_r = pi /
    Omega, then T0. The spring load P = k (x_f - x_a) obeys (subtract the two equations
    of motion, m_f x_f'' = -P and m_a x_a'' = P - T):

        P'' + w^2 P = w^2 beta T,   w^2 = k (1/m_f + 1/m_a),  beta = m_f / (m_f + m_a),

    from rest. With y = P / beta, during the rise (particular solutions of the constant
    and the cosine, homogeneous part fixed by y(0) = y'(0) = 0)

        y = T0/2 [1 - (w^2 cos(Omega t) - Omega^2 cos(w t)) / (w^2 - Omega^2)],

    so at t_r (cos(Omega t_r) = -1, sin(Omega t_r) = 0)

        y(t_r) - T0 = T0/2 [(w^2 + Omega^2 cos(w t_r)) / (w^2 - Omega^2) - 1],
        y'(t_r) = -T0/2 Omega^2 w sin(w t_r) / (w^2 - Omega^2),

    and after it y oscillates about T0 with amplitude
    a = sqrt((y(t_r) - T0)^2 + (y'(t_r) / w)^2): the peak is P = beta (T0 + a), reached
    within one period after t_r (the rise stays below it: checked on the closed form).
    The thrust table has 2049 points: its chord error T0 (pi/2048)^2 / 16 = 1.5e-7 T0
    moves the peak by at most about twice that (dynamic factor <= 2), so 1e-6 of it."""
    mf, ma, k, T0, t_r = 300.0, 700.0, 1e6, 5e4, 0.1
    ch = Chain.build([("f", 0.0, mf), ("a", 1.0, ma)], [("f", "a", k)], base="a",
                     launcher_stiffness=1e8, thrust_node="a", gravity=0.0)
    w, W = np.sqrt(k * (1 / mf + 1 / ma)), np.pi / t_r
    beta = mf / (mf + ma)
    y_r = 0.5 * T0 * (1 + (w**2 + W**2 * np.cos(w * t_r)) / (w**2 - W**2))
    v_r = -0.5 * T0 * W**2 * w * np.sin(w * t_r) / (w**2 - W**2)
    peak = beta * (T0 + np.hypot(y_r - T0, v_r / w))
    t = np.linspace(0.0, t_r, 20001)
    rise = beta * 0.5 * T0 * (1 - (w**2 * np.cos(W * t) - W**2 * np.cos(w * t)) / (w**2 - W**2))
    assert rise.max() < peak
    curve = ThrustCurve.raised_cosine(T0, t_r, points=2049)
    tr = simulate(ch, curve, Release(time=0.0), duration=t_r + 2 * (2 * np.pi / w),
                  method="peaks")
    assert tr.peaks.compression[0] == pytest.approx(peak, rel=1e-6)


def test_exact_peak_between_samples_against_a_dense_evaluation():
    """The peak found between coarse samples against the same exact propagation sampled
    1000 times more densely (today's method at dt / 1000): the dense maximum may read
    low by (pi/2 / 1000)^2 / 2 = 1.2e-6 of a crest at most (4 samples per period, so a
    dense step is a 1/4000 period), never high (the reported peak's own bound is below
    1e-12 of it)."""
    ch = calibrated_rod(6, targets=2)
    curve = ThrustCurve.raised_cosine(1.3 * ch.weight, 0.05)
    new = simulate(ch, curve, Release(thrust=1.2 * ch.weight), 0.4, method="peaks")
    dt = float(np.median(np.diff(new.t)))
    dense = simulate(ch, curve, Release(thrust=1.2 * ch.weight), 0.4, dt=dt / 1000)
    comp, _ = dense.max_compression(after=dense.release_time)
    peak = np.abs(new.peaks.compression).max()
    assert np.all(new.peaks.bound < 1e-12 * peak)
    assert np.all(comp <= new.peaks.compression + 1e-12 * peak)
    assert np.all(comp >= new.peaks.compression - 1.2e-6 * peak)
    # The coarse samples alone miss the crests by far more than that: the test can fail.
    coarse, _ = new.max_compression(after=new.release_time)
    assert np.max(new.peaks.compression - coarse) > 1e-4 * peak


def test_modal_damping_gives_the_target_ratios_exactly():
    """Classical damping C = M Phi diag(2 zeta w) Phi^T M: the complex modes keep the
    undamped shapes and have exactly the ratios (eigenvalue round-off, 1e-9); beyond the
    targets the last ratio; off the launcher the free-free elastic modes get the same
    list and the rigid translation none (C 1 = 0 to round-off)."""
    from spring_mass.damping import calibrate_modal_damping

    targets = [0.02, 0.05, 0.01]
    cal = calibrate_modal_damping(rod(12), targets)
    np.testing.assert_allclose(cal.achieved, targets, rtol=1e-9)
    z = complex_damping(cal.chain, "launcher")
    np.testing.assert_allclose(z, targets + [0.01] * 9, rtol=1e-9)
    zf = complex_damping(cal.chain, "free")
    assert zf[0] == 0.0
    np.testing.assert_allclose(zf[1:], targets + [0.01] * 8, rtol=1e-9)
    C = cal.chain.damping("free").toarray()
    assert np.abs(C @ np.ones(12)).max() < 1e-9 * np.abs(C).max()
    assert not cal.chain.dashpots  # it replaces them
    with pytest.raises(InputError, match="more modes"):
        calibrate_modal_damping(rod(4), [0.01] * 5)
    with pytest.raises(InputError, match="zeta"):
        calibrate_modal_damping(rod(4), [1.2])


def test_dashpot_failure_names_the_damping_model_key():
    with pytest.raises(ModelError, match=r'\[longitudinal\] damping_model = "modal"'):
        calibrate_dashpots(rod(20), [(i, i + 1) for i in range(19)], [0.02, 0.0])


def test_method_is_checked_before_computing():
    from spring_mass.transient import release_from_hold

    with pytest.raises(InputError, match="method"):
        simulate(rod(4), ThrustCurve.raised_cosine(1e6, 1.0), Release(time=0.1), 1.0,
                 method="fast")
    with pytest.raises(InputError, match="method"):
        release_from_hold(rod(4), 2 * rod(4).weight, 1.0, method="ivp")

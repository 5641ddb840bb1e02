r"""The swivelled engine in the axial inertia field (loads.flight.model, issue 15 point 5):
the closed-loop poles of a rigid missile against its characteristic polynomial derived
by hand, the stiffness terms as the Hessian of the field's potential, and the size of
the effect (default vehicle, a heavy engine on a short vehicle, a massless engine).

The rigid missile: a tube with the default nose profile, no elastic mode kept
(``n_modes=0``), the engine a point mass ``l`` aft of the gimbal, an ideal servo (no
valve lag, stiff oil: ``delta_a' = omega_a (delta_c - delta_a)``), no compensation
(``G_c = 1``), gyros seeing ``theta`` itself.
"""

from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from beams import StickModel
from fem.errors import InputError
from loads.flight.model import FlightModel, build, flight_model
from loads.flight.stability import stability
from loads.vehicle import Actuator, ControlSystem, default_vehicle

COND = default_vehicle().flight_condition()  # max q: t = 60 s, 350 m/s


def rigid_missile(length=30.0, engine_mass=1900.0, engine_inertia=300.0, offset=0.8,
                  thrust=1.44e6, n_modes=0, EI=1e10, **control) -> FlightModel:
    """The rigid missile of the module docstring: the default vehicle's tube length,
    engine (1900 kg, 0.8 m aft of the gimbal at ``length - 2.2``), thrust and
    autopilot gains unless given; ``control`` overrides :class:`ControlSystem` fields."""
    model = StickModel(stations=[0.0, 1.5, 3.5, length], EI=EI, KAG=EI, rhoA=2500.0,
                       rhoI=50.0, diameter=[1.0, 2.3, 3.0], elements_per_bay=3)
    gimbal = length - 2.2
    model = model.add_mass(gimbal + offset, engine_mass, engine_inertia, "engine")
    servo = Actuator(loop_gain=30.0, stiffness=1e8, area_arm=0.005)  # ideal: tau = 0, c = 0
    ctrl = ControlSystem(**{**dict(gyro_station=length / 3, attitude_gain=1.5,
                                   rate_gain=0.8, actuator=servo, engine_damping=1.8e5),
                            **control})
    return build(model, thrust, gimbal, COND, ctrl, n_modes=n_modes)


def hand_polynomial(m: FlightModel, swivel_field: bool = True) -> np.ndarray:
    r"""Characteristic polynomial of the rigid missile, derived by hand (coefficients,
    highest power first); ``swivel_field=False``: without the swivel's axial-field terms
    (the model before them: eq 23's pendulum without its ``theta``, no moment ``-m_e l a_x
    delta``).

    Unknowns ``v = y'``, ``theta``, ``delta``, ``delta_a`` (Laplace, zero initial state).
    ``mu = m_e l``, ``c = J_e + m_e l (x_e - x_cg)``, ``I_e = J_e + m_e l^2``, ``N`` and
    ``A_m = int w (x - x_cg) dx`` the aero force and moment per rad, ``alpha_T = -theta -
    v / V``, ``l_c = x_g - x_cg``, ``F = m_e l a_x``:

    * drift: ``(M s + N/V) v + mu s^2 delta + (N + T) theta + T_c delta = 0``
      (the tilted thrust ``-T theta``, the swivelled ``-T_c delta``);
    * pitch: ``(A_m/V) v + (I s^2 + A_m) theta + (c s^2 + T_c l_c + F) delta = 0``
      (``F delta``: the CG shift ``m_e l delta / M`` off the thrust line);
    * engine: ``mu s v + (c' s^2 + R) theta + (I_e s^2 + B_e s + K) delta = K_a delta_a``
      with ``c' = c``, ``mu' = mu`` (eq 23; 0 with eq 22), ``R = F`` (the pendulum's
      ``theta``; 0 with eq 22 or without the field terms), ``K = K_a + K_e + F`` (``F``
      only with eq 23);
    * servo: ``(s + omega_a) delta_a = omega_a (K_theta + K_R s) theta``.

    Rows ``y, theta, delta`` with ``delta_a = 0`` are the 3x3 matrix ``[[a, b, e], [f, g,
    h], [p, r, k]]``: ``a = M s + n``, ``n = N/V``, ``b = N + T``, ``e = mu s^2 + T_c``,
    ``f = A_m/V``, ``g = I s^2 + A_m``, ``h = c s^2 + P``, ``P = T_c l_c + F``, ``p = mu'
    s``, ``r = c' s^2 + R``, ``k = I_e s^2 + B_e s + K``. Its determinant, by the first
    row, ``D_3 = a (g k - h r) - b (f k - h p) + e (f r - g p)``, is

    ``g k - h r = G_4 s^4 + G_3 s^3 + G_2 s^2 + G_1 s + G_0`` with ``G_4 = I I_e - c c'``,
    ``G_3 = I B_e``, ``G_2 = I K + A_m I_e - c R - c' P``, ``G_1 = A_m B_e``, ``G_0 = A_m K
    - P R``;

    ``d_5 = M G_4 - I mu mu'`` (the mass matrix's determinant), ``d_4 = M G_3 + n G_4 + f c'
    mu``, ``d_3 = M G_2 + n G_3 + b c mu' - A_m mu mu' - I mu' T_c``, ``d_2 = M G_1 + n G_2
    - b f I_e + f mu R + f c' T_c``, ``d_1 = M G_0 + n G_1 - b (f B_e - P mu') - A_m mu'
    T_c``, ``d_0 = n G_0 - b f K + f R T_c``.

    The servo row ``[0, -omega_a C, 0, s + omega_a]`` (``C = K_theta + K_R s``) and the
    column ``[0, 0, -K_a, s + omega_a]`` of ``delta_a`` add ``K_a omega_a C (a h - e f)``
    with ``a h - e f = M c s^3 + h_2 s^2 + M P s + h_0``, ``h_2 = n c - mu f``, ``h_0 = n P
    - T_c f``: ``det = (s + omega_a) D_3 + K_a omega_a C (a h - e f)``, degree 6, whose
    coefficients follow. (Check: a massless engine on an infinitely stiff and fast servo
    leaves ``(a g - b f) + C (a P - T_c f)``, the classic attitude loop of
    tests/test_flight.py.)
    """
    ctl, eng, act = m.control, m.engine, m.control.actuator
    M, I, T, V = m.mass, m.inertia, m.thrust, m.condition.velocity
    Tc = T * ctl.swivel_fraction
    mu = eng.mass * eng.offset
    c = eng.inertia + mu * (m.engine_x - m.cg)
    Ie, B = eng.gimbal_inertia, eng.damping
    eq23 = eng.equation == "eq23"
    mu_, c_ = (mu, c) if eq23 else (0.0, 0.0)
    F = mu * m.axial_acceleration
    P = Tc * (m.gimbal - m.cg) + (F if swivel_field else 0.0)
    R = F if swivel_field and eq23 else 0.0
    K = act.stiffness + eng.spring + (F if eq23 else 0.0)
    N, Am = m.normal_force, m.aero_moment
    n, f, b = N / V, Am / V, N + T
    wa, Ka, Kt, KR = act.loop_gain, act.stiffness, ctl.attitude_gain, ctl.rate_gain
    G4, G3, G2, G1, G0 = I * Ie - c * c_, I * B, I * K + Am * Ie - c * R - c_ * P, Am * B, \
        Am * K - P * R
    d5 = M * G4 - I * mu * mu_
    d4 = M * G3 + n * G4 + f * c_ * mu
    d3 = M * G2 + n * G3 + b * c * mu_ - Am * mu * mu_ - I * mu_ * Tc
    d2 = M * G1 + n * G2 - b * f * Ie + f * mu * R + f * c_ * Tc
    d1 = M * G0 + n * G1 - b * (f * B - P * mu_) - Am * mu_ * Tc
    d0 = n * G0 - b * f * K + f * R * Tc
    h3, h2, h1, h0 = M * c, n * c - mu * f, M * P, n * P - Tc * f
    k = Ka * wa
    return np.array([d5,
                     d4 + wa * d5,
                     d3 + wa * d4 + k * KR * h3,
                     d2 + wa * d3 + k * (KR * h2 + Kt * h3),
                     d1 + wa * d2 + k * (KR * h1 + Kt * h2),
                     d0 + wa * d1 + k * (KR * h0 + Kt * h1),
                     wa * d0 + k * Kt * h0])


def match(got: np.ndarray, want: np.ndarray) -> float:
    """Largest ``min |got - s| / |s|`` over the wanted roots ``s``."""
    return max(float(np.min(np.abs(got - s)) / abs(s)) for s in want)


def poles(m: FlightModel) -> np.ndarray:
    return np.asarray(m.closed_loop().poles())


def without_swivel_field(m: FlightModel) -> FlightModel:
    """``m`` with the axial field's swivel terms taken out again (the model before them):
    ``K_theta_delta`` and, with eq 23, the engine row's ``K_delta_theta`` (its ``psi_g``
    share was there before) removed from ``-M^-1 K`` in the documented state layout
    ``[theta, q, delta, y', theta', q', delta', delta_a, (w)]``."""
    nz = m.mass_matrix.shape[0]
    F = m.engine.mass * m.engine.offset * m.axial_acceleration
    dK = np.zeros((nz, nz))
    dK[1, -1] = F
    if m.engine.equation == "eq23":
        dK[-1, 1] = F
    A = m.A.copy()
    A[nz - 1:2 * nz - 1, :nz - 1] += np.linalg.solve(m.mass_matrix, dK)[:, 1:]
    return replace(m, A=A, stiffness=m.stiffness - dK)


def rigid_body(p: np.ndarray) -> np.ndarray:
    """The three slowest closed-loop poles: drift and the attitude pair."""
    return p[np.argsort(np.abs(p))][:3]


def shift(m: FlightModel) -> np.ndarray:
    """Relative move ``|s - s_0| / |s_0|`` of each rigid-body pole ``s_0`` of the model
    without the swivel field terms to the pole ``s`` of the model it becomes (one-to-one
    assignment over all poles: on a heavy engine two real attitude roots merge into a
    pair, and nearest poles would count one twice)."""
    new, old = poles(m), poles(without_swivel_field(m))
    cost = np.abs(old[:, None] - new[None, :]) / np.abs(old)[:, None]
    i, j = linear_sum_assignment(cost)
    slow = np.argsort(np.abs(old))[:3]
    return cost[i, j][np.argsort(i)][slow]


CASES = {
    "default engine": {},
    "part of the thrust swivels, bellows spring": dict(swivel_fraction=0.75,
                                                       engine_spring=2e6),
    "eq 22": dict(swivel_equation="eq22"),
    "heavy engine, short vehicle": dict(length=12.0, engine_mass=8000.0,
                                        engine_inertia=2000.0, offset=1.0, thrust=1.0e6),
}


@pytest.mark.parametrize("case", CASES)
def test_rigid_closed_loop_poles_are_the_hand_polynomial_roots(case):
    m = rigid_missile(**CASES[case])
    assert m.n_modes == 0 and m.n_plant == 6  # theta, delta, y', theta', delta', delta_a
    got = poles(m)
    want = np.roots(hand_polynomial(m))
    assert got.size == want.size == 6
    # a 6x6 eigenproblem against the roots of a sextic: round-off (seen 3e-12)
    assert match(got, want) <= 1e-9
    # both ways round, so that no pole is matched twice
    assert match(want, got) <= 1e-9
    # the polynomial without the swivel terms misses by far more (seen 1.1e-3 to 0.43)
    assert match(got, np.roots(hand_polynomial(m, swivel_field=False))) > 1e-4
    # and the model with them taken out is that polynomial's: the helper below is exact
    assert match(poles(without_swivel_field(m)),
                 np.roots(hand_polynomial(m, swivel_field=False))) <= 1e-9


def test_the_rigid_model_has_its_stability_table():
    # n_modes=0 (build only): poles labelled against the rigid cubic and the servo-engine
    # block, margins of the one (rigid) band; flight_model keeps at least one mode
    tab = stability(rigid_missile())
    assert tab.stable and [b.band for b in tab.margins] == ["rigid"]
    assert {p.label for p in tab.poles} == {"rigid body", "servo-engine"}
    with pytest.raises(InputError, match="n_modes"):
        flight_model(default_vehicle(), n_modes=0)


def test_the_rigid_model_is_the_limit_of_a_stiff_one():
    # One elastic mode kept on a stiff tube: its coupling moves the rigid missile's poles
    # by O((|s| / omega_1)^2), i.e. as 1 / EI (seen 1.35e-5 at EI = 1e15, 1.35e-7 at 1e17)
    want = np.roots(hand_polynomial(rigid_missile()))
    err = [match(poles(rigid_missile(n_modes=1, EI=EI)), want) for EI in (1e15, 1e17)]
    assert err[0] < 1e-4
    np.testing.assert_allclose(err[0] / err[1], 100.0, rtol=0.05)


@pytest.fixture(scope="module")
def fm():
    return flight_model(default_vehicle(), n_modes=5)


@pytest.mark.parametrize("equation", ["eq23", "eq22"])
def test_swivel_stiffness_is_the_hessian_of_the_axial_field_potential(fm, equation):
    m = fm if equation == "eq23" else flight_model(
        default_vehicle(), control=replace(fm.control, swivel_equation="eq22"), n_modes=5)
    N, K, Mz = m.n_modes, m.stiffness, m.mass_matrix
    F = m.engine.mass * m.engine.offset * m.axial_acceleration
    Tc = m.thrust * m.control.swivel_fraction
    tilt = np.concatenate([[0.0, 1.0], m.psi_g])  # d(theta + psi_el(x_g)) / d[y, theta, q]
    # airframe column: the swivelled thrust at the gimbal (-T_c delta on [1, l_c, phi_g])
    # plus the field's F in the pitch row, with either engine equation; the modal rows'
    # F psi_g is left out with the recovery's load (module docstring): thrust alone
    thrust = Tc * np.concatenate([[1.0, m.gimbal - m.cg], m.phi_g])
    field = np.zeros(N + 2)
    field[1] = F
    np.testing.assert_allclose(K[:-1, -1], thrust + field, rtol=1e-12, atol=1e-9 * F)
    if equation == "eq22":
        assert np.all(K[-1, :-1] == 0)  # the seed's short engine equation
        return
    # engine row: the Hessian's row (the pendulum sees theta + psi_el(x_g))
    np.testing.assert_allclose(K[-1, :-1], F * tilt, rtol=1e-12)
    # the delta-delta entry: servo spring, bellows and the pendulum
    np.testing.assert_allclose(K[-1, -1], m.control.actuator.stiffness + m.engine.spring + F,
                               rtol=1e-15)
    # so the field's rigid-body part is symmetric: K_theta_delta (less the thrust's) is
    # K_delta_theta
    np.testing.assert_allclose(K[1, -1] - thrust[1], K[-1, 1], rtol=1e-12)
    # A tilted vehicle thrusting along its axis leaves the engine unloaded: the pendulum's
    # theta part F theta cancels the inertial coupling m_e l y'' of the drift acceleration
    # y'' = -a_x theta of the tilted thrust (exact: both are m_e l a_x theta)
    np.testing.assert_allclose(K[-1, 1], Mz[-1, 0] * m.axial_acceleration, rtol=1e-15)


def test_default_vehicle_rigid_poles_move_by_0p2_percent(fm):
    # The ratio of the new moment to the control moment, m_e l / (M (x_g - x_cg)):
    # 1900 x 0.8 / (76 835 x 10.15) = 1.95e-3 on the default vehicle at max q
    eps = fm.engine.mass * fm.engine.offset / (fm.mass * (fm.gimbal - fm.cg))
    np.testing.assert_allclose(eps, 1.95e-3, rtol=5e-3)
    # measured: the attitude pair 1.86e-3, the drift root 2.01e-3 (5 modes; 1.86e-3 and
    # 2.02e-3 with the 10 of the CLI and the validation report), about eps
    d = shift(fm)
    assert np.all((d > 0.5 * eps) & (d < 1.5 * eps)), d
    # it raises the control moment: the attitude pair moves to more damping (Re s: -1.2221
    # -> -1.2256 with 10 modes)
    new, old = rigid_body(poles(fm)), rigid_body(poles(without_swivel_field(fm)))
    pair_new, pair_old = new[np.argmax(new.imag)], old[np.argmax(old.imag)]
    assert pair_new.real < pair_old.real


def test_heavy_engine_on_a_short_vehicle_moves_the_poles_more(fm):
    heavy = rigid_missile(length=12.0, engine_mass=8000.0, engine_inertia=2000.0,
                          offset=1.0, thrust=1.0e6)
    eps = heavy.engine.mass * heavy.engine.offset / (heavy.mass * (heavy.gimbal - heavy.cg))
    assert eps > 0.07  # 8000 x 1 / (38 000 x 2.8): 40 times the default vehicle's
    # measured per rigid-body pole: drift 9.8e-2, attitude roots 6.8e-2 and 0.59 (two
    # real roots of the model without the terms become a pair), against the default's
    # 2e-3
    assert shift(heavy).max() > 20 * shift(fm).max()
    assert shift(heavy).min() > 0.03


def test_a_massless_engine_leaves_the_poles_unchanged():
    # the terms are m_e l a_x: with m_e -> 1e-6 kg (its J_e kept, so that I_e > 0) they are
    # 1e-12 of the control moment, and the model's poles are those of the polynomial with
    # and without them alike, to round-off
    m = rigid_missile(engine_mass=1e-6)
    got = poles(m)
    assert match(got, np.roots(hand_polynomial(m))) <= 1e-9
    assert match(got, np.roots(hand_polynomial(m, swivel_field=False))) <= 1e-9
    assert np.max(shift(m)) <= 1e-9

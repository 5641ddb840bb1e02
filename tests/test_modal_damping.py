"""Damping that a ratio cannot express: damped rigid-body modes (a rate ``c``) and modes
coupled by a non-proportional damping matrix (issue 15, point 5).

References (unit modal mass, from rest):

- ``q'' + c q' = p`` (a rigid-body mode with a viscous term and no stiffness). Step
  ``p``: ``q = p t / c - p (1 - e^{-c t}) / c^2``, ``q' = p (1 - e^{-c t}) / c``. Ramp
  ``p = r t``: ``q = r t^2 / (2 c) - r t / c^2 + r (1 - e^{-c t}) / c^3``,
  ``q' = r t / c - r (1 - e^{-c t}) / c^2`` (substitute: ``q'' + c q' = r t``).
- Its one-step coefficients in closed form, ``Phi = [[1, h phi_1], [0, phi_0]]``,
  ``int_0^h e^{As} b ds = [h^2 phi_2, h phi_1]``, ``g_e = [h^2 phi_3, h phi_2]`` with
  ``phi_k(-c h)`` the exponential-integrator functions (``phi_0 = e^z``,
  ``phi_{k+1} = (phi_k - 1/k!) / z``), evaluated in 80-digit decimal arithmetic.
- ``scipy.signal.lsim(..., interp=True)``: the same first-order hold (force linear
  between samples), which SciPy builds from the unbalanced exponential of the whole
  state-space system, so it agrees with ours to round-off. For the coupled case it
  integrates the *physical* three-mass chain, an independent route to the modal one.

Tolerances, relative to the peak of each reference history: the recurrence is exact for a
piecewise-linear force, so only round-off remains (~``n_steps eps`` plus the
exponential's error; observed <= 7e-14 here): 1e-12, as in ``test_fem_transient.py``;
5e-12 against the physical chain, whose reference carries more round-off of its own (see
that test). The whole file runs in ~2 s.
"""

import doctest
import warnings
from decimal import Decimal, localcontext

import numpy as np
import pytest
from scipy import linalg, signal

import fem.modal
import fem.transient
from fem.errors import InputError
from fem.modal import modal_damping
from fem.transient import CoarseStepWarning, CoupledModalTransient, ModalTransient, solve_modal

EXACT = 1e-12  # round-off of the exact recurrence, see the module docstring


def assert_peak_close(actual, expected, rtol):
    """|actual - expected| <= rtol * max|expected| (the error relative to the peak)."""
    expected = np.asarray(expected)
    scale = np.max(np.abs(expected))
    err = np.max(np.abs(np.asarray(actual) - expected))
    assert err <= rtol * scale, f"peak-relative error {err / scale:.3e} > {rtol:.1e}"


def damped_rigid(c, dt, force):
    res = ModalTransient(np.array([0.0]), dt=dt, rate=np.array([c])).solve(force[None, :])
    return res.t, res.q[0], res.qd[0], res.qdd[0]


def lsim_states(A, B, force, t, x0):
    """States (n_states, n_steps) of ``x' = A x + B u`` by SciPy's first-order hold;
    ``force``: (n_inputs, n_steps)."""
    n = len(A)
    system = signal.StateSpace(A, B, np.eye(n), np.zeros((n, np.shape(B)[1])))
    _, _, x = signal.lsim(system, np.asarray(force).T, t, X0=x0, interp=True)
    return x.T


# --- damped rigid-body mode: closed forms ------------------------------------------

# c t at the end of the record from 0.2 (nearly undamped) to 40 (velocity long settled)
RIGID_CASES = [(0.5, 0.01), (4.0, 0.05), (40.0, 0.002)]


@pytest.mark.parametrize("c, dt", RIGID_CASES)
def test_damped_rigid_mode_under_a_step_is_the_closed_form(c, dt):
    p = 3.0
    t, q, qd, qdd = damped_rigid(c, dt, np.full(500, p))
    decay = -np.expm1(-c * t)  # 1 - e^{-ct} without cancellation
    assert_peak_close(q, p * t / c - p * decay / c**2, EXACT)
    assert_peak_close(qd, p * decay / c, EXACT)
    assert_peak_close(qdd, p * np.exp(-c * t), EXACT)  # = p - c q'


@pytest.mark.parametrize("c, dt", RIGID_CASES)
def test_damped_rigid_mode_under_a_ramp_is_the_closed_form(c, dt):
    r = 2.0
    t = np.arange(500) * dt
    _, q, qd, _ = damped_rigid(c, dt, r * t)
    decay = -np.expm1(-c * t)
    assert_peak_close(q, r * t**2 / (2 * c) - r * t / c**2 + r * decay / c**3, EXACT)
    assert_peak_close(qd, r * t / c - r * decay / c**2, EXACT)


@pytest.mark.parametrize("c, dt", RIGID_CASES)
def test_damped_rigid_mode_matches_lsim(c, dt):
    """Step, then ramp, then a random walk, from a non-zero initial state."""
    t = np.arange(600) * dt
    rng = np.random.default_rng(1)
    force = np.where(t < t[200], 1.5, 1.5 + 4.0 * (t - t[200]))
    force[400:] += rng.standard_normal(200).cumsum()
    res = ModalTransient(np.array([0.0]), dt=dt, rate=np.array([c])).solve(
        force[None, :], np.array([0.3]), np.array([-1.2]))
    x = lsim_states([[0.0, 1.0], [0.0, -c]], [[0.0], [1.0]], force[None, :], t, [0.3, -1.2])
    assert_peak_close(res.q[0], x[0], EXACT)
    assert_peak_close(res.qd[0], x[1], EXACT)


def _phi(z: Decimal, k: int) -> Decimal:
    """``phi_k(z)`` for ``k <= 3`` by the direct formula: with 80 digits its cancellation
    at ``|z| = 1e-12`` still leaves > 40 correct digits."""
    terms = [Decimal(1), z, z * z / 2]
    return (z.exp() - sum(terms[:k], Decimal(0))) / z**k


@pytest.mark.parametrize("ch", [1e-12, 1e-6, 1e-2, 1.0, 1e2, 1e4, 1e8])
def test_damped_rigid_mode_coefficients_stay_accurate_for_small_and_large_damping(ch):
    """The balanced exponential needs no scaling of its own for ``c h``: ``Phi``,
    ``g_e`` and ``g_s + g_e`` to a few eps relative (observed <= 2.1e-15). ``g_s``'s
    velocity entry is a difference of entries of size ``h / (c h)`` and keeps their
    absolute error: bounded relative to ``g_s + g_e`` (observed 2e-16), i.e. to the
    velocity it contributes to."""
    h = 0.01
    solver = ModalTransient(np.array([0.0]), dt=h, rate=np.array([ch / h]))
    with localcontext() as ctx:
        ctx.prec = 80
        z, hd = -Decimal(ch), Decimal(h)
        phi = [_phi(z, k) for k in range(4)]
        Phi = np.array([[1.0, float(hd * phi[1])], [0.0, float(phi[0])]])
        integral = np.array([float(hd**2 * phi[2]), float(hd * phi[1])])
        g_e = np.array([float(hd**2 * phi[3]), float(hd * phi[2])])
        g_s = np.array([float(hd**2 * (phi[2] - phi[3])), float(hd * (phi[1] - phi[2]))])

    def relative(a, b):
        return np.max(np.abs(a - b) / np.where(b == 0, 1.0, np.abs(b)))

    assert relative(solver.transition[0], Phi) <= 1e-14
    assert relative(solver.load_end[0], g_e) <= 1e-14
    assert relative(solver.load_start[0] + solver.load_end[0], integral) <= 1e-14
    assert np.all(np.abs(solver.load_start[0] - g_s) <= 1e-15 * np.abs(integral))


def test_heavily_damped_rigid_mode_follows_the_force_quasi_statically():
    """``c h = 1e4``: the velocity is ``p / c`` within a step; the step response is still
    the closed form to round-off."""
    c, dt, p = 1e6, 0.01, 2.0
    t, q, qd, _ = damped_rigid(c, dt, np.full(100, p))
    assert_peak_close(q, p * t / c - p * -np.expm1(-c * t) / c**2, EXACT)
    assert_peak_close(qd[1:], np.full(99, p / c), EXACT)


# --- rate form and ratio form ------------------------------------------------------


def test_rate_form_equals_ratio_form_for_elastic_modes():
    rng = np.random.default_rng(2)
    omega = np.concatenate([[0.0], rng.uniform(0.5, 300.0, 40)])  # w dt up to 1.5
    zeta = np.concatenate([[0.3], rng.uniform(0.0, 1.5, 40)])  # over-damped ones too
    dt = 0.005
    force = rng.standard_normal((omega.size, 3000)).cumsum(axis=1)
    q0, v0 = rng.standard_normal(omega.size), rng.standard_normal(omega.size)
    by_ratio = ModalTransient(omega, zeta, dt)
    by_rate = ModalTransient(omega, dt=dt, rate=2 * zeta * omega)
    # Coefficients differ by the rounding of 2 zeta (w h) against (2 zeta w) h only.
    for name in ("transition", "load_start", "load_end"):
        a, b = getattr(by_ratio, name), getattr(by_rate, name)
        assert np.max(np.abs(a - b)) <= 1e-14 * np.max(np.abs(a)), name
    one, two = by_ratio.solve(force, q0, v0), by_rate.solve(force, q0, v0)
    for i in range(omega.size):
        for field in ("q", "qd", "qdd"):
            assert_peak_close(getattr(two, field)[i], getattr(one, field)[i], 1e-13)
    np.testing.assert_array_equal(by_ratio.rate, 2.0 * zeta * omega)
    assert by_ratio.rate[0] == 0.0  # a ratio leaves the rigid-body mode undamped


def test_rate_form_reports_the_equivalent_ratios():
    solver = ModalTransient(np.array([0.0, 0.0, 4.0]), dt=0.01,
                            rate=np.array([0.0, 2.0, 0.8]))
    np.testing.assert_array_equal(solver.zeta, [0.0, np.inf, 0.1])
    np.testing.assert_array_equal(solver.rate, [0.0, 2.0, 0.8])
    res = solve_modal(solver.omega, None, np.ones((3, 20)), 0.01, rate=solver.rate)
    np.testing.assert_array_equal(res.q, solver.solve(np.ones((3, 20))).q)


def test_ratio_form_is_unchanged_by_the_rate_option():
    """Positional ``(omega, zeta, dt)`` calls reproduce earlier releases bit for bit: the
    balanced 4x4 exponential built as before, with ``-2 zeta (w h)``."""
    omega, zeta, dt = np.array([0.0, 3.0, 250.0]), np.array([0.1, 0.02, 0.7]), 0.01
    solver = ModalTransient(omega, zeta, dt)
    W = omega * dt
    s = np.maximum(W, 1.0)
    Z = np.zeros((3, 4, 4))
    Z[:, 0, 1], Z[:, 1, 0], Z[:, 1, 1] = s, -W**2 / s, -2.0 * zeta * W
    Z[:, 1, 2], Z[:, 2, 3] = s, 1.0
    T = np.stack([1.0 / s, np.full(3, 1.0 / dt)], axis=1)
    np.testing.assert_array_equal(solver.transition,
                                  T[:, :, None] * linalg.expm(Z)[:, :2, :2] / T[:, None, :])
    np.testing.assert_array_equal(solver.zeta, zeta)


# --- modes coupled by damping ------------------------------------------------------

M_NODE, K_SPRING = 2.0, 800.0  # three equal masses (kg), two equal springs (N/m)
C_GROUND, C_12 = 3.0, 1.5  # dashpot node 0 to ground, and between nodes 1 and 2 (N s/m)


def three_mass_chain():
    """Free-free chain 0 - 1 - 2 with a dashpot to ground at node 0 (it damps the rigid
    translation) and one across the second spring: ``C`` is not a combination of ``M``
    and ``K``. Modes in closed form, mass-normalized: rigid ``[1, 1, 1] / sqrt(3 m)``,
    ``[1, 0, -1] / sqrt(2 m)`` at ``w^2 = k / m``, ``[1, -2, 1] / sqrt(6 m)`` at
    ``w^2 = 3 k / m``."""
    M = np.eye(3) * M_NODE
    K = K_SPRING * np.array([[1.0, -1, 0], [-1, 2, -1], [0, -1, 1]])
    C = np.zeros((3, 3))
    C[0, 0] += C_GROUND
    C[1:, 1:] += C_12 * np.array([[1.0, -1], [-1, 1]])
    X = np.column_stack([np.ones(3) / np.sqrt(3), np.array([1.0, 0, -1]) / np.sqrt(2),
                         np.array([1.0, -2, 1]) / np.sqrt(6)]) / np.sqrt(M_NODE)
    omega = np.sqrt(np.array([0.0, 1.0, 3.0]) * K_SPRING / M_NODE)
    return M, C, K, X, omega


def chain_case():
    """Loads on the chain: a thrust ramped up in 0.5 s and held at the aft node, a random
    walk at the middle one, and a non-zero initial state; 10 s at 4 ms (the rigid mode's
    time constant ``1 / (X^T C X)_00`` is 2 s)."""
    dt, n_steps = 0.004, 2500
    t = np.arange(n_steps) * dt
    rng = np.random.default_rng(4)
    F = np.zeros((3, n_steps))
    F[2] = 50.0 * np.minimum(t / 0.5, 1.0)
    F[1] = 5.0 * rng.standard_normal(n_steps).cumsum() * np.sqrt(dt)
    return dt, t, F, np.array([0.01, -0.02, 0.0]), np.array([0.3, 0.0, -0.1])


def test_coupled_modes_with_a_damped_rigid_mode_match_lsim_of_the_physical_chain():
    """Modal route (``X^T C X``, 3 coupled modes, back to ``x = X q``) against SciPy's
    integration of ``M x'' + C x' + K x = F`` itself. Tolerance 5e-12: observed 9e-13,
    and lsim of the modal equations differs from this reference just as much (while it
    agrees with ours to 1e-14), so this is the physical reference's own round-off."""
    M, C, K, X, omega = three_mass_chain()
    dt, t, F, x0, v0 = chain_case()
    modal_c = modal_damping(X, C)
    assert abs(modal_c[0, 1]) > 0.1 * modal_c[1, 1]  # really coupled, rigid mode too
    res = CoupledModalTransient(omega, modal_c, dt).solve(X.T @ F, X.T @ M @ x0,
                                                          X.T @ M @ v0)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-Minv @ K, -Minv @ C]])
    B = np.vstack([np.zeros((3, 3)), Minv])
    ref = lsim_states(A, B, F, t, np.concatenate([x0, v0]))
    x, v = X @ res.q, X @ res.qd
    for i in range(3):
        assert_peak_close(x[i], ref[i], 5e-12)
        assert_peak_close(v[i], ref[3 + i], 5e-12)
    # Keeping only the diagonal (the classical decoupling) gets the springs' stretch
    # visibly wrong here.
    uncoupled = ModalTransient(omega, dt=dt, rate=np.diag(modal_c)).solve(
        X.T @ F, X.T @ M @ x0, X.T @ M @ v0)
    stretch, wrong = np.diff(ref[:3], axis=0), np.diff(X @ uncoupled.q, axis=0)
    assert np.max(np.abs(wrong - stretch)) > 0.05 * np.max(np.abs(stretch))


def test_coupled_modes_match_lsim_of_the_modal_equations():
    """Each modal coordinate against its own peak, and ``q''`` against the equations of
    motion on SciPy's states. (In physical coordinates the rigid drift, ~150 m here,
    would hide the elastic part: ``K x`` of the reference cancels to ``eps |K| |x|``.)"""
    M, C, _, X, omega = three_mass_chain()
    dt, t, F, x0, v0 = chain_case()
    modal_c, p = modal_damping(X, C), X.T @ F
    q0, qd0 = X.T @ M @ x0, X.T @ M @ v0
    res = CoupledModalTransient(omega, modal_c, dt).solve(p, q0, qd0)
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.diag(omega**2), -modal_c]])
    B = np.vstack([np.zeros((3, 3)), np.eye(3)])
    ref = lsim_states(A, B, p, t, np.concatenate([q0, qd0]))
    qdd = p - omega[:, None] ** 2 * ref[:3] - modal_c @ ref[3:]
    for i in range(3):
        assert_peak_close(res.q[i], ref[i], EXACT)
        assert_peak_close(res.qd[i], ref[3 + i], EXACT)
        assert_peak_close(res.qdd[i], qdd[i], EXACT)


def test_coupled_with_diagonal_damping_equals_the_uncoupled_solver():
    """``C = diag(c)``: the 2n-state recurrence must reproduce the mode-by-mode one
    (rigid, damped rigid, soft, stiff above Nyquist, over-damped modes), including the
    blocked evaluation (3001 steps, 54 blocks) and the record of a single sample."""
    omega = np.array([0.0, 0.0, 0.01, 6.0, 40.0, 900.0, 25.0])
    rate = np.array([0.0, 3.0, 0.0, 0.12, 1.6, 90.0, 150.0])
    dt = 0.005  # 900 rad/s: w dt = 4.5, above pi
    rng = np.random.default_rng(5)
    force = rng.standard_normal((omega.size, 3001)).cumsum(axis=1)
    q0, v0 = rng.standard_normal(omega.size), rng.standard_normal(omega.size)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)
        coupled = CoupledModalTransient(omega, np.diag(rate), dt)
        uncoupled = ModalTransient(omega, dt=dt, rate=rate)
    for n_steps in (1, 2, 3001):
        a = coupled.solve(force[:, :n_steps], q0, v0)
        b = uncoupled.solve(force[:, :n_steps], q0, v0)
        np.testing.assert_array_equal(a.t, b.t)
        for i in range(omega.size):
            for field in ("q", "qd", "qdd"):
                assert_peak_close(getattr(a, field)[i], getattr(b, field)[i], EXACT)


@pytest.mark.parametrize("n_steps", [2, 5, 97, 1200])
def test_coupled_blocked_evaluation_matches_the_plain_recurrence(n_steps):
    _, C, _, X, omega = three_mass_chain()
    solver = CoupledModalTransient(omega, modal_damping(X, C), 0.01)
    rng = np.random.default_rng(n_steps)
    p = rng.standard_normal((3, n_steps))
    x = np.concatenate([rng.standard_normal(3), rng.standard_normal(3)])
    res = solver.solve(p, x[:3], x[3:])
    states = [x]
    for k in range(n_steps - 1):
        x = solver.transition @ x + solver.load_start @ p[:, k] + solver.load_end @ p[:, k + 1]
        states.append(x)
    plain = np.array(states).T
    for i in range(3):
        assert_peak_close(res.q[i], plain[i], EXACT)
        assert_peak_close(res.qd[i], plain[3 + i], EXACT)


def test_modal_damping_of_rayleigh_damping_is_diagonal():
    """``C = a M + b K`` is classical: ``X^T C X = diag(a + b w^2)``."""
    M, _, K, X, omega = three_mass_chain()
    a, b = 0.2, 1e-3
    np.testing.assert_allclose(modal_damping(X, a * M + b * K), np.diag(a + b * omega**2),
                               rtol=0, atol=1e-13)


def test_doctests_run():
    for module in (fem.transient, fem.modal):
        assert doctest.testmod(module).failed == 0


# --- bad input -----------------------------------------------------------------------

OMEGA = np.array([0.0, 2.0])


@pytest.mark.parametrize(
    "field, kwargs",
    [
        ("rate", dict(zeta=np.array([0.0, 0.05]), rate=np.array([1.0, 0.2]))),
        ("zeta", dict()),
        ("rate", dict(rate=np.array([-0.1, 0.2]))),
        ("rate", dict(rate=np.array([np.nan, 0.2]))),
        ("rate", dict(rate=np.array([np.inf, 0.2]))),
        ("rate", dict(rate=np.array([0.1, 0.2, 0.3]))),
        ("rate", dict(rate=np.ones((2, 1)))),
        ("rate", dict(rate="heavy")),
    ],
)
def test_bad_damping_of_the_uncoupled_solver_names_the_field(field, kwargs):
    with pytest.raises(InputError) as err:
        ModalTransient(OMEGA, dt=0.01, **kwargs)
    assert err.value.field == field
    assert str(err.value).startswith(field)


def test_missing_dt_names_the_field():
    with pytest.raises(InputError, match="dt: is required") as err:
        ModalTransient(OMEGA, rate=np.array([1.0, 0.2]))
    assert err.value.field == "dt"


def test_both_damping_forms_in_the_one_call_form_are_refused():
    with pytest.raises(InputError, match="together with zeta") as err:
        solve_modal(OMEGA, np.zeros(2), np.ones((2, 5)), 0.01, rate=np.zeros(2))
    assert err.value.field == "rate"


@pytest.mark.parametrize(
    "damping, expected",
    [
        (np.array([[1.0, 0.3], [0.2, 1.0]]), "symmetric"),
        (np.array([[1.0, 2.0], [2.0, 1.0]]), "semidefinite"),  # eigenvalues 3, -1
        (np.array([[-0.1, 0.0], [0.0, 1.0]]), "semidefinite"),
        (np.eye(3), r"shape \(2, 2\)"),
        (np.ones((2, 3)), r"shape \(2, 2\)"),
        (np.ones(2), r"shape \(2, 2\)"),
        (np.array([[np.nan, 0.0], [0.0, 1.0]]), "finite"),
    ],
)
def test_bad_damping_matrix_names_the_field(damping, expected):
    with pytest.raises(InputError, match=expected) as err:
        CoupledModalTransient(OMEGA, damping, 0.01)
    assert err.value.field == "damping"


def test_round_off_asymmetry_of_a_projected_matrix_is_accepted():
    _, C, _, X, omega = three_mass_chain()
    modal_c = modal_damping(X, C)
    modal_c[0, 1] *= 1 + 1e-13  # what forming X^T C X in another order can leave
    solver = CoupledModalTransient(omega, modal_c, 0.01)
    np.testing.assert_array_equal(solver.damping, solver.damping.T)

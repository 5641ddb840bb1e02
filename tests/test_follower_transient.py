"""Flight transients with a follower thrust (issue 16 item 6): the coupled rigid-body pair
in the exact modal solver, and mode-acceleration recovery with left and right vectors,
checked against full-model solutions (loads.response.recovery, "Follower thrust")."""

import dataclasses
import warnings
from contextlib import contextmanager

import numpy as np
import pytest
from scipy import signal

from beams import StickModel
from beams.assembly import assemble_model
from beams.axial import axial_condition
from beams.conventions import section_loads
from beams.loading import checked, load_vectors
from fem import CoarseStepWarning
from fem.errors import InputError
from fem.peaks import OutputMap
from fem.transient import CoupledModalTransient, solve_modal
from loads.response.recovery import (
    ModalHistory,
    acceleration_terms,
    direct,
    held_history,
    integrate,
    load_case,
    load_maps,
    modal_system,
    recover,
)

L, EI, KAG, RHOA = 10.0, 2.0e7, 5.0e8, 120.0  # the stocky free-free beam of test_recovery
A_X = 30.0                                     # thrust acceleration (m/s^2), ~3 g
GIMBAL = L                                     # follower thrust at the aft end
ENGINE = dict(forces=[(L, 1.0e3)])             # lateral engine force at the gimbal


def beam(n_el: int = 12) -> StickModel:
    return StickModel.uniform(L, n_el, EI, KAG, RHOA, rhoI=0.3).add_mass(2.0, 50.0, 4.0)


def complete(model: StickModel, patterns=(ENGINE,), a: float = A_X):
    """Every mode of the model in flight (on the mesh with the loads' nodes): no modal
    truncation."""
    stations = tuple(x for p in patterns for x in checked(model, **p).stations())
    n_dof = assemble_model(model, stations + (GIMBAL,)).n_dof
    return modal_system(model, n_dof - model.n_rigid, list(patterns), a, GIMBAL)


@contextmanager
def top_modes_alias():
    """Every mode kept puts the top ones above Nyquist: exact anyway (fem.transient)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)
        yield


def cosine_ramp(t: np.ndarray, rise: float) -> np.ndarray:
    return 0.5 * (1 - np.cos(np.pi * np.clip(t / rise, 0.0, 1.0)))


def flight_matrices(system):
    """K (non-symmetric: follower term) and element stiffnesses k_el of the system's mesh,
    built from beams.axial, not from the recovery module."""
    model, asm = system.model, system.assembled
    axial = axial_condition(model, asm, A_X, GIMBAL, model.n_rigid)
    K = (asm.stiffness + asm.supports.ground_stiffness(asm.n_dof) + axial.stiffness).toarray()
    return K, asm.k_element + axial.k_element


def element_loads(system, k_el, x, acc, f_el):
    """Moment, shear of element-end forces ``k d + m a - f`` (trailing time axis)."""
    E = system.assembled.mesh.element_dofs
    end = (np.einsum("eij,ej...->ei...", k_el, x[E])
           + np.einsum("eij,ej...->ei...", system.assembled.m_element, acc[E]) - f_el)
    return section_loads(end)


# --- the coupled modal solver ---------------------------------------------------------


def test_stiffness_coupling_matches_lsim():
    """``q'' + C q' + (W^2 + G) q = p`` with a non-symmetric, indefinite ``G`` coupling two
    rigid-body and two elastic modes (one with w h = 2.4), damping coupled too. Reference:
    scipy's lsim on ``[q, h q']`` (its first-order hold is exact for the same linear
    forces; velocities scaled by h so that its unbalanced exponential loses nothing)."""
    rng = np.random.default_rng(3)
    omega = np.array([0.0, 0.0, 8.0, 120.0])
    C = np.array([[0.0, 0, 0, 0], [0, 0.4, 0.1, 0], [0, 0.1, 0.6, 0.2], [0, 0, 0.2, 3.0]])
    G = rng.normal(size=(4, 4)) * 5.0
    dt, n_steps = 0.02, 301
    p = rng.normal(size=(4, n_steps))
    res = CoupledModalTransient(omega, C, dt, coupling=G).solve(p)

    n = 4
    A = np.block([[np.zeros((n, n)), np.eye(n) / dt],
                  [-dt * (np.diag(omega**2) + G), -C]])
    B = np.vstack([np.zeros((n, n)), dt * np.eye(n)])
    _, y, _ = signal.lsim((A, B, np.eye(2 * n), np.zeros((2 * n, n))), p.T, res.t,
                          interp=True)
    q, qd = y[:, :n].T, y[:, n:].T / dt
    # both exact for the sampled force: round-off of two 8-state exponentials and of
    # 300 steps of growth (G is indefinite, so some solutions grow): 1e-11 of the peak
    assert np.abs(res.q - q).max() <= 1e-11 * np.abs(q).max()
    assert np.abs(res.qd - qd).max() <= 1e-11 * np.abs(qd).max()
    # q'' from the equation of motion, coupling included: the same arithmetic, round-off
    qdd = p - C @ res.qd - (np.diag(omega**2) + G) @ res.q
    assert np.abs(res.qdd - qdd).max() <= 1e-12 * np.abs(qdd).max()


def test_defective_rigid_pair_under_a_unit_couple():
    """The rigid pair under a follower thrust, ``q_t'' + g q_r = 0``, ``q_r'' = 1``:
    ``q_r = t^2 / 2``, ``q_t = -g t^4 / 24`` (a Jordan block at zero frequency: no
    eigenvectors to diagonalize, polynomial growth). The exponential of the nilpotent
    state matrix is a finite series, so the recurrence is exact to round-off: 1e-12
    relative over 1000 steps of t^4 growth."""
    g, dt, n_steps = 10.4, 0.002, 1001
    G = np.array([[0.0, g], [0.0, 0.0]])
    res = CoupledModalTransient(np.zeros(2), np.zeros((2, 2)), dt, coupling=G).solve(
        np.vstack([np.zeros(n_steps), np.ones(n_steps)]))
    t = res.t
    for got, exact in ((res.q[1], t**2 / 2), (res.q[0], -g * t**4 / 24),
                       (res.qd[1], t), (res.qd[0], -g * t**3 / 6),
                       (res.qdd[1], np.ones_like(t)), (res.qdd[0], -g * t**2 / 2)):
        np.testing.assert_allclose(got, exact, rtol=1e-12, atol=1e-14 * np.abs(exact).max())


def test_zero_coupling_is_bitwise_the_damping_only_solver():
    """``coupling=0`` adds exact zeros to the state matrix: the same numbers, bit for bit."""
    rng = np.random.default_rng(4)
    omega, C = np.array([0.0, 3.0, 7.0]), np.diag([0.0, 0.2, 0.5])
    p = rng.normal(size=(3, 60))
    plain = CoupledModalTransient(omega, C, 0.05).solve(p)
    zero = CoupledModalTransient(omega, C, 0.05, coupling=np.zeros((3, 3))).solve(p)
    for name in ("q", "qd", "qdd"):
        assert np.array_equal(getattr(plain, name), getattr(zero, name))


@pytest.mark.parametrize("coupling", [
    np.zeros((3, 3)), np.zeros((2, 3)), np.zeros(2), np.array([[0.0, np.nan], [0.0, 0.0]]),
    np.array([[0.0, np.inf], [0.0, 0.0]]),
])
def test_bad_coupling_names_the_field(coupling):
    with pytest.raises(InputError, match="coupling"):
        CoupledModalTransient(np.zeros(2), np.zeros((2, 2)), 0.1, coupling=coupling)


# --- the follower system ----------------------------------------------------------------


def test_rigid_coupling_is_the_tilted_thrust():
    """A rigid pitch ``theta`` tilts the follower thrust ``T = a m``: a lateral force
    ``-T theta`` (conventions: x aft, theta counterclockwise), so in mass-normalized
    rigid coordinates (translation ``1 / sqrt(m)``, rotation about the CG
    ``1 / sqrt(I)``) ``q_t'' + A_01 q_theta = 0`` with ``A_01 = a sqrt(m / I)``; the
    geometric stiffness does no work on a translation, so nothing else enters. Exact on
    any mesh (rigid motions are exact): 1e-10 for the round-off of Y^T K X. The rest of
    ``Y^T K X`` is ``diag(w^2)`` with zero off-diagonal blocks (the derivation's
    ``A G = G Lambda`` => ``G = 0``): round-off, 1e-12 of the largest eigenvalue."""
    model = beam(12)
    system = complete(model)
    md, mp = system.modes, model.mass_properties()
    A = system.rigid_coupling
    assert md.follower and A.shape == (2, 2)
    # the rigid pair as the sign argument takes it: +y translation, counterclockwise pitch
    assert np.all(md.deflection[:, 0] > 0) and np.all(md.rotation[:, 1] > 0)
    assert A[0, 0] == A[1, 0] == A[1, 1] == 0.0  # strictly upper: round-off dropped
    assert A[0, 1] == pytest.approx(A_X * np.sqrt(mp.mass / mp.pitch_inertia), rel=1e-10)
    K, _ = flight_matrices(system)
    M = system.assembled.mass.toarray()
    X, Y = md.vectors, md.left_vectors
    S = Y.T @ K @ X
    S_exact = np.zeros_like(S)
    S_exact[:2, :2] = A
    S_exact[2:, 2:] = np.diag(md.eigenvalue[2:])
    assert np.abs(S - S_exact).max() <= 1e-12 * md.eigenvalue.max()
    # biorthonormal to round-off (fem.eigen), so that M^-1 = X Y^T
    assert np.abs(Y.T @ M @ X - np.eye(md.n)).max() <= 1e-11


def test_left_mean_axes_static_loads_from_every_mode():
    """The pseudostatic loads of mode acceleration, rebuilt from every mode: ``x_s = X_e
    Lambda^-1 Y_e^T F``, ``alpha = Y_r^T F`` balance the load, ``K x_s + M X_r alpha =
    F``, on the left mean axes ``Y_r^T M x_s = 0``, and their element loads ``k x_s +
    m X_r alpha - f`` are the system's static loads (the static solution moved by
    ``-X_r beta``). Round-off: 1e-9 of the peak (a sum over every mode scaled by
    1 / w^2). The shift is real: the static solution on the right mean axes differs in
    shear by far more (its moment does not: a rigid pitch carries no moment)."""
    model = beam(12)
    loads = dict(forces=[(L, 1.0e3), (4.0, -300.0)], moments=[(6.0, 500.0)])
    system = complete(model, [loads])
    md, el = system.modes, system.elastic
    X, Y = md.vectors, md.left_vectors
    K, k_el = flight_matrices(system)
    M = system.assembled.mass.toarray()
    F, f_el = load_vectors(system.assembled, system.patterns[0])
    x_s = X[:, el] @ ((Y[:, el].T @ F) / md.eigenvalue[el])
    alpha = Y[:, :2].T @ F
    free = system.assembled.supports.free_dofs(system.assembled.n_dof)
    balance = (K @ x_s + M @ X[:, :2] @ alpha - F)[free]
    assert np.abs(balance).max() <= 1e-9 * np.abs(F).max()  # every mode summed: round-off
    # Y_r^T M X_e = 0 to round-off: ~1e-13 of |Y_r| |M x_s| (Cauchy-Schwarz scale)
    offset = np.abs(Y[:, :2].T @ M @ x_s)
    assert np.all(offset <= 1e-12 * np.linalg.norm(Y[:, :2], axis=0) * np.linalg.norm(M @ x_s))
    moment, shear = element_loads(system, k_el, x_s, X[:, :2] @ alpha, f_el)
    m_scale = np.abs(moment).max()
    v_scale = np.abs(shear).max()
    assert np.abs(system.static_moment[..., 0] - moment).max() <= 1e-9 * m_scale
    assert np.abs(system.static_shear[..., 0] - shear).max() <= 1e-9 * v_scale
    right = model.static(**loads, axial_acceleration=A_X, thrust_station=GIMBAL,
                         stations=(GIMBAL,))
    assert np.abs(right.moment - moment).max() <= 1e-9 * m_scale
    assert np.abs(right.shear - shear).max() >= 1e-7 * v_scale  # the shift matters


def state_space_loads(system, case, zeta):
    """Exact response of the whole non-symmetric model: lsim on ``[x, h x']`` with the
    element-end forces as outputs (``a* = M^-1 (F - K x)``, as the recoveries use).
    Independent of the modes except the damping ``C = M X_e diag(2 zeta w) Y_e^T M``."""
    md, el, asm = system.modes, system.elastic, system.assembled
    K, k_el = flight_matrices(system)
    M = asm.mass.toarray()
    C = (M @ md.vectors[:, el] * (2 * zeta * md.omega[el])) @ (M @ md.left_vectors[:, el]).T
    F, f_el = load_vectors(asm, case.patterns[0])
    free = asm.supports.free_dofs(asm.n_dof)
    sub = np.ix_(free, free)
    Minv = np.linalg.inv(M[sub])
    n, h = free.size, case.dt
    A = np.block([[np.zeros((n, n)), np.eye(n) / h], [-h * Minv @ K[sub], -Minv @ C[sub]]])
    B = np.concatenate([np.zeros(n), h * Minv @ F[free]])[:, None]
    E = asm.mesh.element_dofs
    select = np.zeros((E.size, asm.n_dof))
    select[np.arange(E.size), E.ravel()] = 1.0
    S = select[:, free]
    k_blk = np.zeros((E.size, E.size))
    m_blk = np.zeros((E.size, E.size))
    for e in range(len(E)):
        k_blk[4 * e:4 * e + 4, 4 * e:4 * e + 4] = k_el[e]
        m_blk[4 * e:4 * e + 4, 4 * e:4 * e + 4] = asm.m_element[e]
    out = np.hstack([k_blk @ S - m_blk @ S @ Minv @ K[sub], np.zeros((E.size, n))])
    feed = (m_blk @ S @ Minv @ F[free] - f_el.ravel())[:, None]
    _, y, _ = signal.lsim((A, B, out, feed), case.histories[0], case.t, interp=True)
    return section_loads(y.T.reshape(len(E), 4, -1))


def test_complete_mode_acceleration_equals_full_state_space_in_flight():
    """Every mode kept, the follower system's mode acceleration (left vectors, rigid pair
    integrated with A, its loads m_r q_r, static loads on the left mean axes) is the
    exact solution of the non-symmetric model. Both are exact for the sampled force:
    1e-9 of the peak covers the round-off of the 56-state exponential (w h up to ~17)
    against the modal sums. The rigid pitch's share of the shear is a third of the peak
    by the end, so leaving it out, or the wrong mean axes (1e-5), would show."""
    model = beam(12)
    system = complete(model)
    t = np.linspace(0.0, 0.2, 401)
    case = load_case(model, [ENGINE], np.clip(t / 0.01, 0.0, 1.0), t)
    zeta = 0.03
    with top_modes_alias():
        hist = integrate(system, case, zeta)
    ma = recover(system, case, hist)
    moment, shear = state_space_loads(system, case, zeta)
    assert np.abs(ma.moment - moment).max() <= 1e-9 * np.abs(moment).max()
    assert np.abs(ma.shear - shear).max() <= 1e-9 * np.abs(shear).max()
    rigid_shear = system.modes.shear[:, :, :2] @ hist.q_rigid
    assert np.abs(rigid_shear).max() >= 0.2 * np.abs(shear).max()


def newmark_bound(system, case, hist, loads):
    """What Newmark's period error ``eps_n = (w_n h)^2 / 12`` can do to the loads: after
    the ramp each mode rings freely with amplitude ``E_n`` (from the exact modal state
    at the end of the ramp), and Newmark's copy drifts out of phase by ``eps_n w_n t``
    radians, at most a difference of ``2 E_n``. Bound per section:
    ``sum_n |load_n| E_n min(2, eps_n w_n T)``. The forced, quasi-static part is
    followed to O(h^2) of its own (slow) variation, and the rigid pair, forced by a
    constant after the ramp, to (h / T)^2 of its motion: both far below."""
    md, el = system.modes, system.elastic
    w, zeta, h, T = md.omega[el], hist.zeta, case.dt, case.t[-1]
    k = int(np.argmax(case.histories[0] >= 1.0))  # first sample of the constant load
    d = hist.q[:, k] - system.modal_force[el, 0] / w**2
    E = np.hypot(d, (hist.qd[:, k] + zeta * w * d) / (w * np.sqrt(1 - zeta**2)))
    drift = np.minimum(2.0, (w * h) ** 2 / 12 * w * T)
    return np.abs(loads[:, :, el]) @ (E * drift)


@pytest.mark.parametrize("per_period", [50, 100])
def test_mode_acceleration_with_thrust_equals_newmark(per_period):
    """Newmark on the whole non-symmetric model (:func:`direct`: LU step, damping
    ``M X diag(2 zeta w) Y^T M``) against exact mode acceleration with every mode, so no
    truncation: the difference is Newmark's, within :func:`newmark_bound` (it comes to
    ~60 % of it). Then with the first 8 elastic modes only: the truncation adds at most
    what mode acceleration drops, ``sum_{n>8} |m_n| max |(q'' + 2 zeta w q') / w^2|``."""
    model = beam(12)
    system = complete(model)
    f1 = system.modes.frequency[2]
    t = np.arange(0.0, 0.1, 1 / (per_period * f1))
    case = load_case(model, [ENGINE], cosine_ramp(t, 0.02), t)
    with top_modes_alias():
        hist = integrate(system, case, 0.02)
    modal = recover(system, case, hist)
    newmark = direct(system, case, 0.02)
    md = system.modes
    bound_m = newmark_bound(system, case, hist, md.moment)
    bound_v = newmark_bound(system, case, hist, md.shear)
    err_m = np.abs(newmark.moment - modal.moment).max(axis=-1)
    err_v = np.abs(newmark.shear - modal.shear).max(axis=-1)
    # section by section; the free nose carries no moment, where both solutions are
    # round-off (~1e-13 of the peak): a floor of 1e-10 of the peak
    assert np.all(err_m <= bound_m + 1e-10 * np.abs(modal.moment).max())
    assert np.all(err_v <= bound_v + 1e-10 * np.abs(modal.shear).max())

    n = 8
    truncated = recover(system, case, hist, n_modes=n)
    dropped = np.abs(acceleration_terms(system, hist)[n:]).max(axis=-1)
    el = system.elastic
    trunc_m = np.abs(md.moment[:, :, el][:, :, n:]) @ dropped
    trunc_v = np.abs(md.shear[:, :, el][:, :, n:]) @ dropped
    assert np.abs(newmark.moment - truncated.moment).max() <= (bound_m + trunc_m).max()
    assert np.abs(newmark.shear - truncated.shear).max() <= (bound_v + trunc_v).max()


def test_newmark_error_in_flight_is_second_order():
    """Newmark's error is ``(w h)^2 / 12``: halving the step divides the difference from
    the exact modal solution by 4 (slope 2; 1.8..2.2 leaves room for the higher-order
    terms at 40-80 steps per period of the first mode)."""
    model = beam(12)
    system = complete(model)
    f1 = system.modes.frequency[2]
    errors = []
    for per_period in (40, 80):
        t = np.arange(0.0, 0.1, 1 / (per_period * f1))
        case = load_case(model, [ENGINE], cosine_ramp(t, 0.02), t)
        with top_modes_alias():
            modal = recover(system, case, integrate(system, case, 0.02))
        errors.append(np.abs(direct(system, case, 0.02).moment - modal.moment).max())
    assert 1.8 <= np.log2(errors[0] / errors[1]) <= 2.2


def test_mode_displacement_converges_to_mode_acceleration_in_flight():
    """Engine force on the free beam in flight. Mode displacement's error is the
    quasi-static tail ``sum_{n>N} m_n p_n / w_n^2``, ~ N^-2 (as without thrust: the
    follower term changes the modes, not their orders); mode acceleration keeps the tail
    in its static part. Against mode acceleration with every mode: mode displacement
    falls at a log-log slope steeper than -1.5 over N = 4..16 and mode acceleration stays
    5 times below it; with every mode the two differ only by the consistent-mass share
    of the concentrated force, ``m_el (M^-1 F)_el``, which lives next to the force:
    12 elements away it is below 1e-5 of the peak (test_recovery's argument)."""
    model = beam(24)
    system = complete(model)
    t = np.linspace(0.0, 0.3, 1501)
    case = load_case(model, [ENGINE], np.clip(t / 0.02, 0.0, 1.0), t)
    with top_modes_alias():
        hist = integrate(system, case, 0.02)
    ref = recover(system, case, hist)
    stations = (2.5, 5.0, 7.5)
    n_list = np.array([4, 6, 8, 12, 16])

    def error(method, n):
        r = recover(system, case, hist, method, n)
        return max(np.abs(r.moment_at(s) - ref.moment_at(s)).max()
                   / np.abs(ref.moment_at(s)).max() for s in stations)

    e_md = np.array([error("mode_displacement", n) for n in n_list])
    e_ma = np.array([error("mode_acceleration", n) for n in n_list])
    assert np.all(np.diff(e_md) < 0), e_md
    assert np.polyfit(np.log(n_list), np.log(e_md), 1)[0] < -1.5, e_md
    assert np.all(e_ma < e_md / 5), (e_ma, e_md)
    every = recover(system, case, hist, "mode_displacement")
    far = system.assembled.mesh.x[1:] <= 0.5 * L
    assert np.abs(every.moment - ref.moment)[far].max() <= 1e-5 * np.abs(ref.moment).max()
    assert np.abs(every.shear - ref.shear)[far].max() <= 1e-5 * np.abs(ref.shear).max()


def test_step_held_with_damping_settles_on_the_left_mean_axes_static_loads():
    """A step held for 1 s with 20 % damping: each mode's dynamic part decays as
    ``e^{-zeta w t}`` from at most its static share, so the loads settle on the static
    ones plus the rigid pair's (closed form: ``q_theta = p_theta t^2 / 2``, ``q_t = p_t
    t^2 / 2 - A_01 p_theta t^4 / 24``; still growing: the shear of the tilted axial
    load). The bound is ``sum_n |load_n p_n / w_n^2| d_n /
    sqrt(1 - zeta^2)``, ``d_n`` the slower of the exact decay and Newmark's (``|R_n|^N``,
    ``R_n = (1 + lambda h / 2) / (1 - lambda h / 2)``), ~1e-8 of the static loads.
    Mode acceleration and the direct solution of the whole model both settle there: on
    the moment of the inertia-relief static solution, and on the shear of the *left*
    mean axes, which differs from the right ones' by ~1e-5: the direct solution, which
    has no axes, confirms the choice."""
    model = beam(12)
    system = complete(model)
    md, el = system.modes, system.elastic
    zeta, h = 0.2, 1 / (40 * md.frequency[4])
    t = np.arange(0.0, 1.0, h)
    case = load_case(model, [ENGINE], np.ones_like(t), t)
    with top_modes_alias():
        hist = integrate(system, case, zeta)
    T, w, p = t[-1], md.omega[el], system.modal_force[:, 0]
    lam = w * (-zeta + 1j * np.sqrt(1 - zeta**2))
    decay = np.maximum(np.exp(-zeta * w * T),
                       np.abs((1 + lam * h / 2) / (1 - lam * h / 2)) ** (t.size - 1))
    amplitude = np.abs(p[el] / w**2) * decay / np.sqrt(1 - zeta**2)
    bound_m = (np.abs(md.moment[:, :, el]) @ amplitude).max()
    bound_v = (np.abs(md.shear[:, :, el]) @ amplitude).max()

    a01 = system.rigid_coupling[0, 1]
    q_r = np.array([p[0] * T**2 / 2 - a01 * p[1] * T**4 / 24, p[1] * T**2 / 2])
    rigid_shear = md.shear[:, :, :2] @ q_r
    static = model.static(**ENGINE, axial_acceleration=A_X, thrust_station=GIMBAL,
                          stations=(GIMBAL,))
    left_shear = system.static_shear[..., 0]
    v_scale = np.abs(left_shear).max()
    assert bound_m <= 1e-7 * np.abs(static.moment).max()  # settled: the test means it
    for loads in (recover(system, case, hist), direct(system, case, zeta)):
        assert np.abs(loads.moment[..., -1] - static.moment).max() <= bound_m
        assert np.abs(loads.shear[..., -1] - rigid_shear - left_shear).max() <= bound_v
        # the right mean axes are further off than the bound allows
        assert np.abs(loads.shear[..., -1] - rigid_shear - static.shear).max() > 100 * bound_v
    assert np.abs(rigid_shear).max() > v_scale  # the pitch's share dominates by now


def test_true_peaks_between_samples_in_flight():
    """Coarse samples (12 per period of the first mode) of a one-period sine pulse: the
    exact continuous loads of the follower system (state ``[q_r, q_e, q_r', q_e']``,
    rigid pair coupled by A, its loads in the maps) against the same piecewise-linear
    history sampled 64 times finer. Between samples: equal to round-off (1e-12 of the
    peak). Peaks: the fine samples miss a crest by at most ``(w_top h_fine)^2 / 8`` of
    it, w_top the fastest kept mode; the coarse samples miss by percents."""
    model = beam(12)
    system = modal_system(model, 3, [ENGINE], A_X, GIMBAL)
    md = system.modes
    dt = 1 / (12 * md.frequency[2])
    t = np.arange(40) * dt
    g = np.sin(2 * np.pi * t / (10 * dt)) * (t <= 10 * dt)
    case = load_case(model, [ENGINE], g, t)
    hist = integrate(system, case, 0.02)
    coarse = recover(system, case, hist)
    k = 64
    t_fine = np.arange((t.size - 1) * k + 1) * (dt / k)
    fine_case = load_case(model, [ENGINE], np.interp(t_fine, t, g), t_fine)
    fine_hist = integrate(system, fine_case, 0.02)
    fine = recover(system, fine_case, fine_hist)

    j = 5 * k + 23  # a time between coarse samples 5 and 6
    # the state itself, the translation driven by the pitch through A included (it
    # carries no section load, so only the state shows it): round-off, 1e-12 of each
    held = held_history(system, case, hist)
    n_state = 2 * md.n
    state = held.at(OutputMap(np.eye(n_state)), t_fine[j])
    fine_state = np.concatenate([fine_hist.q_rigid, fine_hist.q, fine_hist.qd_rigid,
                                 fine_hist.qd])
    assert np.all(np.abs(state - fine_state[:, j])
                  <= 1e-12 * np.abs(fine_state).max(axis=-1))
    moment, shear = coarse.section_loads_at(t_fine[j])
    assert np.abs(moment - fine.moment[..., j]).max() <= 1e-12 * np.abs(fine.moment).max()
    assert np.abs(shear - fine.shear[..., j]).max() <= 1e-12 * np.abs(fine.shear).max()

    miss = (md.omega[-1] * dt / k) ** 2 / 8
    for true, samples, fine_samples in ((coarse.peak_moment(), coarse.moment, fine.moment),
                                        (coarse.peak_shear(), coarse.shear, fine.shear)):
        sampled = np.abs(fine_samples).max(axis=-1)
        scale = sampled.max()
        assert np.all(true >= sampled - 1e-12 * scale)  # a true peak is never below
        assert np.all(true <= sampled * (1 + miss) + 1e-12 * scale)
        assert (true - np.abs(samples).max(axis=-1)).max() >= 0.01 * scale


# --- bad input and the thrust-free path ---------------------------------------------------


def test_follower_history_without_the_rigid_pair_is_refused():
    model = beam(6)
    system = modal_system(model, 3, [ENGINE], A_X, GIMBAL)
    t = np.arange(21) / (20 * system.modes.frequency[-1])
    case = load_case(model, [ENGINE], np.ones(t.size), t)
    hist = integrate(system, case, 0.02)
    elastic_only = ModalHistory(t=hist.t, q=hist.q, qd=hist.qd, qdd=hist.qdd, zeta=hist.zeta)
    for method in ("mode_acceleration", "mode_displacement"):
        with pytest.raises(InputError, match="q_rigid"):
            recover(system, case, elastic_only, method)
    with pytest.raises(InputError, match="q_rigid"):
        held_history(system, case, elastic_only)
    with pytest.raises(InputError, match="q_rigid"):
        recover(system, case, dataclasses.replace(hist, q_rigid=hist.q_rigid[:, :-1]))
    broken = dataclasses.replace(system, rigid_coupling=np.zeros((0, 0)))
    with pytest.raises(InputError, match="rigid_coupling"):
        integrate(broken, case, 0.02)
    symmetric = dataclasses.replace(system, modes=dataclasses.replace(
        system.modes, left_vectors=system.modes.vectors))
    with pytest.raises(InputError, match="left_vectors"):
        integrate(symmetric, case, 0.02)


@pytest.mark.parametrize("supported, a", [(False, 0.0), (True, 9.81)])
def test_without_thrust_the_elastic_path_is_unchanged(supported, a):
    """No follower thrust -- a free vehicle without axial load, or one on the launcher
    under gravity (fixed-direction reaction, symmetric) -- keeps the elastic-only path
    bit for bit: no rigid coupling or rigid history, static loads straight from the
    static solution, and the recoveries the textbook sums of the elastic modes."""
    model = beam(8).clamp(L) if supported else beam(8)
    loads = dict(forces=[(L, 1.0e3)], moments=[(5.0, 200.0)])
    system = modal_system(model, 6, [loads], a)
    md, el = system.modes, system.elastic
    assert not md.follower and system.rigid_coupling.shape == (0, 0)
    static = model.static(**loads, axial_acceleration=a)
    assert np.array_equal(system.static_moment[..., 0], static.moment)
    assert np.array_equal(system.static_shear[..., 0], static.shear)
    t = np.linspace(0.0, 0.05, 201)
    case = load_case(model, [loads], cosine_ramp(t, 0.01), t)
    hist = integrate(system, case, 0.02)
    assert hist.q_rigid is None and hist.qd_rigid is None and hist.qdd_rigid is None
    ref = solve_modal(md.omega[el], np.full(el.stop - el.start, 0.02),
                      system.modal_force[el] @ case.histories, case.dt)
    assert np.array_equal(hist.q, ref.q) and np.array_equal(hist.qdd, ref.qdd)
    c = acceleration_terms(system, hist)
    ma = recover(system, case, hist)
    assert np.array_equal(ma.moment, system.static_moment @ case.histories
                          - md.moment[:, :, el] @ c)
    assert np.array_equal(ma.shear, system.static_shear @ case.histories
                          - md.shear[:, :, el] @ c)
    mdisp = recover(system, case, hist, "mode_displacement", 4)
    assert np.array_equal(mdisp.moment, md.moment[:, :, el][:, :, :4] @ hist.q[:4])
    moment_map, _ = load_maps(system)
    assert moment_map.C.shape[-1] == 2 * (el.stop - el.start)  # no rigid columns

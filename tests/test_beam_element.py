"""Timoshenko element: limits and internal consistency of the local matrices."""

import numpy as np
import pytest

from beams import element


def test_euler_bernoulli_limits_are_the_textbook_matrices():
    """KAG = inf, rhoI = 0: Hermite stiffness, mass (rhoA L/420 [156 22L 54 -13L ...])
    and geometric stiffness (P/30L [36 3L 4L^2 -L^2 ...]). Exact up to round-off."""
    L = np.array([1.7])
    l = L[0]
    phi = element.shear_parameter(np.array([3.0]), np.array([np.inf]), L)
    assert phi[0] == 0.0
    k = element.stiffness(np.array([3.0]), np.array([np.inf]), L)[0]
    k_ref = (
        3.0
        / l**3
        * np.array(
            [
                [12, 6 * l, -12, 6 * l],
                [6 * l, 4 * l**2, -6 * l, 2 * l**2],
                [-12, -6 * l, 12, -6 * l],
                [6 * l, 2 * l**2, -6 * l, 4 * l**2],
            ]
        )
    )
    np.testing.assert_allclose(k, k_ref, rtol=1e-14)
    m = element.mass(np.array([2.0]), np.array([0.0]), L, phi)[0]
    m_ref = (
        2.0
        * l
        / 420
        * np.array(
            [
                [156, 22 * l, 54, -13 * l],
                [22 * l, 4 * l**2, 13 * l, -3 * l**2],
                [54, 13 * l, 156, -22 * l],
                [-13 * l, -3 * l**2, -22 * l, 4 * l**2],
            ]
        )
    )
    np.testing.assert_allclose(m, m_ref, rtol=1e-13, atol=1e-15)
    kg = element.geometric_stiffness(np.array([5.0]), np.array([5.0]), L, phi)[0]
    kg_ref = (
        -5.0
        / (30 * l)
        * np.array(
            [
                [36, 3 * l, -36, 3 * l],
                [3 * l, 4 * l**2, -3 * l, -(l**2)],
                [-36, -3 * l, 36, -3 * l],
                [3 * l, -(l**2), -3 * l, 4 * l**2],
            ]
        )
    )
    np.testing.assert_allclose(kg, kg_ref, rtol=1e-13, atol=1e-13)


def test_rotary_inertia_limit_is_the_rayleigh_matrix():
    """KAG = inf with rhoI > 0: the rotary part is rhoI/(30 L) [36 3L 4L^2 -L^2 ...]."""
    L = np.array([0.8])
    l = L[0]
    m = element.mass(np.array([0.0]), np.array([4.0]), L, np.array([0.0]))[0]
    ref = (
        4.0
        / (30 * l)
        * np.array(
            [
                [36, 3 * l, -36, 3 * l],
                [3 * l, 4 * l**2, -3 * l, -(l**2)],
                [-36, -3 * l, 36, -3 * l],
                [3 * l, -(l**2), -3 * l, 4 * l**2],
            ]
        )
    )
    np.testing.assert_allclose(m, ref, rtol=1e-13, atol=1e-14)


def test_closed_form_stiffness_equals_shape_function_energy():
    """The closed-form stiffness must equal int EI psi'^2 + KAG gamma^2 over the
    element's own shape functions (shear strain constant, psi' linear). 5-point Gauss
    is exact for these polynomial integrands; psi' by differentiating the exact
    quadratic with a central difference of step 1e-4 (exact for a quadratic up to
    round-off, ~1e-9 relative)."""
    EI, KAG, L = np.array([2.0e9, 5.0e8]), np.array([3.0e8, 1.0e9]), np.array([0.9, 2.5])
    phi = element.shear_parameter(EI, KAG, L)
    xi, w = np.polynomial.legendre.leggauss(5)
    xi, w = 0.5 * (xi + 1), 0.5 * w
    h = 1e-4
    _, p_plus, _ = element.shape_functions(phi, L, xi + h)
    _, p_minus, _ = element.shape_functions(phi, L, xi - h)
    dpsi = (p_plus - p_minus) / (2 * h) / L[:, None, None]
    _, Npsi, Nux = element.shape_functions(phi, L, xi)
    gamma = Nux - Npsi
    assert np.allclose(gamma, gamma[:, :1, :])  # constant shear strain
    k = np.einsum("q,e,eqi,eqj->eij", w, EI * L, dpsi, dpsi) + np.einsum(
        "q,e,eqi,eqj->eij", w, KAG * L, gamma, gamma
    )
    np.testing.assert_allclose(k, element.stiffness(EI, KAG, L), rtol=1e-8)


def test_shape_functions_reproduce_rigid_motions():
    phi, L = np.array([0.0, 3.0]), np.array([1.0, 0.4])
    xi = np.linspace(0, 1, 7)
    Nu, Npsi, Nux = element.shape_functions(phi, L, xi)
    t = np.array([1.0, 0.0, 1.0, 0.0])
    np.testing.assert_allclose(Nu @ t, 1.0, atol=1e-13)
    np.testing.assert_allclose(Npsi @ t, 0.0, atol=1e-13)
    for e in range(2):  # rotation about station 0: u = x, psi = 1
        r = np.array([0.0, 1.0, L[e], 1.0])
        np.testing.assert_allclose(Nu[e] @ r, xi * L[e], atol=1e-13)
        np.testing.assert_allclose(Npsi[e] @ r, 1.0, atol=1e-13)
        np.testing.assert_allclose(Nux[e] @ r, 1.0, atol=1e-13)


def test_mass_is_positive_definite_and_symmetric():
    L = np.array([0.1, 1.0, 3.0])
    phi = np.array([0.0, 2.0, 50.0])
    m = element.mass(np.ones(3), np.full(3, 0.3), L, phi)
    assert np.all(m == np.transpose(m, (0, 2, 1)))  # exactly symmetric
    assert np.all(np.linalg.eigvalsh(m) > 0)


@pytest.mark.parametrize("phi", [0.0, 0.7, 12.0])
def test_consistent_load_totals(phi):
    """A uniform load q on an element: the lateral nodal loads sum to q L and the nodal
    moments balance the first moment (q L^2 / 2 about node 1)."""
    L = np.array([2.0])
    f = element.consistent_load(np.array([3.0]), np.array([3.0]), L, np.array([phi]))[0]
    assert f[0] + f[2] == pytest.approx(6.0, rel=1e-14)
    assert f[1] + f[3] + f[2] * 2.0 == pytest.approx(3.0 * 2.0**2 / 2, rel=1e-14)


def test_closed_form_coefficients_invert_the_end_value_matrix():
    # d = C c with the rows u(0), psi(0), u(1), psi(1) of the docstring; the closed form
    # must be C^-1 to round-off (checked against LAPACK's inverse, 1e-12 relative)
    from beams.element import _coefficients
    rng = np.random.default_rng(5)
    L = rng.uniform(0.05, 3.0, 50)
    phi = np.concatenate([[0.0], rng.uniform(0.0, 5.0, 49)])
    C = np.zeros((50, 4, 4))
    C[:, 0, 0] = 1.0
    C[:, 1, 1], C[:, 1, 3] = 1.0 / L, 0.5 * phi / L
    C[:, 2, :] = 1.0
    C[:, 3, 1], C[:, 3, 2], C[:, 3, 3] = 1.0 / L, 2.0 / L, (3.0 + 0.5 * phi) / L
    got = _coefficients(phi, L)
    assert np.allclose(got @ C, np.eye(4), atol=1e-12)
    assert np.allclose(got, np.linalg.inv(C), rtol=1e-12, atol=1e-12 * L.max())

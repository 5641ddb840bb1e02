r"""Two-node Timoshenko beam element (lateral deflection ``u`` and section rotation ``psi``).

Element DOFs ``d = [u1, psi1, u2, psi2]``; ``psi`` is the rotation of the cross-section,
positive counterclockwise (from +x toward +y), so that ``psi = du/dx`` when shear is off.

Interpolation: the element's shape functions are the exact static solution of the
Timoshenko equations with no load inside the element (constant shear, cubic ``u``,
quadratic ``psi``) -- the *interdependent interpolation* element. It is free of shear
locking and exact for a uniform beam under nodal loads; it depends on the shear
parameter ``Phi = 12 EI / (KAG L^2)`` and reduces to the Hermite cubic when
``Phi = 0`` (``KAG -> inf``). Stiffness in closed form (Przemieniecki, *Theory of Matrix
Structural Analysis*, 1968, eq. 5.116). Mass and geometric stiffness are integrated from
the same shape functions (Friedman & Kosmatka, Comput. Struct. 47(3), 1993, 473-481):
using Hermite shapes for the mass instead does not converge to Timoshenko frequencies on
thick sections, because ``Phi`` grows as elements shrink.

Every function is vectorized over elements: inputs are arrays of shape (n_elements,),
outputs (n_elements, 4, 4).
"""

from __future__ import annotations

import numpy as np

# Four-point Gauss-Legendre on [0, 1]: exact to degree 7, and the integrands are at most
# degree 6 (mass: cubic x cubic) and 5 (geometric: linear P x quadratic x quadratic).
_XI, _W = np.polynomial.legendre.leggauss(4)
GAUSS_XI = 0.5 * (_XI + 1.0)
GAUSS_W = 0.5 * _W

DOF_NAMES = ("u", "psi")


def shear_parameter(EI: np.ndarray, KAG: np.ndarray, L: np.ndarray) -> np.ndarray:
    """``Phi = 12 EI / (KAG L^2)``; zero when ``KAG`` is infinite (no shear deformation)."""
    return 12.0 * np.asarray(EI, float) / (np.asarray(KAG, float) * np.asarray(L, float) ** 2)


def stiffness(EI: np.ndarray, KAG: np.ndarray, L: np.ndarray) -> np.ndarray:
    """Elastic stiffness (bending + shear), exact for a uniform element."""
    EI, L = np.asarray(EI, float), np.asarray(L, float)
    phi = shear_parameter(EI, KAG, L)
    c = EI / ((1.0 + phi) * L**3)
    L2 = L**2
    k = np.empty((len(L), 4, 4))
    k[:, 0] = np.stack([12 + 0 * L, 6 * L, -12 + 0 * L, 6 * L], axis=1)
    k[:, 1] = np.stack([6 * L, (4 + phi) * L2, -6 * L, (2 - phi) * L2], axis=1)
    k[:, 2] = -k[:, 0]
    k[:, 3] = np.stack([6 * L, (2 - phi) * L2, -6 * L, (4 + phi) * L2], axis=1)
    return c[:, None, None] * k


def _coefficients(phi: np.ndarray, L: np.ndarray) -> np.ndarray:
    """Map nodal DOFs to the polynomial coefficients of ``u(xi) = sum c_k xi^k``.

    With ``x = xi L``: ``u = c0 + c1 xi + c2 xi^2 + c3 xi^3``; the constant shear strain
    is ``gamma = -Phi c3 / (2 L)`` (from ``EI psi'' = -KAG gamma``), so
    ``psi = u' - gamma = (c1 + 2 c2 xi + (3 xi^2 + Phi/2) c3) / L``. Evaluating
    ``u, psi`` at both ends gives ``d = C c``; this returns ``C^-1``.

    Solved in closed form (not a batched ``inv``: the same numbers, without a LAPACK
    call per element, which dominates a campaign case once its modes are reused):
    ``c3 = (2 u1 + L psi1 - 2 u2 + L psi2) / (1 + Phi)``, ``c1 = L psi1 - Phi c3 / 2``,
    ``c2 = u2 - u1 - L psi1 + (Phi / 2 - 1) c3``, ``c0 = u1``.
    """
    L = np.asarray(L, float)
    phi = np.broadcast_to(np.asarray(phi, float), L.shape)
    zero, one = np.zeros_like(L), np.ones_like(L)
    r3 = np.stack([2 * one, L, -2 * one, L], axis=-1) / (1.0 + phi)[:, None]
    r0 = np.stack([one, zero, zero, zero], axis=-1)
    r1 = np.stack([zero, L, zero, zero], axis=-1) - 0.5 * phi[:, None] * r3
    r2 = np.stack([-one, -L, one, zero], axis=-1) + (0.5 * phi - 1.0)[:, None] * r3
    return np.stack([r0, r1, r2, r3], axis=1)


def shape_functions(
    phi: np.ndarray, L: np.ndarray, xi: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shape functions at ``xi`` in [0, 1].

    Returns
    -------
    Nu, Npsi, Nu_x : ndarray, shape (n_elements, len(xi), 4)
        Deflection ``u``, section rotation ``psi`` and total slope ``du/dx``, each as a
        row acting on ``d = [u1, psi1, u2, psi2]``.
    """
    L = np.asarray(L, float)
    xi = np.atleast_1d(np.asarray(xi, float))
    Cinv = _coefficients(np.asarray(phi, float), L)
    one, z = np.ones_like(xi), np.zeros_like(xi)
    pu = np.stack([one, xi, xi**2, xi**3], axis=-1)
    dpu = np.stack([z, one, 2 * xi, 3 * xi**2], axis=-1)
    Nu = np.einsum("qk,ekd->eqd", pu, Cinv)
    Nu_x = np.einsum("qk,ekd->eqd", dpu, Cinv) / L[:, None, None]
    gamma_row = -0.5 * (np.asarray(phi, float) / L)[:, None] * Cinv[:, 3, :]
    Npsi = Nu_x - gamma_row[:, None, :]
    return Nu, Npsi, Nu_x


def mass(rhoA: np.ndarray, rhoI: np.ndarray, L: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Consistent mass ``int (rhoA Nu^T Nu + rhoI Npsi^T Npsi) dx`` (translation + rotary)."""
    L = np.asarray(L, float)
    Nu, Npsi, _ = shape_functions(phi, L, GAUSS_XI)
    w = GAUSS_W[None, :] * L[:, None]
    trans = np.einsum("eq,eqi,eqj->eij", w * np.asarray(rhoA, float)[:, None], Nu, Nu)
    rot = np.einsum("eq,eqi,eqj->eij", w * np.asarray(rhoI, float)[:, None], Npsi, Npsi)
    return _symmetric(trans + rot)


def geometric_stiffness(
    P_start: np.ndarray, P_end: np.ndarray, L: np.ndarray, phi: np.ndarray
) -> np.ndarray:
    """Geometric stiffness ``-int P(x) Nu_x^T Nu_x dx`` for axial compression ``P``.

    ``P`` (compression positive) varies linearly from ``P_start`` to ``P_end`` along the
    element, as it does under axial acceleration of a uniform bay. It acts on the total
    slope ``du/dx`` (seed 001 eq. 6). Negative ``P`` (tension) stiffens.
    """
    L = np.asarray(L, float)
    _, _, Nu_x = shape_functions(phi, L, GAUSS_XI)
    P = np.asarray(P_start, float)[:, None] + np.outer(
        np.asarray(P_end, float) - np.asarray(P_start, float), GAUSS_XI
    )
    w = GAUSS_W[None, :] * L[:, None]
    return _symmetric(-np.einsum("eq,eqi,eqj->eij", w * P, Nu_x, Nu_x))


def consistent_load(
    q_start: np.ndarray, q_end: np.ndarray, L: np.ndarray, phi: np.ndarray
) -> np.ndarray:
    """Nodal loads ``int Nu^T q(x) dx`` of a lateral load per length varying linearly.

    Returns an array of shape (n_elements, 4).
    """
    L = np.asarray(L, float)
    Nu, _, _ = shape_functions(phi, L, GAUSS_XI)
    q = np.asarray(q_start, float)[:, None] + np.outer(
        np.asarray(q_end, float) - np.asarray(q_start, float), GAUSS_XI
    )
    w = GAUSS_W[None, :] * L[:, None]
    return np.einsum("eq,eqi->ei", w * q, Nu)


def _symmetric(m: np.ndarray) -> np.ndarray:
    """Remove the round-off asymmetry of the quadrature product, so that assembled
    matrices are exactly symmetric (the eigen-solver relies on it)."""
    return 0.5 * (m + np.transpose(m, (0, 2, 1)))

"""Projections of physical quantities on the modes: participation, effective mass,
modal damping.

Units: consistent units throughout; nothing here converts units.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse


def participation(
    vectors: np.ndarray, mass: sparse.sparray, motion: np.ndarray,
    left_vectors: np.ndarray | None = None,
) -> np.ndarray:
    """Participation factors ``Gamma = Y^T M r`` of each mode in rigid motions ``r``.

    Parameters
    ----------
    vectors : ndarray, shape (n_dof, n)
        Mass-normalized right eigenvectors.
    mass : sparse (n_dof, n_dof)
    motion : ndarray, shape (n_dof, k)
        Unit rigid-body motions (e.g. a unit base translation and a unit rotation about a
        reference point).
    left_vectors : ndarray, optional
        Biorthonormal left vectors (non-symmetric problems); default ``vectors``.

    Returns
    -------
    ndarray, shape (n, k)
        ``q_i = Gamma_i * a`` is the modal response to a base acceleration ``a`` along
        each motion.
    """
    Y = vectors if left_vectors is None else left_vectors
    return Y.T @ (sparse.csr_array(mass) @ motion)


def effective_mass(
    vectors: np.ndarray, mass: sparse.sparray, motion: np.ndarray,
    left_vectors: np.ndarray | None = None, mass_vectors: np.ndarray | None = None,
) -> np.ndarray:
    """Modal effective mass of each mode for each rigid motion.

    ``m_eff[i, j] = (y_i^T M r_j)(x_i^T M r_j) / (y_i^T M x_i)``, which for a symmetric
    problem with mass-normalized modes is ``Gamma_ij^2``. Summed over all modes it
    equals ``r_j^T M r_j`` (the total mass for a unit translation, the pitch inertia
    about the reference for a unit rotation): the completeness check of a truncated set.
    ``mass_vectors``, if given, is ``M @ vectors`` already computed.
    """
    Y = vectors if left_vectors is None else left_vectors
    M = sparse.csr_array(mass)
    Mr = M @ motion
    MX = M @ vectors if mass_vectors is None else mass_vectors
    gen = np.einsum("ij,ij->j", Y, MX)
    return (Y.T @ Mr) * (vectors.T @ Mr) / gen[:, None]


def modal_damping(
    vectors: np.ndarray, damping: sparse.sparray | np.ndarray,
    left_vectors: np.ndarray | None = None,
) -> np.ndarray:
    """Modal damping matrix ``Y^T C X`` (1/s) of a physical damping matrix ``C``.

    With mass-normalized modes (``Y^T M X = I``) the modal equations are
    ``q'' + (Y^T C X) q' + diag(w^2) q = Y^T F``. The matrix is diagonal only for
    classical damping (Rayleigh ``a M + b K``, or ``C`` built from the modes); its
    diagonal then holds the rates ``2 zeta_i w_i`` for
    ``fem.transient.ModalTransient(..., rate=...)``. Otherwise the off-diagonal terms
    couple the modes, rigid-body ones included (a dashpot to ground damps the rigid
    translation and every elastic mode that moves its station), and the full matrix goes
    to :class:`fem.transient.CoupledModalTransient`; keeping only the diagonal is the
    classical decoupling approximation.

    Parameters
    ----------
    vectors : ndarray, shape (n_dof, n)
        Mass-normalized right eigenvectors ``X``.
    damping : sparse or ndarray, shape (n_dof, n_dof)
        Physical damping matrix ``C`` (force per velocity).
    left_vectors : ndarray, optional
        Biorthonormal left vectors ``Y`` (non-symmetric problems); default ``vectors``.
        With ``Y != X`` the result is not symmetric in general, and the coupled solver,
        which needs a symmetric matrix, refuses it.

    Returns
    -------
    ndarray, shape (n, n)
        Symmetric up to round-off when ``Y = X`` and ``C`` is symmetric.
    """
    Y = vectors if left_vectors is None else left_vectors
    return Y.T @ (sparse.csr_array(damping) @ vectors)

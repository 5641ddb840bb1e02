"""Direct (non-modal) exact transient of a whole stick model: its first-order state
space integrated by :func:`scipy.signal.lsim` (linear interpolation of the input, one
matrix exponential of the 2n-state system), with the element-end forces as outputs.

Independent of the eigen-solution except for the damping matrix, which is the modal
damping of the given modes, ``C = M Phi diag(2 zeta w) Phi^T M`` (zero without modes).
The outputs use ``a* = M^-1 (F - K x)`` in the element inertia term, as mode
acceleration does (see :mod:`loads.response.recovery`).
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from beams.assembly import assemble_model
from beams.conventions import section_loads
from beams.loading import LateralLoads, load_vectors


def state_space_moments(model, loads: LateralLoads, history: np.ndarray, t: np.ndarray,
                        vectors: np.ndarray | None = None, omega: np.ndarray | None = None,
                        zeta: float = 0.0, x0: np.ndarray | None = None):
    """Moment and shear, (n_elements, 2, n_steps), of ``model`` (free or supported, no
    axial load) under ``loads`` times ``history`` sampled at ``t``, from rest or ``x0``."""
    asm = assemble_model(model, loads.stations())
    M = asm.mass.toarray()
    K = (asm.stiffness + asm.supports.ground_stiffness(asm.n_dof)).toarray()
    free = asm.supports.free_dofs(asm.n_dof)
    n = asm.n_dof
    C = np.zeros((n, n))
    if vectors is not None:
        MX = M @ vectors
        C = (MX * (2 * zeta * omega)) @ MX.T
    F, f_el = load_vectors(asm, loads)
    # Fixed DOFs (clamps) stay zero: keep the free block only.
    Mf, Kf, Cf = (A[np.ix_(free, free)] for A in (M, K, C))
    nf = len(free)
    Minv = np.linalg.inv(Mf)
    A = np.block([[np.zeros((nf, nf)), np.eye(nf)], [-Minv @ Kf, -Minv @ Cf]])
    B = np.concatenate([np.zeros(nf), Minv @ F[free]])[:, None]
    E = asm.mesh.element_dofs
    S = np.zeros((E.size, n))                 # element-end DOF selector
    S[np.arange(E.size), E.ravel()] = 1.0
    S = S[:, free]
    k_blk = _block_diagonal(asm.k_element)
    m_blk = _block_diagonal(asm.m_element)
    Cx = np.hstack([k_blk @ S - m_blk @ S @ Minv @ Kf, np.zeros((E.size, nf))])
    D = (m_blk @ S @ Minv @ F[free] - f_el.ravel())[:, None]
    X0 = None if x0 is None else np.concatenate([x0[free], np.zeros(nf)])
    _, y, _ = signal.lsim((A, B, Cx, D), history, t, X0=X0, interp=True)
    return section_loads(y.T.reshape(len(E), 4, -1))


def _block_diagonal(blocks: np.ndarray) -> np.ndarray:
    n_e, k, _ = blocks.shape
    out = np.zeros((n_e * k, n_e * k))
    for e in range(n_e):
        out[k * e:k * e + k, k * e:k * e + k] = blocks[e]
    return out

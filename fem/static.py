r"""Static solution ``K x = F``, with inertia relief for an unsupported structure.

For a free structure the applied loads are balanced by rigid-body inertia: the
rigid-body accelerations ``alpha = (R^T M R)^{-1} R^T F`` make the net load
``F - M R alpha`` self-equilibrated, and the deflection is made unique by measuring it
from the mean axes, ``R^T M x = 0`` (MSC Nastran's inertia relief, SUPORT-free form;
Craig & Kurdila, *Fundamentals of Structural Dynamics*, 2006, sec. 17.3). Both are
imposed at once through the bordered system

.. math:: \begin{bmatrix} K & M R \\ R^T M & 0 \end{bmatrix}
          \begin{bmatrix} x \\ \alpha \end{bmatrix} = \begin{bmatrix} F \\ 0 \end{bmatrix}.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import linalg as splinalg

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError


@dataclass(frozen=True)
class StaticSolution:
    """Static response.

    Attributes
    ----------
    displacement : ndarray, shape (n_dof,) or (n_dof, n_cases)
        Deflection; for a free structure, relative to the mean axes (``R^T M x = 0``).
    rigid_acceleration : ndarray, shape (r,) or (r, n_cases)
        Inertia-relief accelerations of the rigid-body modes (coefficients of the
        columns of ``rigid``); empty for a supported structure.
    """

    displacement: np.ndarray
    rigid_acceleration: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class StaticOperator:
    """``K`` (bordered by ``M R`` for inertia relief) factorized once, for any number of
    load vectors: :meth:`solve`. See :func:`static_operator`."""

    n_dof: int
    n_rigid: int
    lu: splinalg.SuperLU

    def solve(self, load: np.ndarray) -> StaticSolution:
        """The response to ``load`` (n_dof,) or (n_dof, n_cases)."""
        F = _checked_load(load, self.n_dof)
        rhs = np.concatenate([F, np.zeros((self.n_rigid, *F.shape[1:]))])
        sol = self.lu.solve(rhs)
        # The multipliers are the rigid-body accelerations: K x + M R alpha = F.
        return StaticSolution(displacement=sol[:self.n_dof],
                              rigid_acceleration=sol[self.n_dof:])


def static_operator(
    stiffness: sparse.sparray,
    mass: sparse.sparray | None = None,
    rigid: np.ndarray | None = None,
) -> StaticOperator:
    """Factorize ``K`` (supported) or the inertia-relief system (``rigid`` given): the
    arguments of :func:`static_solve` without the load."""
    K = sparse.csc_array(stiffness, dtype=float)
    n_dof = K.shape[0]
    R = np.zeros((n_dof, 0)) if rigid is None else np.asarray(rigid, dtype=float)
    r = R.shape[1]
    if r and mass is None:
        raise InputError("mass", None, "is needed for inertia relief of a free structure")
    if r:
        MR = sparse.csr_array(sparse.csr_array(mass) @ R)
        B = sparse.block_array([[K, MR], [MR.T, None]], format="csc")
    else:
        B = K
    try:
        lu = splinalg.splu(B)
    except RuntimeError as err:
        raise ModelError(
            "the stiffness is singular: the structure has an unsupported direction or a "
            "mechanism (declare its rigid-body modes for inertia relief)"
        ) from err
    return StaticOperator(n_dof, r, lu)


def static_solve(
    stiffness: sparse.sparray,
    load: np.ndarray,
    mass: sparse.sparray | None = None,
    rigid: np.ndarray | None = None,
) -> StaticSolution:
    """Solve ``K x = F`` (supported) or with inertia relief (``rigid`` given).

    Parameters
    ----------
    stiffness : sparse (n_dof, n_dof)
        Stiffness with supports applied (fixed DOFs removed).
    load : ndarray, shape (n_dof,) or (n_dof, n_cases)
        Applied loads.
    mass : sparse (n_dof, n_dof), optional
        Needed for inertia relief.
    rigid : ndarray, shape (n_dof, r), optional
        Rigid-body motions that survive the supports.
    """
    # checked before factorizing: a wrong load is an input error, whatever K is
    F = _checked_load(load, sparse.csc_array(stiffness).shape[0])
    return static_operator(stiffness, mass, rigid).solve(F)


def _checked_load(load: np.ndarray, n_dof: int) -> np.ndarray:
    """``load`` as floats, with ``n_dof`` rows and finite."""
    F = np.asarray(load, dtype=float)
    if F.shape[0] != n_dof:
        raise InputError("load", F.shape, f"must have {n_dof} rows")
    if not np.all(np.isfinite(F)):
        raise InputError("load", "non-finite entries", "must be finite")
    return F

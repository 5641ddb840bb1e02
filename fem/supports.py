"""Supports: fixed DOFs, springs to ground, and the rigid-body modes that survive them.

The number of rigid-body modes of a supported structure is decided here from what the
model knows (its kinematic rigid-body vectors and where it is held), never from a
frequency threshold: a slosh mode at 0.05 Hz is elastic because a spring holds it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import linalg, sparse

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError


@dataclass(frozen=True)
class Supports:
    """Where a structure is held.

    Parameters
    ----------
    fixed : ndarray of int
        DOFs held at zero displacement.
    spring_dofs : ndarray of int
        DOFs connected to ground by a spring.
    spring_stiffness : ndarray of float
        Stiffness of each spring to ground (> 0), in the units of the DOF
        (force/length for a translation, moment/radian for a rotation).
    """

    fixed: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    spring_dofs: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    spring_stiffness: np.ndarray = field(default_factory=lambda: np.zeros(0))

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __post_init__(self) -> None:
        if len(self.spring_dofs) != len(self.spring_stiffness):
            raise InputError("spring_stiffness", len(self.spring_stiffness),
                             f"needs one value per spring DOF ({len(self.spring_dofs)})")
        k = np.asarray(self.spring_stiffness, dtype=float)
        if np.any(~np.isfinite(k)) or np.any(k <= 0):
            raise InputError("spring_stiffness", k, "must be finite and > 0")
        read_only(self)  # its arrays as read-only views

    def ground_stiffness(self, n_dof: int) -> sparse.csr_array:
        """Springs to ground as a sparse diagonal matrix (repeated DOFs add up)."""
        return sparse.coo_array(
            (np.asarray(self.spring_stiffness, float), (self.spring_dofs, self.spring_dofs)),
            shape=(n_dof, n_dof),
        ).tocsr()

    def free_dofs(self, n_dof: int) -> np.ndarray:
        """DOFs left after removing the fixed ones, in order."""
        keep = np.ones(n_dof, dtype=bool)
        keep[np.asarray(self.fixed, dtype=np.int64)] = False
        return np.flatnonzero(keep)

    def held_dofs(self) -> np.ndarray:
        """Every DOF that a support acts on (fixed or sprung)."""
        return np.union1d(self.fixed, self.spring_dofs).astype(np.int64)


def surviving_rigid_modes(rigid_body: np.ndarray, supports: Supports) -> np.ndarray:
    """Rigid-body vectors of the structure that no support resists.

    A combination ``rigid_body @ c`` survives when it vanishes at every held DOF, so
    the surviving subspace is the null space of ``rigid_body[held, :]``. Its dimension
    is a property of the support geometry (which DOFs are held), found by an SVD whose
    rank tolerance is round-off on that geometry, not a frequency threshold.

    Parameters
    ----------
    rigid_body : ndarray, shape (n_dof, r)
        Rigid-body motions of the unsupported structure (from its kinematics).
    supports : Supports

    Returns
    -------
    ndarray, shape (n_dof, r_surviving)
        A basis of the surviving rigid-body motions (columns are combinations of the
        input columns; normalization is left to the caller).
    """
    rigid_body = np.asarray(rigid_body, dtype=float)
    held = supports.held_dofs()
    if rigid_body.shape[1] == 0 or held.size == 0:
        return rigid_body
    # Scale columns to unit norm so that mixed units (metres vs radians) do not bias
    # the rank decision.
    scale = np.linalg.norm(rigid_body, axis=0)
    if np.any(scale == 0):
        raise InputError("rigid_body", scale, "columns must be non-zero motions")
    null = linalg.null_space(rigid_body[held] / scale)
    return (rigid_body / scale) @ null

"""Vectorized sparse assembly of element tables (COO -> CSR)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from scipy import sparse

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError


@dataclass(frozen=True)
class ElementTable:
    """A batch of elements of one type.

    Parameters
    ----------
    dofs : ndarray of int, shape (n_elements, n_element_dofs)
        Global DOF numbers of each element, in the order of the local matrices.
    matrices : ndarray, shape (n_elements, n_element_dofs, n_element_dofs)
        Local matrices in global orientation.
    """

    dofs: np.ndarray
    matrices: np.ndarray

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __post_init__(self) -> None:
        dofs, mats = np.asarray(self.dofs), np.asarray(self.matrices)
        if dofs.ndim != 2 or mats.ndim != 3 or mats.shape != (*dofs.shape, dofs.shape[1]):
            raise InputError(
                "ElementTable", (dofs.shape, mats.shape),
                "dofs must be (n, k) and matrices (n, k, k)",
            )
        if not np.all(np.isfinite(mats)):
            raise InputError("ElementTable.matrices", "non-finite entries", "must be finite")
        read_only(self)  # its arrays as read-only views


def assemble(n_dof: int, tables: Iterable[ElementTable]) -> sparse.csr_array:
    """Sum element tables into one sparse ``(n_dof, n_dof)`` matrix.

    Duplicate (row, column) entries are summed by the COO -> CSR conversion, which is
    exactly finite-element assembly.
    """
    rows, cols, vals = [], [], []
    for table in tables:
        if table.dofs.size == 0:
            continue
        k = table.dofs.shape[1]
        if table.dofs.size and (table.dofs.min() < 0 or table.dofs.max() >= n_dof):
            raise InputError("ElementTable.dofs", (table.dofs.min(), table.dofs.max()),
                             f"must lie in [0, {n_dof})")
        rows.append(np.repeat(table.dofs, k, axis=1).ravel())
        cols.append(np.tile(table.dofs, (1, k)).ravel())
        vals.append(table.matrices.reshape(-1))
    if not rows:
        return sparse.csr_array((n_dof, n_dof))
    coo = sparse.coo_array(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(n_dof, n_dof),
    )
    return coo.tocsr()

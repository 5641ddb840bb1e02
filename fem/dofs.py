"""Degree-of-freedom map: which global equation belongs to which node and component."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError


@dataclass(frozen=True)
class DofMap:
    """Global DOF numbering.

    Parameters
    ----------
    node : ndarray of int, shape (n_dof,)
        Node number of each DOF.
    kind : tuple of str, length n_dof
        Component name of each DOF (for a beam: ``"u"``, ``"psi"``; any names work).

    DOFs are numbered in the order given. Order them along the structure (all DOFs of a
    node together) so that the assembled matrices stay banded: the Sturm-sequence check
    of :func:`fem.eigensolve` factorizes without reordering.
    """

    node: np.ndarray
    kind: tuple[str, ...]

    __repr__ = summary_repr  # one line, not the arrays

    __eq__ = dataclass_eq  # by value: the generated == raises on the node array
    __hash__ = None  # type: ignore[assignment]  # holds an array

    def __post_init__(self) -> None:
        if len(self.node) != len(self.kind):
            raise InputError("kind", len(self.kind), f"needs one entry per DOF ({len(self.node)})")
        pairs = list(zip(self.node.tolist(), self.kind))
        if len(set(pairs)) != len(pairs):
            raise InputError("DofMap", pairs, "each (node, kind) pair must appear once")
        read_only(self)  # its arrays as read-only views

    @classmethod
    def from_pairs(cls, pairs: list[tuple[int, str]]) -> DofMap:
        """Build a map from ``(node, kind)`` pairs listed in global DOF order."""
        node = np.array([p[0] for p in pairs], dtype=np.int64)
        return cls(node=node, kind=tuple(p[1] for p in pairs))

    @property
    def n_dof(self) -> int:
        return len(self.kind)

    def index(self, node: int, kind: str) -> int:
        """Global number of the DOF ``kind`` at ``node``."""
        hits = np.flatnonzero((self.node == node) & (np.array(self.kind) == kind))
        if hits.size == 0:
            raise InputError("dof", (node, kind), "no such DOF in the model")
        return int(hits[0])

    def of_kind(self, kind: str) -> np.ndarray:
        """Global numbers of every DOF named ``kind``, in DOF order."""
        return np.flatnonzero(np.array(self.kind) == kind)

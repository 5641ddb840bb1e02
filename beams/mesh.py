"""Nodes, elements and DOF numbering of a stick model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem import DofMap
from fem.compare import dataclass_eq, read_only, summary_repr

# Points closer than this fraction of the vehicle length are one point: that is
# round-off in station arithmetic, not snapping (a real attachment 1 mm from a station
# on a 30 m vehicle is 3e-5 of the length and gets its own node).
MERGE_TOL = 1e-9


@dataclass(frozen=True)
class Mesh:
    """Beam nodes and DOFs.

    Attributes
    ----------
    x : ndarray, shape (n_nodes,)
        Node stations, ascending. Element ``e`` joins nodes ``e`` and ``e + 1``.
    bay : ndarray of int, shape (n_elements,)
        Station-table bay of each element.
    dofs : DofMap
        Per node ``u`` and ``psi`` (the forward section's rotation at a joint), then
        ``psi_aft`` at a joint node, then one ``slosh:<k>`` DOF per slosh mass ``k``
        attached there (its absolute lateral displacement). Node-by-node order keeps the
        matrices banded.
    element_dofs : ndarray of int, shape (n_elements, 4)
        ``[u1, psi1, u2, psi2]`` of each element (``psi1`` is ``psi_aft`` at a joint).
    """

    x: np.ndarray
    bay: np.ndarray
    dofs: DofMap
    element_dofs: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def length(self) -> np.ndarray:
        return np.diff(self.x)

    def node_at(self, station: float) -> int:
        """Index of the node at ``station`` (which the mesh was built to contain)."""
        span = self.x[-1] - self.x[0]
        i = int(np.argmin(np.abs(self.x - station)))
        if abs(self.x[i] - station) > MERGE_TOL * span:
            raise KeyError(f"no node at station {station}")
        return i

    def dof(self, station: float, kind: str) -> int:
        return self.dofs.index(self.node_at(station), kind)

    def node_dofs(self, kind: str) -> np.ndarray:
        """DOF of ``kind`` at every node (``u`` or ``psi``), in node order."""
        return self.dofs.of_kind(kind)


def build_mesh(
    stations: np.ndarray,
    elements_per_bay: int,
    extra: np.ndarray,
    joints: np.ndarray,
    slosh: np.ndarray,
) -> Mesh:
    """Subdivide each bay and put a node exactly at every extra station.

    Parameters
    ----------
    stations : bay boundaries, ascending.
    elements_per_bay : equal subdivisions of each bay.
    extra : stations of attachments, loads and supports.
    joints : stations of rotational joints (interior).
    slosh : station of each slosh mass, in attachment order.
    """
    # A bay much shorter than the typical element (a short ring between two long bays)
    # is not subdivided: splitting it would only make slivers.
    bays = np.diff(stations)
    typical = np.median(bays) / elements_per_bay
    counts = np.where(bays < typical, 1, elements_per_bay)
    starts = np.repeat(stations[:-1], counts - 1)
    spacing = np.repeat(bays / counts, counts - 1)
    within = np.concatenate([np.arange(1, c) for c in counts]) if counts.size else np.zeros(0)
    pieces = starts + spacing * within
    exact = np.concatenate([stations, np.asarray(extra, float)])
    # A subdivision point is free to go: drop any that falls within a quarter element of
    # a station or attachment, so that no sliver element (stiffness ~ L^-3) is made.
    gap = _distance_to_nearest(pieces, exact)
    pieces = pieces[gap >= 0.25 * spacing]
    x = _merge(np.concatenate([exact, pieces]), exact, stations[-1] - stations[0])
    mid = 0.5 * (x[:-1] + x[1:])
    bay = np.clip(np.searchsorted(stations, mid) - 1, 0, len(stations) - 2)

    def nodes_of(points) -> np.ndarray:
        p = np.asarray(points, float).reshape(-1)
        return np.argmin(np.abs(x[None, :] - p[:, None]), axis=1) if p.size else p.astype(int)

    n_nodes = len(x)
    joint = np.zeros(n_nodes, dtype=bool)
    joint[nodes_of(joints)] = True
    slosh_nodes = nodes_of(slosh)
    # DOFs per node: u, psi, [psi_aft], then its slosh DOFs in attachment order.
    n_slosh = np.bincount(slosh_nodes, minlength=n_nodes)
    per_node = 2 + joint + n_slosh
    first = np.concatenate([[0], np.cumsum(per_node)[:-1]])
    node = np.repeat(np.arange(n_nodes), per_node)
    kind = np.empty(node.size, dtype=object)
    kind[first] = "u"
    kind[first + 1] = "psi"
    kind[first[joint] + 2] = "psi_aft"
    rank = np.zeros(len(slosh_nodes), dtype=int)  # position among the node's slosh DOFs
    for k, nd in enumerate(slosh_nodes):
        rank[k] = np.count_nonzero(slosh_nodes[:k] == nd)
    for k, nd in enumerate(slosh_nodes):
        kind[first[nd] + 2 + joint[nd] + rank[k]] = f"slosh:{k}"
    dofs = DofMap(node=node, kind=tuple(kind.tolist()))
    e = np.arange(n_nodes - 1)
    element_dofs = np.column_stack(
        [first[e], first[e] + 1 + joint[e], first[e + 1], first[e + 1] + 1]
    ).astype(np.int64)
    return Mesh(x=x, bay=bay, dofs=dofs, element_dofs=element_dofs)


def _distance_to_nearest(points: np.ndarray, targets: np.ndarray) -> np.ndarray:
    t = np.sort(targets)
    i = np.clip(np.searchsorted(t, points), 1, len(t) - 1)
    return np.minimum(np.abs(points - t[i - 1]), np.abs(points - t[i]))


def _merge(points: np.ndarray, exact: np.ndarray, span: float) -> np.ndarray:
    """Sorted unique points; round-off neighbours merge, keeping the exact station."""
    pts = np.unique(points)
    is_exact = np.isin(pts, exact)
    # Within a cluster of round-off neighbours keep one point, preferring an exact one.
    new_cluster = np.concatenate([[True], np.diff(pts) > MERGE_TOL * span])
    cluster = np.cumsum(new_cluster) - 1
    # Sort so that, per cluster, an exact point comes first; then take the first.
    order = np.lexsort((~is_exact, cluster))
    first = np.concatenate([[True], np.diff(cluster[order]) > 0])
    return pts[order][first]


def station_key(stations) -> tuple[float, ...]:
    """``stations`` as a hashable key (floats; an array or any sequence)."""
    return tuple(float(x) for x in np.ravel(np.asarray(stations, float)))

"""Lateral load sets on a stick model and their consistent nodal load vectors.

A :class:`LateralLoads` is a spatial pattern: point forces, point couples and a lateral
load per length. Static solves, modal forces and transient load recovery all build
their load vectors here, on the mesh they share, so that the pseudostatic and modal
parts of a mode-acceleration sum see the same discretized loads.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from beams import element
from beams.model import check_station
from fem.checks import finite
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError

if TYPE_CHECKING:
    from beams.assembly import Assembled
    from beams.model import StickModel


@dataclass(frozen=True)
class LateralLoads:
    """Lateral loads on a stick model (N, N m, N/m; +y and counterclockwise).

    Parameters
    ----------
    forces : ``((x, F), ...)`` point forces at stations ``x`` (a node is put at each)
    moments : ``((x, C), ...)`` point couples
    distributed : ``(stations, q)`` load per length, linear between the given stations
        (strictly increasing) and zero outside them; or None
    """

    forces: tuple[tuple[float, float], ...] = ()
    moments: tuple[tuple[float, float], ...] = ()
    distributed: tuple[np.ndarray, np.ndarray] | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def stations(self) -> tuple[float, ...]:
        """Stations where the mesh needs a node for these loads."""
        out = [x for x, _ in self.forces] + [x for x, _ in self.moments]
        if self.distributed is not None:
            out += [float(v) for v in self.distributed[0]]
        return tuple(float(v) for v in out)


def checked(model: StickModel, forces=(), moments=(), distributed=None) -> LateralLoads:
    """A :class:`LateralLoads` with every station on ``model`` and every value finite."""

    f = tuple((check_station(model, "force x", x), finite("force", v)) for x, v in forces)
    c = tuple((check_station(model, "moment x", x), finite("moment", v)) for x, v in moments)
    return LateralLoads(f, c, _distributed(model, distributed))


def load_vectors(asm: Assembled, loads: LateralLoads) -> tuple[np.ndarray, np.ndarray]:
    """Global load vector ``F`` (n_dof,) and the elements' consistent loads of the
    distributed part ``f_el`` (n_elements, 4), on the mesh of ``asm`` (which must have a
    node at every station of ``loads``)."""
    mesh = asm.mesh
    F = np.zeros(asm.n_dof)
    for x, f in loads.forces:
        F[mesh.dof(x, "u")] += f
    for x, c in loads.moments:
        F[mesh.dof(x, "psi")] += c
    if loads.distributed is None:
        f_el = np.zeros((len(mesh.length), 4))
    else:
        q_start, q_end = element_end_values(mesh.x, *loads.distributed)
        f_el = element.consistent_load(q_start, q_end, mesh.length, asm.phi)
        np.add.at(F, mesh.element_dofs, f_el)
    return F, f_el


def element_end_values(x: np.ndarray, q_x: np.ndarray, q_v: np.ndarray):
    """Load per length at the start and end of each element ``[x_e, x_e+1]`` for a load
    linear between ``q_x`` and zero outside: taken from inside the element, so a load
    that ends at a node stops there instead of ramping down over the next element
    (the mesh has a node at every ``q_x``)."""
    a, b = x[:-1], x[1:]
    tol = 1e-9 * (x[-1] - x[0])  # the mesh's merge tolerance (beams.mesh.MERGE_TOL)
    inside = (a >= q_x[0] - tol) & (b <= q_x[-1] + tol)
    q_start = np.where(inside, np.interp(a, q_x, q_v), 0.0)
    q_end = np.where(inside, np.interp(b, q_x, q_v), 0.0)
    return q_start, q_end


def _distributed(model: StickModel, distributed) -> tuple[np.ndarray, np.ndarray] | None:
    if distributed is None:
        return None
    q_x, q_v = (np.asarray(v, float) for v in distributed)
    if q_x.ndim != 1 or q_x.shape != q_v.shape or q_x.size < 2:
        raise InputError("distributed", (q_x.shape, q_v.shape),
                         "needs matching 1-D arrays (stations, q) of length >= 2")
    if not (np.all(np.isfinite(q_x)) and np.all(np.isfinite(q_v))):
        raise InputError("distributed", "non-finite entries", "must be finite")
    if np.any(np.diff(q_x) <= 0):
        raise InputError("distributed stations", q_x, "must be strictly increasing")
    if q_x[0] < model.stations[0] or q_x[-1] > model.stations[-1]:
        raise InputError("distributed stations", (q_x[0], q_x[-1]),
                         f"must lie on the beam [{model.stations[0]}, {model.stations[-1]}]")
    return q_x, q_v

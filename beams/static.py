"""Static lateral response of a stick model, with inertia relief when it is free."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from beams import sampling
from beams.assembly import assemble_model
from beams.axial import loaded_stiffness
from beams.conventions import MOMENT_CONVENTION, SHEAR_CONVENTION, node_section, section_loads
from beams.loading import checked, load_vectors
from beams.model import check_station
from fem import StaticOperator, static_operator, surviving_rigid_modes
from fem.checks import finite
from fem.compare import dataclass_eq, read_only, summary_repr

if TYPE_CHECKING:
    from beams.model import StickModel


@dataclass(frozen=True)
class StaticResponse:
    """Static deflection and section loads.

    Attributes
    ----------
    x : (n_nodes,) node stations (m)
    deflection, rotation : (n_nodes,) ``u`` (m) and ``psi`` (rad)
    element_x : (n_elements, 2) stations of element ends
    moment, shear : (n_elements, 2) section loads at element ends (N m, N), recovered
        from element forces in equilibrium with the applied loads and, for a free model,
        the inertia-relief accelerations
    lateral_acceleration : (n_nodes,) inertia-relief lateral acceleration of each node
        (m/s^2; zero for a supported model)
    pitch_acceleration : inertia-relief pitch acceleration (rad/s^2)
    vector : (n_dof,) the full displacement vector (slosh DOFs included; DOF order of the
        mesh, as ``Modes.dofs``)
    """

    x: np.ndarray
    deflection: np.ndarray
    rotation: np.ndarray
    element_x: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    lateral_acceleration: np.ndarray
    pitch_acceleration: float
    vector: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    moment_convention = MOMENT_CONVENTION
    shear_convention = SHEAR_CONVENTION

    def moment_at(self, station: float, side: str = "aft") -> float:
        """Bending moment at a node station, on the section just ``"aft"`` or ``"fwd"``."""
        return _at(self, self.moment, station, side)

    def shear_at(self, station: float, side: str = "aft") -> float:
        """Shear at a node station, on the section just ``"aft"`` or ``"fwd"``."""
        return _at(self, self.shear, station, side)

    def at(self, stations, model: StickModel,
           what: Sequence[str] | str = sampling.DEFAULT_QUANTITIES, side: str = "aft",
           axial_acceleration: float = 0.0, thrust_station: float | None = None
           ) -> sampling.StationValues:
        """Deflection, rotation, slope, moment and/or shear (``what``) at ``stations``
        (any, not only nodes), from the element holding each; ``model`` and the axial
        condition are those this response was solved with (checked). Arrays
        (n_stations,). See :func:`beams.sampling.static_at`."""
        return sampling.static_at(self, model, stations, what, side, axial_acceleration,
                                  thrust_station)


def _at(res: StaticResponse, values: np.ndarray, station: float, side: str) -> float:
    e, end = node_section(res.element_x, station, side,
                          hint=" solved: pass it with the loads, or use the element-end "
                               "arrays moment / shear")
    return float(values[e, end])


@dataclass(frozen=True)
class _Operator:
    """The load-independent part of a static solve (see :func:`solve_static`)."""

    rigid: np.ndarray
    k_element: np.ndarray
    free: np.ndarray
    operator: StaticOperator


def _operator(model: StickModel, asm, a: float, thrust_station: float | None) -> _Operator:
    rigid = surviving_rigid_modes(asm.rigid_body, asm.supports)
    K, k_el, _ = loaded_stiffness(model, asm, a, thrust_station, rigid.shape[1])
    free = asm.supports.free_dofs(asm.n_dof)
    M = asm.mass
    return _Operator(rigid, k_el, free,
                     static_operator(K[free][:, free], M[free][:, free], rigid[free]))


def solve_static(
    model: StickModel,
    forces=(),
    moments=(),
    distributed=None,
    axial_acceleration: float = 0.0,
    thrust_station: float | None = None,
    stations=(),
) -> StaticResponse:
    """Static response to lateral loads.

    Parameters
    ----------
    model : StickModel
    forces : sequence of ``(x, F)``
        Lateral point forces (N, +y) at stations ``x`` (a node is put at each).
    moments : sequence of ``(x, C)``
        Point couples (N m, counterclockwise) at stations ``x``.
    distributed : ``(stations, q)``, optional
        Lateral load per length (N/m, +y), linear between the given stations and zero
        outside them.
    axial_acceleration, thrust_station
        Axial condition, as in :meth:`StickModel.modes` (beam-column effect).
    stations : sequence of float
        Extra mesh nodes (pass the same ones to :meth:`StickModel.modes` to get modes on
        the same mesh, as mode-acceleration recovery needs).

    A free model (no supports) is solved with inertia relief: the loads are balanced by
    rigid-body accelerations and the deflection is measured from the mean axes.
    """
    loads = checked(model, forces, moments, distributed)
    extra = list(loads.stations()) + [check_station(model, "mesh station", x) for x in stations]
    if thrust_station is not None:
        extra.append(check_station(model, "thrust_station", thrust_station))
    asm = assemble_model(model, tuple(extra))
    mesh = asm.mesh
    a = finite("axial_acceleration", axial_acceleration)
    # the operator depends on the model, mesh and axial condition only: factorized once
    # for all the loads a campaign's cases put on one configuration
    key = ("static", a, thrust_station, mesh.x.tobytes())
    op = model.memoized(key, lambda: _operator(model, asm, a, thrust_station))
    rigid, k_el, free = op.rigid, op.k_element, op.free

    F, f_el = load_vectors(asm, loads)
    sol = op.operator.solve(F[free])
    X = np.zeros(asm.n_dof)
    X[free] = sol.displacement
    acc = rigid @ sol.rigid_acceleration if rigid.shape[1] else np.zeros(asm.n_dof)

    d, dd = X[mesh.element_dofs], acc[mesh.element_dofs]
    end_forces = (np.einsum("eij,ej->ei", k_el, d)
                  + np.einsum("eij,ej->ei", asm.m_element, dd) - f_el)
    moment, shear = section_loads(end_forces)
    u_dofs, psi_dofs = mesh.node_dofs("u"), mesh.node_dofs("psi")
    return StaticResponse(
        x=mesh.x,
        deflection=X[u_dofs],
        rotation=X[psi_dofs],
        element_x=np.column_stack([mesh.x[:-1], mesh.x[1:]]),
        moment=moment,
        shear=shear,
        lateral_acceleration=acc[u_dofs],
        pitch_acceleration=float(acc[psi_dofs][0]) if rigid.shape[1] else 0.0,
        vector=X,
    )


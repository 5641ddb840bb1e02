r"""Axial load from axial acceleration, and the lateral stiffness terms it creates.

Under axial acceleration ``a`` (gravity on the pad; thrust acceleration in flight) every
mass is loaded aft by ``a dm`` (d'Alembert) and the axial reaction ``T = a m_total``
acts forward at the reaction station (launcher support, or the engine gimbal). The
compression at a section is then

.. math::  P(x) = a\, m_{fwd}(x) - T\, H(x - x_r),

with ``m_fwd`` the mass forward of ``x`` (distributed, line, point and slosh masses), so
``P`` is linear along each element and jumps at lumped masses and at ``x_r``
(seed 001, definition of ``P`` after eq. 5).

Lateral effects, all from the second-order potential of these loads:

* geometric stiffness ``-int P u'^2 / 2`` on the total slope (seed eq. 6);
* slosh coupling ``a m_j psi(l_j) zeta_j`` (DESIGN.md; seed eqs. 1-2);
* for a **follower** thrust, which stays along the engine-mount axis, the lateral
  component ``-T psi(x_r)`` at the gimbal: a non-symmetric stiffness term
  ``K[u_r, psi_r] += T``. With it a rigid rotation stores no energy (the rigid-body
  pair stays at zero frequency, rotation driving lateral translation: Beal, AIAA J.
  3(3), 1965). Without it (the symmetric approximation) a free vehicle would show a
  spurious pitch divergence. The thrust line is taken to turn with the section
  rotation ``psi`` of the thrust structure (``= u'`` without shear, as in seed
  eq. 16).

A fixed-direction reaction (the launcher) needs none of the follower term: gravity and
the support reaction keep their directions, and the symmetric geometric stiffness is
exact.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy import sparse

from beams import element
from beams.assembly import Assembled
from fem import ElementTable, assemble
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError

if TYPE_CHECKING:
    from beams.model import StickModel


@dataclass(frozen=True)
class AxialState:
    """Axial load of one flight or pad condition.

    Attributes
    ----------
    acceleration : axial acceleration ``a`` (m/s^2), positive when it loads masses aft
    reaction_station : station of the axial reaction (launcher support or gimbal)
    reaction : the reaction force ``T = a m_total`` (N)
    follower : whether the reaction is a follower thrust
    compression : (n_elements, 2) ``P`` at the forward and aft end of each element (N)
    stiffness : sparse lateral stiffness created by the axial load (geometric, slosh
        coupling and, for a follower, the non-symmetric thrust term)
    k_element : (n_elements, 4, 4) element geometric stiffness (for load recovery)
    """

    acceleration: float
    reaction_station: float
    reaction: float
    follower: bool
    compression: np.ndarray
    stiffness: sparse.csr_array
    k_element: np.ndarray

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __post_init__(self) -> None:
        read_only(self)  # shared (memoized per model): nobody may edit it


def axial_state(
    asm: Assembled, rhoA_element: np.ndarray, acceleration: float,
    reaction_station: float, follower: bool,
) -> AxialState:
    """Compression distribution and axial stiffness terms for acceleration ``a``.

    ``rhoA_element`` is the mass per length of each element: pass ``asm.rhoA`` (bay
    values plus line masses; ``model.rhoA[asm.mesh.bay]`` misses the line masses).
    """
    mesh = asm.mesh
    L = mesh.length
    a = float(acceleration)
    total = float(asm.node_mass.sum() + np.sum(rhoA_element * L))
    T = a * total
    r_node = mesh.node_at(reaction_station)

    # Mass forward of the start of element e: lumped masses at nodes 0..e plus the
    # distributed mass of elements 0..e-1.
    lumped = np.cumsum(asm.node_mass)[:-1]
    distributed = np.concatenate([[0.0], np.cumsum(rhoA_element * L)[:-1]])
    start = a * (lumped + distributed) - T * (np.arange(len(L)) >= r_node)
    end = start + a * rhoA_element * L
    k_g = element.geometric_stiffness(start, end, L, asm.phi)

    tables = [ElementTable(mesh.element_dofs, k_g)]
    tables.append(_slosh_coupling(asm, a))
    if follower:
        u_r, psi_r = mesh.dofs.index(r_node, "u"), mesh.dofs.index(r_node, "psi")
        tables.append(ElementTable(np.array([[u_r, psi_r]]),
                                   np.array([[[0.0, T], [0.0, 0.0]]])))
    return AxialState(
        acceleration=a,
        reaction_station=float(mesh.x[r_node]),
        reaction=T,
        follower=follower,
        compression=np.stack([start, end], axis=1),
        stiffness=assemble(asm.n_dof, tables),
        k_element=k_g,
    )


def _slosh_coupling(asm: Assembled, a: float) -> ElementTable:
    """``a m psi zeta`` with ``zeta = w - u``: entries ``-a m`` (psi, u), ``+a m`` (psi, w)."""
    mesh = asm.mesh
    mass = asm.mass.diagonal()[asm.slosh_dofs]
    dofs = np.array([[mesh.dofs.index(n, "u"), mesh.dofs.index(n, "psi"), w]
                     for n, w in zip(asm.slosh_nodes, asm.slosh_dofs)], dtype=np.int64)
    pattern = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
    mats = (a * mass)[:, None, None] * pattern
    return ElementTable(dofs.reshape(-1, 3), mats.reshape(-1, 3, 3))


def axial_condition(model: StickModel, asm: Assembled, a: float,
                    thrust_station: float | None, n_rigid: int) -> AxialState:
    """The axial state of ``model`` (assembled as ``asm``) under axial acceleration ``a``:
    a fixed-direction reaction at ``thrust_station`` (default the aft end) when the
    model is supported (``n_rigid == 0``), a follower thrust there when it is free.
    Built once per model, mesh and condition (shared, read-only: see
    :meth:`StickModel.memoized`)."""
    key = ("axial", float(a), thrust_station, n_rigid, asm.mesh.x.tobytes())
    return model.memoized(key, lambda: _axial_condition(model, asm, a, thrust_station,
                                                        n_rigid))


def loaded_stiffness(model: StickModel, asm: Assembled, a: float,
                     thrust_station: float | None, n_rigid: int
                     ) -> tuple[sparse.csr_array, np.ndarray, AxialState | None]:
    """The stiffness a solution of ``model`` under axial acceleration ``a`` uses: the
    structure's with the supports' ground springs, plus the axial load's (non-symmetric
    under a follower thrust); the element stiffnesses that recover its section loads;
    and the axial state (None at ``a = 0``). One place for modes, statics and transients,
    so that all three solve the same structure."""
    K = asm.stiffness + asm.supports.ground_stiffness(asm.n_dof)
    if a == 0.0:
        return K, asm.k_element, None
    axial = axial_condition(model, asm, a, thrust_station, n_rigid)
    return K + axial.stiffness, asm.k_element + axial.k_element, axial


def _axial_condition(model: StickModel, asm: Assembled, a: float,
                     thrust_station: float | None, n_rigid: int) -> AxialState:
    rhoA = asm.rhoA  # line masses included
    if n_rigid == 0:
        station = model.stations[-1] if thrust_station is None else thrust_station
        return axial_state(asm, rhoA, a, station, follower=False)
    if n_rigid == 2:
        if a < 0:
            raise InputError(
                "axial_acceleration", a,
                "must be > 0 on a free vehicle: the follower thrust at the gimbal pushes "
                "forward (a deceleration by drag is not a follower load at the gimbal)",
            )
        if thrust_station is None:
            raise InputError(
                "thrust_station", None,
                "a free vehicle under axial acceleration needs the station of the thrust "
                "(engine gimbal), where the follower thrust acts",
            )
        return axial_state(asm, rhoA, a, thrust_station, follower=True)
    raise ModelError(
        f"the model keeps {n_rigid} rigid-body mode(s) under axial acceleration: a vehicle "
        "free to pitch under a fixed-direction axial load tips over. Support it fully "
        "(launcher) or remove every support (flight, with a follower thrust)"
    )

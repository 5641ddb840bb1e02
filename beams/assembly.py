"""Element tables of a stick model, handed to ``fem`` for sparse assembly."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy import sparse

from beams import element
from beams.mesh import Mesh, build_mesh, station_key
from fem import ElementTable, Supports, assemble
from fem.compare import dataclass_eq, read_only, summary_repr

if TYPE_CHECKING:
    from beams.model import StickModel


@dataclass(frozen=True)
class Assembled:
    """A meshed stick model with its matrices (no axial load).

    Attributes
    ----------
    mesh : Mesh
    phi : shear parameter of each element
    rhoA, rhoI : (n_elements,) mass and rotary inertia per length of each element, line
        masses included (:func:`element_mass_per_length`): what every distributed-mass
        consumer reads (mass matrix, axial load, NASTRAN deck)
    k_element, m_element : (n_elements, 4, 4) beam element stiffness and mass
    stiffness : structure stiffness (beam, joints, slosh springs; not the supports)
    mass : mass (beam, point masses, slosh masses)
    slosh_stiffness : the slosh springs alone (to tell slosh modes from bending)
    supports : fixed DOFs and springs to ground
    rigid_body : (n_dof, 2) unit translation and unit rotation about station 0
    node_mass : (n_nodes,) lumped mass carried at each node (point + slosh masses)
    slosh_dofs, slosh_nodes : DOF and node of each slosh mass, in attachment order
    """

    mesh: Mesh
    phi: np.ndarray
    rhoA: np.ndarray
    rhoI: np.ndarray
    k_element: np.ndarray
    m_element: np.ndarray
    stiffness: sparse.csr_array
    mass: sparse.csr_array
    slosh_stiffness: sparse.csr_array
    supports: Supports
    rigid_body: np.ndarray
    node_mass: np.ndarray
    slosh_dofs: np.ndarray
    slosh_nodes: np.ndarray

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __post_init__(self) -> None:
        read_only(self)  # shared (memoized per model): nobody may edit it

    @property
    def n_dof(self) -> int:
        return self.mesh.dofs.n_dof


def assemble_model(model: StickModel, extra_stations: tuple[float, ...] = ()) -> Assembled:
    """Mesh ``model`` (nodes at every attachment and at ``extra_stations``) and assemble
    (once per model and stations: the result is shared, read-only)."""
    return model.memoized(("assembled", station_key(extra_stations)),
                          lambda: _assemble(model, extra_stations))


def _assemble(model: StickModel, extra_stations: tuple[float, ...]) -> Assembled:
    stations = list(model.node_stations()) + list(extra_stations)
    mesh = build_mesh(
        model.stations, model.elements_per_bay, np.array(stations, float),
        joints=np.array([j.x for j in model.joints]),
        slosh=np.array([s.x for s in model.slosh]),
    )
    L, bay = mesh.length, mesh.bay
    phi = element.shear_parameter(model.EI[bay], model.KAG[bay], L)
    k_el = element.stiffness(model.EI[bay], model.KAG[bay], L)
    rhoA, rhoI = element_mass_per_length(model, mesh)
    m_el = element.mass(rhoA, rhoI, L, phi)
    n_dof = mesh.dofs.n_dof

    beam_k = ElementTable(mesh.element_dofs, k_el)
    beam_m = ElementTable(mesh.element_dofs, m_el)
    u_at = lambda s: mesh.dof(s, "u")  # noqa: E731
    psi_at = lambda s: mesh.dof(s, "psi")  # noqa: E731

    point_m = _diagonal_table(
        [u_at(p.x) for p in model.masses] + [psi_at(p.x) for p in model.masses],
        [p.mass for p in model.masses] + [p.inertia for p in model.masses],
    )
    slosh_dofs = np.array([mesh.dofs.index(mesh.node_at(s.x), f"slosh:{k}")
                           for k, s in enumerate(model.slosh)], dtype=np.int64)
    slosh_nodes = np.array([mesh.node_at(s.x) for s in model.slosh], dtype=np.int64)
    slosh_m = _diagonal_table(slosh_dofs, [s.mass for s in model.slosh])
    slosh_k = _two_dof_spring(
        [(u_at(s.x), w) for s, w in zip(model.slosh, slosh_dofs)],
        [s.stiffness for s in model.slosh],
    )
    joint_k = _two_dof_spring(
        [(psi_at(j.x), mesh.dof(j.x, "psi_aft")) for j in model.joints],
        [j.stiffness for j in model.joints],
    )

    node_mass = np.zeros(len(mesh.x))
    np.add.at(node_mass, [mesh.node_at(p.x) for p in model.masses],
              [p.mass for p in model.masses])
    np.add.at(node_mass, slosh_nodes, [s.mass for s in model.slosh])

    return Assembled(
        mesh=mesh,
        phi=phi,
        rhoA=rhoA,
        rhoI=rhoI,
        k_element=k_el,
        m_element=m_el,
        stiffness=assemble(n_dof, [beam_k, slosh_k, joint_k]),
        mass=assemble(n_dof, [beam_m, point_m, slosh_m]),
        slosh_stiffness=assemble(n_dof, [slosh_k]),
        supports=_supports(model, mesh),
        rigid_body=_rigid_body(model, mesh),
        node_mass=node_mass,
        slosh_dofs=slosh_dofs,
        slosh_nodes=slosh_nodes,
    )


def element_mass_per_length(model: StickModel, mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """``rhoA`` (kg/m) and ``rhoI`` (kg m) of each element of ``mesh``: its bay's values
    plus the line masses covering it (:func:`line_mass_per_length`). Read-only arrays."""
    line_a, line_i = line_mass_per_length(model, mesh)
    rhoA = model.rhoA[mesh.bay] + line_a
    rhoI = model.rhoI[mesh.bay] + line_i
    rhoA.setflags(write=False)
    rhoI.setflags(write=False)
    return rhoA, rhoI


def line_mass_per_length(model: StickModel, mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """Mass and rotary inertia per length that the line masses add to each element.

    The mesh has a node at each line-mass end, so an element lies wholly inside or
    wholly outside a line; its midpoint tells which (exact: the ends are nodes, and the
    merge tolerance of the mesh is far below any element length).
    """
    mid = 0.5 * (mesh.x[:-1] + mesh.x[1:])
    mass, rotary = np.zeros(mid.size), np.zeros(mid.size)
    for line in model.line_masses:
        inside = (mid > line.x0) & (mid < line.x1)
        mass[inside] += line.mass_per_length
        rotary[inside] += line.rotary_per_length
    return mass, rotary


def _diagonal_table(dofs, values) -> ElementTable:
    dofs = np.asarray(dofs, dtype=np.int64).reshape(-1, 1)
    return ElementTable(dofs, np.asarray(values, float).reshape(-1, 1, 1))


def _two_dof_spring(pairs, k) -> ElementTable:
    """Springs ``1/2 k (d_b - d_a)^2`` between DOF pairs."""
    dofs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    unit = np.array([[1.0, -1.0], [-1.0, 1.0]])
    return ElementTable(dofs, np.asarray(k, float)[:, None, None] * unit)


def _supports(model: StickModel, mesh: Mesh) -> Supports:
    fixed: list[int] = []
    for c in model.clamps:
        node = mesh.node_at(c.x)
        fixed.append(mesh.dofs.index(node, "u"))
        if not c.rotation:
            continue
        fixed.append(mesh.dofs.index(node, "psi"))
        if any(mesh.node_at(j.x) == node for j in model.joints):
            fixed.append(mesh.dofs.index(node, "psi_aft"))
    dofs, k = [], []
    for s in model.springs:
        if s.lateral > 0:
            dofs.append(mesh.dof(s.x, "u"))
            k.append(s.lateral)
        if s.rotational > 0:
            dofs.append(mesh.dof(s.x, "psi"))
            k.append(s.rotational)
    return Supports(
        fixed=np.unique(np.array(fixed, dtype=np.int64)),
        spring_dofs=np.array(dofs, dtype=np.int64),
        spring_stiffness=np.array(k, float),
    )


def _rigid_body(model: StickModel, mesh: Mesh) -> np.ndarray:
    """Unit lateral translation and unit pitch rotation about station 0 of every DOF."""
    dofs = mesh.dofs
    R = np.zeros((dofs.n_dof, 2))
    x_of_dof = mesh.x[dofs.node]
    kinds = np.array(dofs.kind)
    moves = (kinds == "u") | np.char.startswith(kinds.astype(str), "slosh:")
    turns = (kinds == "psi") | (kinds == "psi_aft")
    R[moves, 0] = 1.0
    R[moves, 1] = x_of_dof[moves]
    R[turns, 1] = 1.0
    return R

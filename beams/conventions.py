"""Coordinates and sign conventions of the lateral stick model -- the one place they are set.

Axes
    ``x`` is the missile station, measured along the vehicle axis from the nose tip,
    positive aft. ``y`` is the lateral direction of the analysis plane; ``z = x cross y``.
Displacements
    ``u`` lateral deflection, positive +y. ``psi`` rotation of the cross-section,
    positive counterclockwise about +z (from +x toward +y), so ``psi = du/dx`` when
    shear deformation is off. A rigid pitch rotation ``theta`` gives ``u = theta x``.
Internal loads
    The bending moment ``M`` and the shear ``V`` are the moment and lateral force that
    the part of the vehicle aft of a section exerts on the part forward of it, positive
    counterclockwise about +z and along +y respectively. Then ``M = EI dpsi/dx``
    (``M > 0`` compresses the +y side of the section), ``V = KAG (du/dx - psi)``, and,
    with no distributed couple, ``dM/dx = -V`` and ``dV/dx = -q`` for a lateral load
    ``q`` per length along +y. (Seed 001 uses the opposite sign for ``M``,
    ``EI psi' = -M``.) Under axial load the reported values are the section loads in
    fixed axes, recovered from element-end forces in equilibrium (geometric stiffness
    and element inertia included), not from differentiated shapes.
Axial load
    ``P`` is axial compression, positive.

Units: consistent units (SI in the examples and the default vehicle); nothing converts.
"""

from __future__ import annotations

import numpy as np

from fem.errors import InputError

MOMENT_CONVENTION = (
    "M: moment exerted on the forward part by the aft part, counterclockwise about +z "
    "positive (M = EI dpsi/dx; M > 0 compresses the +y side)"
)
SHEAR_CONVENTION = (
    "V: lateral force exerted on the forward part by the aft part, +y positive "
    "(V = KAG (du/dx - psi); dM/dx = -V)"
)


def section_loads(end_forces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bending moment and shear at both ends of each element from its end forces.

    Parameters
    ----------
    end_forces : ndarray, shape (n_elements, 4, ...)
        Forces the nodes exert on each element, ``[F1, C1, F2, C2]`` (lateral forces
        along +y, couples counterclockwise), trailing axes for several load cases.

    Returns
    -------
    moment, shear : ndarray, shape (n_elements, 2, ...)
        Values at the forward (index 0) and aft (index 1) end of each element. At the
        aft end the element *is* the forward part, so the loads are the node's forces on
        it; at the forward end the element is the aft part, so they change sign.
    """
    f = np.asarray(end_forces, float)
    moment = np.stack([-f[:, 1], f[:, 3]], axis=1)
    shear = np.stack([-f[:, 0], f[:, 2]], axis=1)
    return moment, shear


def node_section(element_x: np.ndarray, station: float, side: str = "aft",
                 hint: str = "") -> tuple[int, int]:
    """``(element, end)`` indices, into element-end arrays such as ``moment`` (n_el, 2,
    ...), of the section just ``"aft"`` or just ``"fwd"`` of the node at ``station``.

    At the nose there is no forward section and at the aft end no aft one: both sides
    then give the one section there is. ``hint`` is appended to the error raised when
    ``station`` is not a node (within 1e-9 of the length, the mesh's merge tolerance).
    """

    if side not in ("aft", "fwd"):
        raise InputError("side", side, "must be 'aft' or 'fwd'")
    nodes = np.append(element_x[:, 0], element_x[-1, 1])
    i = int(np.argmin(np.abs(nodes - station)))
    if abs(nodes[i] - station) > 1e-9 * (nodes[-1] - nodes[0]):
        raise InputError("station", station, "is not a node of the mesh" + hint)
    n_el = len(element_x)
    if (side == "aft" and i < n_el) or i == 0:
        return i, 0
    return i - 1, 1

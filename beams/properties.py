"""Mass properties of a stick model."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from beams.assembly import assemble_model

if TYPE_CHECKING:
    from beams.model import StickModel


@dataclass(frozen=True)
class MassProperties:
    """Rigid-body mass properties.

    Attributes
    ----------
    mass : total mass (kg): beam (line masses included), point masses and slosh masses.
    cg : CG station (m from the nose, positive aft).
    pitch_inertia : pitch moment of inertia about the CG (kg m^2), including the rotary
        inertia of the beam, of line masses and of point masses.
    """

    mass: float
    cg: float
    pitch_inertia: float


def mass_properties(model: StickModel) -> MassProperties:
    """Mass, CG and pitch inertia from the consistent mass matrix.

    The element shape functions reproduce rigid translation and rotation exactly, so
    ``r^T M r`` with the rigid-body vectors gives the exact integrals
    ``int rhoA``, ``int rhoA x`` and ``int (rhoA x^2 + rhoI)`` plus the lumped terms
    (``rhoA``, ``rhoI`` per element, line masses included).
    """
    asm = assemble_model(model)
    t, rot = asm.rigid_body[:, 0], asm.rigid_body[:, 1]
    Mt, Mr = asm.mass @ t, asm.mass @ rot
    m = float(t @ Mt)
    cg = float(t @ Mr) / m
    return MassProperties(mass=m, cg=cg, pitch_inertia=float(rot @ Mr) - m * cg**2)

"""Discrete items attached to the stick model at stations.

Each attachment is a small frozen dataclass that validates itself. An attachment may sit
at any station; the mesh puts a node exactly there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem.checks import finite, non_negative, positive
from fem.errors import InputError


@dataclass(frozen=True)
class PointMass:
    """Lumped mass at station ``x`` with pitch inertia about its own center.

    ``mass`` in kg, ``inertia`` in kg m^2 (may be zero: a DOF left without rotary inertia
    is handled by the eigen-solver).
    """

    x: float
    mass: float
    inertia: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        finite("x", self.x)
        positive(f"mass ({self.name or 'point mass'} at x={self.x})", self.mass)
        non_negative(f"inertia ({self.name or 'point mass'} at x={self.x})", self.inertia)


@dataclass(frozen=True)
class LineMass:
    """Mass distributed uniformly over the stations ``[x0, x1]``, with rotary inertia.

    ``mass_per_length`` in kg/m (> 0) and ``rotary_per_length`` in kg m (>= 0: the pitch
    moment of inertia per length about the beam axis, as the bays' ``rhoI``). The mesh
    puts nodes at ``x0`` and ``x1`` and every element in between carries the line mass
    on top of its bay's ``rhoA`` and ``rhoI``; several line masses make a
    piecewise-constant distribution (they add where they overlap).
    """

    x0: float
    x1: float
    mass_per_length: float
    rotary_per_length: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        label = self.name or "line mass"
        finite(f"x0 ({label})", self.x0)
        finite(f"x1 ({label})", self.x1)
        if not self.x1 > self.x0:
            raise InputError(f"x1 ({label})", self.x1, f"must be > x0 = {self.x0}")
        positive(f"mass_per_length ({label} on [{self.x0}, {self.x1}])",
                 self.mass_per_length)
        non_negative(f"rotary_per_length ({label} on [{self.x0}, {self.x1}])",
                     self.rotary_per_length)

    @property
    def length(self) -> float:
        return float(self.x1 - self.x0)

    @property
    def mass(self) -> float:
        """Total mass ``mass_per_length (x1 - x0)`` (kg)."""
        return float(self.mass_per_length * self.length)


@dataclass(frozen=True)
class SloshMass:
    """First-mode slosh spring-mass of a tank, attached at station ``x``.

    The mass moves laterally relative to the beam by ``zeta = w - u(x)`` against a
    spring ``stiffness`` (N/m). Under axial acceleration ``a`` its potential energy is
    ``1/2 K zeta^2 + a m psi(x) zeta`` (DESIGN.md; reproduces seed 001 eqs. 1-2). The
    spring constant itself depends on ``a`` (``K = m omega^2``, ``omega^2`` proportional
    to ``a``): give the value for the flight condition analysed.
    """

    x: float
    mass: float
    stiffness: float
    name: str = ""

    def __post_init__(self) -> None:
        finite("x", self.x)
        positive(f"mass (slosh {self.name or ''} at x={self.x})", self.mass)
        positive(f"stiffness (slosh {self.name or ''} at x={self.x})", self.stiffness)

    @property
    def frequency(self) -> float:
        """Uncoupled slosh frequency ``sqrt(K/m) / 2 pi`` in Hz."""
        return float(np.sqrt(self.stiffness / self.mass) / (2 * np.pi))


@dataclass(frozen=True)
class GroundSpring:
    """Springs from the section at ``x`` to ground: lateral (N/m), rotational (N m/rad)."""

    x: float
    lateral: float = 0.0
    rotational: float = 0.0

    def __post_init__(self) -> None:
        finite("x", self.x)
        non_negative(f"lateral (spring at x={self.x})", self.lateral)
        non_negative(f"rotational (spring at x={self.x})", self.rotational)
        if self.lateral == 0 and self.rotational == 0:
            raise InputError(f"spring at x={self.x}", (self.lateral, self.rotational),
                             "needs a lateral or a rotational stiffness > 0")


@dataclass(frozen=True)
class Joint:
    """Rotational spring (N m/rad) between the sections just forward and aft of ``x``.

    The lateral deflection is continuous across the joint; the two section rotations
    are separate DOFs. A zero stiffness (a free hinge) would be a mechanism and is
    refused.
    """

    x: float
    stiffness: float

    def __post_init__(self) -> None:
        finite("x", self.x)
        positive(f"stiffness (joint at x={self.x})", self.stiffness)


@dataclass(frozen=True)
class Clamp:
    """Deflection held at zero at station ``x``, and the rotation too unless
    ``rotation=False`` (a pin)."""

    x: float
    rotation: bool = True

    def __post_init__(self) -> None:
        finite("x", self.x)

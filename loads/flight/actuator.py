r"""Engine swivel and nonlinear hydraulic damping of the in-flight model (seed 001
sec. 3.4); the actuator's data and equations are in :mod:`loads.vehicle.control`.

Engine swivel (seed eqs 22-23)
------------------------------
``I_e delta'' + B_e delta' + K_e delta = K_a (delta_a - delta)`` (eq 22), with
``I_e = J_e + m_e l^2`` about the gimbal (``J_e`` about the engine CG, ``l`` the CG's
distance aft of the gimbal). The fuller eq 23 adds the inertial coupling to the
airframe's accelerations and the pendulum torque of the axial acceleration; the coupled
model (:mod:`loads.flight.model`) writes the first from one kinetic energy and the second
from the potential of the axial inertia field, whose partner is the pitching moment of
the vehicle CG that the swivel moves off the thrust line.

Nonlinear hydraulic damping (seed sec. 4.1)
-------------------------------------------
:class:`RateDamping` is a damping torque whose slope turns negative at large engine
rates, as in the seed's limit-cycle case, and positive again at still larger rates
(standing for the valve's flow saturation, without which the oscillation would grow
without bound).

Units: the vehicle's (moments in force x length, rad, s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem import checks
from fem.errors import InputError
from loads.vehicle.control import SWIVEL_EQUATIONS


@dataclass(frozen=True)
class EngineSwivel:
    """The swiveling engine(s) about the gimbal.

    Parameters
    ----------
    mass : ``m_e`` of the swiveling engines.
    offset : ``l``, engine CG aft of the gimbal.
    inertia : ``J_e`` about the engine CG (pitch plane).
    damping : ``B_e`` (moment s/rad), viscous damping at the gimbal (seals, bearings,
        hydraulic leakage and damping orifice); default 0.
    spring : ``K_e`` (moment/rad), direct spring between bell and airframe (bellows,
        flex lines); default 0. The axial-acceleration pendulum torque ``m_e l a_x`` is
        added by the coupled model for eq 23; with eq 22 put it here if wanted.
    equation : ``"eq23"`` (default; inertial coupling to the airframe and pendulum term,
        symmetric kinetic energy) or ``"eq22"`` (the seed's short form: the engine
        equation does not see the airframe's accelerations; the airframe still feels
        the engine's inertia).
    """

    mass: float
    offset: float
    inertia: float
    damping: float = 0.0
    spring: float = 0.0
    equation: str = "eq23"

    def __post_init__(self) -> None:
        checks.positive("engine mass", self.mass)
        checks.finite("engine offset", self.offset)
        checks.non_negative("engine inertia", self.inertia)
        checks.non_negative("engine damping", self.damping)
        checks.non_negative("engine spring", self.spring)
        checks.choice("swivel equation", self.equation, SWIVEL_EQUATIONS)
        if self.gimbal_inertia <= 0:
            raise InputError("engine inertia", self.inertia,
                             "the engine needs a pitch inertia about the gimbal > 0")

    @property
    def gimbal_inertia(self) -> float:
        """``I_e = J_e + m_e l^2`` about the gimbal."""
        return self.inertia + self.mass * self.offset**2


@dataclass(frozen=True)
class RateDamping:
    r"""Hydraulic damping torque that turns negative at large engine rates.

    .. math::  \tau_d(r) = B_e r \left[1 - (r/r_n)^2 + \kappa (r/r_n)^4\right]

    The damping slope ``d tau_d / dr`` is ``B_e`` at small rates, negative for rates
    between about ``r_n`` and ``r_n / sqrt(kappa)`` and positive
    again above. ``kappa`` stands for the valve's flow saturation at the largest rates.

    Parameters
    ----------
    damping : ``B_e`` (moment s/rad), the small-rate value (the linear model's).
    rate : ``r_n`` (rad/s), where the damping starts to fall.
    recovery : ``kappa`` (dimensionless), default 0.05.
    """

    damping: float
    rate: float
    recovery: float = 0.05

    def __post_init__(self) -> None:
        checks.positive("damping", self.damping)
        checks.positive("rate", self.rate)
        checks.positive("recovery", self.recovery)
        if self.recovery >= 0.225:
            raise InputError("recovery", self.recovery, "must be < 0.225 for the "
                             "equivalent damping of a harmonic motion to turn negative")

    def torque(self, rate: np.ndarray | float) -> np.ndarray:
        """Damping torque opposing the engine at ``rate`` (rad/s)."""
        u = (np.asarray(rate, float) / self.rate) ** 2
        return self.damping * np.asarray(rate, float) * (1.0 - u + self.recovery * u**2)

    def negative_band(self) -> tuple[float, float]:
        """Rates (rad/s) between which the equivalent damping of a harmonic motion is
        negative: the describing-function coefficient ``B_e [1 - (3/4) a + (5/8) kappa
        a^2]`` with ``a = (R / r_n)^2`` for rate amplitude ``R``."""
        k = self.recovery
        disc = 0.75**2 - 4 * 0.625 * k
        lo = (0.75 - np.sqrt(disc)) / (2 * 0.625 * k)
        hi = (0.75 + np.sqrt(disc)) / (2 * 0.625 * k)
        return (float(self.rate * np.sqrt(lo)), float(self.rate * np.sqrt(hi)))

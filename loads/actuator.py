r"""Thrust-vector actuator and engine swivel of the in-flight model (seed 001 sec. 3.4).

Hydraulic actuator (seed Fig. 9)
--------------------------------
The servo valve passes a flow proportional to the error between the compensated command
``delta_c`` and the sensed rod position ``delta_a``, after a first-order valve lag
``tau`` (the valve action time). Written per unit ``A r`` (piston area times lever arm,
m^3/rad) the flow is a rate ``w`` (rad/s):

.. math::  \tau \dot w = \omega_a (\delta_c - \delta_a) - w,
           \qquad \omega_a = K_v / (A r).

Part of that flow compresses the oil under the pressure ``p = K_a (\delta_a - \delta)
/ (A r)`` set by the torque the actuator passes through its structural spring ``K_a``
to the engine bell: ``Q_c = (V_o / b) dp/dt``. The rod moves with the rest,

.. math::  (1 + c) \dot\delta_a = w + c \dot\delta,
           \qquad c = \frac{K_a V_o}{b (A r)^2} = K_a / K_{oil},

so the oil column is a spring ``K_oil = b (A r)^2 / V_o`` in series with ``K_a`` (a
stiff oil, ``c -> 0``, gives ``dot delta_a = w``). With ``tau = 0`` the valve flow is
algebraic, ``w = omega_a (delta_c - delta_a)``.

Engine swivel (seed eqs 22-23)
------------------------------
``I_e delta'' + B_e delta' + K_e delta = K_a (delta_a - delta)`` (eq 22), with
``I_e = J_e + m_e l^2`` about the gimbal (``J_e`` about the engine CG, ``l`` the CG's
distance aft of the gimbal). The fuller eq 23 adds the inertial coupling to the
airframe's accelerations and the pendulum torque of the axial acceleration; the coupled
model (:mod:`loads.flight`) writes both from one kinetic energy.

Nonlinear hydraulic damping (seed sec. 4.1)
-------------------------------------------
:class:`RateDamping` is a damping torque whose slope turns negative at large engine
rates, as in the seed's limit-cycle case, and positive again at still larger rates
(standing for the valve's flow saturation, without which the oscillation would grow
without bound).

Units: SI (N m, rad, s, m^3, Pa).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem.errors import InputError

SWIVEL_EQUATIONS = ("eq22", "eq23")


def _positive(name: str, value: float, allow_zero: bool = False) -> None:
    ok = isinstance(value, (int, float, np.floating, np.integer)) and np.isfinite(value)
    if not ok or value < 0 or (value == 0 and not allow_zero):
        raise InputError(name, value, "must be finite and " + (">= 0" if allow_zero else "> 0"))


@dataclass(frozen=True)
class Actuator:
    """Hydraulic position servo driving the engine bell (seed Figs. 8-9).

    Parameters
    ----------
    loop_gain : ``omega_a = K_v / (A r)`` (1/s): rod rate per unit position error with
        a stiff oil; the servo's bandwidth. Default 30 rad/s (4.8 Hz): well below
        ``2 zeta_h omega_h`` of the engine on its springs (about 70 rad/s), the
        hydraulic servo's stability bound.
    valve_delay : valve action time ``tau`` (s), a first-order lag; default 5 ms.
    stiffness : ``K_a`` (N m/rad), rod, mounts and back-up structure as a torsional
        spring about the gimbal; default 1e8.
    area_arm : ``A r`` (m^3/rad): piston area 0.01 m^2 on a 0.5 m arm by default.
    fluid_volume : ``V_o`` (m^3) of oil under compression; default 1 l (oil column
        ``K_oil = 3.5e7 N m/rad``; with ``K_a`` in series the engine's resonance on the
        actuator is about 16 Hz).
    bulk_modulus : ``b`` (Pa) of the oil; default 1.4 GPa (MIL-H-5606 with some
        entrained air).
    """

    loop_gain: float = 30.0
    valve_delay: float = 0.005
    stiffness: float = 1.0e8
    area_arm: float = 0.005
    fluid_volume: float = 1.0e-3
    bulk_modulus: float = 1.4e9

    def __post_init__(self) -> None:
        _positive("loop_gain", self.loop_gain)
        _positive("valve_delay", self.valve_delay, allow_zero=True)
        _positive("stiffness", self.stiffness)
        _positive("area_arm", self.area_arm)
        _positive("fluid_volume", self.fluid_volume, allow_zero=True)
        _positive("bulk_modulus", self.bulk_modulus)

    @property
    def oil_stiffness(self) -> float:
        """``K_oil = b (A r)^2 / V_o`` (N m/rad; infinite for no oil volume)."""
        if self.fluid_volume == 0:
            return float("inf")
        return self.bulk_modulus * self.area_arm**2 / self.fluid_volume

    @property
    def compressibility(self) -> float:
        """``c = K_a / K_oil`` (dimensionless)."""
        return self.stiffness * self.fluid_volume / (self.bulk_modulus * self.area_arm**2)

    @property
    def series_stiffness(self) -> float:
        """``K_a`` and the oil column in series (N m/rad)."""
        return self.stiffness / (1.0 + self.compressibility)


@dataclass(frozen=True)
class EngineSwivel:
    """The swiveling engine(s) about the gimbal.

    Parameters
    ----------
    mass : ``m_e`` (kg) of the swiveling engines.
    offset : ``l`` (m), engine CG aft of the gimbal.
    inertia : ``J_e`` (kg m^2) about the engine CG (pitch plane).
    damping : ``B_e`` (N m s/rad), viscous damping at the gimbal (seals, bearings,
        hydraulic leakage and damping orifice); default 1.8e5.
    spring : ``K_e`` (N m/rad), direct spring between bell and airframe (bellows,
        flex lines); default 0. The axial-acceleration pendulum torque is added by the
        coupled model for eq 23; with eq 22 put it here if wanted.
    equation : ``"eq23"`` (default; inertial coupling to the airframe and pendulum term,
        symmetric kinetic energy) or ``"eq22"`` (the seed's short form: the engine
        equation does not see the airframe's accelerations; the airframe still feels
        the engine's inertia).
    """

    mass: float
    offset: float
    inertia: float
    damping: float = 1.8e5
    spring: float = 0.0
    equation: str = "eq23"

    def __post_init__(self) -> None:
        _positive("engine mass", self.mass)
        if not np.isfinite(self.offset):
            raise InputError("engine offset", self.offset, "must be finite")
        _positive("engine inertia", self.inertia, allow_zero=True)
        _positive("engine damping", self.damping, allow_zero=True)
        _positive("engine spring", self.spring, allow_zero=True)
        if self.equation not in SWIVEL_EQUATIONS:
            raise InputError("swivel equation", self.equation,
                             f"must be one of {SWIVEL_EQUATIONS}")
        if self.gimbal_inertia <= 0:
            raise InputError("engine inertia", self.inertia,
                             "the engine needs a pitch inertia about the gimbal > 0")

    @property
    def gimbal_inertia(self) -> float:
        """``I_e = J_e + m_e l^2`` (kg m^2) about the gimbal."""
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
    damping : ``B_e`` (N m s/rad), the small-rate value (the linear model's).
    rate : ``r_n`` (rad/s), where the damping starts to fall.
    recovery : ``kappa`` (dimensionless), default 0.05.
    """

    damping: float
    rate: float
    recovery: float = 0.05

    def __post_init__(self) -> None:
        _positive("damping", self.damping)
        _positive("rate", self.rate)
        _positive("recovery", self.recovery)
        if self.recovery >= 0.225:
            raise InputError("recovery", self.recovery, "must be < 0.225 for the "
                             "equivalent damping of a harmonic motion to turn negative")

    def torque(self, rate: np.ndarray | float) -> np.ndarray:
        """Damping torque (N m) opposing the engine at ``rate`` (rad/s)."""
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

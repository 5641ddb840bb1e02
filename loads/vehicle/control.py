r"""The autopilot and thrust-vector actuator a vehicle file describes (``[control]`` and
``[control.actuator]``): data only; the dynamics are in :mod:`loads.flight`.

Hydraulic actuator (seed 001 Fig. 9)
------------------------------------
The servo valve passes a flow proportional to the error between the compensated command
``delta_c`` and the sensed rod position ``delta_a``, after a first-order valve lag
``tau`` (the valve action time). Written per unit ``A r`` (piston area times lever arm)
the flow is a rate ``w`` (rad/s):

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

Units: the vehicle's consistent units (moments in force x length, rad, s).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from fem import checks
from fem.errors import InputError

SwivelEquation = Literal["eq22", "eq23"]
SWIVEL_EQUATIONS: tuple[str, ...] = get_args(SwivelEquation)


@dataclass(frozen=True)
class Actuator:
    """Hydraulic position servo driving the engine bell (seed Figs. 8-9).

    Parameters
    ----------
    loop_gain : ``omega_a = K_v / (A r)`` (1/s): rod rate per unit position error with a
        stiff oil; the servo's bandwidth. Keep it well below ``2 zeta_h omega_h`` of the
        engine on its springs, the hydraulic servo's stability bound.
    stiffness : ``K_a`` (moment/rad), rod, mounts and back-up structure as a torsional
        spring about the gimbal.
    area_arm : ``A r`` (length^3/rad): piston area times lever arm.
    valve_delay : valve action time ``tau`` (s), a first-order lag; 0: none.
    fluid_volume : ``V_o`` (length^3) of oil under compression; 0: a stiff oil column.
    bulk_modulus : ``b`` (pressure) of the oil; needed when ``fluid_volume > 0``.
    """

    loop_gain: float
    stiffness: float
    area_arm: float
    valve_delay: float = 0.0
    fluid_volume: float = 0.0
    bulk_modulus: float | None = None

    def __post_init__(self) -> None:
        checks.positive("loop_gain", self.loop_gain)
        checks.non_negative("valve_delay", self.valve_delay)
        checks.positive("stiffness", self.stiffness)
        checks.positive("area_arm", self.area_arm)
        checks.non_negative("fluid_volume", self.fluid_volume)
        if self.bulk_modulus is not None:
            checks.positive("bulk_modulus", self.bulk_modulus)
        elif self.fluid_volume > 0:
            raise InputError("bulk_modulus", None, "is required when fluid_volume > 0 "
                             "(the oil column's compressibility)")

    @property
    def oil_stiffness(self) -> float:
        """``K_oil = b (A r)^2 / V_o`` (moment/rad; infinite for no oil volume)."""
        if self.fluid_volume == 0 or self.bulk_modulus is None:
            return float("inf")
        return self.bulk_modulus * self.area_arm**2 / self.fluid_volume

    @property
    def compressibility(self) -> float:
        """``c = K_a / K_oil`` (dimensionless)."""
        if self.fluid_volume == 0 or self.bulk_modulus is None:
            return 0.0
        return self.stiffness * self.fluid_volume / (self.bulk_modulus * self.area_arm**2)

    @property
    def series_stiffness(self) -> float:
        """``K_a`` and the oil column in series (moment/rad)."""
        return self.stiffness / (1.0 + self.compressibility)


@dataclass(frozen=True)
class ControlSystem:
    """Autopilot and thrust-vector control of the in-flight model (seed 001 eqs 20-23).

    Parameters
    ----------
    gyro_station : station of the attitude and rate gyros.
    attitude_gain : ``K_theta`` (rad of engine per rad of attitude error).
    rate_gain : ``K_R`` (s).
    actuator : the hydraulic servo.
    compensation : ``(num, den)`` polynomial coefficients (highest power first) of the
        compensation ``G_c(s)``, proper; default ``((1,), (1,))``, none.
    swivel_fraction : ``T_c / T``, thrust of the swiveling engines over the total.
    engine_damping : ``B_e`` (moment s/rad) at the gimbal (seals, bearings, orifice).
    engine_spring : ``K_e`` (moment/rad), direct spring between bell and airframe.
    swivel_equation : ``"eq23"`` (full engine equation, default) or ``"eq22"`` (the
        seed's short form).
    accept_unstable_compensation : an unstable ``G_c`` is refused unless True (then it is
        reported in the stability table).
    """

    gyro_station: float
    attitude_gain: float
    rate_gain: float
    actuator: Actuator
    compensation: tuple[tuple[float, ...], tuple[float, ...]] = ((1.0,), (1.0,))
    swivel_fraction: float = 1.0
    engine_damping: float = 0.0
    engine_spring: float = 0.0
    swivel_equation: SwivelEquation = "eq23"
    accept_unstable_compensation: bool = False

    def __post_init__(self) -> None:
        checks.finite("gyro_station", self.gyro_station)
        # the convention's gains are positive: a negative one reverses the feedback
        checks.non_negative("attitude_gain", self.attitude_gain)
        checks.non_negative("rate_gain", self.rate_gain)
        if not isinstance(self.accept_unstable_compensation, bool):
            raise InputError("accept_unstable_compensation", self.accept_unstable_compensation,
                             "must be true or false")
        checks.non_negative("engine_damping", self.engine_damping)
        checks.non_negative("engine_spring", self.engine_spring)
        if not isinstance(self.actuator, Actuator):
            raise InputError("actuator", self.actuator, "must be an Actuator")
        swivel = checks.finite("swivel_fraction", self.swivel_fraction)
        if not 0 < swivel <= 1:
            raise InputError("swivel_fraction", self.swivel_fraction, "must lie in (0, 1]")
        checks.choice("swivel_equation", self.swivel_equation, SWIVEL_EQUATIONS)
        if len(self.compensation) != 2:
            raise InputError("compensation", self.compensation, "must be (num, den)")
        num, den = (np.atleast_1d(checks.finite_array(f"compensation {part}", c))
                    for part, c in zip(("num", "den"), self.compensation))
        object.__setattr__(self, "compensation", (tuple(num.tolist()), tuple(den.tolist())))
        if den.size == 0 or den[0] == 0:
            raise InputError("compensation_den", self.compensation[1],
                             "needs a nonzero leading coefficient")
        if np.trim_zeros(num, "f").size > den.size:
            raise InputError("compensation", self.compensation, "must be proper")
        poles = self.compensation_poles
        if np.any(poles.real >= 0) and not self.accept_unstable_compensation:
            raise InputError("compensation", self.compensation,
                             f"has poles {np.round(poles, 4).tolist()} in the closed right "
                             "half-plane: set accept_unstable_compensation = true to "
                             "analyse it on purpose")

    @property
    def compensation_poles(self) -> np.ndarray:
        return np.roots(np.asarray(self.compensation[1], float))

    @property
    def compensation_unstable(self) -> bool:
        return bool(np.any(self.compensation_poles.real >= 0))

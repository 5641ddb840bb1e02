r"""In-flight random gust: rms bending moment along the free-free vehicle.

Model
-----
A transverse gust ``w_g`` meets the vehicle flying at ``V_0`` as an angle of attack
``alpha = w_g / V_0`` (small angles). The section normal force per unit angle of attack
is the slender-body running load ``n_alpha = 2 q dS/dx`` of
:mod:`loads.environment.aerodynamics`.

The gust field is frozen in space (Taylor), so a station ``x`` aft of the nose meets
it ``x / V_0`` later: the generalized force per unit nose angle of attack is
``W_n(omega) = int n_alpha phi_n e^{-i omega x / V_0} dx`` (``penetration=True``, the
default), or its ``omega = 0`` value if the lag is ignored. The modal covariance is the
full double sum of :mod:`loads.response.random_response` with this frequency-dependent force,

.. math::  C_{nm} = \int_0^\infty \mathrm{Re}\left[H_n W_n \overline{H_m W_m}\right]
           P_\alpha \, d\omega,

and ``P_alpha = Phi_w(omega / V_0) / V_0^3`` (:meth:`GustSpectrum.angle_of_attack`).

What the model leaves out (the coupled in-flight analysis, :mod:`loads.flight`, adds
control)
    * the rigid-body response: the two rigid-body modes are dropped (the elastic modes of
      the free-free vehicle carry the inertia relief; without control a free vehicle's
      plunge and pitch under a stationary random force grow without bound, and a
      statically unstable vehicle diverges);
    * the control system (gimbal deflections, thrust-vector forces) and the angle of
      attack from the vehicle's own pitching, plunging and bending (aerodynamic stiffness
      and damping);
    * unsteady lift build-up (Kussner/Sears lag), compressibility, and the body's
      upwash on itself: quasi-steady slender-body lift only.

Units: consistent (the model's).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from beams.model import StickModel
from beams.modes import Modes
from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError
from loads.environment.aerodynamics import normal_force_slope
from loads.environment.flight_condition import FlightCondition
from loads.environment.spectra import GustSpectrum
from loads.response.random_response import (
    ModalCovariance,
    lagged_covariance,
    quadrature_projection,
)


@dataclass(frozen=True)
class GustResponse:
    """rms response of the free-free vehicle to a random gust (elastic modes only).

    Attributes
    ----------
    condition : the flight condition; spectrum : the gust PSD used.
    penetration : whether the nose-to-tail time lag of the gust was kept.
    x, element_x : node and element-end stations.
    rms_deflection : (n_nodes,) relative to the rigid-body motion.
    rms_moment, rms_shear : (n_elements, 2) (``beams.conventions``).
    normal_force_total : ``int n_alpha dx`` (force/rad) = ``2 q S_max`` for slender
        bodies.
    covariance : modal covariance of the elastic modes.
    """

    condition: FlightCondition
    spectrum: GustSpectrum
    penetration: bool
    x: np.ndarray
    element_x: np.ndarray
    rms_deflection: np.ndarray
    rms_moment: np.ndarray
    rms_shear: np.ndarray
    normal_force_total: float
    covariance: ModalCovariance

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def open_loop_gust(model: StickModel, modes: Modes, thrust_station: float | None,
                   condition: FlightCondition, spectrum: GustSpectrum, zeta: float,
                   penetration: bool = True) -> GustResponse:
    """rms response of the free-free ``model`` (its ``modes``; the rigid-body ones are
    dropped) flying at ``condition`` through the turbulence ``spectrum``, damping
    ratio ``zeta`` on every elastic mode (see the module docstring)."""
    keep = np.arange(modes.n_rigid, modes.n)
    if keep.size == 0:
        raise InputError("modes", modes.n, "no elastic mode to respond")
    checks.positive("zeta", zeta)
    xq, wq, B = quadrature_projection(modes, model, thrust_station)
    n_a = normal_force_slope(model, xq, condition.dynamic_pressure)
    psd = spectrum.angle_of_attack(condition.velocity)
    w = modes.omega[keep]
    z = np.full(keep.size, float(zeta))
    cov = lagged_covariance(w, z, B[keep] * n_a, xq, condition.velocity, psd, penetration)
    d0, _ = cov.mean_square(modes.deflection[:, keep])
    m0, _ = cov.mean_square(modes.moment[..., keep])
    v0, _ = cov.mean_square(modes.shear[..., keep])
    total = float(wq @ n_a)
    return GustResponse(condition, spectrum, penetration, modes.x, modes.element_x,
                        np.sqrt(d0), np.sqrt(m0), np.sqrt(v0), total, cov)

r"""In-flight random gust: rms bending moment along the free-free vehicle.

Model
-----
A transverse gust ``w_g`` meets the vehicle flying at ``V_0`` as an angle of attack
``alpha = w_g / V_0`` (small angles). The section normal force per unit angle of attack
is the slender-body (Munk 1924) running load

.. math::  n_\alpha(x) = 2 q \frac{dS}{dx}, \qquad S = \frac{\pi d^2}{4},

positive on the nose cone and flares, zero on cylinders, negative on boat-tails; it sums
to ``2 q S_max`` (``C_N_alpha = 2`` per radian on the largest section). The vehicle file
has one diameter per bay (a staircase), so the outer mould line is taken as the
piecewise-linear curve through ``d = 0`` at the nose tip and each bay's diameter at its
mid-station: the nose and flares get a distributed ``dS/dx`` (an estimate; replace it by
wind-tunnel or CFD running loads when they exist).

The gust field is frozen in space (Taylor), so a station ``x`` aft of the nose meets
it ``x / V_0`` later: the generalized force per unit nose angle of attack is
``W_n(omega) = int n_alpha phi_n e^{-i omega x / V_0} dx`` (``penetration=True``, the
default), or its ``omega = 0`` value if the lag is ignored. The modal covariance is the
full double sum of :mod:`loads.random_response` with this frequency-dependent force,

.. math::  C_{nm} = \int_0^\infty \mathrm{Re}\left[H_n W_n \overline{H_m W_m}\right]
           P_\alpha \, d\omega,

and ``P_alpha = Phi_w(omega / V_0) / V_0^3`` (:meth:`GustSpectrum.angle_of_attack`).

What the model leaves out (until the coupled in-flight analysis adds control)
    * the rigid-body response: the two rigid-body modes are dropped (the elastic modes of
      the free-free vehicle carry the inertia relief; without control a free vehicle's
      plunge and pitch under a stationary random force grow without bound, and a
      statically unstable vehicle diverges);
    * the control system (gimbal deflections, thrust-vector forces) and the angle of
      attack from the vehicle's own pitching, plunging and bending (aerodynamic stiffness
      and damping);
    * unsteady lift build-up (Kussner/Sears lag), compressibility, and the body's
      upwash on itself: quasi-steady slender-body lift only.

Default flight condition (the default vehicle near maximum dynamic pressure)
    ``t = 60 s``: vertical ascent with thrust 1.44 MN from 109 t at 538 kg/s, drag
    neglected, gives ``V = g_0 I_sp ln(m_0 / m) - g t ~ 350 m/s`` at ~9.5 km, where the
    ISA density is 0.44 kg/m^3: ``q = 27 kPa``. The gust: Dryden transverse, ``sigma_w =
    3 m/s`` (roughly MIL-F-8785C moderate turbulence at altitude, recalled),
    ``L_w = 533 m`` (1750 ft). All are inputs.

Units: SI.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from fem.errors import InputError
from loads.random_response import (
    ModalCovariance,
    frequency_grid,
    quadrature_projection,
    transfer,
)
from loads.spectra import GustSpectrum, InputPSD

if TYPE_CHECKING:
    from beams.model import StickModel
    from beams.modes import Modes
    from loads.vehicle import Vehicle

#: Damping ratio of the free-free bending modes in flight by default.
DEFAULT_ZETA = 0.01
#: Default gust: Dryden transverse, sigma_w 3 m/s, L_w 533.4 m (1750 ft, MIL-F-8785C).
DEFAULT_GUST = GustSpectrum("dryden", sigma=3.0, scale_length=533.4)


@dataclass(frozen=True)
class FlightCondition:
    """Where the gust is met: flight ``time`` (s), velocity (m/s), air density (kg/m^3)."""

    time: float = 60.0
    velocity: float = 350.0
    density: float = 0.44

    def __post_init__(self) -> None:
        for name in ("velocity", "density"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise InputError(name, v, "must be finite and > 0")
        if not (np.isfinite(self.time) and self.time >= 0):
            raise InputError("time", self.time, "must be finite and >= 0")

    @property
    def dynamic_pressure(self) -> float:
        """``q = rho V^2 / 2`` (Pa)."""
        return 0.5 * self.density * self.velocity**2


def outer_diameter(model: StickModel, x: np.ndarray) -> np.ndarray:
    """Piecewise-linear outer diameter (m) at stations ``x``: 0 at the nose tip, each
    bay's diameter at its mid-station, constant beyond the last mid-station."""
    st = np.asarray(model.stations, float)
    d = np.asarray(model.diameter, float)
    xs = np.concatenate([[st[0]], 0.5 * (st[:-1] + st[1:])])
    ds = np.concatenate([[0.0], d])
    return np.interp(np.asarray(x, float), xs, ds)


def normal_force_slope(model: StickModel, x: np.ndarray, dynamic_pressure: float
                       ) -> np.ndarray:
    """Slender-body running normal force per unit angle of attack ``2 q dS/dx`` (N/m/rad)
    at stations ``x`` (piecewise constant between the profile's breaks)."""
    st = np.asarray(model.stations, float)
    xs = np.concatenate([[st[0]], 0.5 * (st[:-1] + st[1:])])
    S = np.pi * outer_diameter(model, xs) ** 2 / 4
    slope = np.diff(S) / np.diff(xs)
    seg = np.clip(np.searchsorted(xs, np.asarray(x, float), side="right") - 1, 0, None)
    out = np.where(seg < slope.size, slope[np.minimum(seg, slope.size - 1)], 0.0)
    return 2.0 * dynamic_pressure * out


@dataclass(frozen=True)
class GustResponse:
    """rms response of the free-free vehicle to a random gust (elastic modes only).

    Attributes
    ----------
    condition : the flight condition; spectrum : the gust PSD used.
    penetration : whether the nose-to-tail time lag of the gust was kept.
    x, element_x : node and element-end stations (m).
    rms_deflection : (n_nodes,) m, relative to the rigid-body motion.
    rms_moment, rms_shear : (n_elements, 2) N m and N (``beams.conventions``).
    normal_force_total : ``int n_alpha dx`` (N/rad) = ``2 q S_max`` for slender bodies.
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


def gust_response(vehicle: Vehicle, condition: FlightCondition | None = None,
                  spectrum: GustSpectrum | None = None, zeta: float = DEFAULT_ZETA,
                  n_modes: int = 10, penetration: bool = True) -> GustResponse:
    """rms bending moment along the free-free ``vehicle`` in a random gust.

    ``n_modes`` counts the rigid-body modes (dropped); ``zeta`` applies to every elastic
    mode. See the module docstring for the model and what it leaves out.
    """
    condition = FlightCondition() if condition is None else condition
    spectrum = DEFAULT_GUST if spectrum is None else spectrum
    cfg = vehicle.configuration("flight", condition.time)
    modes = cfg.modes(n_modes)
    return response_of_modes(cfg.model, modes, cfg.thrust_station, condition, spectrum,
                             zeta, penetration)


def response_of_modes(model: StickModel, modes: Modes, thrust_station: float | None,
                      condition: FlightCondition, spectrum: GustSpectrum,
                      zeta: float = DEFAULT_ZETA, penetration: bool = True) -> GustResponse:
    """:func:`gust_response` on given free-free modes."""
    keep = np.arange(modes.n_rigid, modes.n)
    if keep.size == 0:
        raise InputError("modes", modes.n, "no elastic mode to respond")
    if not (np.isfinite(zeta) and zeta > 0):
        raise InputError("zeta", zeta, "must be finite and > 0")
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


def lagged_covariance(omega_n: np.ndarray, zeta_n: np.ndarray, point_forces: np.ndarray,
                      stations: np.ndarray, velocity: float, psd: InputPSD,
                      penetration: bool = True) -> ModalCovariance:
    """Full double-sum modal covariance for a gust met with a nose-to-tail lag.

    Parameters
    ----------
    omega_n, zeta_n : (n,) elastic modes (rad/s) and damping ratios.
    point_forces : (n, n_points) modal force per unit nose angle of attack of each
        quadrature point (``w_p n_alpha(x_p) y_n(x_p)``).
    stations : (n_points,) their stations (m from the nose).
    velocity : flight speed (m/s): the gust reaches ``x`` after ``x / V``.
    psd : angle-of-attack PSD (rad^2 per rad/s).
    penetration : keep the lag (else every station sees the gust at once).
    """
    nodes, weights = frequency_grid(omega_n, zeta_n, psd.features)
    p = np.asarray(psd(nodes), float)
    if np.any(p < 0) or not np.all(np.isfinite(p)):
        raise InputError("psd", psd.label, "must be finite and >= 0")
    pw = p * weights
    H = transfer(nodes, omega_n, zeta_n)  # (f, n)
    if penetration:
        lag = np.exp(-1j * np.outer(nodes, np.asarray(stations, float) / velocity))
        W = lag @ point_forces.T  # (f, n)
    else:
        W = np.broadcast_to(point_forces.sum(axis=1), H.shape)
    A = H * W
    c0 = ((A.T * pw) @ A.conj()).real
    c2 = ((A.T * (pw * nodes**2)) @ A.conj()).real
    return ModalCovariance("full", np.asarray(omega_n, float), np.asarray(zeta_n, float),
                           0.5 * (c0 + c0.T), 0.5 * (c2 + c2.T), nodes.size)

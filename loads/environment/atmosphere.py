r"""The 1976 U.S. Standard Atmosphere, in any unit system of the package.

The values come from ``ambiance`` (``Atmosphere(h)`` for a geometric altitude ``h`` in
metres), which implements the standard's layers (ICAO 1993, the same layers, lapse rates
and constants as the U.S. Standard Atmosphere 1976 up to 80 km geopotential): nothing is
typed in here. Altitudes are converted to metres and the results back with
:meth:`loads.units.UnitSystem.factor` of their kinds (density mass/length^3, pressure
force/length^2, speed of sound length/time; temperature in K in every system).

ambiance covers geometric altitudes from -5004 m to 81020 m (80 km geopotential). Below,
:class:`fem.errors.InputError`. Above, density and pressure continue exponentially with
the scale height (6.5 km) of the exponential through the last layer's end points, and
temperature and speed of sound keep their top values: never NaN nor a jump to zero, and
the density there is below 1.3e-5 of sea level's, so ``q`` is negligible for loads.

:func:`atmosphere` calls ambiance, about 2 ms a call whatever its size (it recomputes
its layer lookup per property). An integrator's right-hand side, called thousands of
times at one altitude, uses :func:`atmosphere_spline`: per layer, cubic splines of
``ln rho``, ``ln p``, ``T`` and ``a`` through ambiance's values every 50 m or less, not
smoothed across the layer boundaries (where ``dT/dh`` jumps); within 1e-9 of ambiance
(tested).

Units: those of the :class:`~loads.units.UnitSystem` passed (altitude in its length).

Example
-------
>>> from loads.environment.atmosphere import atmosphere
>>> from loads.units import unit_system
>>> round(float(atmosphere(0.0).density), 4)
1.225
>>> round(float(atmosphere(0.0, unit_system("US-ft")).density), 7)
0.0023769
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ambiance import CONST, Atmosphere
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline, PPoly

from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from loads.units import SI, UnitSystem

__all__ = ["AtmosphereSpline", "AtmosphereState", "atmosphere", "atmosphere_spline",
           "layer_boundaries"]

#: Geometric altitude range of ambiance, m.
_BOTTOM_M, _TOP_M = float(CONST.h_min), float(CONST.h_max)


@dataclass(frozen=True)
class AtmosphereState:
    """Standard-atmosphere properties at ``altitude`` (geometric; arrays of its shape):
    ``density`` (mass/length^3), ``pressure`` (force/length^2), ``temperature`` (K) and
    ``speed_of_sound`` (length/s), in the unit system asked for."""

    altitude: np.ndarray
    density: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    speed_of_sound: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def _altitude_m(altitude: ArrayLike, units: UnitSystem) -> tuple[np.ndarray, np.ndarray]:
    """The checked altitude and the same in metres (before any computing)."""
    h = checks.finite_array("altitude", altitude)
    h_m = h * units.factor("length")
    if h_m.size and np.min(h_m) < _BOTTOM_M - 1e-9:
        low = float(h.flat[int(np.argmin(h_m))])
        raise InputError("altitude", low, f"must be >= {_BOTTOM_M / units.factor('length'):g} "
                         f"{units.length}, the bottom of the standard atmosphere (-5 km)")
    return h, h_m


def _ambiance(h_m: np.ndarray) -> np.ndarray:
    """ambiance's SI (density, pressure, temperature, speed of sound) at ``h_m`` within
    its range, stacked on a last axis of 4."""
    air = Atmosphere(h_m.ravel())
    out = np.stack([air.density, air.pressure, air.temperature, air.speed_of_sound], -1)
    return out.reshape(*h_m.shape, 4)


def _top() -> tuple[np.ndarray, float]:
    """ambiance's four SI values at its top, and the density scale height (m) of the
    exponential through the last layer's end points (its base, 71 km geopotential, and
    its top, 80 km)."""
    base = float(Atmosphere.geop2geom_height(CONST.LAYER_SPEC_PROP[-2][0])[0])
    values = _ambiance(np.array([base, _TOP_M]))
    return values[1], (_TOP_M - base) / float(np.log(values[0, 0] / values[1, 0]))


def _continued(h_m: np.ndarray, inside: np.ndarray, top: np.ndarray, scale: float
               ) -> np.ndarray:
    """The four SI values: ``inside`` (ambiance's, last axis of 4) within its range,
    above it density and pressure decaying from ``top`` with the ``scale`` height and
    temperature and speed of sound held."""
    above = h_m > _TOP_M
    if not np.any(above):
        return inside
    decay = np.exp(-(h_m - _TOP_M) / scale)
    held = np.stack(np.broadcast_arrays(top[0] * decay, top[1] * decay, top[2], top[3]), -1)
    return np.where(above[..., None], held, inside)


def _to_units(h: np.ndarray, si: np.ndarray, units: UnitSystem) -> AtmosphereState:
    return AtmosphereState(
        altitude=h, density=si[..., 0] / units.factor("density"),
        pressure=si[..., 1] / units.factor("pressure"), temperature=si[..., 2],
        speed_of_sound=si[..., 3] / units.factor("velocity"))


def atmosphere(altitude: ArrayLike, units: UnitSystem = SI) -> AtmosphereState:
    """The 1976 standard atmosphere at geometric ``altitude`` (length of ``units``; any
    shape), from ambiance; above 81.02 km continued exponentially (module docstring).

    Raises :class:`~fem.errors.InputError` for an altitude below -5 km or not finite.
    """
    h, h_m = _altitude_m(altitude, units)
    inside = _ambiance(np.clip(h_m, _BOTTOM_M, _TOP_M))
    return _to_units(h, _continued(h_m, inside, *_top()), units)


def layer_boundaries(units: UnitSystem = SI) -> np.ndarray:
    """Geometric altitudes (length of ``units``) where the atmosphere is not smooth: the
    bases of ambiance's layers from 0 km geopotential up (the lapse rate jumps; ambiance's
    base pressures, rounded to 6 digits, make its values jump by up to 4e-6) and its top,
    where the continuation above starts."""
    bases = Atmosphere.geop2geom_height([row[0] for row in CONST.LAYER_SPEC_PROP[1:-1]])
    return np.append(bases, _TOP_M) / units.factor("length")


@dataclass(frozen=True, eq=False)
class AtmosphereSpline:
    """A fast evaluator of :func:`atmosphere` (built by :func:`atmosphere_spline`):
    ``poly``, the piecewise cubic of (ln rho, ln p, T, a) in SI against the altitude in
    metres over ambiance's range; ``top``, the four SI values at its top; ``scale``, the
    density scale height (m) above it."""

    units: UnitSystem
    poly: PPoly
    top: np.ndarray
    scale: float

    __repr__ = summary_repr  # one line, not the arrays

    def __post_init__(self) -> None:
        # the SI values of the units, looked up once: the right-hand side's hot path
        object.__setattr__(self, "_si", tuple(self.units.factor(k) for k in
                                              ("length", "density", "velocity")))
        read_only(self)  # its arrays as read-only views

    def __call__(self, altitude: ArrayLike) -> AtmosphereState:
        h, h_m = _altitude_m(altitude, self.units)
        fit = self.poly(np.minimum(h_m, _TOP_M))
        inside = np.concatenate([np.exp(fit[..., :2]), fit[..., 2:]], axis=-1)
        return _to_units(h, _continued(h_m, inside, self.top, self.scale), self.units)

    def density_and_speed_of_sound(self, altitude: float) -> tuple[float, float]:
        """Density and speed of sound at one altitude, for a right-hand side: the values
        of :meth:`__call__` without its checks (an altitude below the range raises
        :class:`~fem.errors.ModelError`: the integration has gone astray)."""
        length, density, speed = self._si  # type: ignore[attr-defined]
        h_m = altitude * length
        if h_m > _TOP_M:
            rho = self.top[0] * np.exp(-(h_m - _TOP_M) / self.scale)
            return float(rho) / density, float(self.top[3]) / speed
        if not h_m >= _BOTTOM_M:
            raise ModelError(f"altitude {altitude:g} {self.units.length} is below the "
                             "standard atmosphere (-5 km)")
        fit = self.poly(h_m)
        return float(np.exp(fit[0])) / density, float(fit[3]) / speed


def atmosphere_spline(units: UnitSystem = SI, spacing: float = 50.0) -> AtmosphereSpline:
    """Fit :class:`AtmosphereSpline` to ambiance, layer by layer (between the geometric
    altitudes of ambiance's geopotential layer bases): not-a-knot cubic splines through
    its values every ``spacing`` metres or less. A cubic's interpolation error is
    ``spacing^4 f^(4) / 384``: with ``ln rho`` varying on a 6-8 km scale, 1e-11 at 50 m.
    ambiance's base pressures are rounded to 6 digits, so its values jump by up to 4e-6
    at a layer boundary: each layer's end values are taken 1e-6 m inside it (an error of
    2e-10), so that the spline keeps the jump instead of spreading it over the layer."""
    spacing = checks.positive("spacing", spacing)
    edges = np.concatenate([[_BOTTOM_M], layer_boundaries(SI)])
    breaks, coefs = [edges[:1]], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        h = np.linspace(lo, hi, max(int(np.ceil((hi - lo) / spacing)), 4) + 1)
        si = _ambiance(np.clip(h, lo + 1e-6, hi - 1e-6))
        spline = CubicSpline(h, np.column_stack([np.log(si[:, :2]), si[:, 2:]]))
        breaks.append(spline.x[1:])
        coefs.append(spline.c)
    poly = PPoly(np.concatenate(coefs, axis=1), np.concatenate(breaks), extrapolate=True)
    return AtmosphereSpline(units, poly, *_top())

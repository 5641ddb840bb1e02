"""Ground wind on a vehicle standing on its launcher: profile, dynamic pressure, drag.

Heights ``z`` are above the ground: the station ``x`` (from the nose, positive aft) of a
vehicle whose base station ``x_b`` stands ``h_b`` above the ground is at
``z = h_b + (x_b - x)``. On a launcher the base station is the aft-most support
(``Launcher.base``), the one whose height the vehicle file gives. The wind blows along
``+y`` (the model's lateral axis), so its drag is a positive lateral load.

Units: consistent (the vehicle's); nothing here assumes SI: the standard values (10 m,
60 mph, ISA sea-level density) come from :class:`loads.units.UnitSystem`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import trapezoid  # numpy < 2 has no np.trapezoid

from beams.assembly import assemble_model
from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError


@dataclass(frozen=True)
class WindProfile:
    """Mean wind speed vs height: power law ``U(z) = U_ref (z / z_ref)^k``, or a table.

    Parameters
    ----------
    speed : U_ref, mean speed at the reference height, > 0.
    reference_height : z_ref, > 0 (10 m, the standard anemometer height, is
        :attr:`loads.units.UnitSystem.anemometer_height`).
    exponent : k >= 0; 1/7 is the common open-terrain value (REFERENCES "Ground winds"),
        0 a uniform wind (seed 001 Fig. 17); no default here (the analyses' one is
        :class:`loads.options.WindOptions`).
    heights, speeds : optional table replacing the power law: increasing heights,
        speeds >= 0, linear in between; heights outside the table are refused.
    """

    speed: float
    reference_height: float
    exponent: float
    heights: tuple[float, ...] = ()
    speeds: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if self.heights or self.speeds:
            h, s = np.asarray(self.heights, float), np.asarray(self.speeds, float)
            if h.ndim != 1 or h.shape != s.shape or h.size < 2:
                raise InputError("heights/speeds", (h.shape, s.shape),
                                 "need matching 1-D tables of length >= 2")
            if not (np.all(np.isfinite(h)) and np.all(np.diff(h) > 0)):
                raise InputError("heights", self.heights, "must be finite and increasing")
            if not (np.all(np.isfinite(s)) and np.all(s >= 0) and s.max() > 0):
                raise InputError("speeds", self.speeds, "must be finite, >= 0, not all zero")
            return
        checks.positive("speed", self.speed)
        checks.positive("reference_height", self.reference_height)
        checks.non_negative("exponent", self.exponent)

    @classmethod
    def uniform(cls, speed: float) -> WindProfile:
        """The same speed at every height (seed 001 Fig. 17; the reference height is
        then immaterial and set to 1)."""
        return cls(speed=speed, reference_height=1.0, exponent=0.0)

    def at(self, z: np.ndarray) -> np.ndarray:
        """Mean speed at heights ``z`` above the ground."""
        z = np.asarray(z, float)
        if self.heights:
            lo, hi = self.heights[0], self.heights[-1]
            if z.min() < lo or z.max() > hi:
                raise InputError("height", (float(z.min()), float(z.max())),
                                 f"lies outside the wind table [{lo}, {hi}]")
            return np.interp(z, self.heights, self.speeds)
        if z.min() < 0:
            raise InputError("height", float(z.min()), "must be >= 0 (above the ground)")
        if self.exponent == 0.0:
            return np.full(z.shape, float(self.speed))
        return self.speed * (z / self.reference_height) ** self.exponent

    def describe(self, length: str = "") -> str:
        """E.g. ``"uniform 26.82 m/s"`` with ``length`` the unit label of lengths."""
        v, L = (f" {length}/s", f" {length}") if length else ("", "")
        if self.heights:
            lo, hi = min(self.heights), max(self.heights)
            return f"table of {len(self.heights)} heights, {lo:g}-{hi:g}{L}"
        if self.exponent == 0.0:
            return f"uniform {self.speed:.4g}{v}"
        return (f"power law {self.speed:.4g}{v} at {self.reference_height:.4g}{L}, "
                f"exponent {self.exponent:.4g}")


@dataclass(frozen=True)
class WindLoading:
    """Wind along a vehicle on its launcher, at the sample stations ``x``.

    Attributes
    ----------
    x : (n,) stations from the nose, the model's bay stations and element nodes
    height : (n,) height above the ground
    speed : (n,) mean wind speed
    diameter : (n,) reference diameter; at a bay boundary the mean of the two bays
    pressure_width : (n,) ``q d = 1/2 rho U^2 d`` (force/length): the section force per
        unit aerodynamic coefficient (drag: times C_D; lift: times C_L)
    drag : (n,) steady drag per length ``C_D q d`` (+y)
    drag_coefficient, air_density, profile : the values used
    """

    x: np.ndarray
    height: np.ndarray
    speed: np.ndarray
    diameter: np.ndarray
    pressure_width: np.ndarray
    drag: np.ndarray
    drag_coefficient: float
    air_density: float
    profile: WindProfile

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def describe(self, length: str = "") -> str:
        return self.profile.describe(length)

    @property
    def distributed(self) -> tuple[np.ndarray, np.ndarray]:
        """``(stations, force/length)`` of the steady drag, as ``StickModel.static``
        takes it."""
        return self.x, self.drag

    def total_drag(self) -> float:
        """Resultant steady drag force, trapezoidal like the consistent loads."""
        return float(trapezoid(self.drag, self.x))


def wind_loading(model, profile: WindProfile, base_station: float, base_height: float,
                 drag_coefficient: float, air_density: float,
                 stations: np.ndarray | None = None) -> WindLoading:
    """Steady wind load along ``model`` (a ``StickModel`` with bay diameters).

    The load is sampled at ``stations`` (default: the nodes of the model's own mesh, so
    that it adds no node; pass the nodes of the mesh you solve on, e.g. ``modes.x``) and
    is linear between them, as the consistent load vector of ``StickModel.static`` takes
    it: the step of diameter at a bay boundary is smeared over the two elements beside
    it (an O(h) error in the load distribution; the resultant is kept to the
    trapezoidal rule). At a bay boundary the diameter is the mean of the two bays.
    """
    checks.positive("drag_coefficient", drag_coefficient)
    checks.positive("air_density", air_density)
    checks.non_negative("base_height", base_height)
    if not (model.stations[0] <= base_station <= model.stations[-1]):
        raise InputError("base_station", base_station, "must lie on the vehicle")
    d_bay = np.asarray(model.diameter, float)
    if d_bay.size == 0 or not np.all(d_bay > 0):
        raise InputError("diameter", model.diameter, "every bay needs a diameter > 0")
    if stations is None:
        x = assemble_model(model).mesh.x
    else:
        x = np.asarray(stations, float)
        if x.ndim != 1 or x.size < 2 or np.any(np.diff(x) <= 0):
            raise InputError("stations", x.shape, "must be >= 2 increasing stations")
        if x[0] < model.stations[0] or x[-1] > model.stations[-1]:
            raise InputError("stations", (x[0], x[-1]), "must lie on the vehicle")
    z = base_height + (base_station - x)
    speed = profile.at(z)
    bay = np.clip(np.searchsorted(model.stations, x, side="right") - 1, 0, len(d_bay) - 1)
    fwd_bay = np.clip(np.searchsorted(model.stations, x, side="left") - 1, 0, len(d_bay) - 1)
    d = 0.5 * (d_bay[bay] + d_bay[fwd_bay])
    qd = 0.5 * air_density * speed**2 * d
    return WindLoading(x=x, height=z, speed=speed, diameter=d, pressure_width=qd,
                       drag=drag_coefficient * qd, drag_coefficient=float(drag_coefficient),
                       air_density=float(air_density), profile=profile)

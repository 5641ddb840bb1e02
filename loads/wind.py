"""Ground wind on a vehicle standing on its launcher: profile, dynamic pressure, drag.

Heights ``z`` are above the ground: the station ``x`` (from the nose, positive aft) of a
vehicle whose base station ``x_b`` stands ``h_b`` above the ground is at
``z = h_b + (x_b - x)``. The wind blows along ``+y`` (the model's lateral axis), so its
drag is a positive lateral load.

Units: SI (m, s, kg, N).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import trapezoid  # numpy < 2 has no np.trapezoid

from fem.errors import InputError

#: ISA sea-level air density (kg/m^3), ICAO Doc 7488.
SEA_LEVEL_DENSITY = 1.225
#: 60 mph, the ground-wind speed of seed 001 Fig. 17 (m/s).
SEED_WIND_SPEED = 26.8224
#: Steady drag coefficient of seed 001 Fig. 17 (a cylinder at high Reynolds number; Roshko
#: 1961 measured about 0.7 above Re = 3.5e6: an input, with the seed's value as default).
SEED_DRAG_COEFFICIENT = 0.55


@dataclass(frozen=True)
class WindProfile:
    """Mean wind speed vs height: power law ``U(z) = U_ref (z / z_ref)^k``, or a table.

    Parameters
    ----------
    speed : U_ref, mean speed at the reference height (m/s), > 0.
    reference_height : z_ref (m), > 0. 10 m is the standard anemometer height.
    exponent : k >= 0; 1/7 is the common open-terrain value (REFERENCES "Ground winds"),
        0 a uniform wind (seed 001 Fig. 17).
    heights, speeds : optional table (m, m/s) replacing the power law: increasing heights,
        speeds >= 0, linear in between; heights outside the table are refused.
    """

    speed: float = SEED_WIND_SPEED
    reference_height: float = 10.0
    exponent: float = 1.0 / 7.0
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
        _positive("speed", self.speed)
        _positive("reference_height", self.reference_height)
        if not (np.isfinite(self.exponent) and self.exponent >= 0):
            raise InputError("exponent", self.exponent, "must be finite and >= 0")

    @classmethod
    def uniform(cls, speed: float) -> WindProfile:
        """The same speed at every height (seed 001 Fig. 17)."""
        return cls(speed=speed, exponent=0.0)

    def at(self, z: np.ndarray) -> np.ndarray:
        """Mean speed (m/s) at heights ``z`` (m) above the ground."""
        z = np.asarray(z, float)
        if self.heights:
            lo, hi = self.heights[0], self.heights[-1]
            if z.min() < lo or z.max() > hi:
                raise InputError("height", (float(z.min()), float(z.max())),
                                 f"lies outside the wind table [{lo}, {hi}] m")
            return np.interp(z, self.heights, self.speeds)
        if z.min() < 0:
            raise InputError("height", float(z.min()), "must be >= 0 (above the ground)")
        if self.exponent == 0.0:
            return np.full(z.shape, float(self.speed))
        return self.speed * (z / self.reference_height) ** self.exponent

    def describe(self) -> str:
        if self.heights:
            lo, hi = min(self.heights), max(self.heights)
            return f"table of {len(self.heights)} heights, {lo:g}-{hi:g} m"
        if self.exponent == 0.0:
            return f"uniform {self.speed:g} m/s"
        return (f"power law {self.speed:g} m/s at {self.reference_height:g} m, "
                f"exponent {self.exponent:.4g}")


@dataclass(frozen=True)
class WindLoading:
    """Wind along a vehicle on its launcher, at the sample stations ``x``.

    Attributes
    ----------
    x : (n,) stations (m from the nose), the model's bay stations and element nodes
    height : (n,) height above the ground (m)
    speed : (n,) mean wind speed (m/s)
    diameter : (n,) reference diameter (m); at a bay boundary the mean of the two bays
    pressure_width : (n,) ``q d = 1/2 rho U^2 d`` (N/m): the section force per unit
        aerodynamic coefficient (drag: times C_D; lift: times C_L)
    drag : (n,) steady drag per length ``C_D q d`` (N/m, +y)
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

    def describe(self) -> str:
        return self.profile.describe()

    @property
    def distributed(self) -> tuple[np.ndarray, np.ndarray]:
        """``(stations, N/m)`` of the steady drag, as ``StickModel.static`` takes it."""
        return self.x, self.drag

    def total_drag(self) -> float:
        """Resultant steady drag force (N), trapezoidal like the consistent loads."""
        return float(trapezoid(self.drag, self.x))


def wind_loading(model, profile: WindProfile, base_station: float, base_height: float,
                 drag_coefficient: float = SEED_DRAG_COEFFICIENT,
                 air_density: float = SEA_LEVEL_DENSITY,
                 stations: np.ndarray | None = None) -> WindLoading:
    """Steady wind load along ``model`` (a ``StickModel`` with bay diameters).

    The load is sampled at ``stations`` (default: the nodes of the model's own mesh, so
    that it adds no node; pass the nodes of the mesh you solve on, e.g. ``modes.x``) and
    is linear between them, as the consistent load vector of ``StickModel.static`` takes
    it: the step of diameter at a bay boundary is smeared over the two elements beside
    it (an O(h) error in the load distribution; the resultant is kept to the
    trapezoidal rule). At a bay boundary the diameter is the mean of the two bays.
    """
    _positive("drag_coefficient", drag_coefficient)
    _positive("air_density", air_density)
    if not np.isfinite(base_height) or base_height < 0:
        raise InputError("base_height", base_height, "must be finite and >= 0")
    if not (model.stations[0] <= base_station <= model.stations[-1]):
        raise InputError("base_station", base_station, "must lie on the vehicle")
    d_bay = np.asarray(model.diameter, float)
    if d_bay.size == 0 or not np.all(d_bay > 0):
        raise InputError("diameter", model.diameter, "every bay needs a diameter > 0")
    if stations is None:
        from beams.assembly import assemble_model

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


def _positive(name: str, value: float) -> None:
    if not (np.isfinite(value) and value > 0):
        raise InputError(name, value, "must be finite and > 0")


def launcher_wind(vehicle, profile: WindProfile | None = None,
                  drag_coefficient: float = SEED_DRAG_COEFFICIENT,
                  air_density: float = SEA_LEVEL_DENSITY) -> WindLoading:
    """Steady wind along ``vehicle`` (a ``loads.vehicle.Vehicle``) standing on its launcher,
    with the launcher's station and height above the ground; default profile: the
    seed's uniform 60 mph (Fig. 17), as :func:`loads.ground_wind.ground_wind_loads`."""
    if vehicle.launcher is None:
        raise InputError("launcher", None, "the vehicle file has no [launcher] table")
    model = vehicle.configuration("launcher").model
    profile = WindProfile.uniform(SEED_WIND_SPEED) if profile is None else profile
    return wind_loading(model, profile,
                        vehicle.launcher.x, vehicle.launcher.height, drag_coefficient,
                        air_density)

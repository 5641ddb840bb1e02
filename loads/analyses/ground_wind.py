r"""Ground-wind loads of a vehicle erected on its launcher (seed 001 section 5.1).

Three loads act in a steady wind of mean speed ``U(z)``:

* the **steady drag** ``C_DS q(x) d(x)`` along the wind (eq. 45), a static load: solved
  with ``StickModel.static`` on the launcher springs, gravity's beam-column effect
  included;
* the **oscillatory drag** ``q d C_D'(t)`` along the wind (eq. 31) and
* the **oscillatory lift** ``q d C_L(t)`` across it (eqs. 28, 30), random, from the
  turbulent vortex shedding; responses from :mod:`loads.response.random_response`.

The stick model is axisymmetric, so its modes serve both planes. The peaks combine by
eq. 46, ``M_R = sqrt((|M_DS| + k sigma_OD)^2 + (k sigma_OL)^2)``, with ``k = 3`` (the
seed's 3-sigma) or the Davenport expected-peak factor of each response over an exposure
time; the sum assumes the drag and lift peaks coincide in time (conservative, as the
seed says).

Modelling choices (each an argument)
    * Strouhal scaling at one reference speed and diameter (the seed's "representative
      diameter"): the largest diameter, and the mean speed at the nose height, where the
      low modes' generalized forces come from (exact for the seed's uniform wind).
    * Spatial correlation: the seed's eq. 34 ``f = F(x) T(t)`` is a fully correlated
      load (the default, conservative for the first modes); ``correlation_diameters``
      sets an exponential coherence ``exp(-|dx| / (n d))`` instead (measured span-wise
      correlation lengths at high Re are a few diameters).
    * Mode-displacement recovery of the section loads (eq. 44) from the modal element
      forces; damping ``zeta`` on every mode (default 0.01, a lightly damped structure on
      its launcher; slosh modes take the same unless an array is given).
    * Not modelled: along-wind buffeting by the wind's own turbulence, aeroelastic
      (motion-induced) forces and lock-in, the tip's 3-D flow (seed: conservative).

Several supports (a rail, a tower with arms): the launcher modes and the static solve
carry a spring at every support. The wind's datum is the aft-most support
(:attr:`Launcher.base`, ``height`` above the ground). The *base moment* (the speed sweep,
the base-moment PSD, ``distance_from_base``) is the moment on the section just forward
of that support, where a single-support launcher takes the whole overturning moment; on
several supports the moment at each of them is what a loads engineer designs the shoes,
arms and the vehicle's attachment frames to, and the largest is often at a forward one
(the root of the overhang), so :meth:`GroundWindLoads.support_table` gives every
support's row (the section just forward of it), and the table's default stations include
them.

Units: the vehicle's. Moments follow ``beams.conventions``; the table reports magnitudes.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from beams.conventions import node_section
from beams.modes import Modes
from beams.static import StaticResponse
from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError
from loads.environment.spectra import InputPSD, StrouhalSpectrum
from loads.environment.wind import WindLoading, WindProfile, wind_loading
from loads.frames import to_frame
from loads.options import GroundWindOptions, WindOptions, merged
from loads.response.random_response import (
    ModalLoad,
    RandomResponse,
    modal_load,
    peak_factor,
    random_response,
    response_psd,
)
from loads.units import UnitSystem
from loads.vehicle import Configuration, Vehicle
from loads.vehicle.model import launcher_of

_DEFAULTS = GroundWindOptions()


@dataclass(frozen=True)
class StationMoments:
    """One row of the Fig. 17-like table (moments, magnitudes).

    ``distance_from_base`` is measured up from the aft-most support (the wind datum)."""

    station: float
    distance_from_base: float
    steady_drag: float
    oscillatory_drag: float
    oscillatory_lift: float
    resultant: float


@dataclass(frozen=True)
class GroundWindLoads:
    """Ground-wind bending moments along the vehicle on its launcher.

    Attributes
    ----------
    label : configuration and wind description.
    units : the vehicle's unit system.
    wind : the steady wind loading (``pressure_width`` = ``q d``).
    modes : the launcher modes used; zeta : (n,) their damping ratios.
    reference_speed, reference_diameter : Strouhal scaling.
    lift_psd, drag_psd : the coefficient PSDs (rad/s) at that scaling.
    load : generalized-force matrix per unit coefficient PSD.
    steady : static response to the steady drag.
    drag, lift : random responses in the drag and lift planes (mean squares).
    drag_factor, lift_factor : (n_elements, 2) peak factors applied (3 or Davenport).
    element_x : (n_elements, 2) element-end stations.
    resultant : (n_elements, 2) eq. 46 moment (magnitude).
    base_station : the wind datum, ``base_height`` above the ground: the aft-most support.
    bay_stations : (n_bays + 1,) the station table's stations, table default.
    options : the options of :func:`ground_wind_loads` (None from :func:`analyse`).
    support_stations : stations of the supports (springs and clamps), nose first.
    support_names : their names (the launcher's; stations only from :func:`analyse`).
    """

    label: str
    units: UnitSystem
    wind: WindLoading
    modes: Modes
    zeta: np.ndarray
    reference_speed: float
    reference_diameter: float
    lift_psd: InputPSD
    drag_psd: InputPSD
    load: ModalLoad
    steady: StaticResponse
    drag: RandomResponse
    lift: RandomResponse
    drag_factor: np.ndarray
    lift_factor: np.ndarray
    element_x: np.ndarray
    resultant: np.ndarray
    base_station: float
    bay_stations: np.ndarray
    options: GroundWindOptions | None = None
    support_stations: tuple[float, ...] = ()
    support_names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def base_section(self) -> tuple[int, int]:
        """``(element, end)`` of the base moment's section: just forward of the base
        station (the aft end of the element ending there)."""
        return node_section(self.element_x, self.base_station, "fwd", hint=" of the modes")

    @property
    def steady_moment(self) -> np.ndarray:
        """(n_elements, 2) steady-drag moment magnitude."""
        return np.abs(self.steady.moment)

    @property
    def drag_peak(self) -> np.ndarray:
        """(n_elements, 2) ``k sigma`` of the oscillatory drag moment."""
        return self.drag_factor * self.drag.rms_moment

    @property
    def lift_peak(self) -> np.ndarray:
        """(n_elements, 2) ``k sigma`` of the oscillatory lift moment."""
        return self.lift_factor * self.lift.rms_moment

    @property
    def resultant_shear(self) -> np.ndarray:
        """(n_elements, 2) the eq. 46 resultant of the shear: ``hypot(|V_DS| + k sigma_VD,
        k sigma_VL)``, with the moment's peak factors at each section (a Davenport factor
        grows as ``sqrt(2 ln nu T)``: the shear's own zero-crossing rate would change it
        by a few per cent at most)."""
        along = np.abs(self.steady.shear) + self.drag_factor * np.sqrt(self.drag.shear)
        return np.hypot(along, self.lift_factor * np.sqrt(self.lift.shear))

    def plane_moment(self, azimuth: float) -> np.ndarray:
        """(n_elements, 2) moment in a body plane ``azimuth`` degrees from the wind
        direction: the along-wind part ``|M_DS| + k sigma_OD`` and the across-wind
        part ``k sigma_OL`` projected on the plane, peaks coinciding as in eq. 46:
        ``(|M_DS| + k sigma_OD) |cos az| + k sigma_OL |sin az|``. It is at most the
        resultant (Cauchy-Schwarz), which it equals at ``tan az = lift / drag part``.
        For a vehicle or launcher whose design differs by plane (fins, arms, an
        umbilical side), and for wind roses dispersing the direction."""
        a = np.radians(checks.finite("azimuth", azimuth))
        along = self.steady_moment + self.drag_peak
        return along * abs(np.cos(a)) + self.lift_peak * abs(np.sin(a))

    def table(self, stations: np.ndarray | None = None) -> list[StationMoments]:
        """Rows at node ``stations`` (default: the bay stations and the supports, aft
        first); the value is the section just forward of the node (the aft end of the
        element ending there)."""
        if stations is None:
            tol = 1e-9 * float(np.ptp(self.bay_stations))
            extra = [x for x in self.support_stations
                     if np.min(np.abs(self.bay_stations - x)) > tol]
            stations = np.sort(np.concatenate([self.bay_stations, extra]))[::-1]
        rows = []
        for s in np.asarray(stations, float):
            e, end = node_section(self.element_x, float(s), "fwd", hint=" of the modes")
            rows.append(StationMoments(
                float(s), float(self.base_station - s), float(self.steady_moment[e, end]),
                float(self.drag_peak[e, end]), float(self.lift_peak[e, end]),
                float(self.resultant[e, end])))
        return rows

    def support_table(self) -> list[StationMoments]:
        """One :meth:`table` row per support, the aft-most (the base) first."""
        return self.table(np.array(self.support_stations[::-1]))

    def to_frame(self, stations: np.ndarray | None = None) -> Any:
        """:meth:`table` as a pandas DataFrame."""
        m = self.units.label("moment")
        return to_frame(self.table(stations), {
            "station": self.units.length, "distance_from_base": self.units.length,
            "steady_drag": m, "oscillatory_drag": m, "oscillatory_lift": m, "resultant": m})

    @property
    def peak_description(self) -> str:
        """``"3 sigma"`` or ``"Davenport expected peak"``."""
        live = self.lift.moment > 0
        k = np.unique(self.lift_factor[live])
        return f"{k[0]:g} sigma" if k.size == 1 else "Davenport expected peak"

    def base_moment_psd(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One-sided PSD (moment^2 per rad/s) of the base moment in the drag and lift
        planes at ``omega`` (rad/s), full double sum."""
        keep = np.arange(self.modes.n_rigid, self.modes.n)
        e, end = self.base_section
        R = self.modes.moment[e, end, keep][None, :]
        G = self.load.matrix[np.ix_(keep, keep)]
        w = self.modes.omega[keep]
        d = response_psd(omega, w, self.zeta, G, self.drag_psd, R)[:, 0]
        lift = response_psd(omega, w, self.zeta, G, self.lift_psd, R)[:, 0]
        return d, lift


def wind_profile(units: UnitSystem, options: WindOptions) -> WindProfile:
    """The mean wind of ``options``: the speed (default the seed's 60 mph) at the
    reference height (default 10 m) of a power law, in ``units``."""
    speed = units.seed_wind_speed if options.speed is None else options.speed
    height = (units.anemometer_height if options.reference_height is None
              else options.reference_height)
    return WindProfile(speed=speed, reference_height=height, exponent=options.exponent)


def air_density(units: UnitSystem, options: WindOptions) -> float:
    """The options' air density, default ISA sea level in ``units``."""
    return units.sea_level_density if options.air_density is None else options.air_density


def ground_wind_loads(vehicle: Vehicle, options: GroundWindOptions | None = None, *,
                      lift: StrouhalSpectrum | None = None,
                      drag: StrouhalSpectrum | None = None,
                      **overrides: Any) -> GroundWindLoads:
    """Steady and random ground-wind moments of ``vehicle`` on its launcher.

    Parameters
    ----------
    vehicle : a vehicle with a launcher.
    options : :class:`~loads.options.GroundWindOptions` (default: the vehicle's
        ``[analysis.ground_wind]``, then the package defaults: the seed's uniform 60 mph,
        C_DS 0.55, 3 sigma, zeta 0.01, 12 modes, full double sum); ``overrides`` replace
        single options (``speed=20.0``).
    lift, drag : coefficient spectra; default :meth:`StrouhalSpectrum.lift` / ``.drag``.

    The wind's datum is the aft-most support (``launcher.base``), ``launcher.height``
    above the ground; every support is a spring of the launcher modes.
    """
    opts = merged(options or vehicle.options(GroundWindOptions), overrides)
    launcher = launcher_of(vehicle)
    cfg = vehicle.configuration("launcher")
    modes = cfg.modes(opts.n_modes)
    res = analyse(cfg, modes, launcher.base, launcher.height,
                  wind_profile(vehicle.units, opts), vehicle.units, lift, drag,
                  opts.drag_coefficient, opts.zeta, opts.method, opts.correlation_diameters,
                  opts.sigma_factor, opts.exposure_time, air_density(vehicle.units, opts))
    names = {s.x: s.name for s in launcher.supports}
    # the options identify the result only with the default spectra
    return replace(res, options=opts if lift is None and drag is None else None,
                   support_names=tuple(names.get(x, f"support at x = {x:g}")
                                       for x in res.support_stations))


def analyse(cfg: Configuration, modes: Modes, base_station: float, base_height: float,
            profile: WindProfile, units: UnitSystem, lift: StrouhalSpectrum | None = None,
            drag: StrouhalSpectrum | None = None,
            drag_coefficient: float = _DEFAULTS.drag_coefficient,
            zeta: float | np.ndarray = _DEFAULTS.zeta, method: str = _DEFAULTS.method,
            correlation_diameters: float | None = None,
            sigma_factor: float = _DEFAULTS.sigma_factor, exposure_time: float | None = None,
            air_density: float | None = None) -> GroundWindLoads:
    """:func:`ground_wind_loads` on given launcher modes (reused across wind speeds); the
    defaults are :class:`~loads.options.GroundWindOptions`'; ``air_density`` None: ISA
    sea level in ``units``. ``base_station``: the wind datum, ``base_height`` above the
    ground (a vehicle's ``launcher.base``, its aft-most support)."""
    lift = StrouhalSpectrum.lift() if lift is None else lift
    drag = StrouhalSpectrum.drag() if drag is None else drag
    rho = units.sea_level_density if air_density is None else air_density
    checks.positive("sigma_factor", sigma_factor)
    if modes.n_rigid:
        raise InputError("modes", modes.n_rigid, "need launcher (supported) modes")
    z = np.broadcast_to(np.asarray(zeta, float), (modes.n,)).copy() if np.ndim(zeta) == 0 \
        else np.asarray(zeta, float)
    # sampled at the modes' nodes (the modes' mesh may carry the thrust station, a node
    # the model's own mesh lacks): static solve and modal projection see one load
    wind = wind_loading(cfg.model, profile, base_station, base_height, drag_coefficient,
                        rho, stations=modes.x)
    d_ref = float(np.max(np.asarray(cfg.model.diameter, float)))
    u_ref = float(wind.speed[0])  # at the nose height
    if not u_ref > 0:
        raise InputError("wind speed at the nose", u_ref, "must be > 0")
    corr = None if correlation_diameters is None else float(correlation_diameters) * d_ref
    if corr is not None:
        checks.positive("correlation_diameters", correlation_diameters)
        longest = float(np.max(np.diff(modes.x)))
        if not corr > longest:
            raise InputError("correlation_diameters", correlation_diameters,
                             f"gives a correlation length of {corr:.4g} {units.length}, "
                             f"shorter than the longest element ({longest:.4g} "
                             f"{units.length})")
    load = modal_load(modes, cfg.model, wind.x, wind.pressure_width, corr, cfg.thrust_station)
    steady = cfg.model.static(distributed=wind.distributed,
                              axial_acceleration=cfg.axial_acceleration,
                              thrust_station=cfg.thrust_station)
    if steady.moment.shape != modes.moment.shape[:2]:
        raise InputError("mesh", steady.moment.shape, "static and modal meshes differ")
    lift_psd, drag_psd = lift.psd(u_ref, d_ref), drag.psd(u_ref, d_ref)
    r_drag = random_response(modes, load, drag_psd, z, method)
    r_lift = random_response(modes, load, lift_psd, z, method)
    if exposure_time is None:
        k_d = np.full(r_drag.moment.shape, float(sigma_factor))
        k_l = np.full(r_lift.moment.shape, float(sigma_factor))
    else:
        k_d = _peak(r_drag, exposure_time)
        k_l = _peak(r_lift, exposure_time)
    res = np.hypot(np.abs(steady.moment) + k_d * r_drag.rms_moment, k_l * r_lift.rms_moment)
    return GroundWindLoads(
        label=f"{cfg.label}, {profile.describe(units.length)}, C_DS {drag_coefficient:g}, "
              f"zeta "
              f"{float(np.min(z)):g}{'' if np.ptp(z) == 0 else '+'}, {method}",
        units=units, wind=wind, modes=modes, zeta=z, reference_speed=u_ref,
        reference_diameter=d_ref,
        lift_psd=lift_psd, drag_psd=drag_psd, load=load, steady=steady, drag=r_drag,
        lift=r_lift, drag_factor=k_d, lift_factor=k_l, element_x=modes.element_x,
        resultant=res, base_station=float(base_station),
        bay_stations=np.asarray(cfg.model.stations, float),
        support_stations=tuple(sorted({float(s.x) for s in cfg.model.springs}
                                      | {float(c.x) for c in cfg.model.clamps})))


def _peak(r: RandomResponse, exposure_time: float) -> np.ndarray:
    rate = r.moment_rate()
    # sections carrying no moment (the free nose end) have no rate: factor 0 there
    live = r.moment > 0
    out = np.zeros(r.moment.shape)
    out[live] = peak_factor(rate[live], exposure_time)
    return out


@dataclass(frozen=True)
class SpeedSweep:
    """Base moments (magnitudes; the section just forward of the aft-most support) vs
    mean wind speed at the reference height."""

    speed: np.ndarray
    steady_drag: np.ndarray
    oscillatory_drag: np.ndarray
    oscillatory_lift: np.ndarray
    resultant: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def sweep_speeds(units: UnitSystem, options: GroundWindOptions) -> np.ndarray:
    """The speeds of the sweep: ``sweep_points`` equal steps up to twice the wind speed."""
    top = 2 * wind_profile(units, options).speed
    n = options.sweep_points
    return top * np.arange(1, n + 1) / n


def resultant_vs_speed(vehicle: Vehicle, speeds: np.ndarray | None = None,
                       options: GroundWindOptions | None = None, *,
                       modes: Modes | None = None, **overrides: Any) -> SpeedSweep:
    """Base moments of :func:`ground_wind_loads` for each reference speed (the modes
    solved once, or the launcher ``modes`` of a ground-wind result with the same
    ``n_modes``); default speeds :func:`sweep_speeds`, other options as there."""
    opts = merged(options or vehicle.options(GroundWindOptions), overrides)
    speeds = sweep_speeds(vehicle.units, opts) if speeds is None else np.asarray(speeds, float)
    if speeds.ndim != 1 or speeds.size == 0 or np.any(~np.isfinite(speeds)) \
            or np.any(speeds <= 0):
        raise InputError("speeds", speeds, "need a 1-D array of speeds > 0")
    launcher = launcher_of(vehicle)
    cfg = vehicle.configuration("launcher")
    if modes is None:
        modes = cfg.modes(opts.n_modes)
    elif modes.n != opts.n_modes or modes.n_rigid:
        raise InputError("modes", modes.n, f"must be the {opts.n_modes} launcher modes")
    rows = []
    height = wind_profile(vehicle.units, opts).reference_height
    for u in speeds:
        prof = WindProfile(speed=float(u), reference_height=height, exponent=opts.exponent)
        r = analyse(cfg, modes, launcher.base, launcher.height, prof, vehicle.units, None,
                    None, opts.drag_coefficient, opts.zeta, opts.method,
                    opts.correlation_diameters, opts.sigma_factor, opts.exposure_time,
                    air_density(vehicle.units, opts))
        b = r.base_section
        rows.append([r.steady_moment[b], r.drag_peak[b], r.lift_peak[b], r.resultant[b]])
    a = np.array(rows)
    return SpeedSweep(speeds, a[:, 0], a[:, 1], a[:, 2], a[:, 3])

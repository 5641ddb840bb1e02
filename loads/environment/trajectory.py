r"""Flight trajectories: a table of the vehicle's state against time, and a planar
point-mass ascent that computes one.

:class:`Trajectory` holds sampled columns (time, speed, density, and when known
altitude, Mach number, flight-path angle, downrange, mass, axial acceleration); it is
either read from a table (:meth:`Trajectory.from_table`) or computed by :func:`ascent`.
A quantity that jumps at an event (the mass at a separation, the axial acceleration at a
burnout, the flight-path angle at the pitch-over kick) is sampled twice at the event's
time, its value just before and just after: :meth:`Trajectory.at` interpolates linearly
between samples and is right-continuous at such a pair.

The ascent
----------
A point mass over a flat, non-rotating Earth, in the vertical plane, with the state
``(x, h, V, gamma, m)`` (downrange, altitude, speed, flight-path angle from the
horizontal, mass):

.. math::

    \dot x = V\cos\gamma, \quad \dot h = V\sin\gamma, \quad
    \dot V = \frac{T - D}{m} - g\sin\gamma, \quad
    \dot\gamma = -\frac{g\cos\gamma}{V}, \quad \dot m = -\dot m_p,

with thrust ``T`` along the velocity (a gravity turn: zero angle of attack, no lift),
drag ``D = q S C_D(M)``, ``q = rho V^2 / 2`` in the 1976 standard atmosphere, and a
constant ``g`` (standard gravity of the unit system by default: the flat Earth of the
model and a constant g go together; over 100 km of altitude the inverse-square law would
lower g by 3 %). Each :class:`Phase` burns its propellant at the constant rate
``propellant_mass / burn_time`` and drops its dry mass at separation; between phases the
vehicle coasts (``T = 0``). The launch (:class:`Launch`): the flight path is held at the
launch angle (vertical by default) until the pitch-over, at a time or a height, where
the velocity is turned by the kick angle; the gravity turn follows (``gamma`` free).

Integration: ``scipy.integrate.solve_ivp`` with DOP853 (explicit Runge-Kutta of order 8,
Hairer, Norsett & Wanner, *Solving ODEs I*, sec. II.10), efficient at the tight
tolerances asked here (rtol 1e-10: 2e-9 of each quantity's range over the default
vehicle's flight against rtol 1e-13). A step straddling a discontinuity loses that
order, so every one ends an integration and a new one starts from the state there:
the known times (ignition, burnout, separation, a pitch-over time) with their changes
applied; as terminal events of ``solve_ivp`` (root-found on the dense output) the
pitch-over at a height, the impact (back at the launch altitude), and the kinks of the
right-hand side, the atmosphere's layer boundaries and the Mach numbers of a C_D
table (a level just crossed is watched for the way back only, so that the restart does
not find it again). The absolute tolerances are the relative one times the problem's
own scales (the largest exhaust speed, the lift-off mass, that speed times the flight
time, 1 rad), so that the accuracy asked is the same in every unit system.

Units: those of the :class:`~loads.units.UnitSystem` passed (time in s; angles in
degrees in the inputs, in radians in the results).

Example
-------
The default vehicle (109.1 t at lift-off, 3 m diameter; stage 1 drops 6.8 t at the
second stage's ignition), C_D = 0.4, a kick of 2 degrees at 30 s (the same kick at 10 s,
at 35 m/s, turns this thrust/weight-1.35 vehicle over into the ground within 100 s):

>>> import numpy as np
>>> from loads.environment.trajectory import Drag, Launch, Phase, ascent
>>> phases = (Phase(0.0, 145.0, 1.44e6, 78e3, dropped_mass=6815.0, separation=147.0),
...           Phase(147.0, 165.0, 3.6e5, 20e3))
>>> path = ascent(phases, 109111.0, Drag(np.pi * 1.5**2, 0.4),
...               Launch(pitch_over_angle=2.0, pitch_over_time=30.0))
>>> t, q = path.max_q()
>>> round(t, 1), round(q / 1e3, 1), round(float(path.at(t).mach), 2)
(65.6, 27.7, 1.27)
>>> c = path.condition(t, "max q")
>>> round(c.velocity), round(c.density, 3)
(377, 0.39)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp
from scipy.interpolate import BSpline

from fem import checks
from fem.compare import dataclass_eq, frozen, read_only, summary_repr
from fem.errors import InputError, ModelError
from loads.environment.atmosphere import (
    AtmosphereSpline,
    atmosphere,
    atmosphere_spline,
    layer_boundaries,
)
from loads.environment.flight_condition import FlightCondition
from loads.units import SI, UnitSystem

__all__ = ["Drag", "FlightState", "Launch", "MaxQ", "Phase", "Trajectory", "ascent"]

#: The optional columns of a trajectory, with the lower bound each must respect.
_OPTIONAL = {"altitude": None, "mach": "non_negative", "flight_path_angle": None,
             "downrange": None, "mass": "positive", "axial_acceleration": None}


# --- the trajectory ------------------------------------------------------------------

@dataclass(frozen=True)
class FlightState:
    """The trajectory's columns at given times (:meth:`Trajectory.at`), arrays of the
    shape of ``time``; the optional ones None where the trajectory lacks them."""

    time: np.ndarray
    velocity: np.ndarray
    density: np.ndarray
    altitude: np.ndarray | None = None
    mach: np.ndarray | None = None
    flight_path_angle: np.ndarray | None = None
    downrange: np.ndarray | None = None
    mass: np.ndarray | None = None
    axial_acceleration: np.ndarray | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def dynamic_pressure(self) -> np.ndarray:
        """``q = rho V^2 / 2`` (force/length^2)."""
        return 0.5 * self.density * self.velocity**2


class MaxQ(NamedTuple):
    """Maximum dynamic pressure: its ``time`` (s) and value (force/length^2)."""

    time: float
    dynamic_pressure: float


def _column(name: str, values: Any, n: int, bound: str | None) -> np.ndarray:
    """A column of ``n`` finite numbers within ``bound`` (``"positive"``,
    ``"non_negative"``), or an error naming its first bad row."""
    a = checks.real_array(name, values)
    if a.shape != (n,):
        raise InputError(name, a.shape, f"needs one value per time ({n})")
    checks_of = [(~np.isfinite(a), "must be finite")]
    if bound == "positive":
        checks_of.append((a <= 0, "must be > 0"))
    elif bound == "non_negative":
        checks_of.append((a < 0, "must be >= 0"))
    for bad, expected in checks_of:
        rows = np.flatnonzero(bad)
        if rows.size:
            i = int(rows[0])
            raise InputError(f"{name}[{i}]", a[i], expected)
    return frozen(a)  # a view: the caller's array keeps its flags


def _times(values: Any, strict: bool) -> np.ndarray:
    """Finite times, increasing (``strict``) or non-decreasing with each repeated time
    a pair (the two sides of an event) and neither end repeated."""
    t = checks.real_array("time", values)
    if t.ndim != 1 or t.size < 2:
        raise InputError("time", t.shape, "needs two rows or more")
    t = _column("time", t, t.size, None)
    step = np.diff(t)
    bad = np.flatnonzero(step <= 0 if strict else step < 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise InputError(f"time[{i}]", t[i], f"must be greater than time[{i - 1}] = "
                         f"{t[i - 1]:g}: times must increase")
    same = np.flatnonzero(step == 0)
    if same.size and (same[0] == 0 or same[-1] == step.size - 1 or np.any(np.diff(same) == 1)):
        raise InputError("time", t[same[0]], "repeats a time three times or at an end (a "
                         "repeated time is the pair of values either side of an event)")
    return t


@dataclass(frozen=True, eq=False)
class Trajectory:
    """The flight's state against time, in ``units``.

    Columns (arrays of one value per ``time``): ``time`` (s from lift-off,
    non-decreasing; a repeated time is the pair of values just before and just after an
    event), ``velocity`` (speed, length/s, >= 0), ``density`` (of the air, > 0); and
    where known (else None) ``altitude`` (length, geometric), ``mach``,
    ``flight_path_angle`` (rad from the horizontal, positive climbing), ``downrange``
    (length), ``mass`` (> 0), ``axial_acceleration`` (``(T - D) / m`` along the body axis,
    positive forward: what an accelerometer on the axis reads, gravity excluded).
    """

    units: UnitSystem
    time: np.ndarray
    velocity: np.ndarray
    density: np.ndarray
    altitude: np.ndarray | None = None
    mach: np.ndarray | None = None
    flight_path_angle: np.ndarray | None = None
    downrange: np.ndarray | None = None
    mass: np.ndarray | None = None
    axial_acceleration: np.ndarray | None = None

    __repr__ = summary_repr  # one line, not the arrays

    def __post_init__(self) -> None:
        if not isinstance(self.units, UnitSystem):
            raise InputError("units", self.units, "must be a loads.units.UnitSystem")
        t = _times(self.time, strict=False)
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "velocity", _column("velocity", self.velocity, t.size,
                                                     "non_negative"))
        object.__setattr__(self, "density", _column("density", self.density, t.size,
                                                    "positive"))
        for name, bound in _OPTIONAL.items():
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _column(name, getattr(self, name), t.size,
                                                       bound))
        read_only(self)  # its arrays as read-only views

    @classmethod
    def from_table(cls, units: UnitSystem, time: ArrayLike, velocity: ArrayLike,
                   altitude: ArrayLike | None = None, density: ArrayLike | None = None,
                   mach: ArrayLike | None = None) -> Trajectory:
        """A trajectory from a table: ``time`` strictly increasing, ``velocity``, and
        ``altitude`` or ``density`` (or both: the table's density then overrides the
        standard atmosphere's); ``mach`` when not given is ``V / a`` of the standard
        atmosphere at ``altitude`` (None without an altitude)."""
        t = _times(time, strict=True)
        v = _column("velocity", velocity, t.size, "non_negative")
        if altitude is None and density is None:
            raise InputError("altitude", None, "a trajectory table needs an altitude or a "
                             "density column")
        h = None if altitude is None else _column("altitude", altitude, t.size, None)
        rho = None if density is None else _column("density", density, t.size, "positive")
        m = None if mach is None else _column("mach", mach, t.size, "non_negative")
        if h is not None:
            air = atmosphere(h, units)
            rho = air.density if rho is None else rho
            m = v / air.speed_of_sound if m is None else m
        assert rho is not None
        return cls(units, t, v, rho, altitude=h, mach=m)

    @property
    def dynamic_pressure(self) -> np.ndarray:
        """``q = rho V^2 / 2`` at each sample (force/length^2)."""
        return 0.5 * self.density * self.velocity**2

    def at(self, time: ArrayLike) -> FlightState:
        """The columns at ``time`` (s, within the trajectory; any shape), interpolated
        linearly between samples (a degree-1 B-spline whose knots are the sample times:
        a repeated time is a double knot, where the result is the value after the
        event)."""
        t = checks.finite_array("time", time)
        t0, t1 = float(self.time[0]), float(self.time[-1])
        if t.size and (t.min() < t0 or t.max() > t1):
            worst = float(t.min() if t.min() < t0 else t.max())
            raise InputError("time", worst, f"must lie within the trajectory, {t0:g} to "
                             f"{t1:g} s")
        names = ["velocity", "density", *(k for k in _OPTIONAL if getattr(self, k) is not None)]
        table = np.column_stack([getattr(self, k) for k in names])
        spline = BSpline(np.concatenate([[t0], self.time, [t1]]), table, 1, extrapolate=False)
        values = spline(t.ravel())
        cols = {k: values[:, j].reshape(t.shape) for j, k in enumerate(names)}
        return FlightState(time=t, **cols)

    def max_q(self) -> MaxQ:
        """The maximum dynamic pressure and its time, between samples: the vertex of the
        parabola through the largest sample and its two neighbours (error of order
        ``dt^3 q'''``), kept within them. At an event's pair of samples, or at an end,
        the sample itself: ``q`` is continuous there but its slope may jump (at a
        burnout), and a maximum at such a kink is the sample."""
        q, t = self.dynamic_pressure, self.time
        i = int(np.argmax(q))
        if i == 0 or i == t.size - 1 or t[i - 1] == t[i] or t[i + 1] == t[i]:
            return MaxQ(float(t[i]), float(q[i]))
        a, b, c = np.polyfit(t[i - 1:i + 2] - t[i], q[i - 1:i + 2], 2)
        if a >= 0:
            return MaxQ(float(t[i]), float(q[i]))
        dt = float(np.clip(-b / (2 * a), t[i - 1] - t[i], t[i + 1] - t[i]))
        return MaxQ(float(t[i] + dt), float(np.polyval([a, b, c], dt)))

    def condition(self, time: float, name: str = "") -> FlightCondition:
        """The :class:`FlightCondition` at ``time`` (velocity and density interpolated),
        labelled ``name``."""
        s = self.at(checks.finite("time", time))
        return FlightCondition(float(time), float(s.velocity), float(s.density), name)


# --- the ascent's inputs -------------------------------------------------------------

@dataclass(frozen=True)
class Phase:
    """A stage's burn: from ``ignition`` (s from lift-off) for ``burn_time`` s at
    constant ``thrust`` (force), burning ``propellant_mass`` at a constant rate; at
    ``separation`` (s; None: at burnout) the vehicle drops ``dropped_mass`` (the spent
    stage: its dry mass and any propellant left in it)."""

    ignition: float
    burn_time: float
    thrust: float
    propellant_mass: float
    dropped_mass: float = 0.0
    separation: float | None = None

    def __post_init__(self) -> None:
        checks.non_negative("ignition", self.ignition)
        checks.positive("burn_time", self.burn_time)
        checks.positive("thrust", self.thrust)
        checks.positive("propellant_mass", self.propellant_mass)
        checks.non_negative("dropped_mass", self.dropped_mass)
        if self.separation is not None and checks.finite("separation", self.separation) \
                < self.burnout:
            raise InputError("separation", self.separation,
                             f"must not precede the burnout at {self.burnout:g} s")

    @property
    def burnout(self) -> float:
        return self.ignition + self.burn_time

    @property
    def drop_time(self) -> float:
        """When ``dropped_mass`` leaves: the separation, else the burnout."""
        return self.burnout if self.separation is None else self.separation

    @property
    def mass_flow(self) -> float:
        return self.propellant_mass / self.burn_time


@dataclass(frozen=True, eq=False)
class Drag:
    """Drag ``D = q S C_D(M)`` on the ``reference_area`` ``S``: ``cd`` a constant, or
    with ``mach`` (increasing, >= 0) the values at those Mach numbers, interpolated
    linearly and constant beyond the table's ends."""

    reference_area: float
    cd: float | ArrayLike
    mach: ArrayLike | None = None

    __repr__ = summary_repr  # one line, not the arrays

    def __post_init__(self) -> None:
        checks.positive("reference_area", self.reference_area)
        if self.mach is None:
            checks.non_negative("cd", self.cd)
            return
        mach = checks.real_array("mach", self.mach)
        if mach.ndim != 1 or mach.size < 2:
            raise InputError("mach", mach.shape, "a C_D table needs two Mach numbers or more")
        mach = _column("mach", mach, mach.size, "non_negative")
        steps = np.flatnonzero(np.diff(mach) <= 0)
        if steps.size:
            i = int(steps[0]) + 1
            raise InputError(f"mach[{i}]", mach[i], f"must be greater than mach[{i - 1}] = "
                             f"{mach[i - 1]:g}: the C_D table's Mach numbers must increase")
        object.__setattr__(self, "mach", mach)
        object.__setattr__(self, "cd", _column("cd", self.cd, mach.size, "non_negative"))

    def coefficient(self, mach: ArrayLike) -> np.ndarray:
        """``C_D`` at Mach number ``mach``."""
        if self.mach is None:
            return np.full(np.shape(mach), float(self.cd))  # type: ignore[arg-type]
        return np.interp(mach, self.mach, self.cd)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Launch:
    """The launch: the flight path is held at ``launch_angle`` (degrees from the
    horizontal; 90 vertical) from the ``launch_altitude`` (length) until the pitch-over
    at ``pitch_over_time`` (s) or at ``pitch_over_height`` (length above the launch
    altitude), one of the two, where the velocity turns down by ``pitch_over_angle``
    (degrees); a gravity turn follows. With ``pitch_over_angle`` 0 the launch angle is
    held throughout (a straight climb)."""

    launch_angle: float = 90.0
    pitch_over_angle: float = 0.0
    pitch_over_time: float | None = None
    pitch_over_height: float | None = None
    launch_altitude: float = 0.0

    def __post_init__(self) -> None:
        a = checks.finite("launch_angle", self.launch_angle)
        if not 0.0 < a <= 90.0:
            raise InputError("launch_angle", a, "must lie in (0, 90] degrees from the "
                             "horizontal")
        k = checks.finite("pitch_over_angle", self.pitch_over_angle)
        if not 0.0 <= k < a:
            raise InputError("pitch_over_angle", k, f"must lie in [0, {a:g}) degrees (below "
                             "the launch angle: the kick must leave the vehicle climbing)")
        if self.pitch_over_time is not None:
            checks.positive("pitch_over_time", self.pitch_over_time)
        if self.pitch_over_height is not None:
            checks.positive("pitch_over_height", self.pitch_over_height)
        if k > 0 and (self.pitch_over_time is None) == (self.pitch_over_height is None):
            raise InputError("pitch_over_time", self.pitch_over_time, "give a pitch-over "
                             "time or a pitch_over_height, one of the two")
        checks.finite("launch_altitude", self.launch_altitude)


# --- the ascent ----------------------------------------------------------------------

@dataclass(frozen=True)
class _Segment:
    """Constants of one integration interval: the thrust and mass flow of the burning
    phase (0 in a coast), whether the launch angle is held, and the model."""

    thrust: float
    mass_flow: float
    held: bool
    gravity: float
    drag: Drag
    air: AtmosphereSpline


def _rhs(t: float, y: np.ndarray, s: _Segment) -> list[float]:
    _, h, v, gamma, m = y
    rho, a = s.air.density_and_speed_of_sound(h)
    drag = 0.5 * rho * v * abs(v) * s.drag.reference_area * float(s.drag.coefficient(abs(v) / a))
    turn = 0.0 if s.held else -s.gravity * np.cos(gamma) / v
    return [v * np.cos(gamma), v * np.sin(gamma),
            (s.thrust - drag) / m - s.gravity * np.sin(gamma), turn, -s.mass_flow]


#: A level whose crossing is an event: ``("altitude", h)`` or ``("mach", M)``.
Level = tuple[str, float]


def _level_value(level: Level, y: np.ndarray, s: _Segment) -> float:
    """How far the state ``y`` is above ``level`` (negative below)."""
    kind, value = level
    if kind == "altitude":
        return float(y[1] - value)
    return abs(float(y[2])) / s.air.density_and_speed_of_sound(float(y[1]))[1] - value


def _event(level: Level, direction: float) -> Any:
    """A terminal event of ``solve_ivp``: the state crossing ``level`` (``direction``
    +1 upward only, -1 downward only, 0 either)."""
    def event(t: float, y: np.ndarray, s: _Segment) -> float:
        return _level_value(level, y, s)
    event.terminal = True  # type: ignore[attr-defined]
    event.direction = direction  # type: ignore[attr-defined]
    return event


def _kinks(drag: Drag, units: UnitSystem) -> list[Level]:
    """Where the right-hand side is not smooth: the atmosphere's layer boundaries (its
    lapse rate jumps, and ambiance's rounded base pressures make density jump by up to
    4e-6) and the Mach numbers of a C_D table (its slope jumps)."""
    out: list[Level] = [("altitude", float(h)) for h in layer_boundaries(units)]
    if drag.mach is not None:
        out += [("mach", float(m)) for m in np.asarray(drag.mach) if m > 0]
    return out


def _check_phases(phases: Sequence[Phase], liftoff_mass: float, gravity: float,
                  units: UnitSystem) -> tuple[Phase, ...]:
    if not isinstance(phases, Sequence) or not phases \
            or not all(isinstance(p, Phase) for p in phases):
        raise InputError("phases", phases, "must be a non-empty sequence of Phase")
    ph = tuple(phases)
    if ph[0].ignition != 0:
        raise InputError("phases[0].ignition", ph[0].ignition, "the first phase ignites at "
                         "lift-off, t = 0")
    for i in range(1, len(ph)):
        if ph[i].ignition < ph[i - 1].drop_time:
            raise InputError(f"phases[{i}].ignition", ph[i].ignition,
                             f"must not precede the end of phases[{i - 1}] (burnout or "
                             f"separation at {ph[i - 1].drop_time:g} s)")
    spent = sum(p.propellant_mass + p.dropped_mass for p in ph)
    if liftoff_mass <= spent:
        raise InputError("liftoff_mass", liftoff_mass, f"must exceed the propellant and "
                         f"dropped masses of the phases ({spent:g} {units.mass})")
    if ph[0].thrust <= liftoff_mass * gravity:
        raise InputError("phases[0].thrust", ph[0].thrust, f"must exceed the lift-off "
                         f"weight {liftoff_mass * gravity:.6g} {units.force}: the vehicle "
                         "would sit on the launcher (a hold-down until the thrust exceeds "
                         "the weight is not modelled)")
    return ph


def _sample(sol: Any, t0: float, y0: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Times and states of one integration: its ends and the multiples of ``dt`` strictly
    inside (those within 1e-9 dt of an end dropped, so that no two samples nearly
    coincide)."""
    t1 = float(sol.t[-1])
    grid = dt * np.arange(np.ceil(t0 / dt), np.floor(t1 / dt) + 1)
    grid = grid[(grid > t0 + 1e-9 * dt) & (grid < t1 - 1e-9 * dt)]
    times = np.concatenate([[t0], grid, [t1]])
    states = np.column_stack([y0, sol.sol(grid) if grid.size else np.empty((5, 0)),
                              sol.y[:, -1]])
    return times, states


def ascent(phases: Sequence[Phase], liftoff_mass: float, drag: Drag,
           launch: Launch | None = None, units: UnitSystem = SI, *,
           end_time: float | None = None, dt: float = 0.1, gravity: float | None = None,
           rtol: float = 1e-10) -> Trajectory:
    """The planar point-mass ascent of a vehicle of ``liftoff_mass`` burning ``phases``
    (in order of ignition, the first at t = 0, none before the previous one's end), with
    ``drag``, launched as ``launch`` (default: vertical, no pitch-over), in ``units``
    (the model and the integration are in the module docstring).

    ``end_time``: s (default: the last burnout or separation); the ascent stops there or
    at impact (back at the launch altitude). ``dt``: s between output samples (plus the
    two sides of every event). ``gravity``: constant g (default: standard gravity of
    ``units``; 0 for a test in free space). ``rtol``: relative tolerance of solve_ivp.

    Raises :class:`~fem.errors.InputError` before integrating for inconsistent inputs,
    among them a thrust at lift-off not above the weight (the vehicle would sink on its
    launcher); :class:`~fem.errors.ModelError` if the integration fails or the
    pitch-over finds the vehicle not moving.
    """
    launch = Launch() if launch is None else launch
    if not isinstance(launch, Launch):
        raise InputError("launch", launch, "must be a Launch")
    if not isinstance(drag, Drag):
        raise InputError("drag", drag, "must be a Drag")
    if not isinstance(units, UnitSystem):
        raise InputError("units", units, "must be a loads.units.UnitSystem")
    m0 = checks.positive("liftoff_mass", liftoff_mass)
    g = units.gravity if gravity is None else checks.non_negative("gravity", gravity)
    ph = _check_phases(phases, m0, g, units)
    last = max(max(p.burnout, p.drop_time) for p in ph)
    t_end = last if end_time is None else checks.positive("end_time", end_time)
    dt = checks.positive("dt", dt)
    rtol = checks.ratio("rtol", rtol, 1e-14, 1e-3)
    try:
        atmosphere(launch.launch_altitude, units)
    except InputError as e:
        raise InputError("launch_altitude", launch.launch_altitude, e.expected) from None
    return _integrate(ph, m0, drag, launch, units, t_end, dt, g, rtol)


def _integrate(ph: tuple[Phase, ...], m0: float, drag: Drag, launch: Launch,
               units: UnitSystem, t_end: float, dt: float, g: float, rtol: float
               ) -> Trajectory:
    """The ascent's integration loop (module docstring), on checked inputs."""
    air = atmosphere_spline(units)
    c = max(p.thrust / p.mass_flow for p in ph)
    atol = rtol * np.array([c * t_end, c * t_end, c, 1.0, m0])
    h0, kick = launch.launch_altitude, np.radians(launch.pitch_over_angle)
    kick_time = launch.pitch_over_time if kick > 0 else None
    kick_height = launch.pitch_over_height if kick > 0 else None
    stops = {t_end, *(t for p in ph for t in (p.burnout, p.drop_time) if t < t_end),
             *(p.ignition for p in ph if 0 < p.ignition < t_end)}
    if kick_time is not None and kick_time < t_end:
        stops.add(kick_time)
    # a level just crossed (or met at the start) is watched for the way back only, so
    # that the restart on it does not find it again at once
    kinks = _kinks(drag, units)
    watch = {k: -1.0 if k == ("altitude", h0) else 0.0 for k in kinks}
    pieces: list[tuple[np.ndarray, np.ndarray, float]] = []
    t, y, held = 0.0, np.array([0.0, h0, 0.0, np.radians(launch.launch_angle), m0]), True
    while t < t_end:
        b = min(s for s in stops if s > t)
        burning = [p for p in ph if p.ignition <= t < p.burnout]
        seg = _Segment(burning[0].thrust if burning else 0.0,
                       burning[0].mass_flow if burning else 0.0, held, g, drag, air)
        fixed: list[Level] = [("altitude", h0)]  # the impact
        if held and kick_height is not None:
            fixed.append(("altitude", h0 + kick_height))
        events = [_event(fixed[0], -1.0), *(_event(k, 1.0) for k in fixed[1:]),
                  *(_event(k, watch[k]) for k in kinks)]
        sol = solve_ivp(_rhs, (t, b), y, method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True, events=events, args=(seg,))
        if sol.status < 0:
            raise ModelError(f"the ascent's integration failed at t = {sol.t[-1]:g} s: "
                             f"{sol.message}")
        pieces.append((*_sample(sol, t, y, dt), seg.thrust))
        t, y = float(sol.t[-1]), sol.y[:, -1].copy()
        k = -1 if sol.status == 0 else \
            min((te[0], i) for i, te in enumerate(sol.t_events) if te.size)[1]
        if k == 0:  # impact
            break
        if k >= len(fixed):  # a kink: restart on it, unchanged
            level = kinks[k - len(fixed)]
            way = watch[level] or (1.0 if _level_value(level, sol.y[:, -2], seg) < 0 else -1.0)
            watch[level] = -way
        if (k == 1 and len(fixed) == 2) or (t == kick_time and held):  # the pitch-over
            if y[2] <= 0:
                raise ModelError(f"the pitch-over at t = {t:g} s finds the speed {y[2]:g} "
                                 f"{units.label('velocity')}: a gravity turn needs V > 0")
            y[3] -= kick
            held = False
        y[4] -= sum(p.dropped_mass for p in ph if p.drop_time == t)
    return _trajectory(units, pieces, drag)


def _trajectory(units: UnitSystem, pieces: list[tuple[np.ndarray, np.ndarray, float]],
                drag: Drag) -> Trajectory:
    """The :class:`Trajectory` of the ascent's pieces (times, 5 x n states, thrust): a
    piece starting as the previous one ended (a restart on a kink) loses its first
    sample, so that only events that change something are pairs of samples. The speed
    is a magnitude (a vertical fall reads as a flight-path angle of -90 degrees)."""
    keep = [pieces[0]]
    for t, y, thrust in pieces[1:]:
        same = thrust == keep[-1][2] and np.array_equal(y[:, 0], keep[-1][1][:, -1])
        keep.append((t[1:], y[:, 1:], thrust) if same else (t, y, thrust))
    time = np.concatenate([t for t, _, _ in keep])
    x, h, v, gamma, m = np.hstack([y for _, y, _ in keep])
    thrusts = np.concatenate([np.full(t.size, f) for t, _, f in keep])
    air = atmosphere(h, units)
    mach = np.abs(v) / air.speed_of_sound
    d = 0.5 * air.density * v * np.abs(v) * drag.reference_area * drag.coefficient(mach)
    return Trajectory(units, time, np.abs(v), air.density, altitude=h, mach=mach,
                      flight_path_angle=np.where(v < 0, gamma - np.pi, gamma), downrange=x,
                      mass=m, axial_acceleration=(thrusts - d) / m)

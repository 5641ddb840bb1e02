r"""Launch in a wind: the post-release transient of a missile bent on its launcher
(seed 001 sec. 5.2, eqs 47-55, Figs. 18-20).

Before release the vehicle stands on its launcher, bent by the steady drag of the wind
(or swinging in one of its constrained modes, driven by vortex shedding). At release
the supports vanish: the same structure is free-free, still carrying the wind. The
initial shape ``X_0`` is expanded in the free-free modes,

.. math:: a_n = \frac{\phi_n^T K X_0}{\omega_n^2} = \phi_n^T M X_0 ,

the strain-energy projection of seed eq 55 (``int [M_0 psi_n' + V_0 (phi_n' - psi_n)]
dx / (M_n w_n^2)``), which in the discrete model equals the mass projection because
``K phi_n = w_n^2 M phi_n``. The vehicle is at rest at release (zero momentum: at the
peak of a constrained-mode swing the velocity is zero too), so ``q_n'(0) = 0``. Each
mode then follows seed eq 48 in general form, ``q_n'' + 2 zeta w_n q_n' + w_n^2 q_n =
Q_n`` with the constant drag's modal force, integrated exactly (:func:`fem.solve_modal`),
and the section loads are recovered by mode acceleration about the free-free
inertia-relief moment of the drag (:mod:`loads.response.recovery`).

Sequential release (a rail: :attr:`Launcher.release` ``"sequential"``). The supports let
go group by group as the vehicle runs along the launcher: a group whose travel is ``d``
lets go at ``t = sqrt(2 d / a)``, ``a = (T - W) / m`` the lift-off acceleration at full
thrust (constant over the short run). Between two releases the vehicle is held by the
supports not yet released, whose springs act at fixed vehicle stations (the shoes ride
with it); after the last it is free-free. Each phase is linear time-invariant, so it is
solved in its own modes (``n_modes + 2`` of them, rigid-body ones included: the free
vehicle's two rigid-body modes are the held one's bounce and rock on its springs; no
axial load, as after a simultaneous release) under the constant drag, in closed form at
any time:

.. math:: q(t) = \frac{Q}{w^2} + e^{-\zeta w t}\left[A \cos w_d t
          + \frac{q_0' + \zeta w A}{w_d} \sin w_d t\right], \quad A = q_0 - \frac{Q}{w^2},

and the state is carried across each release exactly in the model the modes represent:
``X = X_s + Phi (q - Q / w^2)``, ``X' = Phi q'`` (the truncated modes quasi-static at the
phase's static deflection ``X_s``, as mode acceleration assumes), projected on the next
phase's modes with the mass matrix (``q = Y^T M X``; the rigid-body motion of one phase
is rigid in the next, M-orthogonal to its elastic modes, so it drops out). Why modes and
not a state-space ``expm`` of the whole model: the loads keep the mode-acceleration
recovery and the per-mode-count convergence of the simultaneous release, and with every
mode kept they are the exact solution (checked against ``solve_ivp`` in the tests).

Peaks: the reported peak moment and shear of every section are the true peaks of that
exact solution, between the samples included (:mod:`fem.peaks`: the modal state is
exact at every time and the loads are linear in it and in the drag), with the time of
each; a release between two samples is exact too (each phase is searched on a grid of
its own from its release time). The largest sample would miss a crest by up to
``1 - cos(pi / 20)`` = 1.2 % of the highest mode's share at the default step.

Modelling choices (after the seed): the axial load is dropped after release (seed:
"the axial load P does not affect the bending dynamics"), so the free-free modes are
those of the launcher model without supports and without axial load; before release the
static shape includes gravity's beam-column effect on the launcher. The slosh springs
keep their launcher stiffness at the instant of release (the liquid is the same). On a
rail the axial load is dropped from lift-off on as well (the held phases' modes are
those of the stick model on the remaining springs), the wind is the one at the launcher
(the rise of a few metres along the rail is neglected) and the shoes carry no friction.

Units: the vehicle's (consistent); times in its time unit (s).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from beams.conventions import node_section
from beams.loading import LateralLoads, checked
from beams.model import StickModel
from beams.modes import Modes
from fem import CoarseStepWarning, checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from fem.peaks import Extremes, FirstOrderHold, HeldHistory, OutputMap, combine
from loads.analyses.ground_wind import (
    GroundWindLoads,
    air_density,
    ground_wind_loads,
    wind_profile,
)
from loads.environment.wind import WindLoading, wind_loading
from loads.frames import to_frame
from loads.options import GroundWindOptions, ReleaseOptions, WindOptions, merged
from loads.response.recovery import (
    LoadCase,
    LoadPiece,
    ModalSystem,
    TransientLoads,
    held_history,
    integrate,
    load_maps,
    modal_system,
    recover,
)
from loads.units import UnitSystem
from loads.vehicle import Vehicle
from loads.vehicle.model import Launcher, item_label, launcher_of

#: Modal damping after release in the seed's damped case (sec. 5.2.2: b_n = 0.02).
SEED_DAMPING = ReleaseOptions().zeta


@dataclass(frozen=True)
class SupportRelease:
    """Launcher supports that let go together.

    Attributes
    ----------
    time : after lift-off (the first motion along the launcher), >= 0
    stations : stations of the supports let go (their lateral and rotational springs)
    names : their names, for the output (default: by station)
    travel : the vehicle's travel along the launcher when they let go (0: at lift-off)
    """

    time: float
    stations: tuple[float, ...]
    names: tuple[str, ...] = ()
    travel: float = 0.0

    def __post_init__(self) -> None:
        checks.non_negative("time", self.time)
        checks.non_negative("travel", self.travel)
        xs = tuple(checks.finite(f"stations[{i}]", x) for i, x in enumerate(self.stations))
        if not xs:
            raise InputError("stations", self.stations, "a release lets go of at least "
                             "one support")
        names = tuple(self.names) or tuple(f"support at x = {x:g}" for x in xs)
        if len(names) != len(xs):
            raise InputError("names", self.names, f"must name each of the {len(xs)} "
                             "supports")
        object.__setattr__(self, "stations", xs)
        object.__setattr__(self, "names", names)

    def describe(self, length: str = "") -> str:
        """E.g. ``"t = 0.769 s: forward shoe (x = 12 m), after 1 m of travel"``."""
        L = f" {length}" if length else ""
        who = ", ".join(f"{n} (x = {x:g}{L})" for n, x in zip(self.names, self.stations))
        run = f", after {self.travel:g}{L} of travel" if self.travel > 0 else ", at lift-off"
        return f"t = {self.time:.4g} s: {who}{run}"


@dataclass(frozen=True)
class ReleasePhase:
    """An interval of the transient with a fixed set of supports.

    Attributes
    ----------
    start, end : s after lift-off (``end`` inf for the last, free-free phase)
    held : stations of the supports still holding (empty: free-free)
    system : the phase's modes (no axial load), the drag's modal forces and pseudostatic
        section loads (inertia relief where rigid-body modes survive)
    static_displacement : (n_dof,) the phase's static deflection under the drag
    """

    start: float
    end: float
    held: tuple[float, ...]
    system: ModalSystem
    static_displacement: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def frequencies(self) -> np.ndarray:
        """(n_modes,) elastic frequencies (Hz) of the phase's kept modes."""
        return self.system.modes.frequency[self.system.elastic]


@dataclass(frozen=True)
class ReleaseStart:
    """One pre-release state.

    Attributes
    ----------
    name : e.g. ``"steady wind"`` or ``"launcher mode 5 (3.79 Hz), swing"``
    displacement : (n_dof,) ``X_0`` on the launcher, DOF order of the free-free modes
    moment, shear : (n_elements, 2) section loads before release
    wind_after_release : whether the steady drag keeps acting (the drag start) or the
        start is an oscillation superposed on it (a constrained-mode start)
    """

    name: str
    displacement: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    wind_after_release: bool

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class ReleaseResponse:
    """Post-release transient of one start, for 1 ... n elastic modes.

    Attributes
    ----------
    start : the pre-release state
    zeta : damping ratio of every elastic mode after release
    coefficients : (n_elastic,) ``a_n``, initial elastic modal coordinates (in the modes
        of the first phase after lift-off: the free-free modes for a simultaneous
        release, the launcher's without axial load on a rail whose first shoe travels)
    expansion_moment : (n_elastic, n_elements, 2) ``sum_{n <= N} a_n m_n``: the initial
        moment from the first N of those modes (seed Fig. 19's curves)
    peak_moment, peak_shear : (n_elastic, n_elements, 2) largest |M|, |V| over the
        transient with the first N elastic modes (of every phase on a rail; seed
        Fig. 20), mode acceleration: the true peaks of the exact solution, between the
        samples included (:mod:`fem.peaks`)
    peak_moment_time, peak_shear_time : (n_elastic, n_elements, 2) when each occurs (s)
    loads : the full transient with every elastic mode
    """

    start: ReleaseStart
    zeta: float
    coefficients: np.ndarray
    expansion_moment: np.ndarray
    peak_moment: np.ndarray
    peak_shear: np.ndarray
    peak_moment_time: np.ndarray
    peak_shear_time: np.ndarray
    loads: TransientLoads

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class LaunchStudy:
    """Launch in a wind: drag start and constrained-mode starts, damped and undamped.

    Attributes
    ----------
    wind : the steady wind along the vehicle on its launcher
    units : the vehicle's unit system (None for a bare stick model)
    launcher_modes, free_modes : constrained (with gravity) and free-free modes
    system : the free-free modal system (modal forces, inertia-relief drag moment)
    responses : ``{(start name, zeta): ReleaseResponse}``
    duration, dt : transient length and step (s)
    schedule : when each support lets go (one release at t = 0 when simultaneous)
    phases : the intervals of a sequential release, each with its supports and modes
        (empty for a simultaneous release: the free-free ``system`` from t = 0)
    liftoff_acceleration : ``(T - W) / m`` that sets a sequential release's times (None
        when simultaneous or when the times were given)
    """

    wind: WindLoading | None
    launcher_modes: Modes
    free_modes: Modes
    system: ModalSystem
    starts: tuple[ReleaseStart, ...]
    responses: dict[tuple[str, float], ReleaseResponse]
    duration: float
    dt: float
    units: UnitSystem | None = None
    options: ReleaseOptions | None = None
    schedule: tuple[SupportRelease, ...] = ()
    phases: tuple[ReleasePhase, ...] = ()
    liftoff_acceleration: float | None = None

    __repr__ = summary_repr  # one line, not the arrays

    @property
    def element_x(self) -> np.ndarray:
        return self.free_modes.element_x

    @property
    def dampings(self) -> tuple[float, ...]:
        return tuple(sorted({z for _, z in self.responses}))

    @property
    def sequential(self) -> bool:
        """Whether the supports let go at different times (phases were solved)."""
        return bool(self.phases)

    def response(self, start: str, zeta: float) -> ReleaseResponse:
        """The transient of the start named ``start`` at damping ``zeta``."""
        try:
            return self.responses[(start, float(zeta))]
        except KeyError:
            raise InputError("start/zeta", (start, zeta),
                             f"was not run; runs: {sorted(self.responses)}") from None

    def to_frame(self, stations: np.ndarray | None = None) -> Any:
        """:meth:`envelope_table` as a pandas DataFrame: one column per start, damping
        and mode count N."""
        flat = []
        for row in self.envelope_table(stations):
            out = {k: v for k, v in row.items() if not isinstance(v, list)}
            for k, v in row.items():
                if isinstance(v, list):
                    out |= {f"{k}, N={n + 1}": p for n, p in enumerate(v)}
            flat.append(out)
        u = self.units
        moment = u.label("moment") if u else ""
        return to_frame(flat, {k: moment for k in flat[0] if k != "station"}
                        | {"station": u.length if u else ""})

    def envelope_table(self, stations: np.ndarray | None = None) -> list[dict]:
        """One row per station (default: the bay boundaries): pre-release moment, its
        expansion in all kept modes, and the peak post-release moment of every start
        and damping with 1..n modes (magnitudes; seed Figs. 19-20)."""
        xs = self.system.model.stations if stations is None else np.asarray(stations, float)
        ends = [node_section(self.element_x, x, hint=" of the release model") for x in xs]
        drag = self.starts[0]
        first = self.response(drag.name, self.dampings[0])
        rows = []
        for x, at in zip(xs, ends):
            row: dict = {"station": float(x),
                         "pre_release_moment": float(drag.moment[at]),
                         "expansion_moment": float(first.expansion_moment[-1][at])}
            for (name, z), r in self.responses.items():
                row[f"{name}, zeta={z:g}"] = [float(p[at]) for p in r.peak_moment]
            rows.append(row)
        return rows


def swing_options(vehicle: Vehicle, options: ReleaseOptions) -> GroundWindOptions:
    """The ground-wind analysis whose lift response sets the constrained-mode swings: the
    vehicle's ground-wind options with the release's wind, enough modes for the starts."""
    base = vehicle.options(GroundWindOptions)
    n_needed = options.constrained_modes + len(vehicle.configuration("launcher").model.slosh) + 2
    wind = {f.name: getattr(options, f.name) for f in fields(WindOptions)}
    return replace(base, **wind, n_modes=max(base.n_modes, n_needed))


def liftoff_acceleration(thrust: float, mass: float, g: float,
                         field: str = "thrust") -> float:
    """``a = (T - m g) / m``, the acceleration along the launcher at full thrust; an
    error naming ``field`` when the thrust does not exceed the weight."""
    checks.positive("mass", mass)
    checks.positive("g", g)
    weight = mass * g
    if not checks.finite(field, thrust) > weight:
        raise InputError(field, thrust, f"must exceed the lift-off weight m g = "
                         f"{weight:.6g} for a sequential release (the vehicle would not "
                         "move along the launcher)")
    return (thrust - weight) / mass


def release_schedule(launcher: Launcher, acceleration: float | None = None
                     ) -> tuple[SupportRelease, ...]:
    """When each of ``launcher``'s lateral supports lets go: all at t = 0 for a
    simultaneous release; for a sequential one, each group of
    :meth:`Launcher.release_order` at ``t = sqrt(2 d / a)`` (constant ``acceleration``
    ``a`` from rest). Supports with only an axial spring carry no lateral load and are
    left out."""
    groups = launcher.release_order()
    if launcher.release == "sequential":
        if acceleration is None:
            raise InputError("acceleration", None, "a sequential release needs the "
                             "lift-off acceleration")
        checks.positive("acceleration", acceleration)
    out = []
    for travel, sups in groups:
        lateral = [s for s in sups if s.lateral > 0 or s.rotational > 0]
        if not lateral:
            continue
        t = 0.0 if launcher.release == "simultaneous" else float(
            np.sqrt(2 * travel / acceleration))  # type: ignore[operator]
        out.append(SupportRelease(t, tuple(s.x for s in lateral),
                                  tuple(s.name for s in lateral), float(travel)))
    return tuple(out)


def launch_in_wind(vehicle: Vehicle, options: ReleaseOptions | None = None, *,
                   ground_wind: GroundWindLoads | None = None,
                   **overrides: Any) -> LaunchStudy:
    """Post-release loads of ``vehicle`` launched in a steady wind.

    Parameters
    ----------
    vehicle : a vehicle with a ``[launcher]``
    options : :class:`~loads.options.ReleaseOptions` (default: the vehicle's
        ``[analysis.release]``, then the package defaults: the seed's uniform 60 mph,
        C_D 0.55, 10 modes, zeta 0 and 0.02, 3 constrained-mode starts); ``overrides``
        replace single options (``n_modes=8``). The wind defaults like the ground-wind
        analysis's, so that both start from the same steady-drag state.
    ground_wind : the ground-wind result of :func:`swing_options` when already computed
        (the report passes it); recomputed when absent or run with other options.

    The constrained-mode starts (``swing = "ground-wind"``) bend each launcher mode to
    ``swing_sigma`` times its rms modal coordinate under the vortex-shedding lift of the
    same wind, in the lift plane, where no steady load acts after release; ``swing =
    "base-moment"`` bends it until its base moment equals the steady drag's (at the
    support whose section carries the drag's largest moment: the only one of a tower).

    A launcher with ``release = "sequential"`` lets its supports go at the times of
    :func:`release_schedule`, from the lift-off acceleration ``(T - W) / m`` of the first
    stage's thrust and the lift-off mass (an error if ``T <= W``). The wind's datum is the
    aft-most support (:attr:`Launcher.base`, ``height`` above the ground).
    """
    opts = merged(options or vehicle.options(ReleaseOptions), overrides)
    launcher = launcher_of(vehicle)
    cfg = vehicle.configuration("launcher")
    accel = None
    if launcher.release == "sequential":
        first = vehicle.stages[0]
        accel = liftoff_acceleration(vehicle.phase(0.0).thrust, cfg.mass, vehicle.g,
                                     f"{item_label('stage', 0, f'stage {first.number}')} "
                                     "thrust")
    schedule = release_schedule(launcher, accel)
    profile = wind_profile(vehicle.units, opts)
    wind = wind_loading(cfg.model, profile, launcher.base, launcher.height,
                        opts.drag_coefficient, air_density(vehicle.units, opts))
    drag = checked(cfg.model, distributed=wind.distributed)
    amplitudes = None
    if opts.swing == "ground-wind" and opts.constrained_modes > 0:
        gw_opts = swing_options(vehicle, opts)
        if ground_wind is None or ground_wind.options != gw_opts:
            ground_wind = ground_wind_loads(vehicle, gw_opts)
        n = opts.constrained_modes + len(cfg.model.slosh) + 2
        amplitudes = opts.swing_sigma * np.sqrt(np.diag(ground_wind.lift.covariance.c0))[:n]
    dampings = tuple(sorted({opts.zeta, 0.0} if opts.undamped else {opts.zeta}))
    study = launch_release(cfg.model, drag, cfg.axial_acceleration, cfg.thrust_station,
                           opts.n_modes, dampings, opts.constrained_modes, opts.duration,
                           opts.dt, wind=wind, swing_amplitudes=amplitudes,
                           schedule=schedule if launcher.release == "sequential" else None)
    return replace(study, units=vehicle.units, options=opts, schedule=schedule,
                   liftoff_acceleration=accel)


def launch_release(model: StickModel, loads: LateralLoads, axial_acceleration: float = 0.0,
                   thrust_station: float | None = None,
                   n_modes: int = ReleaseOptions().n_modes,
                   dampings: tuple[float, ...] = (0.0, SEED_DAMPING),
                   constrained_modes: int = ReleaseOptions().constrained_modes,
                   duration: float | None = None,
                   dt: float | None = None, wind: WindLoading | None = None,
                   swing_amplitudes: np.ndarray | None = None,
                   schedule: tuple[SupportRelease, ...] | None = None) -> LaunchStudy:
    """Release of a supported stick model bent by steady ``loads`` that keep acting.

    Parameters
    ----------
    model : the vehicle on its launcher (supports included)
    loads : the steady lateral loads (the wind's drag)
    axial_acceleration, thrust_station : axial condition before release (gravity on the
        launcher; it shapes the pre-release state and the constrained modes only)
    n_modes : free-free elastic modes kept (slosh and bending, in frequency order); a
        held phase of a sequential release keeps as many modes, rigid-body ones included
        (``n_modes + 2``)
    dampings : post-release damping ratios to run (seed: 0 and 0.02)
    constrained_modes : number of launcher bending modes used as starts (the seed
        recommends a start per constrained mode with appreciable wind-induced amplitude),
        each released at rest at the top of its swing, with no steady load
    swing_amplitudes : modal-coordinate amplitude of each launcher mode (mass-normalized,
        in launcher-mode order, as many as the launcher modes solved); None: each mode is
        bent until its base moment equals the steady load's (at the support section,
        just forward of a support, where the steady moment is largest; the response is
        linear in the start: scale by the real amplitude ratio)
    duration : transient length (s); default 5 periods of the lowest free-free bending
        mode after the last release, which covers the seed's peaks (within the first
        cycles)
    dt : output step (s); default 1/20 of the period of the highest mode kept
    wind : the wind the loads come from (kept in the result for reports)
    schedule : None: every support lets go at t = 0 (simultaneous). Else the groups of
        supports (by station) in order of time, every support of ``model`` in one of
        them: a sequential release, solved phase by phase (see the module notes).
    """
    checks.integer("n_modes", n_modes, minimum=1)
    checks.integer("constrained_modes", constrained_modes, minimum=0)
    for i, z in enumerate(dampings):
        checks.ratio(f"dampings[{i}]", z)
    for name, v in (("duration", duration), ("dt", dt)):
        if v is not None:
            checks.positive(name, v)
    if not (model.clamps or model.springs):
        raise InputError("model", "free", "must stand on its supports before release")
    supports = support_stations(model)
    if schedule is not None:
        _check_schedule(model, supports, schedule)
    stations = loads.stations() + supports
    free = model.free()
    system = modal_system(free, n_modes, [loads], stations=supports)
    pre = model.static(loads.forces, loads.moments, loads.distributed, axial_acceleration,
                       thrust_station, stations=stations)
    drag = ReleaseStart("steady wind", pre.vector, pre.moment, pre.shear, True)
    launcher_modes = model.modes(constrained_modes + len(model.slosh) + 2, axial_acceleration,
                                 thrust_station, stations=stations)
    for what, x in (("pre-release state", pre.x), ("launcher modes", launcher_modes.x)):
        if x.shape != system.modes.x.shape or not np.allclose(x, system.modes.x, rtol=0,
                                                               atol=1e-9 * model.length):
            raise InputError("thrust_station", thrust_station,
                             f"adds a node to the {what} that the free-free modes lack")
    # the base moment: at the support section (just forward of each support) where the
    # drag's moment is largest -- the one support of a tower or hold-down posts; on a
    # rail whose aft shoe is a lateral spring at the aft end that moment is zero there
    base = max((node_section(system.modes.element_x, x, "fwd") for x in supports),
               key=lambda e: abs(pre.moment[e]))
    starts = (drag,) + _mode_starts(launcher_modes, constrained_modes, drag, swing_amplitudes,
                                    base)
    md = system.modes
    phases = () if schedule is None else release_phases(model, loads, schedule, n_modes,
                                                        supports, system)
    omega = md.omega[system.elastic]
    bending = omega[[k == "bending" for k in md.kind[system.elastic]]]
    if duration is None:
        last = schedule[-1].time if schedule else 0.0
        duration = last + 5 * 2 * np.pi / (bending[0] if bending.size else omega[0])
    if dt is None:
        top = max([omega[-1]] + [p.system.modes.omega[-1] for p in phases])
        dt = 2 * np.pi / top / 20
    n_steps = int(np.ceil(duration / dt)) + 1
    responses = {}
    for s in starts:
        g = np.full((1, n_steps), 1.0 if s.wind_after_release else 0.0)
        case = LoadCase(system.patterns, g, float(dt))
        for z in dampings:
            responses[(s.name, float(z))] = (
                release_response(system, case, s, float(z)) if not phases else
                phased_response(phases, case, s, float(z)))
    default = (SupportRelease(0.0, supports),)
    return LaunchStudy(wind=wind, launcher_modes=launcher_modes, free_modes=md,
                       system=system, starts=starts, responses=responses,
                       duration=float(duration), dt=float(dt),
                       schedule=default if schedule is None else tuple(schedule),
                       phases=phases)


def support_stations(model: StickModel) -> tuple[float, ...]:
    """Stations of ``model``'s supports (springs to ground and clamps), nose first."""
    return tuple(sorted({float(s.x) for s in model.springs}
                        | {float(c.x) for c in model.clamps}))


def _check_schedule(model: StickModel, supports: tuple[float, ...],
                    schedule: tuple[SupportRelease, ...]) -> None:
    """Every support of ``model`` let go once, by a known station, in order of time."""
    tol = 1e-9 * model.length
    if isinstance(schedule, SupportRelease) or not isinstance(schedule, (tuple, list)) \
            or not schedule:
        raise InputError("schedule", schedule, "must be a non-empty tuple of "
                         "SupportRelease, or None for a simultaneous release")
    left = list(supports)
    for i, ev in enumerate(schedule):
        if not isinstance(ev, SupportRelease):
            raise InputError(f"schedule[{i}]", type(ev).__name__, "must be a SupportRelease")
        if i and ev.time < schedule[i - 1].time:
            raise InputError(f"schedule[{i}] time", ev.time, "must not precede the "
                             f"previous release ({schedule[i - 1].time:g} s)")
        for x in ev.stations:
            hit = [s for s in left if abs(s - x) <= tol]
            if not hit:
                raise InputError(f"schedule[{i}] stations", x, "is no support of the model "
                                 "not yet released (supports at "
                                 + ", ".join(f"{s:g}" for s in supports) + ")")
            left.remove(hit[0])
    if left:
        raise InputError("schedule", tuple(left), "these supports are never released: "
                         "every support must let go for the vehicle to fly")


def _held(model: StickModel, stations: tuple[float, ...]) -> StickModel:
    """``model`` keeping only the supports at ``stations``."""
    tol = 1e-9 * model.length

    def keep(x: float) -> bool:
        return any(abs(x - s) <= tol for s in stations)

    return replace(model, springs=tuple(s for s in model.springs if keep(s.x)),
                   clamps=tuple(c for c in model.clamps if keep(c.x)))


def release_phases(model: StickModel, loads: LateralLoads,
                   schedule: tuple[SupportRelease, ...], n_modes: int,
                   stations: tuple[float, ...], free: ModalSystem | None = None
                   ) -> tuple[ReleasePhase, ...]:
    """The phases of a sequential release: from lift-off (t = 0) on every support, then
    on those not yet released after each group, free-free after the last; phases of
    zero length are left out. Each keeps ``n_modes + 2`` modes (rigid-body ones
    included: ``n_modes`` elastic ones when free-free) without axial load, on the mesh
    with nodes at ``stations`` (every support's; ``free``: the free-free system when
    already solved on that mesh)."""
    held = support_stations(model)
    tol = 1e-9 * model.length
    bounds = [0.0] + [ev.time for ev in schedule]
    sets = [held]
    for ev in schedule:
        held = tuple(s for s in held if all(abs(s - x) > tol for x in ev.stations))
        sets.append(held)
    out = []
    for k, keep in enumerate(sets):
        start = bounds[k]
        end = bounds[k + 1] if k + 1 < len(bounds) else np.inf
        if not end > start:
            continue
        if not keep and free is not None:
            sys = free
        else:
            m = _held(model, keep)
            # as many modes as the free-free phase, rigid-body ones included: the free
            # vehicle's two rigid-body modes are the held one's bounce and rock on the
            # springs (and with every free-free mode kept, every phase keeps all its own)
            sys = modal_system(m, 2 + n_modes - m.n_rigid, [loads], stations=stations)
        st = sys.model.static(loads.forces, loads.moments, loads.distributed,
                              stations=loads.stations() + stations)
        out.append(ReleasePhase(float(start), float(end), keep, sys, st.vector))
    x0 = out[-1].system.modes.x
    for ph in out:
        if ph.system.modes.x.shape != x0.shape:
            raise InputError("stations", stations, "the phases were meshed differently")
    return tuple(out)


def _mode_starts(modes: Modes, count: int, drag: ReleaseStart,
                 amplitudes: np.ndarray | None,
                 base: tuple[int, int] = (-1, 1)) -> tuple[ReleaseStart, ...]:
    """The first ``count`` launcher bending modes at their swing amplitude, or (None)
    scaled so that the base moment (the section ``base``) equals the drag start's, bent
    the same way."""
    if amplitudes is not None and len(amplitudes) < modes.n:
        raise InputError("swing_amplitudes", len(amplitudes),
                         f"must give one amplitude per launcher mode ({modes.n})")
    out = []
    base_drag = drag.moment[base]
    for j in np.flatnonzero(np.array(modes.kind) == "bending")[:count]:
        m_base = modes.moment[base[0], base[1], j]
        if amplitudes is None:
            if base_drag == 0 or m_base == 0:
                raise ModelError(f"launcher mode {j + 1} or the steady load has no base "
                                 "moment: give swing_amplitudes (a start cannot be scaled "
                                 "to the drag's base moment)")
            s, how = base_drag / m_base, "base moment of the drag"
        else:
            # the same way as the drag where both bend the base (either way if not)
            sign = np.sign(base_drag * m_base) or 1.0
            s, how = float(amplitudes[j]) * sign, "swing"
        out.append(ReleaseStart(
            f"launcher mode {j + 1} ({modes.frequency[j]:.3g} Hz), {how}",
            modes.vectors[:, j] * s, modes.moment[:, :, j] * s, modes.shear[:, :, j] * s,
            False))
    return tuple(out)


def release_response(system: ModalSystem, case: LoadCase, start: ReleaseStart,
                     zeta: float) -> ReleaseResponse:
    """Transient from ``start`` under ``case`` (the drag, or nothing), for 1..n modes."""
    md = system.modes
    el = system.elastic
    if start.displacement.shape != (md.vectors.shape[0],):
        raise InputError("start.displacement", start.displacement.shape,
                         f"must be a DOF vector of the free-free modes' mesh "
                         f"({md.vectors.shape[0]},)")
    a = md.left_vectors[:, el].T @ (system.assembled.mass @ start.displacement)
    # The default dt resolves the highest mode kept; a coarser user dt is reported by
    # the solver's CoarseStepWarning.
    hist = integrate(system, case, zeta, q0=a)
    held = held_history(system, case, hist)
    # The loads with the first N modes, N = 1..n, moment and shear: one output map
    # each, the true peaks of all of them at once (the exact solution between samples,
    # not the largest sample).
    maps = [load_maps(system, k) for k in range(1, a.size + 1)]
    peak_m, peak_v = _moment_and_shear(held, _stacked([m for m, _ in maps]),
                                       _stacked([v for _, v in maps]))
    expansion = np.cumsum(md.moment[:, :, el] * a, axis=2).transpose(2, 0, 1)
    loads = recover(system, case, hist)
    return ReleaseResponse(start=start, zeta=zeta, coefficients=a,
                           expansion_moment=expansion, peak_moment=peak_m.peak,
                           peak_shear=peak_v.peak, peak_moment_time=peak_m.time_of_peak,
                           peak_shear_time=peak_v.time_of_peak, loads=loads)


def _stacked(maps: list[OutputMap]) -> OutputMap:
    """One output map of the outputs of ``maps`` (a new leading axis)."""
    return OutputMap(np.stack([m.C for m in maps]),
                     np.stack([np.zeros(m.C.shape[:-1] + (0,)) if m.D is None else m.D
                               for m in maps]))


def _moment_and_shear(history: HeldHistory, moment: OutputMap,
                      shear: OutputMap) -> tuple[Extremes, Extremes]:
    """True extremes of the moment and of the shear, in one search of both."""
    both = history.extremes(_stacked([moment, shear]))
    m, v = (Extremes(both.maximum[i], both.minimum[i], both.time_of_maximum[i],
                     both.time_of_minimum[i]) for i in (0, 1))
    return m, v


def phased_response(phases: tuple[ReleasePhase, ...], case: LoadCase, start: ReleaseStart,
                    zeta: float) -> ReleaseResponse:
    """Transient of a sequential release from ``start`` under ``case`` (the drag, or
    nothing: one pattern, a constant history), for N = 1..n free-free elastic modes
    (N + 2 modes, rigid-body ones included, in every phase)."""
    first = phases[0].system
    md0 = first.modes
    if start.displacement.shape != (md0.vectors.shape[0],):
        raise InputError("start.displacement", start.displacement.shape,
                         f"must be a DOF vector of the release mesh ({md0.vectors.shape[0]},)")
    g = case.histories
    if g.shape[0] != 1 or np.ptp(g) != 0:
        raise InputError("case.histories", g.shape, "a sequential release takes one "
                         "constant load pattern (the drag, or none)")
    n = phases[-1].system.modes.n - 2   # free-free elastic modes kept
    t = case.t
    _warn_coarse(phases, case.dt)
    peak_m: list[Extremes] = []
    peak_v: list[Extremes] = []
    # The hand-over between phases depends on the modes kept, so each mode count is a
    # run of its own (n runs of a few closed-form evaluations: cheap beside the modes).
    for k in range(1, n + 1):
        mom, she, pieces = _phased_loads(phases, start.displacement, float(g[0, 0]), zeta,
                                         k, t)
        parts = [_moment_and_shear(p.history, p.moment, p.shear) for p in pieces]
        peak_m.append(combine([m for m, _ in parts]))
        peak_v.append(combine([v for _, v in parts]))
    el0 = first.elastic
    a = md0.left_vectors[:, el0].T @ (first.assembled.mass @ start.displacement)
    # N free-free modes go with N + 2 - n_rigid modes of a held phase (see
    # release_phases): the expansion with N is the first phase's with that many
    expansion = np.cumsum(md0.moment[:, :, el0] * a, axis=2).transpose(2, 0, 1)
    expansion = expansion[2 - md0.n_rigid:]
    loads = TransientLoads(t=t, element_x=md0.element_x, moment=mom, shear=she,
                           method="mode_acceleration", n_modes=n, exact=pieces)
    return ReleaseResponse(start=start, zeta=zeta, coefficients=a,
                           expansion_moment=expansion,
                           peak_moment=np.stack([e.peak for e in peak_m]),
                           peak_shear=np.stack([e.peak for e in peak_v]),
                           peak_moment_time=np.stack([e.time_of_peak for e in peak_m]),
                           peak_shear_time=np.stack([e.time_of_peak for e in peak_v]),
                           loads=loads)


def _phased_loads(phases: tuple[ReleasePhase, ...], x0: np.ndarray, g: float, zeta: float,
                  n: int, t: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, tuple[LoadPiece, ...]]:
    """Moment and shear (n_elements, 2, n_t) at times ``t`` with the first ``n + 2``
    modes of every phase (rigid-body modes included: ``n`` elastic ones when free-free),
    from rest at ``x0``, the load pattern times ``g`` acting; and the loads of each phase
    between ``t[0]`` and ``t[-1]`` at every time (:class:`LoadPiece`, on a grid of the
    phase's own from its start, so that a release between two samples is exact too)."""
    md0 = phases[0].system.modes
    mom = np.empty(md0.moment.shape[:2] + t.shape)
    she = np.empty_like(mom)
    pieces = []
    x, v = x0, np.zeros_like(x0)
    for ph in phases:
        sys = ph.system
        md = sys.modes
        el = slice(md.n_rigid, 2 + n)
        w, Y, mass = md.omega[el], md.left_vectors[:, el], sys.assembled.mass
        f = sys.modal_force[el, 0]
        p = g * f
        q0, v0 = Y.T @ (mass @ x), Y.T @ (mass @ v)
        inside = (t >= ph.start) & (t < ph.end)
        q, _ = modal_free_response(w, zeta, p, q0, v0, t[inside] - ph.start)
        m_n, v_n = md.moment[:, :, el], md.shear[:, :, el]
        # mode acceleration: (q'' + 2 zeta w q') / w^2 = Q / w^2 - q
        m_s = sys.static_moment[:, :, 0] - m_n @ (f / w**2)
        v_s = sys.static_shear[:, :, 0] - v_n @ (f / w**2)
        mom[:, :, inside] = g * m_s[..., None] + m_n @ q
        she[:, :, inside] = g * v_s[..., None] + v_n @ q
        if ph.start < t[-1]:
            pieces.append(_phase_piece(w, zeta, f, g, q0, v0, (m_n, m_s), (v_n, v_s),
                                       ph.start, min(ph.end, float(t[-1])), float(t[1] - t[0])))
        if np.isfinite(ph.end):
            qe, ve = modal_free_response(w, zeta, p, q0, v0, np.array([ph.end - ph.start]))
            phi = md.vectors[:, el]
            x = g * (ph.static_displacement - phi @ (p / w**2)) + phi @ qe[:, 0]
            v = phi @ ve[:, 0]
    return mom, she, tuple(pieces)


def _phase_piece(w: np.ndarray, zeta: float, f: np.ndarray, g: float, q0: np.ndarray,
                 v0: np.ndarray, moment: tuple[np.ndarray, np.ndarray],
                 shear: tuple[np.ndarray, np.ndarray], start: float, end: float,
                 dt: float) -> LoadPiece:
    """The loads of one phase on ``[start, end]`` at every time: its modes' closed-form
    state on equal steps of at most ``dt`` from ``start``, the constant load ``g`` the
    input; ``moment`` and ``shear``: the modal loads and the static part per unit ``g``
    (``M = m_n q + g M_s'``)."""
    steps = max(1, int(np.ceil((end - start) / dt * (1 - 1e-12))))
    h = (end - start) / steps
    q, qd = modal_free_response(w, zeta, g * f, q0, v0, h * np.arange(steps + 1))
    held = FirstOrderHold.modal(w, np.full(w.size, zeta), f[:, None], h)
    hist = HeldHistory(held, np.vstack([q, qd]), np.full((1, steps + 1), g), start)

    def output(modal: np.ndarray, static: np.ndarray) -> OutputMap:
        return OutputMap(np.concatenate([modal, np.zeros_like(modal)], axis=-1),
                         static[..., None])

    return LoadPiece(hist, output(*moment), output(*shear))


def modal_free_response(omega: np.ndarray, zeta: float, force: np.ndarray, q0: np.ndarray,
                        v0: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact ``q``, ``q'`` (n_modes, n_t) of ``q'' + 2 zeta w q' + w^2 q = Q`` (constant
    ``Q``, ``0 <= zeta < 1``, ``w > 0``) from ``q0``, ``v0`` at t = 0, at times ``t``."""
    w, tt = omega[:, None], np.asarray(t, float)[None, :]
    wd = w * np.sqrt(1.0 - zeta**2)
    qs = (force / omega**2)[:, None]
    A = q0[:, None] - qs
    B = (v0[:, None] + zeta * w * A) / wd
    decay = np.exp(-zeta * w * tt)
    c, s = np.cos(wd * tt), np.sin(wd * tt)
    q = qs + decay * (A * c + B * s)
    qd = decay * (v0[:, None] * c - (zeta * w * B + wd * A) * s)
    return q, qd


def _warn_coarse(phases: tuple[ReleasePhase, ...], dt: float) -> None:
    """As :func:`fem.solve_modal` does: the samples alias modes above pi / dt."""
    top = max(float(p.system.modes.omega[-1]) for p in phases)
    if top * dt > np.pi:
        warnings.warn(f"modes up to {top:.6g} rad/s lie above the Nyquist frequency "
                      f"pi/dt = {np.pi / dt:.6g} rad/s: the response at the samples is "
                      "exact, but the samples alias it and may miss its peaks; reduce dt",
                      CoarseStepWarning, stacklevel=4)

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

Modelling choices (after the seed): the axial load is dropped after release (seed:
"the axial load P does not affect the bending dynamics"), so the free-free modes are
those of the launcher model without supports and without axial load; before release the
static shape includes gravity's beam-column effect on the launcher. The slosh springs
keep their launcher stiffness at the instant of release (the liquid is the same).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from beams.conventions import node_section
from beams.loading import LateralLoads, checked
from beams.model import StickModel
from beams.modes import Modes
from fem import checks
from fem.errors import InputError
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
    ModalSystem,
    TransientLoads,
    acceleration_terms,
    integrate,
    modal_system,
    pseudostatic,
)
from loads.units import UnitSystem
from loads.vehicle import Vehicle
from loads.vehicle.model import launcher_of

#: Modal damping after release in the seed's damped case (sec. 5.2.2: b_n = 0.02).
SEED_DAMPING = ReleaseOptions().zeta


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


@dataclass(frozen=True)
class ReleaseResponse:
    """Post-release transient of one start, for 1 ... n elastic modes.

    Attributes
    ----------
    start : the pre-release state
    zeta : damping ratio of every elastic mode after release
    coefficients : (n_elastic,) ``a_n``, initial elastic modal coordinates
    expansion_moment : (n_elastic, n_elements, 2) ``sum_{n <= N} a_n m_n``: the initial
        moment from the first N free-free modes (seed Fig. 19's curves)
    peak_moment, peak_shear : (n_elastic, n_elements, 2) largest |M|, |V| over the
        transient with the first N elastic modes (seed Fig. 20), mode acceleration
    loads : the full transient with every elastic mode
    """

    start: ReleaseStart
    zeta: float
    coefficients: np.ndarray
    expansion_moment: np.ndarray
    peak_moment: np.ndarray
    peak_shear: np.ndarray
    loads: TransientLoads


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

    @property
    def element_x(self) -> np.ndarray:
        return self.free_modes.element_x

    @property
    def dampings(self) -> tuple[float, ...]:
        return tuple(sorted({z for _, z in self.responses}))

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
    "base-moment"`` bends it until its base moment equals the steady drag's.
    """
    opts = merged(options or vehicle.options(ReleaseOptions), overrides)
    launcher = launcher_of(vehicle)
    cfg = vehicle.configuration("launcher")
    profile = wind_profile(vehicle.units, opts)
    wind = wind_loading(cfg.model, profile, launcher.x, launcher.height,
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
                           opts.dt, wind=wind, swing_amplitudes=amplitudes)
    return replace(study, units=vehicle.units, options=opts)


def launch_release(model: StickModel, loads: LateralLoads, axial_acceleration: float = 0.0,
                   thrust_station: float | None = None,
                   n_modes: int = ReleaseOptions().n_modes,
                   dampings: tuple[float, ...] = (0.0, SEED_DAMPING),
                   constrained_modes: int = ReleaseOptions().constrained_modes,
                   duration: float | None = None,
                   dt: float | None = None, wind: WindLoading | None = None,
                   swing_amplitudes: np.ndarray | None = None) -> LaunchStudy:
    """Release of a supported stick model bent by steady ``loads`` that keep acting.

    Parameters
    ----------
    model : the vehicle on its launcher (supports included)
    loads : the steady lateral loads (the wind's drag)
    axial_acceleration, thrust_station : axial condition before release (gravity on the
        launcher; it shapes the pre-release state and the constrained modes only)
    n_modes : free-free elastic modes kept (slosh and bending, in frequency order)
    dampings : post-release damping ratios to run (seed: 0 and 0.02)
    constrained_modes : number of launcher bending modes used as starts (the seed
        recommends a start per constrained mode with appreciable wind-induced amplitude),
        each released at rest at the top of its swing, with no steady load
    swing_amplitudes : modal-coordinate amplitude of each launcher mode (mass-normalized,
        in launcher-mode order, as many as the launcher modes solved); None: each mode is
        bent until its base moment equals the steady-load base moment (the response is
        linear in the start: scale by the real amplitude ratio)
    duration : transient length (s); default 5 periods of the lowest free-free bending
        mode, which covers the seed's peaks (within the first cycles)
    dt : output step (s); default 1/20 of the period of the highest mode kept
    wind : the wind the loads come from (kept in the result for reports)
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
    stations = loads.stations()
    free = model.free()
    system = modal_system(free, 2 + n_modes, [loads])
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
    starts = (drag,) + _mode_starts(launcher_modes, constrained_modes, drag, swing_amplitudes)
    md = system.modes
    omega = md.omega[system.elastic]
    bending = omega[[k == "bending" for k in md.kind[system.elastic]]]
    if duration is None:
        duration = 5 * 2 * np.pi / (bending[0] if bending.size else omega[0])
    if dt is None:
        dt = 2 * np.pi / omega[-1] / 20
    n_steps = int(np.ceil(duration / dt)) + 1
    responses = {}
    for s in starts:
        g = np.full((1, n_steps), 1.0 if s.wind_after_release else 0.0)
        case = LoadCase(system.patterns, g, float(dt))
        for z in dampings:
            responses[(s.name, float(z))] = release_response(system, case, s, float(z))
    return LaunchStudy(wind=wind, launcher_modes=launcher_modes, free_modes=md,
                        system=system, starts=starts, responses=responses,
                        duration=float(duration), dt=float(dt))


def _mode_starts(modes: Modes, count: int, drag: ReleaseStart,
                 amplitudes: np.ndarray | None) -> tuple[ReleaseStart, ...]:
    """The first ``count`` launcher bending modes at their swing amplitude, or (None)
    scaled so that the base moment equals the drag start's, bent the same way."""
    if amplitudes is not None and len(amplitudes) < modes.n:
        raise InputError("swing_amplitudes", len(amplitudes),
                         f"must give one amplitude per launcher mode ({modes.n})")
    out = []
    base_drag = drag.moment[-1, 1]
    for j in np.flatnonzero(np.array(modes.kind) == "bending")[:count]:
        base = modes.moment[-1, 1, j]
        if amplitudes is None:
            s, how = base_drag / base, "base moment of the drag"
        else:
            s, how = float(amplitudes[j]) * np.sign(base_drag / base), "swing"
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
    m_n, v_n = md.moment[:, :, el], md.shear[:, :, el]
    c = acceleration_terms(system, hist)                    # (n, T)
    m_s, v_s = pseudostatic(system, case)                   # (n_el, 2, T) each
    # Running sums over modes: the loads with the first N modes, N = 1..n (one
    # (n_elements, 2, T) array at a time instead of all N at once).
    mom, she = m_s.copy(), v_s.copy()
    peak_m = np.empty((c.shape[0],) + mom.shape[:2])
    peak_v = np.empty_like(peak_m)
    for k in range(c.shape[0]):
        mom -= m_n[:, :, k, None] * c[k]
        she -= v_n[:, :, k, None] * c[k]
        peak_m[k], peak_v[k] = np.abs(mom).max(axis=-1), np.abs(she).max(axis=-1)
    expansion = np.cumsum(m_n * a, axis=2).transpose(2, 0, 1)
    loads = TransientLoads(t=hist.t, element_x=md.element_x, moment=mom,
                           shear=she, method="mode_acceleration",
                           n_modes=int(a.size))
    return ReleaseResponse(start=start, zeta=zeta, coefficients=a,
                           expansion_moment=expansion, peak_moment=peak_m,
                           peak_shear=peak_v, loads=loads)

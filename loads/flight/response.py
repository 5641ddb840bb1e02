r"""Gust response of the coupled in-flight model: discrete gusts in time, random gusts
in frequency, bending moments by mode acceleration (seed 001 eqs 24-27, Figs. 12-14),
and the limit cycle of a hydraulic damping that turns negative (seed sec. 4.1).

Every response runs through :meth:`FlightModel.gust_system`: the closed loop of a
controlled vehicle, the open-loop plant otherwise (no engine: ``delta`` and ``delta_c``
are zero, and the loads have the first two patterns only). An open-loop model's drift
root (:mod:`loads.flight.stability`) is allowed; any other pole with ``Re s >= 0`` is
refused.

Loads
-----
The airframe carries four load patterns (:attr:`FlightModel.system`): the running aero
load per unit ``alpha_T``, the engine's lateral force at the gimbal
``F_g = -T_c delta - T psi_el(x_g)`` (open loop: ``-T psi_el(x_g)``), and, closed loop,
the swiveling engines' extra inertia at their CG, a force ``-m_e l delta''`` and a couple
``-J_e delta''``. With their histories
``g(t)``, the pseudostatic moment is ``M_R = sum_k M_s,k(x) g_k(t)`` (inertia relief of a
free vehicle), the dynamic part ``M_F = -sum_n m_n(x) (q_n'' + 2 zeta_n w_n q_n') / w_n^2``
and the total ``M_T = M_R + M_F`` (mode acceleration, seed eq 24 with its damping term);
the mode-displacement sum ``sum m_n q_n`` (eq 25) is returned beside it for checking.
Moments follow :mod:`beams.conventions` (seed 001 uses the opposite sign). Between the
gimbal and the engine CG the recovered moment is not meaningful: the engines are lumped
at their CG on the beam.

Gusts
-----
A gust of lateral velocity ``V_w(t)`` is the angle of attack ``alpha_g = V_w / V_0``
applied at once along the vehicle (as the seed's eq 15; no nose-to-tail lag).
1-cosine: ``V_w = (V_m / 2)(1 - cos(2 pi t / t_g))``; triangular: linear up to ``V_m``
at ``t_g / 2`` and back to zero at ``t_g``; ``t_g = L_g / V_0`` for gust length ``L_g``
(twice the gradient distance). Time responses use python-control's
:func:`control.forced_response` (exact for inputs linear between samples).

Peaks: the moment ``M_T`` is a linear output ``C_M x + D_M alpha_g`` of the closed-loop
state (``M_R`` and ``M_F`` are linear in the plant's outputs, which are ``C x + D u``;
the map is read off :func:`_assemble` applied to unit outputs), and the state is exact
between samples for the piecewise-linear gust: :meth:`GustTimeResponse.peak_moment` is
the true peak of the continuous moment (:mod:`fem.peaks`), with its time, not the
largest sample.

Time grid from the model (:func:`gust_grid`): the output step ``dt`` is 1/20 of the
shorter of the shortest period kept (highest elastic mode) and the gust time ``t_g``, so
that the histories show the highest mode's oscillation (sampled crests within
``1 - cos(pi/20)`` = 1.2 %; the peaks are found between samples) and the gust by 20
points, the gust's own piecewise-linear reading being within ``1 - cos(pi/20)`` of the
smooth shape; the duration is ``t_g`` plus one period ``2 pi / Im s`` of the slowest
oscillatory pole of the system integrated (the attitude loop, or the weathercock pair):
the first overshoot after the gust comes within half of it.

Random gusts: ``E[M^2] = int |H_M(i w)|^2 P_alpha(w) dw`` with the closed-loop transfer
``H_M`` from ``alpha_g`` to the moment and ``P_alpha`` of
:meth:`loads.environment.spectra.GustSpectrum.angle_of_attack`, on the quadrature of
:func:`loads.response.random_response.frequency_grid` built on the closed-loop poles.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import control as ct
import numpy as np
from scipy.integrate import solve_ivp

from beams.conventions import node_section
from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from fem.peaks import Extremes, FirstOrderHold, HeldHistory, OutputMap, sampled_extremes
from fem.transient import uniform_step
from loads.environment.gusts import discrete_gust
from loads.environment.spectra import GustSpectrum
from loads.flight.actuator import RateDamping
from loads.flight.model import FlightModel
from loads.flight.stability import stability
from loads.response.random_response import frequency_grid
from loads.response.recovery import ModalHistory, acceleration_terms


@dataclass(frozen=True)
class GustTimeResponse:
    """Time response of the closed loop to a gust.

    Attributes
    ----------
    t : (n_t,) s; alpha_g, alpha_T : (n_t,) rad; delta, delta_rate, delta_acc : engine
    angle (rad), rate, acceleration; delta_c : command (rad) (all four zero for an
    open-loop model: no engine DOF); theta : rigid pitch (rad).
    q, qd, qdd : (N, n_t) elastic modal coordinates and derivatives (mass-normalized).
    element_x : (n_el, 2) stations; moment_static (M_R), moment_dynamic (M_F),
    moment (M_T = M_R + M_F), moment_displacement (eq 25) : (n_el, 2, n_t) N m;
    shear : (n_el, 2, n_t) N, by mode acceleration as ``M_T`` (the shear of the same
    patterns and modes).
    histories : (4, n_t) the pattern histories ``[alpha_T, F_g, -m_e l delta'',
    -J_e delta'']`` ((2, n_t), ``[alpha_T, F_g]``, open loop).
    exact, moment_map, shear_map : the linear system's solution at every time (state
    and gust input) and ``M_T`` and the shear as its outputs (leading shape (n_el, 2));
    None for a response without one (the nonlinear limit cycle), whose peaks are then
    the samples'.
    """

    t: np.ndarray
    alpha_g: np.ndarray
    alpha_T: np.ndarray
    theta: np.ndarray
    delta: np.ndarray
    delta_rate: np.ndarray
    delta_acc: np.ndarray
    delta_c: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    element_x: np.ndarray
    moment_static: np.ndarray
    moment_dynamic: np.ndarray
    moment: np.ndarray
    moment_displacement: np.ndarray
    histories: np.ndarray
    shear: np.ndarray
    exact: HeldHistory | None = None
    moment_map: OutputMap | None = None
    shear_map: OutputMap | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def at(self, station: float, what: str = "moment") -> np.ndarray:
        """History at the section just aft of node ``station`` of ``moment``,
        ``moment_static``, ``moment_dynamic`` or ``moment_displacement``."""
        if what not in ("moment", "moment_static", "moment_dynamic", "moment_displacement"):
            raise InputError("what", what, "must name a moment field")
        e, end = node_section(self.element_x, station)
        return getattr(self, what)[e, end]

    def moment_extremes(self) -> Extremes:
        """(n_el, 2) largest and smallest ``M_T`` over the response and when: between
        samples, exactly, when the response has its linear system (``exact``)."""
        if self.exact is None or self.moment_map is None:
            return sampled_extremes(self.moment, self.t)
        return self.exact.extremes(self.moment_map)

    def peak_moment(self) -> np.ndarray:
        """(n_el, 2) largest ``|M_T|`` over time, the true peak (:meth:`moment_extremes`)."""
        return self.moment_extremes().peak

    def shear_extremes(self) -> Extremes:
        """As :meth:`moment_extremes`, for the shear."""
        if self.exact is None or self.shear_map is None:
            return sampled_extremes(self.shear, self.t)
        return self.exact.extremes(self.shear_map)

    def section_loads_at(self, times) -> tuple[np.ndarray, np.ndarray]:
        """Moment and shear (n_el, 2), each section at its own time (``times``: (n_el, 2)
        or one time), e.g. the shear when the section's moment peaks: exact between
        samples with the linear system, else linear between samples."""
        tau = np.broadcast_to(np.asarray(times, float), self.moment.shape[:2])
        if self.exact is None or self.moment_map is None or self.shear_map is None:
            def between(h: np.ndarray) -> np.ndarray:
                flat = h.reshape(-1, h.shape[-1])
                return np.array([np.interp(s, self.t, row) for s, row in
                                 zip(tau.reshape(-1), flat)]).reshape(tau.shape)
            return between(self.moment), between(self.shear)
        return (self.exact.at(self.moment_map, tau),
                self.exact.at(self.shear_map, tau))


#: Output step: this fraction of the shorter of the shortest period kept and the gust
#: time (peaks within 1 - cos(pi / 20) = 1.2 %; see the module docstring).
STEPS_PER_PERIOD = 20
#: Periods of the slowest oscillatory pole simulated after the gust.
PERIODS_AFTER_GUST = 1.0
#: Largest number of output samples: the three moment histories take n_el x 2 x n_t
#: floats each (about 0.5 GB at 50 elements).
MAX_SAMPLES = 200_000
#: How the command line names the options that set the time grid.
_FLAGS = {"dt": "--gust-dt on flight, --flight-gust-dt on the report",
          "duration": "--gust-duration on flight, --flight-gust-duration on the report"}


def gust_grid(model: FlightModel, gust_time: float, duration: float | None = None,
              dt: float | None = None) -> np.ndarray:
    """Output times (s) of a gust response: ``dt`` and ``duration`` as given, or from
    the model (module docstring) where None; errors name the command-line options."""
    checks.positive("gust time", gust_time)
    if dt is None:
        dt = min(2 * np.pi / float(model.omega.max()), gust_time) / STEPS_PER_PERIOD
    elif not dt > 0:
        raise InputError("gust_dt", dt, f"must be > 0 s ({_FLAGS['dt']})")
    if duration is None:
        p = np.asarray(model.gust_system().poles())
        osc = p.imag[p.imag > 0]
        slow = 2 * np.pi / osc.min() if osc.size else 0.0
        duration = gust_time + PERIODS_AFTER_GUST * slow
    elif not duration > 0:
        raise InputError("gust_duration", duration, f"must be > 0 s ({_FLAGS['duration']})")
    if duration <= 10 * dt:
        raise InputError("gust_duration", duration, f"must exceed 10 gust_dt = {10 * dt:g} "
                         f"s: raise it ({_FLAGS['duration']}) or lower the step "
                         f"({_FLAGS['dt']})")
    if duration / dt > MAX_SAMPLES:
        raise InputError("gust_duration", duration, f"/ gust_dt {dt:g} s gives more than "
                         f"{MAX_SAMPLES} samples: shorten it ({_FLAGS['duration']}) or "
                         f"raise the step ({_FLAGS['dt']})")
    return np.arange(0.0, duration + 0.5 * dt, dt)


def gust_response(model: FlightModel, shape: str, amplitude: float, length: float,
                  duration: float | None = None, dt: float | None = None
                  ) -> GustTimeResponse:
    """Time response (closed loop, or open loop for an open-loop model) to a discrete
    gust of ``shape`` (``"1-cosine"`` or ``"triangular"``), velocity ``amplitude`` and
    ``length``, over ``duration`` s at output step ``dt`` s (None: from the model,
    :func:`gust_grid`; the solution is exact between samples for the piecewise-linear
    input).
    """
    V = model.condition.velocity
    checks.positive("length", length)
    t = gust_grid(model, length / V, duration, dt)
    a_g = discrete_gust(shape, amplitude, length, V, t)
    return response_to(model, t, a_g)


def first_bending_period(model: FlightModel) -> float:
    """Period (s) of the lowest elastic bending mode of the model (of its lowest elastic
    mode when it keeps no bending mode)."""
    bend = [w for w, k in zip(model.omega, model.kind) if k == "bending"]
    return float(2 * np.pi / (bend[0] if bend else model.omega[0]))


def response_to(model: FlightModel, t: np.ndarray, alpha_g: np.ndarray) -> GustTimeResponse:
    """Response to a gust angle-of-attack history ``alpha_g`` at ``t``."""
    sys = model.gust_system()
    _require_stable(model, sys)
    U = np.zeros((len(sys.input_labels), t.size))
    U[0] = alpha_g
    res = ct.forced_response(sys, T=t, U=U)
    labels = list(sys.output_labels)
    out = _assemble(model, t, alpha_g, np.asarray(res.outputs), labels)
    # the gust is the only input that is not zero: the system from it alone
    held = FirstOrderHold(np.asarray(sys.A), np.asarray(sys.B)[:, :1], uniform_step(t))
    exact = HeldHistory(held, np.asarray(res.states), U[:1], float(t[0]))
    m_map, v_map = _load_maps(model, sys, labels)
    return replace(out, exact=exact, moment_map=m_map, shear_map=v_map)


def _load_maps(model: FlightModel, sys, labels: list[str]) -> tuple[OutputMap, OutputMap]:
    """``M_T = C_M x + D_M alpha_g`` and the shear likewise, of ``sys``
    (:meth:`FlightModel.gust_system`): :func:`_assemble` is linear in the outputs
    ``Y = C x + D u`` (no constant term), so applied to the unit outputs (one per
    "sample") it returns the maps ``L`` with ``M_T = L Y``."""
    n_out = len(labels)
    unit = _assemble(model, np.zeros(n_out), np.zeros(n_out), np.eye(n_out), labels)
    C, D = np.asarray(sys.C), np.asarray(sys.D)[:, :1]
    return (OutputMap(unit.moment @ C, unit.moment @ D),
            OutputMap(unit.shear @ C, unit.shear @ D))


def _require_stable(model: FlightModel, sys) -> None:
    p = np.asarray(sys.poles())
    if model.loop == "open":
        bad = [r.s for r in stability(model).poles if r.label != "drift" and r.s.real >= 0]
    else:
        bad = list(p[p.real >= 0])
    if bad:
        worst = max(bad, key=lambda s: s.real)
        raise ModelError(f"the {model.loop} loop is unstable (pole {worst:.4g}): a gust "
                         "response grows without bound; see loads.flight.stability.stability")


def _engine_histories(model: FlightModel, q, delta, delta_acc) -> np.ndarray:
    """The histories of the load patterns after the aero one: ``F_g`` and (closed loop)
    the engine's inertia force and couple, from the modal coordinates and ``delta``."""
    Tc = 0.0 if model.control is None else model.thrust * model.control.swivel_fraction
    F_g = -Tc * delta - model.thrust * (model.psi_g @ q)
    e = model.engine
    if e is None:
        return np.asarray(F_g)[None]
    return np.vstack([F_g, -e.mass * e.offset * delta_acc, -e.inertia * delta_acc])


def _assemble(model: FlightModel, t, alpha_g, Y, labels) -> GustTimeResponse:
    n = model.n_plant
    N = model.n_modes
    X, Xd = Y[:n], Y[n:2 * n]
    idx = {nm: i for i, nm in enumerate(model.state_names)}
    q = X[[idx[f"q{i + 1}"] for i in range(N)]]
    qd = X[[idx[f"q{i + 1}'"] for i in range(N)]]
    qdd = Xd[[idx[f"q{i + 1}'"] for i in range(N)]]
    zero = np.zeros(t.size)
    closed = model.loop == "closed"
    delta = X[idx["delta"]] if closed else zero
    ddelta = X[idx["delta'"]] if closed else zero
    dddelta = Xd[idx["delta'"]] if closed else zero
    alpha_T = Y[labels.index("alpha_T")]
    g = np.vstack([alpha_T, _engine_histories(model, q, delta, dddelta)])
    md = model.system.modes
    el = model.system.elastic
    m_n = md.moment[:, :, el]
    M_R = model.system.static_moment @ g
    hist = ModalHistory(t=t, q=q, qd=qd, qdd=qdd, zeta=model.zeta)
    acc = acceleration_terms(model.system, hist)
    M_F = -(m_n @ acc)
    shear = model.system.static_shear @ g - md.shear[:, :, el] @ acc
    return GustTimeResponse(
        t=t, alpha_g=np.asarray(alpha_g, float), alpha_T=alpha_T, theta=X[idx["theta"]],
        delta=delta, delta_rate=ddelta, delta_acc=dddelta,
        delta_c=Y[labels.index("delta_c")] if closed else zero, q=q, qd=qd, qdd=qdd,
        element_x=md.element_x, moment_static=M_R, moment_dynamic=M_F, moment=M_R + M_F,
        moment_displacement=m_n @ q, histories=g, shear=shear)


@dataclass(frozen=True)
class RandomGustLoads:
    """rms loads of the closed loop (or the open loop) under a continuous-turbulence
    spectrum (``rms_delta`` 0 in the open loop).

    element_x : (n_el, 2); rms_moment : (n_el, 2) N m (mode acceleration);
    rms_alpha_T, rms_delta : rad; spectrum : the gust PSD; n_points : quadrature size;
    cutoff : rad/s, upper end of the integration.
    """

    element_x: np.ndarray
    rms_moment: np.ndarray
    rms_alpha_T: float
    rms_delta: float
    spectrum: GustSpectrum
    n_points: int
    cutoff: float

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def random_gust_loads(model: FlightModel, spectrum: GustSpectrum,
                      cutoff: float | None = None) -> RandomGustLoads:
    """rms bending moment, angle of attack and engine angle through
    :meth:`FlightModel.gust_system`.

    ``cutoff`` (rad/s): the spectrum is integrated up to it; default the highest elastic
    mode kept. Above it the model does not hold: the static correction of mode
    acceleration stands for the truncated modes only below their frequencies (above, the
    recovered moment tends to a spurious plateau instead of zero), and the uniform gust
    angle of attack of eq 15 ignores that gusts shorter than the vehicle
    (``2 pi V / omega`` < 5.4 m at 407 rad/s and 350 m/s) average out along it. With a
    von Karman spectrum (``omega^(-5/3)``) the plateau would dominate the variance.
    ``np.inf`` integrates everything (for checks on quantities without the plateau).
    """
    w_cut = float(model.omega.max()) if cutoff is None else float(cutoff)
    if not w_cut > 0:
        raise InputError("cutoff", cutoff, "must be > 0 rad/s")
    cl = model.gust_system()
    _require_stable(model, cl)
    p = np.asarray(cl.poles())
    osc = p[(p.imag > 1e-9)]
    wn, zn = np.abs(osc), -osc.real / np.abs(osc)
    psd = spectrum.angle_of_attack(model.condition.velocity)
    real = -p[np.abs(p.imag) <= 1e-9].real
    feats = tuple(psd.features) + tuple((0.0, float(r)) for r in real if r > 0)
    if np.isfinite(w_cut):  # a grid break at the cutoff itself
        feats = feats + ((w_cut, 0.01 * w_cut),)
    nodes, weights = frequency_grid(wn, zn, feats)
    keep = nodes <= w_cut * (1 + 1e-12)
    nodes, weights = nodes[keep], weights[keep]
    H = _moment_transfer(model, cl, nodes)  # dict of complex arrays
    pw = np.asarray(psd(nodes), float) * weights
    ms = np.einsum("f,ejf->ej", pw, np.abs(H["moment"]) ** 2)
    return RandomGustLoads(
        element_x=model.system.modes.element_x, rms_moment=np.sqrt(ms),
        rms_alpha_T=float(np.sqrt(pw @ np.abs(H["alpha_T"]) ** 2)),
        rms_delta=float(np.sqrt(pw @ np.abs(H["delta"]) ** 2)),
        spectrum=spectrum, n_points=int(nodes.size), cutoff=w_cut)


def _moment_transfer(model: FlightModel, cl, omega: np.ndarray) -> dict[str, np.ndarray]:
    """Transfer functions of ``cl`` (:meth:`FlightModel.gust_system`) from ``alpha_g``
    at ``omega`` (rad/s)."""
    G = np.asarray(ct.frequency_response(cl[:, 0], omega).complex)[:, 0, :]  # (out, f)
    labels = list(cl.output_labels)
    n, N = model.n_plant, model.n_modes
    idx = {nm: i for i, nm in enumerate(model.state_names)}
    s = 1j * omega
    q = G[[idx[f"q{i + 1}"] for i in range(N)]]
    closed = model.loop == "closed"
    zero = np.zeros(omega.size, complex)
    d = G[idx["delta"]] if closed else zero
    dd = G[n + idx["delta'"]] if closed else zero
    a_T = G[labels.index("alpha_T")]
    g = np.vstack([a_T, _engine_histories(model, q, d, dd)])
    w = model.omega[:, None]
    m_n = model.system.modes.moment[:, :, model.system.elastic]
    dyn = (s**2 + 2 * model.zeta[:, None] * w * s) * q / w**2
    moment = model.system.static_moment @ g - m_n @ dyn
    return {"moment": moment, "alpha_T": a_T, "delta": d}


@dataclass(frozen=True)
class LimitCycle:
    """Nonlinear time response with a :class:`~loads.flight.actuator.RateDamping` engine damper.

    Attributes
    ----------
    t : (n_t,) s; delta_rate : (n_t,) engine rate (rad/s); q1 : first bending coordinate.
    frequency_hz : oscillation frequency of the last ``window`` seconds (zero crossings
        of the engine rate); first_bending_hz : the open-loop first bending frequency.
    rate_amplitude : engine-rate amplitude (rad/s) in that window; describing_band :
        the rate band where the damper's equivalent damping is negative.
    element_x : (n_el, 2); peak_nonlinear, peak_linear : (n_el, 2) peak ``|M_T|`` with
        the nonlinear damper (limit cycle, ``M_LC``) and with the linear one (``M_D``).
    ratio : ``M_LC / M_D`` along the vehicle (seed Fig. 12's quantity).
    """

    t: np.ndarray
    delta_rate: np.ndarray
    q1: np.ndarray
    frequency_hz: float
    first_bending_hz: float
    rate_amplitude: float
    describing_band: tuple[float, float]
    element_x: np.ndarray
    peak_nonlinear: np.ndarray
    peak_linear: np.ndarray
    ratio: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def limit_cycle(model: FlightModel, law: RateDamping, alpha_g_t: np.ndarray,
                t: np.ndarray, window: float = 1.0) -> LimitCycle:
    """Integrate the closed loop with the engine damping torque ``law.torque(delta')``
    in place of ``B_e delta'`` (:func:`scipy.integrate.solve_ivp`, LSODA, rtol 1e-8:
    the oscillation's amplitude is set by a balance of small energy terms, so it is
    integrated tightly) under the gust ``alpha_g_t`` sampled at ``t`` (linear between).

    ``law.damping`` must equal the model's engine damping (the linear model's slope);
    the model must be closed loop (it has the engine).
    """
    if model.engine is None:
        raise InputError("model", model.label, f"is open loop ({model.note}): the limit "
                         "cycle needs the engine and its hydraulic damper")
    if not np.isclose(law.damping, model.engine.damping, rtol=1e-12):
        raise InputError("law.damping", law.damping,
                         f"must equal the model's engine damping {model.engine.damping}")
    cl = model.closed_loop()
    _require_stable(model, cl)
    labels = list(cl.output_labels)
    c_rate = cl.C[model.index("delta'")]  # the plant-state outputs come first
    b_g, b_tau = cl.B[:, 0], cl.B[:, 2]
    A = cl.A

    def rhs(time, x):
        r = c_rate @ x
        tau = law.damping * r - float(law.torque(r))  # replaces -B_e r by -tau_d(r)
        return A @ x + b_g * np.interp(time, t, alpha_g_t) + b_tau * tau

    sol = solve_ivp(rhs, (t[0], t[-1]), np.zeros(A.shape[0]), method="LSODA", t_eval=t,
                    rtol=1e-8, atol=1e-12, max_step=float(t[1] - t[0]))
    if not sol.success:
        raise ModelError(f"limit-cycle integration failed: {sol.message}")
    X = sol.y
    Y = cl.C @ X + cl.D[:, [0]] * alpha_g_t[None, :]
    tau = law.damping * (c_rate @ X) - law.torque(c_rate @ X)
    Y = Y + cl.D[:, [2]] * tau[None, :]
    nonlin = _assemble(model, t, alpha_g_t, Y, labels)
    lin = response_to(model, t, alpha_g_t)
    rate = nonlin.delta_rate
    last = t >= t[-1] - window
    r = rate[last]
    zc = np.flatnonzero(np.diff(np.sign(r - r.mean())) > 0)
    if zc.size < 2:
        raise ModelError("no sustained oscillation in the last window: no limit cycle")
    tt = t[last]
    freq = (zc.size - 1) / (tt[zc[-1]] - tt[zc[0]])
    bend = [w for w, k in zip(model.omega, model.kind) if k == "bending"]
    pk_nl = np.abs(nonlin.moment).max(axis=-1)
    pk_l = np.abs(lin.moment).max(axis=-1)
    ratio = np.divide(pk_nl, pk_l, out=np.ones_like(pk_nl), where=pk_l > 0)
    return LimitCycle(t=t, delta_rate=rate, q1=nonlin.q[[k == "bending" for k in
                                                          model.kind]][0],
                      frequency_hz=float(freq), first_bending_hz=float(bend[0] / (2 * np.pi)),
                      rate_amplitude=float(0.5 * (r.max() - r.min())),
                      describing_band=law.negative_band(), element_x=nonlin.element_x,
                      peak_nonlinear=pk_nl, peak_linear=pk_l, ratio=ratio)


@dataclass(frozen=True)
class SteadyWindLoads:
    """Quasi-steady loads of flight into a steady crosswind (the wind-shear build-up of
    the angle of attack, slow beside the attitude loop): ``moment``, ``shear`` (n_el, 2),
    the total angle of attack ``alpha_T`` (rad), the engine angle ``delta`` (rad; 0 open
    loop) and the lateral acceleration (length/s^2) of the trimmed vehicle."""

    element_x: np.ndarray
    alpha_w: float
    moment: np.ndarray
    shear: np.ndarray
    alpha_T: float
    delta: float
    lateral_acceleration: float

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def steady_wind_loads(model: FlightModel, alpha_w: float) -> SteadyWindLoads:
    """The vehicle trimmed in a crosswind of angle ``alpha_w = V_w / V0`` (rad): every
    state at rest but the lateral drift, which accelerates; the drift velocity is still
    zero (the wind has just built up: the drift root's time constant, ~15 s on the
    default vehicle, is long beside the attitude loop's). The equations of the gust
    system ``x' = A x + B alpha_g`` with ``y' = 0`` held and ``x' = 0`` except ``y''``:
    ``n - 1`` equations in the other ``n - 1`` states, solved directly; the loads are
    the gust system's own moment and shear outputs (:func:`_load_maps`), the same
    mode-acceleration recovery as the gust's. A fin-stabilized vehicle weathercocks to
    ``alpha_T = 0`` and carries nothing; an autopilot holding attitude trims with the
    engine and carries the aerodynamic load (NASA SP-8035, quasi-steady wind loads)."""
    a = checks.finite("alpha_w", alpha_w)
    sys = model.gust_system()
    A, B = np.asarray(sys.A), np.asarray(sys.B)[:, 0]
    states = [s.removeprefix("vehicle_") for s in sys.state_labels]
    iyd = states.index("y'")
    keep = np.array([i for i in range(A.shape[0]) if i != iyd])
    Ak, rhs = A[np.ix_(keep, keep)], -B[keep] * a
    x = np.zeros(A.shape[0])
    try:
        x[keep] = np.linalg.solve(Ak, rhs)
    except np.linalg.LinAlgError:
        x[keep] = np.nan
    # the states' scales differ by many decades (actuator, modes): judge the solve by
    # its residual, not by the condition number of the unscaled matrix
    res = np.abs(Ak @ x[keep] - rhs).max()
    if not (np.all(np.isfinite(x)) and res <= 1e-9 * (np.abs(Ak).max() * np.abs(x).max()
                                                     + np.abs(rhs).max())):
        raise ModelError(f"the {model.loop}-loop model has no quasi-steady trim in a "
                         "crosswind (its equations without the drift are singular)")
    labels = list(sys.output_labels)
    m_map, v_map = _load_maps(model, sys, labels)
    y = np.asarray(sys.C) @ x + np.asarray(sys.D)[:, 0] * a
    i_alpha = labels.index("alpha_T")
    delta = float(x[states.index("delta")]) if "delta" in states else 0.0
    return SteadyWindLoads(
        element_x=model.system.modes.element_x, alpha_w=a,
        moment=m_map.C @ x + np.asarray(m_map.D)[..., 0] * a,
        shear=v_map.C @ x + np.asarray(v_map.D)[..., 0] * a,
        alpha_T=float(y[i_alpha]), delta=delta,
        lateral_acceleration=float(A[iyd] @ x + B[iyd] * a))

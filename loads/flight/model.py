r"""Coupled in-flight lateral dynamics: rigid body, bending-sloshing modes, swiveling
engine, autopilot and hydraulic actuator (seed 001 sec. 3, eqs 9-23, Fig. 10), or, for a
vehicle that does not steer with its thrust, the open-loop aeroelastic model.

Closed or open loop
-------------------
:func:`flight_model` builds the **closed loop** (engine DOF, actuator, autopilot) when
the stack flying at the condition's time has a ``"gimballed"`` nozzle, is burning, and a
:class:`~loads.vehicle.control.ControlSystem` is given (the vehicle's ``[control]``).
Otherwise it builds the **open-loop** aeroelastic model of the same airframe: rigid body,
bending and slosh modes, the aerodynamics, and the thrust as a follower force at the
nozzle, with no engine DOF, actuator or controller:

* a ``"fixed"`` nozzle (fin-stabilized): the thrust turns with the airframe's slope at
  the nozzle, lateral force ``-T psi_el(x_g)``: the gimballed model's ``F_g`` without
  ``delta``;
* a gimballed nozzle without ``[control]``: the same, the nozzle locked (``delta = 0``);
* a coasting stack (thrust 0): every thrust term vanishes, and the configuration has no
  slosh masses (the liquid is frozen, :mod:`loads.vehicle.configuration`).

Both are one assembly (:func:`build`): the airframe's second-order matrices in
``[y, theta, q]``, to which the closed loop appends the engine row and column and the
actuator states. The engines need no point mass of their own in the open loop (whatever
lies aft of the nozzle is on the beam).

Coordinates and modes
---------------------
The bending-sloshing modes are the free-free modes of the stick model *with the engine
clamped* (``delta = 0``: the engines are the point mass at their CG on the beam), solved
**without the axial load** (``axial_acceleration=0``): symmetric, mass-normalized, with
two exact rigid-body modes, so that the mode-acceleration recovery of
:mod:`loads.response.recovery` applies. The axial load changes the free-free frequencies by about
1 % (seed Fig. 4; this vehicle: see ``validation/cases/flight_dynamics.py``); the thrust's
lateral components are kept explicitly, as the seed does in eqs 14, 17 and 19.

Generalized coordinates ``z = [y, theta, q_1..q_N, delta]``: lateral drift ``y`` of the
CG (inertial, normal to the nominal path), rigid pitch ``theta`` about the CG (project
convention: ``u = y + theta (x - x_cg)``, ``theta`` counterclockwise from +x toward +y,
``x`` aft), the elastic modal coordinates and the engine angle ``delta`` relative to the
airframe at the gimbal (positive like ``theta``; absent from the open-loop model, whose
``z = [y, theta, q_1..q_N]``). The engines swivel about the gimbal
``x_g``; their CG is ``l = x_e - x_g`` aft of it. Their extra motion ``l delta'``,
``delta'`` adds to the kinetic energy the cross terms that give the mass matrix

.. math::

   \mathbf M = \begin{bmatrix} M & 0 & 0 & m_e l \\ 0 & I_c & 0 & c_\theta \\
   0 & 0 & \mathbf I & c_n \\ m_e l & c_\theta & c_n & I_e \end{bmatrix},\quad
   c_\theta = J_e + m_e l (x_e - x_{cg}),\ c_n = m_e l \phi_n(x_e) + J_e \psi_n(x_e).

These are the seed's engine-inertia couplings: its moving axes ``C_0 = -K_0 delta``,
``C_1 = K_1 delta`` (eq 11) are the rigid-body motions that cancel the first two
columns, ``K_0 = m_e l / M``, ``K_1 = c_theta / I_c`` (reported, signs of this
convention), and ``c_n`` is the nozzle integral of eq 23. The seed's ``K_2n`` (eq 13),
the angular momentum of a mode computed with the thrust, is zero here: modes without
the axial load are orthogonal to rigid pitch.

Forces (linear, small angles)
-----------------------------
* Aerodynamics (eqs 14, 15, 17, 19): running normal force ``w(x) alpha_T`` with the
  slender-body ``w = 2 q dS/dx`` of
  :func:`loads.environment.aerodynamics.normal_force_slope`, and the
  total angle of attack (positive when the air moves toward +y relative to the body,
  which then feels a +y normal force)

  .. math:: \alpha_T = \alpha_g - \theta - \dot y / V_0 + \sum_{slosh} a_n q_n,
            \qquad a_n = -\int w \psi_n dx / \int w dx,

  ``alpha_g = V_w / V_0`` the gust; ``a_n`` the aero-weighted airframe rotation of a
  slosh mode (the seed's ``a_n``; bending modes' local angles of attack are left out,
  as in the seed).
* Thrust ``T`` (all engines; ``T_c`` of them swivel): lateral force at the gimbal
  ``F_g = -T_c delta - T psi_el(x_g)`` relative to the airframe axis (eq 19's engine
  force), and the drift term ``-T theta`` of the tilted thrust in the translation
  equation (eq 17; gravity is along a vertical nominal path and drops out), and the
  moment ``T u_e`` of the thrust acting at the laterally deflected gimbal, ``u_e = sum
  phi_n(x_g) q_n``, in the pitch equation (eq 14's ``-(T_c + T_s) u_e`` in this sign
  convention; the distributed axial inertia forces add no net moment, since elastic
  modes keep the CG: the swivel, which moves the CG, is the exception, below). Its
  local share, with the axial inertia forces' couples, is the P-delta moment of the
  axial load on the bent airframe: like the axial load in the modes it is left out of
  the recovered bending moments (order ``T u_e``, at most 2.4 kN m in the default gust,
  3 % of the peak moment).
* Engine (eq 23): ``K_a (delta_a - delta) - B_e delta' - K_e delta - m_e l a_x (delta +
  theta + psi_el(x_g))`` (the last is the pendulum torque of the axial acceleration,
  below; dropped with ``equation="eq22"``, whose engine row also drops the inertial
  coupling).
* Swivelled engine in the axial field (below): the pitching moment ``-m_e l a_x
  delta``, with either engine equation.

Sensing and control (eqs 20-21): gyros at ``x_gyro`` see ``theta_FB = theta + sum
psi_n(x_gyro) q_n`` and its rate. The command is

.. math::  \delta_c = G_c(s) \left[K_\theta (\theta_{FB} - \theta_c)
           + K_R \dot\theta_{FB}\right]

(the seed's eq 21 with ``delta`` of this sign convention: a positive engine angle
pushes the tail toward -y and turns the vehicle clockwise, ``theta`` decreasing, the
nose toward +y).

The axial inertia field and the swivelled engine
------------------------------------------------
In the axes that translate with the nominal motion (acceleration ``a_x = T / M`` toward
``-x``, forward), every particle feels the axial inertia force ``m a_x`` toward ``+x``:
a uniform field, with the potential ``V = -a_x sum m X`` (``X`` a particle's axial
station in those axes). The vehicle with the engine clamped leaves ``sum m X`` unchanged
to second order in ``theta`` and ``q`` (rigid pitch about the CG, modes that keep the
CG), apart from the P-delta terms of the bent airframe, left out with the axial load in
the modes. The swivel is what moves mass off the clamped shape: the engine CG lies ``l``
aft of the gimbal on the engine axis, at the angle ``phi_0 + delta`` from the nominal
path (``phi_0 = theta + psi_el(x_g)`` the airframe's angle at the gimbal), so that
``X_e = X_g + l cos(phi_0 + delta)`` and, measured from the clamped engine,

.. math::

   V_\delta = -m_e a_x l \left[\cos(\phi_0 + \delta) - \cos\phi_0\right]
             = m_e l a_x \left(\phi_0 \delta + \tfrac12 \delta^2\right) + O(3).

Its Hessian is a *symmetric* stiffness (the engine in the accelerating frame is a
pendulum hanging aft),

.. math::

   K_{\delta\delta} \mathrel{+}= m_e l a_x, \quad
   K_{\delta\theta} = K_{\theta\delta} = m_e l a_x, \quad
   K_{\delta n} = K_{n\delta} = m_e l a_x \psi_n(x_g),

of which the model keeps all but ``K_n delta`` (rows ``q_n`` below):

* Row ``theta``: the moment ``-m_e l a_x delta``. A swivel ``delta`` moves the vehicle
  CG by ``m_e l delta / M`` toward ``+y``; the thrust through the gimbal misses it by
  that much, a moment ``-T m_e l delta / M`` about it. The seed has it in eq 14 as
  ``-(T_c + T_s) u_e`` with the moving axes' shift ``C_0 = -K_0 delta`` in ``u_e``. It
  adds to the control moment ``-T_c (x_g - x_cg) delta`` with the same sign, by the
  ratio ``m_e l / (M (x_g - x_cg))`` when all the thrust swivels (default vehicle:
  ``1900 x 0.8 / (76 835 x 10.15) = 0.195 %``, which moves its rigid-body poles by
  0.19-0.20 %; ``mu_c`` stays the thrust's share alone).
* Rows ``q_n``: ``-m_e l a_x psi_n(x_g) delta``, the couple of the engine's axial load,
  offset by ``l delta``, on each mode's rotation at the gimbal, is **left out**: the
  gust loads of :mod:`loads.flight.response` recover the bending moment from load
  patterns whose histories carry no such couple, and a modal force without its pattern
  would part the mode-acceleration moment from the mode-displacement one (by 1.2e-3 of
  the peak at x = 19.5 m with 40 modes, the couple's own static moment, where they
  otherwise agree to 2e-5). Its share of the rigid-body poles is 1e-4 of theirs on the
  default vehicle. Keeping it needs the couple ``-m_e l a_x delta`` in the engine-couple
  pattern's history (at the engine CG: it differs from the gimbal only between the two,
  where the recovered moment is not meaningful) together with ``K_n delta``.
* Row ``delta``: the pendulum torque ``-m_e l a_x (delta + theta + psi_el(x_g))`` of
  eq 23. Its ``theta`` part cancels the inertial coupling ``m_e l y''`` when the tilted
  thrust accelerates the vehicle sideways, ``y'' = -a_x theta``: a rigid vehicle that
  thrusts along its tilted axis leaves the engine unloaded, as it must, since the
  acceleration then points along the body axis.

The thrust itself does no work on ``delta`` (it acts at the gimbal, which ``delta`` does
not move); its terms are the airframe rows' above and are not symmetric (a follower
force has no potential). ``psi_el(x_g)``, the slope at the gimbal, stands for the chord
``(phi_n(x_e) - phi_n(x_g)) / l`` from gimbal to engine CG, as eq 23's ``u_e'`` does: they
differ by the bending of the short stub between the two. With ``equation="eq22"`` the
engine row drops its share (``K_delta*``), as it drops the inertial coupling; the pitch
row keeps ``K_theta_delta``, as the airframe keeps the engine's inertia.

Example
-------
>>> from loads.vehicle import default_vehicle
>>> from loads.flight.stability import stability
>>> model = flight_model(default_vehicle())        # its first flight condition, its autopilot
>>> round(model.mu_alpha, 3), stability(model).stable
(1.198, True)
>>> from dataclasses import replace
>>> bare = replace(default_vehicle(), control=None)  # no autopilot: the nozzle locked
>>> open_loop = flight_model(bare)
>>> open_loop.loop, stability(open_loop).stable      # no fins: statically unstable
('open', False)

Units: the vehicle's (consistent; angles in rad); moments in the convention of
:mod:`beams.conventions`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import control as ct
import numpy as np
from scipy.integrate import trapezoid  # numpy < 2 has no np.trapezoid

from beams.model import StickModel, check_station
from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from loads.environment.aerodynamics import normal_force_slope
from loads.environment.flight_condition import FlightCondition
from loads.flight.actuator import EngineSwivel
from loads.options import FlightOptions
from loads.response.recovery import ModalSystem, modal_system
from loads.vehicle import Vehicle
from loads.vehicle.control import Actuator, ControlSystem

#: Defaults from the one registry (:class:`loads.options.FlightOptions`): modal damping in
#: flight, bending (seed: 0.5-1 % of critical) and slosh (ring-baffled tanks, ~1 %), and
#: the elastic modes kept.
BENDING_ZETA = FlightOptions().bending_zeta
SLOSH_ZETA = FlightOptions().slosh_zeta
N_MODES = FlightOptions().n_modes

Loop = Literal["closed", "open"]


@dataclass(frozen=True)
class FlightModel:
    """The coupled linear model at one flight condition (every number documented).

    Attributes
    ----------
    label : e.g. ``"flight t=60 s"``; condition, control : the inputs (``control`` None
        for the open loop).
    loop : ``"closed"`` (engine, actuator, autopilot) or ``"open"`` (airframe only);
        note : one line saying which and why.
    nozzle : ``"gimballed"`` or ``"fixed"``, the flying stage's.
    mass, inertia, cg : total mass, pitch inertia about the CG, CG station.
    thrust : ``T`` (0 while coasting); axial_acceleration ``a_x = T / M``.
    gimbal : station of the thrust (gimbal or fixed nozzle); engine_x : station of the
        swiveling engines' CG (None in the open loop).
    engine : the swivel data (mass and inertia from the vehicle's point mass; None in
        the open loop).
    normal_force : ``N_alpha = int w dx`` (force/rad); center_of_pressure.
    reference_diameter : largest bay diameter of the flying stack (the caliber).
    mu_alpha : ``N_alpha (x_cg - x_cp) / I_c`` (1/s^2), > 0 statically unstable.
    mu_c : ``T_c (x_g - x_cg) / I_c`` (1/s^2), the thrust's control moment per rad of
        engine (the swivel's CG shift adds ``m_e l a_x / I_c``, module docstring; None in
        the open loop).
    K0, K1 : seed eq 11 moving-axes factors (see the module docstring; None in the open
        loop).
    system : modes and pseudostatic loads of the load patterns (aero per unit
        ``alpha_T``; unit force at the gimbal; in the closed loop also unit force and
        unit couple at the engine CG) for mode-acceleration recovery.
    omega, zeta, kind : elastic modes (rad/s), damping ratios, ``"slosh"``/``"bending"``.
    aero_force : (N,) ``int w phi_n dx`` per unit ``alpha_T``; aero_moment ``int w (x -
        x_cg) dx``; a_n : (N,) slosh angle of attack per unit ``q_n`` (0 for bending).
    phi_g, psi_g : (N,) mode deflection / rotation at the gimbal; phi_e, psi_e,
        psi_gyro : the same at the engine CG and the gyro (None in the open loop).
    mass_matrix, stiffness, damping : second-order matrices in ``z``.
    gust_input : force vector per unit ``alpha_g``; delta_a_input, torque_input : per
        unit ``delta_a`` and engine disturbance torque (None in the open loop).
    A, B : first-order plant, states ``[theta, q, delta, y', theta', q', delta',
        delta_a, (w)]``, inputs ``[delta_c, alpha_g, tau_e]`` (open loop: states
        ``[theta, q, y', theta', q']``, input ``[alpha_g]``); state_names.
    """

    label: str
    condition: FlightCondition
    control: ControlSystem | None
    loop: Loop
    note: str
    nozzle: str
    mass: float
    inertia: float
    cg: float
    thrust: float
    axial_acceleration: float
    gimbal: float
    engine_x: float | None
    engine: EngineSwivel | None
    normal_force: float
    center_of_pressure: float
    reference_diameter: float
    mu_alpha: float
    mu_c: float | None
    K0: float | None
    K1: float | None
    system: ModalSystem
    omega: np.ndarray
    zeta: np.ndarray
    kind: tuple[str, ...]
    aero_force: np.ndarray
    aero_moment: float
    a_n: np.ndarray
    phi_g: np.ndarray
    psi_g: np.ndarray
    phi_e: np.ndarray | None
    psi_e: np.ndarray | None
    psi_gyro: np.ndarray | None
    mass_matrix: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gust_input: np.ndarray
    delta_a_input: np.ndarray | None
    torque_input: np.ndarray | None
    A: np.ndarray
    B: np.ndarray
    state_names: tuple[str, ...]

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def n_modes(self) -> int:
        return int(self.omega.size)

    @property
    def n_plant(self) -> int:
        return int(self.A.shape[0])

    @property
    def inputs(self) -> tuple[str, ...]:
        """The plant's inputs: ``delta_c, alpha_g, tau_e`` (closed) or ``alpha_g``."""
        return ("delta_c", "alpha_g", "tau_e") if self.loop == "closed" else ("alpha_g",)

    @property
    def static_margin(self) -> float:
        """``(x_cp - x_cg) / d`` in calibers of :attr:`reference_diameter`: > 0 when the
        centre of pressure lies aft of the CG (statically stable)."""
        return (self.center_of_pressure - self.cg) / self.reference_diameter

    @property
    def drift_rate(self) -> float:
        """``T / (M V)`` (1/s): the drift root of the rigid body (see
        :mod:`loads.flight.stability`)."""
        return self.thrust / (self.mass * self.condition.velocity)

    def index(self, name: str) -> int:
        """Position of a plant state by name (``"theta"``, ``"q1'"``, ``"delta"``...)."""
        try:
            return self.state_names.index(name)
        except ValueError:
            raise InputError("state", name, f"must be one of {self.state_names}") from None

    def plant(self) -> ct.StateSpace:
        """Open-loop plant (python-control), inputs :attr:`inputs`; outputs the states,
        their derivatives, (closed loop) ``theta_FB`` and ``theta_FB'``, and
        ``alpha_T``."""
        n, k = self.n_plant, len(self.inputs)
        fb = self.feedback_rows() if self.loop == "closed" else np.zeros((0, n))
        C = np.vstack([np.eye(n), self.A, fb, self.alpha_row()[None]])
        D = np.vstack([np.zeros((n, k)), self.B, np.zeros((fb.shape[0] + 1, k))])
        D[-1, self.inputs.index("alpha_g")] = 1.0  # alpha_T contains alpha_g directly
        outs = ([s for s in self.state_names] + [s + "_dot" for s in self.state_names]
                + (["theta_fb", "theta_fb_rate"] if fb.size else []) + ["alpha_T"])
        return ct.ss(self.A, self.B, C, D, inputs=list(self.inputs), outputs=outs,
                     states=list(self.state_names), name="vehicle")

    def gust_system(self) -> ct.StateSpace:
        """The system a gust drives: :meth:`closed_loop` or, open loop, :meth:`plant`
        (both take ``alpha_g`` as their first input and output the states first)."""
        return self.closed_loop() if self.loop == "closed" else self.plant()

    def _closed(self) -> tuple[ControlSystem, np.ndarray]:
        if self.control is None or self.psi_gyro is None:
            raise InputError("control", None, f"the {self.label} model is open loop "
                             f"({self.note}): it has no autopilot")
        return self.control, self.psi_gyro

    def feedback_rows(self) -> np.ndarray:
        """(2, n) output rows of ``theta_FB`` and ``theta_FB'`` (eq 20)."""
        _, psi_gyro = self._closed()
        N = self.n_modes
        rows = np.zeros((2, self.n_plant))
        rows[0, 0], rows[0, 1:1 + N] = 1.0, psi_gyro
        off = N + 2
        rows[1, off + 1], rows[1, off + 2:off + 2 + N] = 1.0, psi_gyro
        return rows

    def alpha_row(self) -> np.ndarray:
        """(n,) output row of ``alpha_T - alpha_g`` (eq 15)."""
        N = self.n_modes
        r = np.zeros(self.n_plant)
        r[0], r[1:1 + N] = -1.0, self.a_n
        r[self.index("y'")] = -1.0 / self.condition.velocity
        return r

    def controller(self) -> ct.StateSpace:
        """``delta_c = G_c [K_theta (theta_FB - theta_c) + K_R theta_FB']`` as a
        python-control system, inputs ``theta_fb, theta_fb_rate, theta_c``."""
        c, _ = self._closed()
        G = ct.ss(ct.tf(*[list(v) for v in c.compensation]))
        gains = np.array([[c.attitude_gain, c.rate_gain, -c.attitude_gain]])
        law = ct.ss(np.zeros((0, 0)), np.zeros((0, 3)), np.zeros((1, 0)), gains)
        sys = ct.series(law, G)
        return ct.ss(sys.A, sys.B, sys.C, sys.D, inputs=["theta_fb", "theta_fb_rate",
                                                         "theta_c"],
                     outputs=["delta_c"], name="autopilot")

    def closed_loop(self) -> ct.StateSpace:
        """Closed loop (python-control interconnection), inputs ``alpha_g, theta_c,
        tau_e``; outputs those of :meth:`plant` plus ``delta_c``."""
        P, K = self.plant(), self.controller()
        outs = list(P.output_labels) + ["delta_c"]
        return ct.interconnect([P, K], inplist=["alpha_g", "theta_c", "tau_e"],
                               outlist=outs, inputs=["alpha_g", "theta_c", "tau_e"],
                               outputs=outs, name="closed loop")

    def loop_transfer(self) -> ct.StateSpace:
        """Loop broken at the actuator command: ``L = -delta_c / delta_c_injected``
        (negative-feedback convention: the loop is stable with margins of ``L``)."""
        P = self.plant()
        Pfb = ct.ss(P.A, P.B[:, :1], self.feedback_rows(), np.zeros((2, 1)))
        K = self.controller()
        Kfb = ct.ss(K.A, K.B[:, :2], K.C, K.D[:, :2])
        return -ct.series(Pfb, Kfb)


def engine_of(model: StickModel, gimbal: float, aft: float) -> tuple[float, float, float]:
    """``(x_e, m_e, J_e)`` of the heaviest point mass aft of the gimbal (the engines)."""
    cands = [m for m in model.masses if gimbal < m.x <= aft]
    if not cands:
        raise InputError("gimbal", gimbal, "no point mass (the engines) lies aft of the "
                         "gimbal on the flying stack")
    m = max(cands, key=lambda p: p.mass)
    return float(m.x), float(m.mass), float(m.inertia)


def loop_of(nozzle: str, burning: bool, control: ControlSystem | None) -> tuple[Loop, str]:
    """Closed or open loop for a stage's ``nozzle``, whether it burns and the autopilot
    given, with the one line saying why."""
    if nozzle == "fixed":
        return "open", "fixed nozzle: fin-stabilized, no thrust-vector control (open loop)"
    if not burning:
        return "open", "coasting: no thrust to steer with (open loop, nozzle locked)"
    if control is None:
        return "open", ("gimballed nozzle without [control]: analysed with the nozzle "
                        "locked (open loop)")
    return "closed", "gimballed nozzle with the [control] autopilot (closed loop)"


def flight_model(vehicle: Vehicle, condition: FlightCondition | None = None,
                 control: ControlSystem | None = None, n_modes: int = N_MODES,
                 bending_zeta: float = BENDING_ZETA, slosh_zeta: float = SLOSH_ZETA,
                 stations=()) -> FlightModel:
    """Build the coupled model of ``vehicle`` at ``condition`` (default: the vehicle's
    first ``[[flight_condition]]``) with ``control`` (default: the vehicle's
    ``[control]``, if any): closed loop for a burning gimballed stage with an autopilot,
    open loop otherwise (:func:`loop_of`; the module docstring).

    ``n_modes`` counts the elastic bending-sloshing modes (at least 1: the gust responses
    recover loads from them); ``stations`` are extra mesh nodes for moment recovery.
    """
    checks.integer("n_modes", n_modes, minimum=1)
    condition = vehicle.flight_condition() if condition is None else condition
    control = vehicle.control if control is None else control
    phase = vehicle.phase(condition.time)
    loop, note = loop_of(phase.stage.nozzle, phase.burning, control)
    cfg = vehicle.configuration("flight", condition.time)
    fins = tuple((f.x, f.normal_force_slope) for f in vehicle.fins
                 if f.x <= phase.stage.aft_station)
    return build(cfg.model, phase.thrust, cfg.thrust_station, condition,
                 control if loop == "closed" else None, n_modes, bending_zeta, slosh_zeta,
                 stations, cfg.label, note=note, nozzle=phase.stage.nozzle, fins=fins)


def aero_patterns(model: StickModel, q: float) -> tuple[list[dict], np.ndarray, np.ndarray]:
    """The slender-body running load per unit angle of attack as constant-per-segment
    load patterns: ``(patterns, edges (k, 2), values (k,))``."""
    st = np.asarray(model.stations, float)
    xs = np.concatenate([[st[0]], 0.5 * (st[:-1] + st[1:])])
    mids = 0.5 * (xs[:-1] + xs[1:])
    vals = normal_force_slope(model, mids, q)
    keep = np.flatnonzero(np.abs(vals) > 0)
    edges = np.column_stack([xs[:-1], xs[1:]])[keep]
    pats = [dict(distributed=(np.array(e), np.array([v, v]))) for e, v in
            zip(edges, vals[keep])]
    return pats, edges, vals[keep]


def build(model: StickModel, thrust: float, gimbal: float, condition: FlightCondition,
          control: ControlSystem | None, n_modes: int = N_MODES,
          bending_zeta: float = BENDING_ZETA, slosh_zeta: float = SLOSH_ZETA, stations=(),
          label: str = "", note: str = "", nozzle: str = "gimballed",
          fins: tuple[tuple[float, float], ...] = ()) -> FlightModel:
    """:func:`flight_model` on a given free-free stick model with total ``thrust`` at
    station ``gimbal``: the closed loop with ``control`` (engines a point mass aft of
    ``gimbal``), the open loop with ``control=None`` (``note`` says why). ``fins``:
    ``(station, C_N_alpha x area)`` of each fin set, a concentrated normal force ``q
    C_N_alpha A alpha_T`` added to the slender-body running load.

    ``n_modes=0`` keeps no elastic mode: the rigid airframe, whose poles and margins
    (:func:`loads.flight.stability.stability`) check the rigid-body loop against closed
    forms; the gust responses of :mod:`loads.flight.response` need the modes."""
    checks.integer("n_modes", n_modes, minimum=0)
    checks.ratio("bending_zeta", bending_zeta)
    checks.ratio("slosh_zeta", slosh_zeta)
    checks.non_negative("thrust", thrust)
    check_station(model, "gimbal", gimbal)
    if control is not None and not thrust > 0:
        raise InputError("thrust", thrust, "the closed loop steers with the thrust: it "
                         "needs a burning stage (give control=None for the open loop)")
    engine, x_e = None, float("nan")
    if control is not None:
        check_station(model, "gyro_station", control.gyro_station)
        x_e, m_e, J_e = engine_of(model, gimbal, model.stations[-1])
        engine = EngineSwivel(m_e, x_e - gimbal, J_e, control.engine_damping,
                              control.engine_spring, control.swivel_equation)
    if model.diameter is None:
        raise InputError("aerodynamic data", None, "the stick model has no diameters: the "
                         "running normal force w(x) = 2 q dS/dx needs them")
    pats, edges, vals = aero_patterns(model, condition.dynamic_pressure)
    q = condition.dynamic_pressure
    for i, (x_f, area) in enumerate(fins):
        check_station(model, f"fin {i + 1} x", x_f)
        checks.positive(f"fin {i + 1} normal_force_slope", area)
    fin_x = np.array([x for x, _ in fins], float)
    fin_n = np.array([q * a for _, a in fins], float)
    if not pats and not fins:
        raise InputError("aerodynamic data", "no running normal force",
                         "the vehicle's diameters give w(x) = 0 everywhere and it has no "
                         "[[fin]]")
    # the fins' point forces join the running load's patterns in the one aero column
    pats = pats + [dict(forces=((float(x), float(n)),)) for x, n in zip(fin_x, fin_n)]
    patterns = pats + [dict(forces=((gimbal, 1.0),))]
    extra: tuple[float, ...] = (gimbal, *map(float, fin_x))
    if control is not None and engine is not None:
        patterns += [dict(forces=((x_e, 1.0),)), dict(moments=((x_e, 1.0),))]
        extra += (x_e, control.gyro_station)
    system = modal_system(model, n_modes, patterns, stations=extra + tuple(stations))
    md = system.modes
    if md.n_rigid != 2:
        raise ModelError(f"the flight model must be free-free (found {md.n_rigid} "
                         "rigid-body modes)")
    props = model.mass_properties()
    M, I, cg = props.mass, props.pitch_inertia, props.cg
    # Combine the per-segment aero patterns into one column (all carry alpha_T).
    system = _merge_aero(system, len(pats))
    el = system.elastic
    N_alpha = float(np.sum(vals * (edges[:, 1] - edges[:, 0])) + fin_n.sum())
    if not N_alpha > 0:
        raise ModelError(f"the running normal force sums to {N_alpha:g} per rad: the "
                         "uniform-angle-of-attack model needs a positive total")
    M_alpha = float(np.sum(vals * 0.5 * ((edges[:, 1] - cg) ** 2 - (edges[:, 0] - cg) ** 2))
                    + np.sum(fin_n * (fin_x - cg)))
    node = {s: int(np.argmin(np.abs(md.x - s))) for s in extra}
    phi = md.deflection[:, el]
    psi = md.rotation[:, el]
    omega = md.omega[el]
    kind = md.kind[el]
    zeta = np.array([slosh_zeta if kd == "slosh" else bending_zeta for kd in kind])
    fin_nodes = [node[float(x)] for x in fin_x]
    a_n = np.array([-(_segment_mean(md.x, psi[:, i], edges, vals)
                      + float(np.sum(fin_n * psi[fin_nodes, i]))) / N_alpha
                    if kd == "slosh" else 0.0 for i, kd in enumerate(kind)])
    W = system.modal_force[el]  # (N, 2 or 4): aero, gimbal force, (engine force, couple)
    T = float(thrust)
    air = _airframe(M, I, omega, zeta, np.concatenate([[N_alpha, M_alpha], W[:, 0]]),
                    np.concatenate([[1.0, gimbal - cg], W[:, 1]]), a_n,
                    condition.velocity, T, phi[node[gimbal]], psi[node[gimbal]])
    x_cp = cg + M_alpha / N_alpha
    closed = None
    if control is not None and engine is not None:
        closed = _closed_loop(air, engine, control, T, (M, I, cg), float(gimbal), x_e,
                              (phi[node[x_e]], psi[node[x_e]]), psi[node[gimbal]])
    if closed is None:
        A, B, names = _first_order(air.M, air.K, air.C, air.aero[:, None], len(omega))
    else:
        A, B, names = closed.A, closed.B, closed.names
    return FlightModel(
        label=label, condition=condition, control=control,
        loop="open" if closed is None else "closed",
        note=note or ("open loop" if closed is None else "closed loop"), nozzle=nozzle,
        mass=M, inertia=I, cg=cg, thrust=T, axial_acceleration=T / M,
        gimbal=float(gimbal), engine_x=None if closed is None else x_e, engine=engine,
        normal_force=N_alpha, center_of_pressure=x_cp,
        reference_diameter=float(np.max(model.diameter)),
        mu_alpha=N_alpha * (cg - x_cp) / I,
        mu_c=None if closed is None else closed.mu_c,
        K0=None if closed is None else closed.K0,
        K1=None if closed is None else closed.K1,
        system=system, omega=omega, zeta=zeta, kind=kind, aero_force=W[:, 0].copy(),
        aero_moment=M_alpha, a_n=a_n,
        phi_g=phi[node[gimbal]].copy(), psi_g=psi[node[gimbal]].copy(),
        phi_e=None if closed is None else phi[node[x_e]].copy(),
        psi_e=None if closed is None else psi[node[x_e]].copy(),
        psi_gyro=None if closed is None or control is None
        else psi[node[control.gyro_station]].copy(),
        mass_matrix=air.M if closed is None else closed.M,
        stiffness=air.K if closed is None else closed.K,
        damping=air.C if closed is None else closed.C,
        gust_input=air.aero if closed is None else closed.aero,
        delta_a_input=None if closed is None else closed.b_a,
        torque_input=None if closed is None else closed.b_t,
        A=A, B=B, state_names=names,
    )


@dataclass(frozen=True)
class _Airframe:
    """Second-order matrices of the airframe in ``z = [y, theta, q]``: mass, stiffness,
    damping, the aero force vector per unit ``alpha_T`` and the gimbal-force vector per
    unit lateral force at the nozzle."""

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    aero: np.ndarray
    gimbal: np.ndarray


def _airframe(M: float, I: float, omega: np.ndarray, zeta: np.ndarray, aero: np.ndarray,
              g_vec: np.ndarray, a_n: np.ndarray, V: float, T: float, phi_g: np.ndarray,
              psi_g: np.ndarray) -> _Airframe:
    """Rigid body, modes, aerodynamics (``alpha_T = -theta - y'/V + a_n q``) and the
    follower thrust at the nozzle (``F_g = -T psi_el(x_g)``, the tilted thrust ``-T
    theta`` on the drift, the moment ``T u_e`` of the offset thrust line): every thrust
    term is proportional to ``T``."""
    N = omega.size
    nz = N + 2
    iy, ith, iq = 0, 1, slice(2, 2 + N)
    Mz = np.zeros((nz, nz))
    Mz[iy, iy], Mz[ith, ith] = M, I
    Mz[iq, iq] = np.eye(N)
    Kz = np.zeros((nz, nz))
    Cz = np.zeros((nz, nz))
    Kz[iq, iq] = np.diag(omega**2)
    Cz[iq, iq] = np.diag(2 * zeta * omega)
    e_z = np.zeros(nz)
    e_z[ith], e_z[iq] = -1.0, a_n
    e_v = np.zeros(nz)
    e_v[iy] = -1.0 / V
    Kz -= np.outer(aero, e_z)
    Cz -= np.outer(aero, e_v)
    f_g = np.zeros(nz)            # F_g = -(f_g . z)
    f_g[iq] = T * psi_g
    Kz += np.outer(g_vec, f_g)
    Kz[iy, ith] += T              # tilted thrust: -T theta on the drift
    Kz[ith, iq] -= T * phi_g      # thrust line offset u_e: +T u_e about the CG
    return _Airframe(Mz, Kz, Cz, aero, g_vec)


@dataclass(frozen=True)
class _Closed:
    """The closed loop's additions: second-order matrices with ``delta``, the actuator
    input vectors, the first-order plant, ``mu_c``, ``K0`` and ``K1``."""

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    aero: np.ndarray
    b_a: np.ndarray
    b_t: np.ndarray
    A: np.ndarray
    B: np.ndarray
    names: tuple[str, ...]
    mu_c: float
    K0: float
    K1: float


def _closed_loop(air: _Airframe, engine: EngineSwivel, control: ControlSystem,
                 T: float, props: tuple[float, float, float], gimbal: float, x_e: float,
                 at_engine: tuple[np.ndarray, np.ndarray], psi_g: np.ndarray) -> _Closed:
    """The airframe plus the engine DOF and the actuator states (module docstring);
    ``props = (M, I, x_cg)``, ``at_engine = (phi_n(x_e), psi_n(x_e))``."""
    M, I, cg = props
    Tc = T * control.swivel_fraction
    ell, m_e, J_e = engine.offset, engine.mass, engine.inertia
    c_th = J_e + m_e * ell * (x_e - cg)
    c_n = m_e * ell * at_engine[0] + J_e * at_engine[1]
    Mz, Kz, Cz, aero, b_a, b_t = _with_engine(air, engine, control.actuator, Tc,
                                              np.concatenate([[m_e * ell, c_th], c_n]),
                                              psi_g, T / M)
    A, B, names = _first_order(Mz, Kz, Cz, np.column_stack([aero, b_t]), psi_g.size,
                               control.actuator, b_a)
    return _Closed(Mz, Kz, Cz, aero, b_a, b_t, A, B, names, Tc * (gimbal - cg) / I,
                   m_e * ell / M, c_th / I)


def _with_engine(air: _Airframe, engine: EngineSwivel, acts: Actuator, Tc: float,
                 coupling: np.ndarray, psi_g: np.ndarray, a_x: float):
    """The closed loop's second-order matrices: the airframe's with the engine angle
    ``delta`` appended (inertial coupling ``coupling = [m_e l, c_theta, c_n]``, the
    swiveled thrust ``-T_c delta`` at the gimbal, the actuator and engine springs and
    damping, the axial field on the swivelled engine); returns ``(M, K, C, aero, b_a,
    b_t)``.

    The axial field enters as the Hessian of ``V_delta = m_e l a_x (phi_0 delta +
    delta^2 / 2)``, ``phi_0 = theta + psi_el(x_g)`` (module docstring): the engine row
    (eq 23 only) and the pitch row's entry of its column; the modal rows' entries are
    left out."""
    n0 = air.M.shape[0]
    nz = n0 + 1
    iq, idl = slice(2, n0), nz - 1
    Mz, Kz, Cz = (np.pad(a, ((0, 1), (0, 1))) for a in (air.M, air.K, air.C))
    Mz[:-1, idl] = coupling
    Mz[idl, idl] = engine.gimbal_inertia
    if engine.equation == "eq23":
        Mz[idl, :-1] = Mz[:-1, idl]
    Kz[:-1, idl] += air.gimbal * Tc  # F_g = -T_c delta at the gimbal
    Kz[idl, idl] += acts.stiffness + engine.spring
    Cz[idl, idl] += engine.damping
    pend = engine.mass * engine.offset * a_x
    # the CG shift m_e l delta / M off the thrust line, -m_e l a_x delta on the pitch:
    # an airframe row, kept with eq 22 like the engine's inertia in Mz[:-1, idl]. Its
    # couple on the modes (K_n_delta) waits for the recovery's load (module docstring).
    Kz[1, idl] += pend
    if engine.equation == "eq23":
        Kz[idl, idl] += pend
        Kz[idl, 1] += pend  # the pendulum sees theta: K_delta_theta = K_theta_delta
        Kz[idl, iq] += pend * psi_g
    aero = np.append(air.aero, 0.0)
    b_a = np.zeros(nz)
    b_a[idl] = acts.stiffness
    b_t = np.zeros(nz)
    b_t[idl] = 1.0
    return Mz, Kz, Cz, aero, b_a, b_t


def _merge_aero(system: ModalSystem, k: int) -> ModalSystem:
    """Sum the ``k`` aero segment columns into one (they share the history alpha_T)."""
    f = system.modal_force
    sm, ss = system.static_moment, system.static_shear
    return replace(
        system, patterns=(system.patterns[0],) + system.patterns[k:],
        modal_force=np.column_stack([f[:, :k].sum(axis=1), f[:, k:]]),
        static_moment=np.concatenate([sm[..., :k].sum(axis=-1, keepdims=True),
                                      sm[..., k:]], axis=-1),
        static_shear=np.concatenate([ss[..., :k].sum(axis=-1, keepdims=True),
                                     ss[..., k:]], axis=-1),
    )


def _segment_mean(x: np.ndarray, f: np.ndarray, edges: np.ndarray, vals: np.ndarray
                  ) -> float:
    """``sum_k vals_k int_{edge_k} f dx`` with ``f`` linear between the nodes ``x``
    (the edges are mesh nodes, so trapezoids on the nodes inside are exact)."""
    total = 0.0
    for (a, b), v in zip(edges, vals):
        inside = (x >= a - 1e-9) & (x <= b + 1e-9)
        total += v * float(trapezoid(f[inside], x[inside]))
    return total


def _first_order(Mz: np.ndarray, Kz: np.ndarray, Cz: np.ndarray, forces: np.ndarray,
                 N: int, acts: Actuator | None = None, b_a: np.ndarray | None = None
                 ) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """First-order plant of ``M z'' + C z' + K z = forces u`` (``forces`` (nz, k): the
    inputs acting on ``z``, ``alpha_g`` first), with the actuator's states and its
    command ``delta_c`` as the first input when ``acts`` is given (``b_a`` the force
    per unit ``delta_a``). States ``[theta, q, (delta), y', theta', q', (delta',
    delta_a, w)]``: the drift ``y`` itself is dropped (nothing depends on it)."""
    nz = Mz.shape[0]
    Minv = np.linalg.inv(Mz)
    keep = np.arange(1, nz)  # z without y
    if np.any(Kz[:, 0] != 0):
        raise ModelError("internal: the drift y must not carry stiffness")
    n_servo = 0 if acts is None else 1 + int(acts.valve_delay > 0)
    n = (nz - 1) + nz + n_servo
    off = 0 if acts is None else 1  # delta_c comes first
    A = np.zeros((n, n))
    B = np.zeros((n, off + forces.shape[1]))
    pz, pv = slice(0, nz - 1), slice(nz - 1, 2 * nz - 1)
    A[pz, nz - 1 + 1:2 * nz - 1] = np.eye(nz - 1)
    A[pv, pz] = -(Minv @ Kz)[:, keep]
    A[pv, pv] = -Minv @ Cz
    for j in range(forces.shape[1]):
        B[pv, off + j] = Minv @ forces[:, j]
    q = [f"q{i + 1}" for i in range(N)]
    z = ["y", "theta"] + q + (["delta"] if acts is not None else [])
    names = z[1:] + [s + "'" for s in z]
    if acts is None or b_a is None:
        return A, B, tuple(names)
    ia = 2 * nz - 1
    A[pv, ia] = Minv @ b_a
    c = acts.compressibility
    i_ddelta = nz - 1 + nz - 1   # delta' in the velocity block
    A[ia, i_ddelta] = c / (1 + c)
    if acts.valve_delay > 0:
        iw = ia + 1
        A[ia, iw] = 1.0 / (1 + c)
        A[iw, ia] = -acts.loop_gain / acts.valve_delay
        A[iw, iw] = -1.0 / acts.valve_delay
        B[iw, 0] = acts.loop_gain / acts.valve_delay
    else:
        A[ia, ia] = -acts.loop_gain / (1 + c)
        B[ia, 0] = acts.loop_gain / (1 + c)
    names += ["delta_a"] + (["w"] if acts.valve_delay > 0 else [])
    return A, B, tuple(names)

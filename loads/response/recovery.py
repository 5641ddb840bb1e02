r"""Section loads of a lateral transient from its modes: mode displacement and mode
acceleration (seed 001 sec. 3.6).

The applied loads are a sum of spatial patterns times time histories,
``F(x, t) = sum_k P_k(x) g_k(t)``. Each elastic mode obeys
``q'' + 2 zeta w q' + w^2 q = p(t)``, ``p = Y^T F`` (mass-normalized modes).

*Mode displacement* (seed eq 25) sums the modal section loads weighted by the modal
coordinates, ``M(x, t) = sum_n m_n(x) q_n(t)``. Under a concentrated load it converges
slowly: the quasi-static part of the response is spread over all modes.

*Mode acceleration* (seed eq 24, with its damping term) replaces
``q = (p - q'' - 2 zeta w q') / w^2``:

.. math::  M(x, t) = M_s(x, t) - \sum_n m_n(x) \frac{q_n'' + 2 \zeta_n w_n q_n'}{w_n^2},

where ``M_s = sum_k M_{s,k}(x) g_k(t)`` is the pseudostatic moment of the applied loads
balanced by rigid-body inertia (the inertia-relief static solution of a free vehicle,
the plain static solution of a supported one). It is the mode-displacement sum plus the
static correction of the truncated modes, ``M_s - sum_kept m_n p_n / w_n^2``; with every
mode kept the two are equal to the direct (full-model) solution.

The modal loads ``m_n`` and the pseudostatic ``M_s`` are both element-end forces in
equilibrium (``k d + m a - f``), on one mesh: :func:`modal_system` builds both from the
same load patterns and checks that the meshes agree. With every mode kept, mode
acceleration equals ``k x + m a* - f`` with ``a* = M^-1 (F - K x)``: the element's own
inertia correction sees the elastic and applied forces but not the modal damping force
``C x'``, which acts on no particular section (it is a fit of the whole structure's
dissipation). The difference from using the true acceleration is the element's share
``m_el (M^-1 C x')_el``, of order the element length times the damping; :func:`direct`
recovers its loads the same way so that the two solutions are comparable.

Rigid-body coordinates carry no section loads of their own: their inertia enters through
``M_s`` (mode acceleration) or through the elastic modes' quasi-static response (mode
displacement). Follower-thrust modes, whose rigid-body pair is coupled, are refused.

Peaks between samples
---------------------
Both recoveries are linear in the elastic state ``[q, q']`` and the load histories
``g``: with ``q'' = p - 2 zeta w q' - w^2 q`` (the equation of motion),
``(q'' + 2 zeta w q') / w^2 = p / w^2 - q``, so mode acceleration is
``M = sum m_n q_n + (M_s - sum m_n f_n / w_n^2) g`` (``f_n`` the modal force per unit
history) and mode displacement ``sum m_n q_n``. The modal solution is exact between
samples for histories linear between them, so :meth:`TransientLoads.peak_moment` reports
the true peak of that continuous moment (:mod:`fem.peaks`), not the largest sample
(which misses a crest by up to ``1 - cos(pi / 20)`` = 1.2 % at 20 samples per period).
A direct (Newmark) solution has no such description: its peaks are the samples'.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from beams.assembly import Assembled, assemble_model
from beams.axial import axial_condition
from beams.conventions import node_section, section_loads
from beams.loading import LateralLoads, checked, load_vectors
from beams.model import StickModel
from beams.modes import Modes
from fem import newmark, solve_modal, surviving_rigid_modes
from fem.compare import dataclass_eq
from fem.errors import InputError, ModelError
from fem.peaks import (
    Extremes,
    FirstOrderHold,
    HeldHistory,
    OutputMap,
    combine,
    sampled_extremes,
)
from fem.transient import uniform_step

METHODS = ("mode_acceleration", "mode_displacement")


@dataclass(frozen=True)
class LoadCase:
    """Applied lateral loads ``F(x, t) = sum_k patterns[k](x) histories[k, j]`` at
    ``t_j = j dt`` (linear between the samples).

    Attributes
    ----------
    patterns : spatial load patterns (N, N m, N/m per unit of the history)
    histories : (n_patterns, n_steps) dimensionless multipliers
    dt : sample spacing (s)
    """

    patterns: tuple[LateralLoads, ...]
    histories: np.ndarray
    dt: float

    @property
    def t(self) -> np.ndarray:
        return np.arange(self.histories.shape[1]) * self.dt

    def stations(self) -> tuple[float, ...]:
        """Every station the patterns need a node at."""
        return tuple(x for p in self.patterns for x in p.stations())


def load_case(model: StickModel, patterns, histories, t) -> LoadCase:
    """A checked :class:`LoadCase`: ``patterns`` are :class:`LateralLoads` or dicts of
    ``forces``, ``moments``, ``distributed``; ``histories`` (n_patterns, n_steps) or,
    for one pattern, (n_steps,), sampled at the uniform, increasing times ``t`` (s;
    the response is reported from ``t[0]`` as time zero)."""
    pats = tuple(p if isinstance(p, LateralLoads) else checked(model, **p) for p in patterns)
    g = np.asarray(histories, float)
    if g.ndim == 1:
        g = g[None, :]
    if g.ndim != 2 or g.shape[0] != len(pats) or g.shape[1] < 2:
        raise InputError("histories", g.shape,
                         f"must have shape ({len(pats)} patterns, n_steps >= 2)")
    if not np.all(np.isfinite(g)):
        raise InputError("histories", "non-finite entries", "must be finite")
    times = np.asarray(t, float)
    if times.shape != (g.shape[1],):
        raise InputError("t", times.shape, f"must have one time per sample ({g.shape[1]},)")
    return LoadCase(pats, g, uniform_step(times))


@dataclass(frozen=True)
class ModalSystem:
    """Modes of a model with, for each load pattern, its modal forces and its
    pseudostatic section loads, all on the modes' mesh.

    Attributes
    ----------
    modes : the modes (rigid-body modes first)
    model : the stick model they belong to
    modal_force : (n_modes, n_patterns) ``Y^T F_k`` per unit history
    static_moment, static_shear : (n_elements, 2, n_patterns) pseudostatic section loads
        of each pattern (inertia relief if the model is free)
    axial_acceleration, thrust_station : the axial condition of modes and statics
    assembled : the model assembled on the modes' mesh (no axial load), for projections
        and the direct check
    """

    modes: Modes
    model: StickModel
    patterns: tuple[LateralLoads, ...]
    modal_force: np.ndarray
    static_moment: np.ndarray
    static_shear: np.ndarray
    assembled: Assembled
    axial_acceleration: float = 0.0
    thrust_station: float | None = None

    # ==: by value, arrays included (the generated one raises on arrays)
    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        return (f"ModalSystem({self.modes.n} modes ({self.modes.n_rigid} rigid), "
                f"{len(self.patterns)} load patterns, {self.modes.x.size} nodes; "
                f"axial acceleration {self.axial_acceleration:g})")

    @property
    def elastic(self) -> slice:
        return slice(self.modes.n_rigid, self.modes.n)


def modal_system(model: StickModel, n_modes: int, patterns, axial_acceleration: float = 0.0,
                 thrust_station: float | None = None, stations=()) -> ModalSystem:
    """Solve ``n_modes`` modes (rigid included) and the pseudostatic response of each
    pattern on one mesh (nodes at every load station and at ``stations``)."""
    pats = tuple(p if isinstance(p, LateralLoads) else checked(model, **p) for p in patterns)
    extra = tuple(x for p in pats for x in p.stations()) + tuple(stations)
    modes = model.modes(n_modes, axial_acceleration, thrust_station, stations=extra)
    if modes.follower:
        raise ModelError("follower-thrust modes couple the rigid-body pair: the uncoupled "
                         "modal transient does not apply; solve the modes without the "
                         "axial load (seed 001 sec. 5.2 drops it) or use a direct solution")
    asm = assemble_model(model, extra + ((thrust_station,) if thrust_station is not None
                                         else ()))
    _same_mesh(modes.x, asm.mesh.x, "assembled model")
    p = np.empty((modes.n, len(pats)))
    sm, ss = [], []
    for k, pat in enumerate(pats):
        F, _ = load_vectors(asm, pat)
        p[:, k] = modes.left_vectors.T @ F
        st = model.static(pat.forces, pat.moments, pat.distributed, axial_acceleration,
                          thrust_station, stations=extra)
        _same_mesh(modes.x, st.x, "static solution")
        sm.append(st.moment)
        ss.append(st.shear)
    shape = modes.moment.shape[:2] + (0,)
    return ModalSystem(
        modes=modes, model=model, patterns=pats, modal_force=p,
        static_moment=np.stack(sm, axis=-1) if sm else np.zeros(shape),
        static_shear=np.stack(ss, axis=-1) if ss else np.zeros(shape), assembled=asm,
        axial_acceleration=float(axial_acceleration), thrust_station=thrust_station,
    )


def _same_mesh(a: np.ndarray, b: np.ndarray, what: str) -> None:
    if a.shape != b.shape or not np.allclose(a, b, rtol=0, atol=1e-9 * (a[-1] - a[0])):
        raise ModelError(f"the {what} and the modes were meshed differently "
                         f"({len(b)} vs {len(a)} nodes): pass the same stations to both")


@dataclass(frozen=True, eq=False)
class LoadPiece:
    """The section loads of a stretch of a transient at every time, not only at the
    samples: the exact modal solution (elastic state ``[q, q']``, load histories as
    inputs) and the linear maps from it to the moment and the shear (each with leading
    shape (n_elements, 2)). A transient whose modes change (a sequential release) has
    one piece per phase."""

    history: HeldHistory
    moment: OutputMap
    shear: OutputMap


@dataclass(frozen=True)
class TransientLoads:
    """Section loads of a transient at every element end.

    Attributes
    ----------
    t : (n_steps,) s
    element_x : (n_elements, 2) stations of element ends
    moment, shear : (n_elements, 2, n_steps) N m and N, the sign conventions of
        ``Modes.moment_convention`` / ``shear_convention``
    method : ``"mode_acceleration"``, ``"mode_displacement"`` or ``"direct"``
    n_modes : elastic modes summed (0 for a direct solution)
    exact : the loads between samples (see :class:`LoadPiece`), covering ``t[0]`` to
        ``t[-1]``; empty for a direct solution, whose extremes are then the samples'
    """

    t: np.ndarray
    element_x: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    method: str
    n_modes: int
    exact: tuple[LoadPiece, ...] = ()

    def moment_extremes(self) -> Extremes:
        """(n_elements, 2) largest and smallest moment over ``[t[0], t[-1]]`` and when:
        between samples, exactly, when the loads have an exact description."""
        if not self.exact:
            return sampled_extremes(self.moment, self.t)
        return combine([p.history.extremes(p.moment) for p in self.exact])

    def shear_extremes(self) -> Extremes:
        """As :meth:`moment_extremes`, for the shear."""
        if not self.exact:
            return sampled_extremes(self.shear, self.t)
        return combine([p.history.extremes(p.shear) for p in self.exact])

    def section_loads_at(self, times) -> tuple[np.ndarray, np.ndarray]:
        """Moment and shear (n_elements, 2), each section at its own time (``times``:
        (n_elements, 2), or one time for all; within ``[t[0], t[-1]]``), e.g. the shear
        when the moment of the section peaks: exact between samples (a time on a phase
        boundary takes the later phase), linear between them for a direct solution."""
        tau = np.broadcast_to(np.asarray(times, float), self.moment.shape[:2])
        if not self.exact:
            def between(h: np.ndarray) -> np.ndarray:
                flat = h.reshape(-1, h.shape[-1])
                return np.array([np.interp(s, self.t, row) for s, row in
                                 zip(tau.reshape(-1), flat)]).reshape(tau.shape)
            return between(self.moment), between(self.shear)
        moment, shear = np.empty(tau.shape), np.empty(tau.shape)
        for p in self.exact:
            h = p.history
            inside = (tau >= h.t0) if p is not self.exact[0] else np.ones(tau.shape, bool)
            s = np.clip(tau, h.t0, h.t_end)
            moment = np.where(inside, h.at(p.moment, s), moment)
            shear = np.where(inside, h.at(p.shear, s), shear)
        return moment, shear

    def peak_moment(self) -> np.ndarray:
        """(n_elements, 2) largest |M| over time (true peak: :meth:`moment_extremes`)."""
        return self.moment_extremes().peak

    def peak_shear(self) -> np.ndarray:
        """(n_elements, 2) largest |V| over time (true peak: :meth:`shear_extremes`)."""
        return self.shear_extremes().peak

    def moment_at(self, station: float) -> np.ndarray:
        """Moment history (n_steps,) on the section just aft of node ``station``."""
        e, end = _element_end(self.element_x, station)
        return self.moment[e, end]

    def shear_at(self, station: float) -> np.ndarray:
        e, end = _element_end(self.element_x, station)
        return self.shear[e, end]


def _element_end(element_x: np.ndarray, station: float) -> tuple[int, int]:
    return node_section(element_x, station,
                        hint=" (add it with stations=... when building the modal system)")


@dataclass(frozen=True)
class ModalHistory:
    """Elastic modal coordinates of a transient (rigid-body modes left out).

    q, qd, qdd : (n_elastic, n_steps); zeta : (n_elastic,) damping ratios used
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    zeta: np.ndarray


def _check_case(system: ModalSystem, case: LoadCase) -> None:
    if len(case.patterns) != len(system.patterns):
        raise InputError("case", len(case.patterns),
                         f"must have the system's {len(system.patterns)} patterns")


def integrate(system: ModalSystem, case: LoadCase, zeta, q0=None, v0=None) -> ModalHistory:
    """Exact modal transient of the elastic modes (first-order hold on the load
    histories, :func:`fem.solve_modal`). ``zeta``: a ratio or one per elastic mode;
    ``q0``, ``v0``: initial elastic modal coordinates (default rest)."""
    _check_case(system, case)
    el = system.elastic
    n_el = el.stop - el.start
    z = np.broadcast_to(np.asarray(zeta, float), (n_el,)).copy()
    force = system.modal_force[el] @ case.histories
    res = solve_modal(system.modes.omega[el], z, force, case.dt, q0, v0)
    return ModalHistory(t=res.t, q=res.q, qd=res.qd, qdd=res.qdd, zeta=z)


def recover(system: ModalSystem, case: LoadCase, history: ModalHistory,
            method: str = "mode_acceleration", n_modes: int | None = None) -> TransientLoads:
    """Section loads from the first ``n_modes`` elastic modes (default: all solved)."""
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {METHODS}")
    md = system.modes
    el = system.elastic
    n_avail = el.stop - el.start
    n = n_avail if n_modes is None else int(n_modes)
    if not 0 <= n <= n_avail:
        raise InputError("n_modes", n_modes, f"must lie in [0, {n_avail}] elastic modes")
    keep = slice(el.start, el.start + n)
    m_n, v_n = md.moment[:, :, keep], md.shear[:, :, keep]
    if method == "mode_displacement":
        c = history.q[:n]
        moment, shear = m_n @ c, v_n @ c
    else:
        c = acceleration_terms(system, history, n)
        m_s, v_s = pseudostatic(system, case)
        moment, shear = m_s - m_n @ c, v_s - v_n @ c
    piece = LoadPiece(held_history(system, case, history), *load_maps(system, n, method))
    return TransientLoads(t=history.t, element_x=md.element_x, moment=moment, shear=shear,
                          method=method, n_modes=n, exact=(piece,))


def held_history(system: ModalSystem, case: LoadCase, history: ModalHistory) -> HeldHistory:
    """The elastic modal solution of ``case`` at every time (:mod:`fem.peaks`): state
    ``[q, q']`` of the elastic modes, inputs the case's load histories (linear between
    samples), as :func:`integrate` solved it."""
    _check_case(system, case)
    el = system.elastic
    held = FirstOrderHold.modal(system.modes.omega[el], history.zeta,
                                system.modal_force[el], case.dt)
    return HeldHistory(held, np.vstack([history.q, history.qd]), case.histories,
                       float(history.t[0]))


def load_maps(system: ModalSystem, n_modes: int | None = None,
              method: str = "mode_acceleration") -> tuple[OutputMap, OutputMap]:
    """Moment and shear (leading shape (n_elements, 2)) as linear maps of the state
    ``[q, q']`` of :func:`held_history` and the load histories, with the first
    ``n_modes`` elastic modes (all by default); see "Peaks between samples" in the
    module docstring."""
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {METHODS}")
    md, el = system.modes, system.elastic
    n_el = el.stop - el.start
    n = n_el if n_modes is None else int(n_modes)
    if not 0 <= n <= n_el:
        raise InputError("n_modes", n_modes, f"must lie in [0, {n_el}] elastic modes")
    keep = np.arange(n_el) < n
    w2 = system.modes.omega[el] ** 2
    out = []
    for modal, static in ((md.moment[:, :, el], system.static_moment),
                          (md.shear[:, :, el], system.static_shear)):
        kept = modal * keep
        C = np.concatenate([kept, np.zeros_like(kept)], axis=-1)
        if method == "mode_displacement":
            out.append(OutputMap(C))
        else:
            out.append(OutputMap(C, static - kept @ (system.modal_force[el] / w2[:, None])))
    return out[0], out[1]



def acceleration_terms(system: ModalSystem, history: ModalHistory,
                       n: int | None = None) -> np.ndarray:
    """``(q'' + 2 zeta w q') / w^2`` of the first ``n`` elastic modes (all by default),
    (n, n_steps): what mode acceleration subtracts, weighted by the modal loads, from the
    pseudostatic loads (seed eq 24)."""
    el = system.elastic
    n = el.stop - el.start if n is None else n
    w = system.modes.omega[el][:n, None]
    return (history.qdd[:n] + 2 * history.zeta[:n, None] * w * history.qd[:n]) / w**2


def pseudostatic(system: ModalSystem, case: LoadCase) -> tuple[np.ndarray, np.ndarray]:
    """Pseudostatic moment and shear histories, (n_elements, 2, n_steps) each."""
    return system.static_moment @ case.histories, system.static_shear @ case.histories


def direct(system: ModalSystem, case: LoadCase, zeta, x0=None, v0=None) -> TransientLoads:
    """The same transient by direct integration of the whole model (:func:`fem.newmark`,
    average acceleration), for checking the modal solution.

    Damping is the modal damping of the system's elastic modes,
    ``C = M Phi diag(2 zeta w) Phi^T M`` (modes not solved stay undamped), so that the
    two solutions model the same structure. Section loads are the element-end forces
    ``k d + m a - f`` in equilibrium, as the modal loads are. ``x0``, ``v0``: initial DOF
    vectors (default rest). Newmark's period error ``(w dt)^2 / 12`` sets the step.
    """
    _check_case(system, case)
    md, model, asm = system.modes, system.model, system.assembled
    K = asm.stiffness + asm.supports.ground_stiffness(asm.n_dof)
    k_el = asm.k_element
    if system.axial_acceleration != 0.0:
        n_rigid = surviving_rigid_modes(asm.rigid_body, asm.supports).shape[1]
        axial = axial_condition(model, asm, system.axial_acceleration, system.thrust_station,
                                n_rigid)
        K, k_el = K + axial.stiffness, k_el + axial.k_element
    el = system.elastic
    z = np.broadcast_to(np.asarray(zeta, float), (el.stop - el.start,))
    MX = asm.mass @ md.vectors[:, el]
    C = (MX * (2 * z * md.omega[el])) @ MX.T
    free = asm.supports.free_dofs(asm.n_dof)
    loads = [load_vectors(asm, p) for p in case.patterns]
    F = np.asarray(sum(f[:, None] * g for (f, _), g in zip(loads, case.histories)), float)
    x_0 = np.zeros(asm.n_dof) if x0 is None else np.asarray(x0, float)
    v_0 = np.zeros(asm.n_dof) if v0 is None else np.asarray(v0, float)
    sub = np.ix_(free, free)
    res = newmark(asm.mass.toarray()[sub], C[sub], K.toarray()[sub], F[free], case.dt,
                  x_0[free], v_0[free])
    X = np.zeros((asm.n_dof, res.x.shape[1]))
    A = np.zeros_like(X)
    # a* = a + M^-1 C v: the acceleration of the elastic and applied forces alone (see
    # the module notes), as mode acceleration recovers it.
    Mff = asm.mass.toarray()[sub]
    X[free], A[free] = res.x, res.xdd + np.linalg.solve(Mff, C[sub] @ res.xd)
    f_el = sum(fe[:, :, None] * g for (_, fe), g in zip(loads, case.histories))
    d, dd = X[asm.mesh.element_dofs], A[asm.mesh.element_dofs]   # (n_el, 4, T)
    end = (np.einsum("eij,ejt->eit", k_el, d) + np.einsum("eij,ejt->eit", asm.m_element, dd)
           - f_el)
    moment, shear = section_loads(end)
    return TransientLoads(t=res.t, element_x=md.element_x, moment=moment, shear=shear,
                          method="direct", n_modes=0)

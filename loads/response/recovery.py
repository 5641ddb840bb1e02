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
displacement). Under a follower thrust one does (below).

Follower thrust: the non-symmetric case
---------------------------------------
A follower thrust makes ``K`` non-symmetric (:mod:`beams.axial`): right vectors ``X``,
``K X = M X S``; left vectors ``Y``, ``Y^T M X = I``; so ``Y^T K X = S =
blockdiag(A, Lambda)``. ``Lambda`` is diagonal on the elastic block; ``A`` (2 x 2, the
rigid pair) is strictly upper triangular, rotation driving translation (the tilted
thrust pushes sideways): defective, at zero frequency. The off-diagonal blocks vanish:
``G = Y_r^T M X_e`` obeys ``A G = G Lambda``, whose only solution is ``G = 0`` (``A``
nilpotent, ``Lambda > 0``); ``Y_e^T M X_r = 0`` alike. With ``x = X q`` and the damping
``C = M X_e diag(2 zeta w) Y_e^T M`` (``Y^T C X = blockdiag(0, diag(2 zeta w))``: what
:func:`direct` uses, so that both model one structure) the modal equations are

.. math::  q_r'' + A q_r = Y_r^T F, \qquad q_e'' + 2 \zeta w q_e' + w^2 q_e = Y_e^T F:

the elastic modes stay uncoupled, and the rigid coordinates do not drive them; the
rigid pair is integrated exactly as one block (:class:`fem.transient.CoupledModalTransient`
with ``coupling=A``). They do carry section loads now: a rigid rotation ``theta`` tilts
the axial load, ``P theta`` of lateral force in fixed axes (the shear convention of
:mod:`beams.conventions`), so the rigid modes' loads ``m_r q_r`` (shear; their moment is
round-off) join both recoveries.

The pseudostatic part follows from the identity with every mode kept: ``M^-1 = X Y^T``,
so the exact loads are ``k x + m a* - f = m q + m_el X Y^T F - f`` (``m = k X - m_el X
S`` the modal loads). Putting the elastic equations in for ``q_e`` leaves mode
acceleration with ``M_s = k x_s + m_el X_r alpha - f``, ``x_s = X_e Lambda^-1 Y_e^T F``,
``alpha = Y_r^T F``. This solves ``K x_s + M X_r alpha = F``, the balance of
:meth:`StickModel.static`'s inertia relief, but with the *left* mean axes
``Y_r^T M x_s = 0`` where the static solution ``x_b`` has ``X_r^T M x_b = 0`` (the right
elastic vectors are not M-orthogonal to the rigid ones here). They differ by a rigid
motion, ``x_s = x_b - X_r beta`` with ``beta = Y_r^T M x_b`` (and ``alpha = alpha_b +
A beta``), so :func:`modal_system` subtracts ``m_r beta`` from the static solution's
loads. For a symmetric ``K``, ``beta = 0``: the supported and thrust-free cases are
unchanged.

Peaks between samples
---------------------
Both recoveries are linear in the elastic state ``[q, q']`` and the load histories
``g``: with ``q'' = p - 2 zeta w q' - w^2 q`` (the equation of motion),
``(q'' + 2 zeta w q') / w^2 = p / w^2 - q``, so mode acceleration is
``M = sum m_n q_n + (M_s - sum m_n f_n / w_n^2) g`` (``f_n`` the modal force per unit
history) and mode displacement ``sum m_n q_n``. Under a follower thrust the state is
``[q_r, q_e, q_r', q_e']``, with the rigid pair's ``A`` in the state matrix and its
loads ``m_r q_r`` in both maps. The modal solution is exact between
samples for histories linear between them, so :meth:`TransientLoads.peak_moment` reports
the true peak of that continuous moment (:mod:`fem.peaks`), not the largest sample
(which misses a crest by up to ``1 - cos(pi / 20)`` = 1.2 % at 20 samples per period).
A direct (Newmark) solution has no such description: its peaks are the samples'.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import sparse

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
from fem.transient import CoupledModalTransient, uniform_step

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
    rigid_coupling : (n_rigid, n_rigid) ``A = Y_r^T K X_r`` (1/s^2), the modal stiffness
        of the rigid-body pair under a follower thrust (rotation drives translation);
        empty when the modes are not follower modes (rigid coordinates not integrated)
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
    rigid_coupling: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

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
    """Solve the modes (the rigid-body ones and ``n_modes`` elastic ones, as
    :meth:`StickModel.modes` counts them; ``modes.n``, ``modes.n_rigid`` and
    :attr:`ModalSystem.elastic` give the counts) and the
    pseudostatic response of each pattern on one mesh (nodes at every load station and
    at ``stations``).

    A free model under axial acceleration (``thrust_station`` the gimbal) has follower
    modes: the modal forces are then taken with the left vectors, the static loads are
    moved to the left mean axes and the rigid pair's coupling ``A`` is kept (module
    docstring, "Follower thrust")."""
    pats = tuple(p if isinstance(p, LateralLoads) else checked(model, **p) for p in patterns)
    extra = tuple(x for p in pats for x in p.stations()) + tuple(stations)
    modes = model.modes(n_modes, axial_acceleration, thrust_station, stations=extra)
    asm = assemble_model(model, extra + ((thrust_station,) if thrust_station is not None
                                         else ()))
    _same_mesh(modes.x, asm.mesh.x, "assembled model")
    r = modes.n_rigid
    coupling = np.zeros((0, 0))
    if modes.follower:
        K, _ = _stiffness(model, asm, float(axial_acceleration), thrust_station)
        # the diagonal and lower entries are round-off (zero in exact arithmetic: the
        # pair stays at zero frequency, translation drives nothing), dropped as
        # fem.eigen drops them for the left vectors
        coupling = np.triu(modes.left_vectors[:, :r].T @ (K @ modes.vectors[:, :r]), 1)
    p = np.empty((modes.n, len(pats)))
    sm, ss = [], []
    for k, pat in enumerate(pats):
        F, _ = load_vectors(asm, pat)
        p[:, k] = modes.left_vectors.T @ F
        st = model.static(pat.forces, pat.moments, pat.distributed, axial_acceleration,
                          thrust_station, stations=extra)
        _same_mesh(modes.x, st.x, "static solution")
        moment, shear = st.moment, st.shear
        if modes.follower:
            # x_s = x_b - X_r beta: the left mean axes of mode acceleration
            beta = modes.left_vectors[:, :r].T @ (asm.mass @ st.vector)
            moment = moment - modes.moment[:, :, :r] @ beta
            shear = shear - modes.shear[:, :, :r] @ beta
        sm.append(moment)
        ss.append(shear)
    shape = modes.moment.shape[:2] + (0,)
    return ModalSystem(
        modes=modes, model=model, patterns=pats, modal_force=p,
        static_moment=np.stack(sm, axis=-1) if sm else np.zeros(shape),
        static_shear=np.stack(ss, axis=-1) if ss else np.zeros(shape), assembled=asm,
        axial_acceleration=float(axial_acceleration), thrust_station=thrust_station,
        rigid_coupling=coupling,
    )


def _stiffness(model: StickModel, asm: Assembled, a: float, thrust_station: float | None
               ) -> tuple[sparse.csr_array, np.ndarray]:
    """The stiffness (supports and axial load included; non-symmetric under a follower
    thrust) and the element stiffnesses for load recovery."""
    K = asm.stiffness + asm.supports.ground_stiffness(asm.n_dof)
    k_el = asm.k_element
    if a != 0.0:
        n_rigid = surviving_rigid_modes(asm.rigid_body, asm.supports).shape[1]
        axial = axial_condition(model, asm, a, thrust_station, n_rigid)
        K, k_el = K + axial.stiffness, k_el + axial.k_element
    return sparse.csr_array(K), k_el


# Y^T M X = I holds to ~1e-13 for solved modes (fem.eigen); left vectors that are
# missing (the right ones in their place) or from another solution miss it by O(1).
_BIORTHOGONALITY_TOL = 1e-6


def _check_follower(system: ModalSystem) -> None:
    """A follower system's left vectors and rigid coupling, as modal_system makes them."""
    md, asm = system.modes, system.assembled
    _same_mesh(md.x, asm.mesh.x, "assembled model")
    Y = np.asarray(md.left_vectors)
    if Y.shape != md.vectors.shape:
        raise InputError("modes.left_vectors", Y.shape,
                         f"must match the right vectors {md.vectors.shape} (follower modes)")
    error = float(np.abs(Y.T @ (asm.mass @ md.vectors) - np.eye(md.n)).max())
    if not error <= _BIORTHOGONALITY_TOL:
        raise InputError("modes.left_vectors", f"max |Y^T M X - I| = {error:.3g}",
                         "must be biorthonormal to the right vectors (follower modes "
                         "need their own left vectors)")
    r = md.n_rigid
    if system.rigid_coupling.shape != (r, r):
        raise InputError("rigid_coupling", system.rigid_coupling.shape,
                         f"must be ({r}, {r}) for follower modes: build the system with "
                         "modal_system")


def _same_mesh(a: np.ndarray, b: np.ndarray, what: str) -> None:
    if a.shape != b.shape or not np.allclose(a, b, rtol=0, atol=1e-9 * (a[-1] - a[0])):
        raise ModelError(f"the {what} and the modes were meshed differently "
                         f"({len(b)} vs {len(a)} nodes): pass the same stations to both")


@dataclass(frozen=True, eq=False)
class LoadPiece:
    """The section loads of a stretch of a transient at every time, not only at the
    samples: the exact modal solution (elastic state ``[q, q']``; ``[q_r, q_e, q_r',
    q_e']`` with the rigid pair under a follower thrust; load histories as inputs) and
    the linear maps from it to the moment and the shear (each with leading shape
    (n_elements, 2)). A transient whose modes change (a sequential release) has one
    piece per phase."""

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
    """Modal coordinates of a transient: the elastic ones, and the rigid-body ones where
    they carry section loads (follower thrust).

    q, qd, qdd : (n_elastic, n_steps); zeta : (n_elastic,) damping ratios used
    q_rigid, qd_rigid, qdd_rigid : (n_rigid, n_steps) the rigid-body pair under a
        follower thrust; None otherwise (left out: they carry no section loads)
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    zeta: np.ndarray
    q_rigid: np.ndarray | None = None
    qd_rigid: np.ndarray | None = None
    qdd_rigid: np.ndarray | None = None


def _check_case(system: ModalSystem, case: LoadCase) -> None:
    if len(case.patterns) != len(system.patterns):
        raise InputError("case", len(case.patterns),
                         f"must have the system's {len(system.patterns)} patterns")


def integrate(system: ModalSystem, case: LoadCase, zeta, q0=None, v0=None) -> ModalHistory:
    """Exact modal transient of the elastic modes (first-order hold on the load
    histories, :func:`fem.solve_modal`). ``zeta``: a ratio or one per elastic mode;
    ``q0``, ``v0``: initial elastic modal coordinates (default rest). Under a follower
    thrust the rigid-body pair, coupled by ``A``, is integrated too, from rest and
    undamped, as one exact block."""
    _check_case(system, case)
    if system.modes.follower:
        _check_follower(system)
    el = system.elastic
    n_el = el.stop - el.start
    z = np.broadcast_to(np.asarray(zeta, float), (n_el,)).copy()
    force = system.modal_force[el] @ case.histories
    res = solve_modal(system.modes.omega[el], z, force, case.dt, q0, v0)
    if not system.modes.follower:
        return ModalHistory(t=res.t, q=res.q, qd=res.qd, qdd=res.qdd, zeta=z)
    r = system.modes.n_rigid
    rigid = CoupledModalTransient(np.zeros(r), np.zeros((r, r)), case.dt,
                                  coupling=system.rigid_coupling
                                  ).solve(system.modal_force[:r] @ case.histories)
    return ModalHistory(t=res.t, q=res.q, qd=res.qd, qdd=res.qdd, zeta=z,
                        q_rigid=rigid.q, qd_rigid=rigid.qd, qdd_rigid=rigid.qdd)


def _rigid_history(system: ModalSystem, history: ModalHistory) -> tuple[np.ndarray, np.ndarray]:
    """``q_r``, ``q_r'`` of a follower system's history, checked."""
    r, n_t = system.modes.n_rigid, history.q.shape[1]
    q, qd = history.q_rigid, history.qd_rigid
    if q is None or qd is None or np.shape(q) != (r, n_t) or np.shape(qd) != (r, n_t):
        raise InputError("history.q_rigid", None if q is None else np.shape(q),
                         f"must be ({r}, {n_t}): follower modes need the rigid-body "
                         "coordinates; integrate the history with integrate()")
    return np.asarray(q), np.asarray(qd)


def recover(system: ModalSystem, case: LoadCase, history: ModalHistory,
            method: str = "mode_acceleration", n_modes: int | None = None) -> TransientLoads:
    """Section loads from the first ``n_modes`` elastic modes (default: all solved);
    under a follower thrust with the rigid pair's loads ``m_r q_r`` too (``history``
    from :func:`integrate`, which carries them)."""
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {METHODS}")
    md = system.modes
    el = system.elastic
    n_avail = el.stop - el.start
    n = n_avail if n_modes is None else int(n_modes)
    if not 0 <= n <= n_avail:
        raise InputError("n_modes", n_modes, f"must lie in [0, {n_avail}] elastic modes")
    # checked before any work: a follower history must carry the rigid pair
    q_r = _rigid_history(system, history)[0] if md.follower else None
    keep = slice(el.start, el.start + n)
    m_n, v_n = md.moment[:, :, keep], md.shear[:, :, keep]
    if method == "mode_displacement":
        c = history.q[:n]
        moment, shear = m_n @ c, v_n @ c
    else:
        c = acceleration_terms(system, history, n)
        m_s, v_s = pseudostatic(system, case)
        moment, shear = m_s - m_n @ c, v_s - v_n @ c
    if q_r is not None:  # the rigid pair's loads (module docstring, "Follower thrust")
        r = md.n_rigid
        moment = moment + md.moment[:, :, :r] @ q_r
        shear = shear + md.shear[:, :, :r] @ q_r
    piece = LoadPiece(held_history(system, case, history), *load_maps(system, n, method))
    return TransientLoads(t=history.t, element_x=md.element_x, moment=moment, shear=shear,
                          method=method, n_modes=n, exact=(piece,))


def held_history(system: ModalSystem, case: LoadCase, history: ModalHistory) -> HeldHistory:
    """The elastic modal solution of ``case`` at every time (:mod:`fem.peaks`): state
    ``[q, q']`` of the elastic modes, inputs the case's load histories (linear between
    samples), as :func:`integrate` solved it. Under a follower thrust the state is
    ``[q_r, q_e, q_r', q_e']`` with the rigid pair coupled by ``A``."""
    _check_case(system, case)
    md, el = system.modes, system.elastic
    if not md.follower:
        held = FirstOrderHold.modal(md.omega[el], history.zeta,
                                    system.modal_force[el], case.dt)
        return HeldHistory(held, np.vstack([history.q, history.qd]), case.histories,
                           float(history.t[0]))
    _check_follower(system)
    q_r, qd_r = _rigid_history(system, history)
    n, r = md.n, md.n_rigid
    stiffness = np.zeros((n, n))
    stiffness[:r, :r] = system.rigid_coupling
    stiffness[el, el] = np.diag(md.omega[el] ** 2)
    damping = np.zeros((n, n))
    damping[el, el] = np.diag(2 * history.zeta * md.omega[el])
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-stiffness, -damping]])
    B = np.vstack([np.zeros_like(system.modal_force), system.modal_force])
    state = np.vstack([q_r, history.q, qd_r, history.qd])
    return HeldHistory(FirstOrderHold(A, B, case.dt), state, case.histories,
                       float(history.t[0]))


def load_maps(system: ModalSystem, n_modes: int | None = None,
              method: str = "mode_acceleration") -> tuple[OutputMap, OutputMap]:
    """Moment and shear (leading shape (n_elements, 2)) as linear maps of the state of
    :func:`held_history` (``[q, q']``; ``[q_r, q_e, q_r', q_e']`` for follower modes)
    and the load histories, with the first ``n_modes`` elastic modes (all by default);
    see "Peaks between samples" in the module docstring."""
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {METHODS}")
    md, el = system.modes, system.elastic
    n_el = el.stop - el.start
    n = n_el if n_modes is None else int(n_modes)
    if not 0 <= n <= n_el:
        raise InputError("n_modes", n_modes, f"must lie in [0, {n_el}] elastic modes")
    keep = np.arange(n_el) < n
    w2 = system.modes.omega[el] ** 2
    r = md.n_rigid if md.follower else 0  # follower: state [q_r, q_e, q_r', q_e']
    out = []
    for modal, static, rigid in ((md.moment[:, :, el], system.static_moment,
                                  md.moment[:, :, :r]),
                                 (md.shear[:, :, el], system.static_shear,
                                  md.shear[:, :, :r])):
        kept = modal * keep
        states = np.concatenate([rigid, kept], axis=-1)  # no rigid columns unless follower
        C = np.concatenate([states, np.zeros_like(states)], axis=-1)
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
    ``C = M X diag(2 zeta w) Y^T M`` over the elastic modes (``Y = X`` unless the modes
    are follower modes; modes not solved stay undamped), so that ``Y^T C X`` is the
    modal solution's ``diag(2 zeta w)`` and the two solutions model the same structure.
    The stiffness carries the axial load (non-symmetric under a follower thrust; the
    Newmark step is an LU solve, which does not need symmetry). Section loads are the
    element-end forces ``k d + m a - f`` in equilibrium, as the modal loads are. ``x0``,
    ``v0``: initial DOF vectors (default rest). Newmark's period error
    ``(w dt)^2 / 12`` sets the step.
    """
    _check_case(system, case)
    md, model, asm = system.modes, system.model, system.assembled
    _same_mesh(md.x, asm.mesh.x, "assembled model")
    if md.follower:
        _check_follower(system)
    K, k_el = _stiffness(model, asm, system.axial_acceleration, system.thrust_station)
    el = system.elastic
    z = np.broadcast_to(np.asarray(zeta, float), (el.stop - el.start,))
    MX = asm.mass @ md.vectors[:, el]
    MY = asm.mass @ md.left_vectors[:, el] if md.follower else MX
    C = (MX * (2 * z * md.omega[el])) @ MY.T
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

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

Values anywhere
---------------
The same sums hold at any station: :func:`transient_at` evaluates the modal fields
(:func:`beams.sampling.modes_at`) and each pattern's pseudostatic fields
(:func:`beams.sampling.static_at`) there, with the element's own shape functions and
balance, and sums them as :func:`recover` does at the element ends (to which it reduces at
a node). Moments between nodes converge at the element's rate, 4 for the Hermite element
(tests/test_transient_anywhere.py), where straight lines between nodes converge at 2.
Its histories are the samples'; peaks between samples are reported at element ends only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from beams.assembly import Assembled, assemble_model
from beams.axial import loaded_stiffness
from beams.conventions import MOMENT_CONVENTION, SHEAR_CONVENTION, node_section, section_loads
from beams.loading import LateralLoads, checked, load_vectors
from beams.model import StickModel
from beams.modes import Modes
from beams.sampling import QUANTITIES, StationValues, locate, modes_at, static_at
from beams.static import StaticResponse
from fem import newmark, solve_modal
from fem.compare import dataclass_eq, read_only, summary_repr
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

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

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

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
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
        K, _, _ = loaded_stiffness(model, asm, float(axial_acceleration), thrust_station, r)
        # the diagonal and lower entries are round-off (zero in exact arithmetic: the
        # pair stays at zero frequency, translation drives nothing), dropped as
        # fem.eigen drops them for the left vectors
        coupling = np.triu(modes.left_vectors[:, :r].T @ (K @ modes.vectors[:, :r]), 1)
    p = np.empty((modes.n, len(pats)))
    sm, ss = [], []
    statics = _pattern_statics(model, modes, asm, pats, axial_acceleration, thrust_station,
                               extra)
    for k, (pat, (st, beta)) in enumerate(zip(pats, statics)):
        F, _ = load_vectors(asm, pat)
        p[:, k] = modes.left_vectors.T @ F
        moment, shear = st.moment, st.shear
        if modes.follower:
            # x_s = x_b - X_r beta: the left mean axes of mode acceleration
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


def _pattern_statics(model: StickModel, modes: Modes, asm: Assembled,
                     patterns: tuple[LateralLoads, ...], a: float,
                     thrust_station: float | None, stations: tuple[float, ...]
                     ) -> list[tuple[StaticResponse, np.ndarray]]:
    """Each pattern's static response (inertia relief if free) on the modes' mesh, and
    ``beta = Y_r^T M x_b`` (n_rigid,), its rigid offset from the left mean axes of mode
    acceleration (module docstring, "Follower thrust"; zeros unless follower modes)."""
    r = modes.n_rigid
    out = []
    for pat in patterns:
        st = model.static(pat.forces, pat.moments, pat.distributed, a, thrust_station,
                          stations=stations)
        _same_mesh(modes.x, st.x, "static solution")
        beta = (modes.left_vectors[:, :r].T @ (asm.mass @ st.vector) if modes.follower
                else np.zeros(r))
        out.append((st, beta))
    return out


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

    __repr__ = summary_repr  # one line, not the arrays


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

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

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

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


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
    _check_method(method)
    md = system.modes
    el = system.elastic
    n = _mode_count(system, n_modes)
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


@dataclass(frozen=True)
class StationHistories:
    """A recovered transient at stations anywhere on the beam (:func:`transient_at`),
    from the elements holding them.

    Attributes
    ----------
    t : (n_steps,) s
    station : (k,) the stations asked for (m)
    element, xi : (k,) the element holding each station and the position in it, 0 at its
        forward end and 1 at its aft end (at a node, the element just ``side`` of it)
    deflection, rotation, slope : (k, n_steps) the elastic deflection ``u`` (m), section
        rotation ``psi`` and axis slope ``du/dx`` (rad), ``X_e q_e``: rigid-body motion
        left out (see :func:`transient_at`); None where not asked for
    moment, shear : (k, n_steps) N m and N, sign conventions :attr:`moment_convention`
        and :attr:`shear_convention`; None where not asked for
    quantities : the names computed
    method : ``"mode_acceleration"`` or ``"mode_displacement"``
    n_modes : elastic modes summed
    """

    t: np.ndarray
    station: np.ndarray
    element: np.ndarray
    xi: np.ndarray
    deflection: np.ndarray | None
    rotation: np.ndarray | None
    slope: np.ndarray | None
    moment: np.ndarray | None
    shear: np.ndarray | None
    quantities: tuple[str, ...]
    method: str
    n_modes: int

    moment_convention = MOMENT_CONVENTION
    shear_convention = SHEAR_CONVENTION

    def __post_init__(self) -> None:
        read_only(self)

    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        return (f"StationHistories({self.station.size} stations x {self.t.size} steps: "
                f"{', '.join(self.quantities)}; {self.method}, {self.n_modes} elastic modes)")


def transient_at(system: ModalSystem, case: LoadCase, history: ModalHistory, stations,
                 method: str = "mode_acceleration", n_modes: int | None = None,
                 what: Sequence[str] | str = ("moment", "shear"), side: str = "aft"
                 ) -> StationHistories:
    r"""Histories of a recovered transient at ``stations`` anywhere on the beam, not only
    at nodes: each from the element holding it, with the element's own shape functions
    and balance (:mod:`beams.sampling`), not a straight line between the nodes.

    Both recoveries are sums of fixed spatial fields times histories, so a value at a
    station is the same sum of the fields' values there:

    .. math::  M(x, t) = \sum_k M_{s,k}(x) g_k(t) - \sum_n m_n(x) c_n(t)
               + \sum_r m_r(x) q_r(t)  \quad	ext{(mode acceleration)}, \qquad
               M(x, t) = \sum_n m_n(x) q_n(t) + \sum_r m_r(x) q_r(t)
               \quad	ext{(mode displacement)},

    with ``c_n = (q_n'' + 2 zeta_n w_n q_n') / w_n^2`` (:func:`acceleration_terms`), the
    modal loads ``m_n(x)`` from :func:`beams.sampling.modes_at` and the pseudostatic
    ``M_{s,k}(x)`` from :func:`beams.sampling.static_at` on pattern ``k``'s static
    response, re-solved here as :func:`modal_system` solved it and checked against the
    system's element-end static loads; under a follower thrust it is moved to the left
    mean axes, ``- m_r(x) beta_k``, and the rigid pair's loads ``m_r q_r`` join (module
    docstring, "Follower thrust"; the sum over ``r`` is empty otherwise). The station
    recovery is linear in the element's DOFs, accelerations and loads, so this is the
    value of the summed field at ``x``; at a node it is :func:`recover`'s element-end
    value on the section ``side`` of it (to round-off). The shear, and with ``what`` the
    deflection, rotation and slope, are the same sums of their own fields.

    The fields are the *elastic* ones, ``u = X_e q_e``: the deflection relative to the
    modes' mean axes (the left ones under a follower thrust), what bends the beam; the
    rigid-body motion is not integrated for a vehicle without follower thrust, and is
    left out under one too, so that both mean the same. With every mode kept both
    methods give the same deflection.

    Parameters
    ----------
    system, case, history, method, n_modes : as in :func:`recover`.
    stations : station or sequence of stations on the beam (m; need not be nodes).
    what : names among ``"deflection", "rotation", "slope", "moment", "shear"``.
    side : at a node, the section just ``"aft"`` or just ``"fwd"`` of it.

    Returns
    -------
    StationHistories
        Arrays (n_stations, n_steps).

    Example
    -------
    A free beam under an engine force ramp; 3.3 m is inside an element, 5.0 m a node:

    >>> import numpy as np
    >>> from beams import StickModel
    >>> model = StickModel.uniform(10.0, 8, EI=2.0e7, KAG=5.0e8, rhoA=120.0)
    >>> engine = dict(forces=[(10.0, 1.0e3)])
    >>> system = modal_system(model, 4, [engine])
    >>> t = np.linspace(0.0, 0.2, 201)
    >>> case = load_case(model, [engine], np.clip(t / 0.02, 0.0, 1.0), t)
    >>> history = integrate(system, case, zeta=0.02)
    >>> v = transient_at(system, case, history, [3.3, 5.0])
    >>> v.moment.shape
    (2, 201)
    >>> node = recover(system, case, history).moment_at(5.0)
    >>> bool(np.abs(v.moment[1] - node).max() <= 1e-9 * np.abs(node).max())
    True
    """
    _check_method(method)
    n = _mode_count(system, n_modes)
    names = _quantity_names(what)
    _check_case(system, case)
    md, model = system.modes, system.model
    x, e, xi = locate(md.x, stations, side)
    _check_history(system, history, case.histories.shape[1])
    q_r = _rigid_history(system, history)[0] if md.follower else None
    if md.follower:
        _check_follower(system)
    modal = modes_at(md, model, x, names, side)                 # (k, n_modes) each
    keep = slice(system.elastic.start, system.elastic.start + n)
    r = md.n_rigid
    if method == "mode_acceleration":
        static = _statics_at(system, modal, x, names, side)    # (k, n_patterns) each
        c = acceleration_terms(system, history, n)
    out: dict[str, np.ndarray | None] = dict.fromkeys(QUANTITIES)
    for name in names:
        v = getattr(modal, name)
        if method == "mode_displacement":
            h = v[:, keep] @ history.q[:n]
        else:
            h = static[name] @ case.histories - v[:, keep] @ c
        if q_r is not None and name in ("moment", "shear"):    # the rigid pair's loads
            h = h + v[:, :r] @ q_r
        out[name] = h
    return StationHistories(t=np.array(history.t, float), station=x, element=e, xi=xi,
                            quantities=names, method=method, n_modes=n, **out)


def _quantity_names(what: Sequence[str] | str) -> tuple[str, ...]:
    names = (what,) if isinstance(what, str) else tuple(what)
    if not names:
        raise InputError("what", what, f"needs at least one of {QUANTITIES}")
    for w in names:
        if w not in QUANTITIES:
            raise InputError("what", w, f"must be one of {QUANTITIES}")
    return names


def _check_history(system: ModalSystem, history: ModalHistory, n_steps: int) -> None:
    """A history of the system's elastic modes, sampled as the case is."""
    el = system.elastic
    shape = (el.stop - el.start, n_steps)
    for name in ("q", "qd", "qdd"):
        if np.shape(getattr(history, name)) != shape:
            raise InputError(f"history.{name}", np.shape(getattr(history, name)),
                             f"must be {shape}: the system's elastic modes at the case's "
                             "samples (integrate the case with integrate())")
    if np.shape(history.zeta) != shape[:1] or np.shape(history.t) != shape[1:]:
        raise InputError("history.zeta / history.t",
                         (np.shape(history.zeta), np.shape(history.t)),
                         f"must be ({shape[0]},) and ({n_steps},)")


#: Misfit, relative to the largest static load, above which the static solutions
#: re-solved by :func:`transient_at` are refused as not the system's: they are the same
#: solve on the same mesh (bitwise equal when measured); a system carrying another
#: model's or pattern's static loads misses by O(1).
_STATIC_MATCH_TOL = 1e-9


def _statics_at(system: ModalSystem, modal: StationValues, x: np.ndarray,
                names: tuple[str, ...], side: str) -> dict[str, np.ndarray]:
    """Pseudostatic fields of every pattern at ``x``, (k, n_patterns) per name, on the
    left mean axes under a follower thrust (``- X_r beta``, as :func:`modal_system`)."""
    md, model, asm = system.modes, system.model, system.assembled
    _same_mesh(md.x, asm.mesh.x, "assembled model")
    statics = _pattern_statics(model, md, asm, system.patterns, system.axial_acceleration,
                               system.thrust_station, tuple(md.x.tolist()))
    r = md.n_rigid if md.follower else 0
    for k, (st, beta) in enumerate(statics):
        for name, mine, rigid, held in (
                ("static_moment", st.moment, md.moment, system.static_moment),
                ("static_shear", st.shear, md.shear, system.static_shear)):
            if held.shape[:2] != mine.shape or held.shape[2] != len(statics):
                raise InputError(f"system.{name}", held.shape,
                                 f"must be {mine.shape + (len(statics),)}: one per pattern "
                                 "on the modes' mesh (build the system with modal_system)")
            shifted = mine - rigid[:, :, :r] @ beta[:r]
            size = np.abs(held[:, :, k]).max()
            misfit = np.abs(shifted - held[:, :, k]).max()
            if misfit > _STATIC_MATCH_TOL * size:
                raise InputError(f"system.{name}", f"misfit {misfit / size:.2g} in pattern {k}",
                                 "is not the static solution of the system's model and "
                                 "patterns: build the system with modal_system")
    values = [static_at(st, model, x, names, side, system.axial_acceleration,
                        system.thrust_station) for st, _ in statics]
    out = {}
    for name in names:
        rigid = getattr(modal, name)[:, :r]
        columns = [getattr(v, name) - rigid @ beta[:r] for v, (_, beta) in zip(values, statics)]
        out[name] = np.stack(columns, axis=1) if columns else np.zeros((x.size, 0))
    return out


def _check_method(method: str) -> None:
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {METHODS}")


def _mode_count(system: ModalSystem, n_modes: int | None) -> int:
    """The elastic modes to sum: all solved when ``n_modes`` is None, else checked."""
    el = system.elastic
    n_avail = el.stop - el.start
    try:
        n = n_avail if n_modes is None else int(n_modes)
    except (TypeError, ValueError, OverflowError):  # None is all; NaN, text: refused
        raise InputError("n_modes", n_modes, "must be a whole number of elastic modes"
                         ) from None
    if n_modes is not None and n != n_modes:
        raise InputError("n_modes", n_modes, "must be a whole number of elastic modes")
    if not 0 <= n <= n_avail:
        raise InputError("n_modes", n_modes, f"must lie in [0, {n_avail}] elastic modes")
    return n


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
    _check_method(method)
    md, el = system.modes, system.elastic
    n_el = el.stop - el.start
    n = _mode_count(system, n_modes)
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
    K, k_el, _ = loaded_stiffness(model, asm, system.axial_acceleration,
                                  system.thrust_station, md.n_rigid)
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

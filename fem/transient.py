r"""Transient response: exact modal equations (uncoupled or coupled by damping), and a
Newmark check integrator.

Modal equations
---------------
Each mode ``i`` obeys ``q'' + c q' + w^2 q = p(t)`` (``p`` is the modal force per unit
modal mass; for mass-normalized modes ``p = Y^T F``). The damping enters as a *rate*
``c`` (1/s): ``c = 2 zeta w`` for a damping ratio ``zeta``, or given directly, which is
the only way to damp a rigid-body mode (``w = 0``, ``q'' + c q' = p``: a dashpot to
ground, aerodynamic damping of a rigid pitch). With the state ``x = [q, q']^T`` this is
``x' = A x + b p`` with

.. math::  A = \begin{bmatrix} 0 & 1 \\ -w^2 & -c \end{bmatrix}, \qquad
           b = \begin{bmatrix} 0 \\ 1 \end{bmatrix}.

The force is given at the samples ``t_k = k h`` and taken as linear between them,
``p(t_k + s) = p_k + (p_{k+1} - p_k) s / h``. Variation of constants over one step gives
the exact recurrence (first-order hold, "ramp invariant")

.. math::  x_{k+1} = \Phi x_k + g_s p_k + g_e p_{k+1}, \qquad \Phi = e^{A h},\quad
           g_e = \frac{1}{h} \int_0^h (h - s)\, e^{A s} b \, ds, \quad
           g_s = \int_0^h e^{A s} b \, ds - g_e.

All three come from one exponential of an augmented matrix (Van Loan 1978):

.. math::  \exp \begin{bmatrix} A h & b h & 0 \\ 0 & 0 & 1 \\ 0 & 0 & 0 \end{bmatrix}
           = \begin{bmatrix} \Phi & g_s + g_e & g_e \\ 0 & 1 & 1 \\ 0 & 0 & 1 \end{bmatrix}.

The exponential exists for every ``w >= 0``, ``c >= 0``, so rigid-body modes
(``w = 0``, ``c = 0``: ``A`` nilpotent, ``q = q_0 + v_0 t + \iint p``), damped rigid-body
modes (``w = 0``, ``c > 0``: eigenvalues ``0`` and ``-c``; a step ``p`` gives
``q = p t / c - p (1 - e^{-c t}) / c^2``), critical damping (``A`` defective) and
overdamping need no special-case formulas; the closed forms of Nigam & Jennings (1969)
and Chopra (sec. 5.2) are the underdamped branch of this recurrence.
The result is exact, up to round-off, for a force that really is piecewise linear
between the samples, whatever the step: ``h`` limits only how well the samples
represent the real force and the response (see :class:`CoarseStepWarning`).

The exponentials are taken, batched over modes, in the balanced coordinates
``z = [s q, h q']`` with ``s = max(w h, 1)``, time in steps and input ``h^2 p / s``: for
a stiff mode (``w h > 1``) all entries of the 4x4 matrix are then of size ``w h``, so
scaling-and-squaring loses no relative accuracy; for ``w h < 1`` its norm is ~1 and the
coefficients come out to ~1e-16 relative even at ``w h = 1e-6`` (where closed-form
coefficient formulas lose ``eps / (w h)^2`` to cancellation). The damping per step
``c h`` needs no scaling of its own (checked against 80-digit closed forms for a damped
rigid-body mode, ``c h`` from 1e-12 to 1e8): ``Phi``, ``g_e`` and ``g_s + g_e`` come out
to a few ``eps`` relative. Only the velocity entry of ``g_s``, ``h / (c h)^2`` for
``c h >> 1``, is a difference of two entries of size ``h / (c h)`` and keeps their
absolute error: ``eps c h`` relative to itself, but ``eps`` relative to the velocity it
contributes to, which is what matters. ``q'' = p - c q' - w^2 q`` at each sample follows
from the equation of motion (exact given exact ``q``, ``q'``).

The recurrence is evaluated in blocks: the record is cut into ``n_b`` blocks of ``L``
steps (``n_b`` such that one step across all blocks is ~16k numbers, at most
``sqrt(n_steps)``). First the response inside every block, from rest, is advanced for
all blocks at once; then the true block-start states follow one block after another,
``x_{(b+1)L} = Phi^L x_{bL} + (block b's response from rest)``; last ``Phi^j x_{bL}`` is
added to step ``j`` of every block. It is the same linear recurrence re-associated
(round-off of the same size) in ``2 L + n_b`` vectorized numpy steps instead of
``n_steps``: per-call overhead vanishes even for a few modes, and no compiled code is
needed.

Modes coupled by damping
------------------------
A damping matrix that is not proportional (dashpots at a few stations, a damper between
a rigid-body and an elastic coordinate) couples the modal equations:
``q'' + C q' + W^2 q = p`` with the modal damping matrix ``C = Y^T C_phys X``
(:func:`fem.modal.modal_damping`; symmetric positive semidefinite) and
``W = diag(w)``. :class:`CoupledModalTransient` applies the same first-order hold to the
whole ``2 n`` state ``x = [q, q']``: ``A = [[0, I], [-W^2, -C]]``, ``B = [0; I]``, and one
exponential of the ``4 n x 4 n`` Van Loan matrix ``[[A h, B h, 0], [0, 0, I], [0, 0, 0]]``,
balanced as above (per mode ``s_i = max(w_i h, 1)``; the velocity block ``-C h`` is left
as it is, since every velocity is scaled by the same ``h``). The set-up is the dense
exponential, ``O((4 n)^3)``; each step costs two dense ``2 n x 2 n`` products
(``16 n^2`` flops, BLAS-3 across the blocks) and the forcing (``8 n^2``, in bulk).
Measured on one core (a shared machine, so +-50 %), set-up + 10,000 steps: 3 modes
0.3 ms + 6 ms; 30 modes 2 ms + 25 ms; 100 modes 30 ms + 0.15 s; 300 modes
0.85 s + 1.0 s, against 3-10 ms + 0.2-0.5 s for the uncoupled solver. The uncoupled
:class:`ModalTransient` (``O(n)`` per step) stays the default for classical damping:
for ``C = diag(c)`` both give the same response to round-off.

A non-symmetric stiffness can couple the modes too: under a follower thrust the
rigid-body pair obeys ``q_r'' + A q_r = p_r`` with the nilpotent ``A = Y_r^T K X_r``
(rotation drives translation; :attr:`fem.eigen.EigenSolution.rigid_coupling`). The
same solver takes it as a stiffness coupling ``G`` (keyword ``coupling``):
``q'' + C q' + (W^2 + G) q = p``, in the stiffness block of ``A``, balanced as
``W^2`` is (entry ``-h^2 G_ij / s_j``: ``h`` from the scaled velocity ``h q'_i``,
``h`` from time in steps, ``1 / s_j`` from the scaled displacement ``s_j q_j``). ``G``
need not be symmetric or definite: the pair's defective block gives the polynomial
growth (``q_t ~ t^4`` under a constant couple) exactly, since the exponential needs no
eigenvectors.

Direct integration
------------------
:func:`newmark` integrates ``M x'' + C x' + K x = F`` of the whole model with the
average-acceleration (trapezoidal) Newmark rule, ``beta = 1/4``, ``gamma = 1/2``.

References: N. C. Nigam & P. C. Jennings, "Calculation of response spectra from
strong-motion earthquake records", *Bull. Seism. Soc. Am.* 59 (1969) 909-922;
A. K. Chopra, *Dynamics of Structures*, sec. 5.2 (interpolation of excitation);
C. F. Van Loan, "Computing integrals involving the matrix exponential", *IEEE Trans.
Autom. Control* 23 (1978) 395-404; N. M. Newmark, *J. Eng. Mech. Div. ASCE* 85 (1959)
67-94; T. J. R. Hughes, *The Finite Element Method* (1987) sec. 9.1-9.3.

Units: consistent units throughout (seconds for time, rad/s for ``w``); nothing here
converts units.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import linalg, sparse
from scipy.sparse import linalg as splinalg

from fem.checks import finite_array, positive
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import MISSING, InputError, ModelError

# Samples cannot represent an oscillation above the Nyquist frequency: w h > pi.
_NYQUIST = np.pi
# The blocked recurrence works on (n_blocks, n_modes) slices of about this many numbers
# (128 kB): cache-resident, and large enough to amortize numpy's per-call overhead.
_BLOCK_SLICE = 16384
# A modal damping matrix Y^T C X formed in floating point is symmetric and semidefinite
# only to about n_dof * eps of its size: 1e-10 covers ~1e5 DOFs and refuses real errors.
_ROUND_OFF = 1e-10


class CoarseStepWarning(UserWarning):
    """A mode lies above the Nyquist frequency ``pi / dt`` of the samples.

    Its response at the samples is still exact for the piecewise-linear force, but the
    samples alias its oscillation and a sampled real force cannot excite it faithfully.
    Harmless for high modes that respond quasi-statically; otherwise reduce ``dt``.
    """


# --- modal solver ------------------------------------------------------------------


@dataclass(frozen=True)
class ModalResponse:
    """Response of uncoupled modal equations at the samples.

    Attributes
    ----------
    t : ndarray, shape (n_steps,)
        Sample times ``k dt`` (s), starting at 0.
    q, qd, qdd : ndarray, shape (n_modes, n_steps)
        Modal displacement, velocity (per s) and acceleration (per s^2), in the units of
        the modal coordinate (for mass-normalized modes: sqrt(mass) times length). They
        are transposed views of time-major storage (Fortran-ordered).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True, eq=False, init=False)
class ModalTransient:
    """Set-up-once exact solver for ``q'' + c q' + w^2 q = p(t)``, mode by mode.

    The damping is given either as ratios ``zeta`` (``c = 2 zeta w``, the usual modal
    damping) or as rates ``c`` (keyword ``rate``), exactly one of them: a ratio cannot
    describe a viscous term with no stiffness, so a damped rigid-body mode needs the rate.

    Parameters
    ----------
    omega : array_like, shape (n_modes,)
        Circular frequencies ``w`` (rad/s), finite and >= 0; ``0`` for rigid-body modes.
    zeta : array_like, shape (n_modes,), optional
        Damping ratios (fraction of critical), finite and >= 0; ``>= 1`` is critically or
        over-damped, handled exactly. Irrelevant for a rigid-body mode.
    dt : float
        Sample spacing ``h`` (s) of the forces, > 0 (required).
    rate : array_like, shape (n_modes,), optional, keyword-only
        Damping rates ``c`` (1/s; the modal damping per unit modal mass), finite and
        >= 0: ``2 zeta w`` for an elastic mode; for a rigid-body mode, ``q'' + c q' = p``
        relaxes the velocity to ``p / c`` with the time constant ``1 / c``.

    Attributes
    ----------
    zeta : ndarray, shape (n_modes,)
        The ratios as given, or ``rate / (2 omega)`` when rates are given: ``inf`` for a
        damped rigid-body mode, ``0`` for an undamped one. Form damping forces from
        ``rate``, never from ``2 zeta omega`` (``inf * 0``).
    rate : ndarray, shape (n_modes,)
        ``c`` (1/s): as given, or ``2 zeta omega``.
    transition : ndarray, shape (n_modes, 2, 2)
        ``Phi = exp(A dt)``, mapping ``[q, q']`` at ``t_k`` to ``t_{k+1}`` (free motion).
    load_start, load_end : ndarray, shape (n_modes, 2)
        ``g_s``, ``g_e``: contributions of ``p_k`` and ``p_{k+1}`` to ``[q, q']`` at
        ``t_{k+1}``.

    Raises
    ------
    InputError
        Neither or both of ``zeta`` and ``rate``; a negative or non-finite entry; a
        shape other than omega's; ``dt`` missing or not > 0.

    Warns
    -----
    CoarseStepWarning
        When some ``omega * dt > pi`` (above the Nyquist frequency of the samples).

    Notes
    -----
    The equations must be uncoupled: rigid-body modes coupled by a follower thrust
    (:attr:`fem.eigen.EigenSolution.rigid_coupling` non-zero) and a damping matrix that
    is not diagonal in the modes are outside this solver (:class:`CoupledModalTransient`
    takes both). :meth:`solve` holds three arrays of the force's size (``q``, ``q'``,
    ``q''``; the force is copied time-major and becomes ``q''`` in place): 2.4 GB for
    1,000 modes by 100,000 steps.

    Examples
    --------
    Unit step force on a 1 rad/s oscillator: ``q = 1 - cos t``.

    >>> import numpy as np
    >>> solver = ModalTransient(np.array([1.0]), np.array([0.0]), dt=0.1)
    >>> res = solver.solve(np.ones((1, 32)))
    >>> bool(np.allclose(res.q[0], 1 - np.cos(res.t), rtol=0, atol=1e-14))
    True

    A rigid-body mode with a viscous rate ``c = 2 /s`` under a unit step:
    ``q = t / c - (1 - e^{-c t}) / c^2``.

    >>> solver = ModalTransient(np.array([0.0]), dt=0.1, rate=np.array([2.0]))
    >>> res = solver.solve(np.ones((1, 32)))
    >>> exact = res.t / 2 - (1 - np.exp(-2 * res.t)) / 4
    >>> bool(np.allclose(res.q[0], exact, rtol=0, atol=1e-14))
    True
    """

    omega: np.ndarray
    zeta: np.ndarray
    dt: float
    rate: np.ndarray
    transition: np.ndarray = field(init=False, repr=False)
    load_start: np.ndarray = field(init=False, repr=False)
    load_end: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays

    def __init__(
        self,
        omega: np.ndarray,
        zeta: np.ndarray | None = None,
        dt: float | None = None,
        *,
        rate: np.ndarray | None = None,
    ) -> None:
        w = _nonnegative_vector("omega", omega)
        ratio, c = _uncoupled_damping(w, zeta, rate)
        h = positive("dt", _required("dt", dt))
        _warn_above_nyquist(w, h, stacklevel=3)
        # Ratios enter as 2 zeta (w h), the product earlier releases formed, so results
        # given as ratios reproduce bit for bit.
        per_step = 2.0 * ratio * (w * h) if rate is None else c * h
        transition, load_start, load_end = _step_coefficients(w, per_step, h)
        for name, value in (
            ("omega", w), ("zeta", ratio), ("dt", h), ("rate", c),
            ("transition", transition), ("load_start", load_start), ("load_end", load_end),
        ):
            object.__setattr__(self, name, value)

    @property
    def n_modes(self) -> int:
        """Number of modal equations."""
        return int(self.omega.size)

    def solve(
        self, force: np.ndarray, q0: np.ndarray | None = None, v0: np.ndarray | None = None
    ) -> ModalResponse:
        """Response to modal forces sampled at ``t_k = k dt``, linear in between.

        Parameters
        ----------
        force : array_like, shape (n_modes, n_steps)
            Modal force per unit modal mass ``p_i(t_k)`` (per s^2 times the modal
            coordinate's unit), ``n_steps >= 1``.
        q0, v0 : array_like, shape (n_modes,), optional
            Initial modal displacement and velocity at ``t = 0``; zero by default.

        Returns
        -------
        ModalResponse
        """
        n = self.n_modes
        p = _modal_forces(force, n)
        q_start = _initial("q0", q0, n)
        v_start = _initial("v0", v0, n)
        n_steps = p.shape[1]
        q, qd, qdd = _blocked_recurrence(self, p, q_start, v_start)
        t = np.arange(n_steps) * self.dt
        return ModalResponse(t=t, q=q[:n_steps].T, qd=qd[:n_steps].T, qdd=qdd[:n_steps].T)


def solve_modal(
    omega: np.ndarray,
    zeta: np.ndarray | None,
    force: np.ndarray,
    dt: float,
    q0: np.ndarray | None = None,
    v0: np.ndarray | None = None,
    *,
    rate: np.ndarray | None = None,
) -> ModalResponse:
    """One-call form of ``ModalTransient(omega, zeta, dt, rate=rate).solve(force, q0, v0)``.

    Pass ``zeta=None`` and ``rate=c`` to give the damping as rates (1/s). Set up a
    :class:`ModalTransient` instead to solve many load cases with one model.
    """
    return ModalTransient(omega, zeta, dt, rate=rate).solve(force, q0, v0)


@dataclass(frozen=True, eq=False)
class CoupledModalTransient:
    """Set-up-once exact solver for coupled modes, ``q'' + C q' + (W^2 + G) q = p(t)``.

    The first-order-hold recurrence of :class:`ModalTransient` for the whole state
    ``x = [q_1..q_n, q'_1..q'_n]`` (see the module docstring, "Modes coupled by
    damping"): exact, up to round-off, for forces linear between the samples, for any
    symmetric semidefinite ``C``, rigid-body modes included. With ``coupling`` ``G``
    the equations are ``q'' + C q' + (W^2 + G) q = p`` (a non-symmetric stiffness: the
    rigid-body pair under a follower thrust).

    Parameters
    ----------
    omega : array_like, shape (n_modes,)
        Circular frequencies ``w`` (rad/s), finite and >= 0; ``0`` for rigid-body modes.
    damping : array_like, shape (n_modes, n_modes)
        Modal damping matrix ``C`` (1/s), per unit modal mass: ``Y^T C_phys X`` for
        mass-normalized modes (:func:`fem.modal.modal_damping`); ``diag(2 zeta w)`` for
        classical damping. Finite, symmetric and positive semidefinite (a damper
        dissipates): asymmetry or negative eigenvalues beyond round-off, 1e-10 of the
        largest entry or eigenvalue (what forming ``Y^T C X`` over ~1e5 DOFs leaves),
        are refused; the symmetric part is used.
    dt : float
        Sample spacing ``h`` (s) of the forces, > 0.
    coupling : array_like, shape (n_modes, n_modes), optional, keyword-only
        Modal stiffness coupling ``G`` (1/s^2) added to ``W^2``: any finite real matrix
        (a follower load is not conservative, so neither symmetry nor definiteness is
        asked; a growing solution is integrated as exactly as a decaying one). Default
        none: the behaviour without it is unchanged.

    Attributes
    ----------
    damping : ndarray, shape (n_modes, n_modes)
        The symmetric part of the matrix given.
    coupling : ndarray, shape (n_modes, n_modes), or None
        ``G`` as given; None when none was given.
    transition : ndarray, shape (2 n_modes, 2 n_modes)
        ``Phi = exp(A dt)`` on ``[q, q']`` (all displacements first).
    load_start, load_end : ndarray, shape (2 n_modes, n_modes)
        Contributions of ``p_k`` and ``p_{k+1}`` to ``[q, q']`` at ``t_{k+1}``.

    Raises
    ------
    InputError
        A bad ``omega`` or ``dt``; ``damping`` of the wrong shape, not finite, not
        symmetric or not semidefinite; ``coupling`` of the wrong shape or not finite.

    Warns
    -----
    CoarseStepWarning
        When some ``omega * dt > pi``.

    Notes
    -----
    Set-up costs one dense exponential of size ``4 n_modes`` (``O(n^3)``) and
    :meth:`solve` ``24 n^2`` flops per step: on one core, 2 ms and 25 ms per 10,000
    steps for 30 modes, 0.85 s and 1.0 s for 300 (the module docstring). Meant for up to
    a few hundred modes; for a diagonal ``C`` use :class:`ModalTransient`
    (``rate=diag(C)``), which is ``O(n)`` per step. Memory: the states ``[q, q']`` and
    their forcing, each ``2 n_modes x n_steps``, plus ``q''``.

    Examples
    --------
    A rigid-body mode and a 3 rad/s mode joined by a damper (off-diagonal rate 0.4 /s);
    ``C`` diagonal would give the uncoupled solution.

    >>> import numpy as np
    >>> C = np.array([[0.5, -0.4], [-0.4, 0.6]])
    >>> solver = CoupledModalTransient(np.array([0.0, 3.0]), C, dt=0.01)
    >>> res = solver.solve(np.ones((2, 101)))
    >>> res.q.shape
    (2, 101)
    >>> bool(np.allclose(res.qdd, 1 - C @ res.qd - np.diag([0.0, 9.0]) @ res.q))
    True

    A rigid-body pair coupled by a follower thrust, ``q_t'' + g q_r = 0``,
    ``q_r'' = 1`` (a unit couple): ``q_r = t^2 / 2``, ``q_t = -g t^4 / 24``.

    >>> G = np.array([[0.0, 2.0], [0.0, 0.0]])
    >>> solver = CoupledModalTransient(np.zeros(2), np.zeros((2, 2)), 0.1, coupling=G)
    >>> res = solver.solve(np.vstack([np.zeros(11), np.ones(11)]))
    >>> bool(np.allclose(res.q[0], -2.0 * res.t**4 / 24, rtol=1e-12, atol=0))
    True
    """

    omega: np.ndarray
    damping: np.ndarray
    dt: float
    coupling: np.ndarray | None = field(default=None, kw_only=True)
    transition: np.ndarray = field(init=False, repr=False)
    load_start: np.ndarray = field(init=False, repr=False)
    load_end: np.ndarray = field(init=False, repr=False)

    __repr__ = summary_repr  # one line, not the arrays

    def __post_init__(self) -> None:
        omega = _nonnegative_vector("omega", self.omega)
        damping = _damping_matrix(self.damping, omega.size)
        dt = positive("dt", self.dt)
        coupling = _coupling_matrix(self.coupling, omega.size)
        _warn_above_nyquist(omega, dt, stacklevel=4)
        transition, load_start, load_end = _coupled_step_coefficients(omega, damping, dt,
                                                                      coupling)
        for name, value in (
            ("omega", omega), ("damping", damping), ("dt", dt), ("coupling", coupling),
            ("transition", transition), ("load_start", load_start), ("load_end", load_end),
        ):
            object.__setattr__(self, name, value)
        read_only(self)  # its arrays as read-only views

    @property
    def n_modes(self) -> int:
        """Number of modal equations."""
        return int(self.omega.size)

    def solve(
        self, force: np.ndarray, q0: np.ndarray | None = None, v0: np.ndarray | None = None
    ) -> ModalResponse:
        """Response to modal forces sampled at ``t_k = k dt``, linear in between.

        Parameters and result as :meth:`ModalTransient.solve`; ``q''`` at the samples is
        ``p - C q' - (W^2 + G) q``.
        """
        n = self.n_modes
        p = _modal_forces(force, n)
        x0 = np.concatenate([_initial("q0", q0, n), _initial("v0", v0, n)])
        x = _blocked_dense_recurrence(self, p, x0)
        q, qd = x[:, :n], x[:, n:]
        qdd = p.T - q * self.omega**2 - qd @ self.damping  # C symmetric: (C q')^T
        if self.coupling is not None and np.any(self.coupling):
            qdd -= q @ self.coupling.T
        t = np.arange(p.shape[1]) * self.dt
        return ModalResponse(t=t, q=q.T, qd=qd.T, qdd=qdd.T)


def modal_force(left_vectors: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Modal forces per unit modal mass ``p = Y^T F`` of physical forces.

    Parameters
    ----------
    left_vectors : ndarray, shape (n_dof, n_modes)
        Left eigenvectors scaled so that ``Y^T M X = I``
        (:attr:`fem.eigen.EigenSolution.left_vectors`; the mass-normalized modes
        themselves for a symmetric stiffness).
    force : ndarray, shape (n_dof, n_steps)
        Physical forces at the samples.

    Returns
    -------
    ndarray, shape (n_modes, n_steps)
    """
    Y = finite_array("left_vectors", left_vectors)
    F = finite_array("force", force)
    if Y.ndim != 2 or F.ndim != 2 or F.shape[0] != Y.shape[0]:
        raise InputError(
            "force", F.shape, f"must be 2-D with as many rows as left_vectors {Y.shape}"
        )
    return Y.T @ F


def uniform_step(t: np.ndarray) -> float:
    """The spacing of a strictly increasing, uniformly spaced time vector (s).

    Samples may deviate from the uniform grid ``t_0 + k dt`` by round-off: ``1e-6 dt``
    (a force-sample time error that changes the response by about a millionth of a
    step's force increment) plus ``16 eps max|t|`` (the rounding of ``t`` itself).
    """
    times = finite_array("t", t)
    if times.ndim != 1 or times.size < 2:
        raise InputError("t", times.shape, "must be a 1-D time vector of >= 2 samples")
    if np.any(np.diff(times) <= 0):
        raise InputError("t", times, "must be strictly increasing")
    dt = (times[-1] - times[0]) / (times.size - 1)
    grid = times[0] + dt * np.arange(times.size)
    tolerance = 1e-6 * dt + 16 * np.finfo(float).eps * np.max(np.abs(times))
    worst = float(np.max(np.abs(times - grid)))
    if worst > tolerance:
        raise InputError("t", times, f"must be uniformly spaced (off the grid by {worst:.3g})")
    return float(dt)


def _step_coefficients(
    omega: np.ndarray, per_step: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``Phi``, ``g_s``, ``g_e`` of every mode from one batched 4x4 exponential.

    Balanced coordinates (see the module docstring): ``z = T^-1 x`` with
    ``T = diag(1/s, 1/h)``, time ``h sigma``, input ``u = h^2 p / s``, so that
    ``dz/dsigma = [[0, s], [-W^2/s, -D]] z + [0, s]^T u`` with ``W = w h`` and the
    damping per step ``D = c h`` (``per_step``).
    """
    big_w = omega * dt
    s = np.maximum(big_w, 1.0)
    Z = np.zeros((omega.size, 4, 4))
    Z[:, 0, 1] = s
    Z[:, 1, 0] = -big_w**2 / s
    Z[:, 1, 1] = -per_step
    Z[:, 1, 2] = s
    Z[:, 2, 3] = 1.0
    E = linalg.expm(Z)
    T = np.stack([1.0 / s, np.full_like(s, 1.0 / dt)], axis=1)  # x = T z, per mode
    transition = T[:, :, None] * E[:, :2, :2] / T[:, None, :]
    to_x = T * (dt**2 / s)[:, None]  # input u = h^2 p / s
    load_end = to_x * E[:, :2, 3]
    load_start = to_x * (E[:, :2, 2] - E[:, :2, 3])
    return transition, load_start, load_end


def _blocked_recurrence(
    solver: ModalTransient, p: np.ndarray, q0: np.ndarray, v0: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time-major ``q``, ``q'``, ``q''`` (each (1 + n_blocks L, n_modes); rows past
    n_steps are padding) by the blocked evaluation of the recurrence."""
    n_modes, n_steps = p.shape
    m = max(n_steps - 1, 1)
    n_blocks = int(np.clip(_BLOCK_SLICE // n_modes, 1, np.sqrt(m)))
    L = -(-m // n_blocks)
    n_blocks = -(-m // L)  # as few blocks as the length allows: least padding
    rows = n_blocks * L + 1
    acc = np.zeros((rows, n_modes))  # the force, turned into the acceleration in place
    acc[:n_steps] = p.T
    q = np.empty((rows, n_modes))
    v = np.empty((rows, n_modes))
    q[0], v[0] = q0, v0
    blocks = (q[1:].reshape(n_blocks, L, n_modes), v[1:].reshape(n_blocks, L, n_modes))
    p_start = acc[:-1].reshape(n_blocks, L, n_modes)
    p_end = acc[1:].reshape(n_blocks, L, n_modes)
    _local_responses(solver, blocks, (p_start, p_end), q0, v0)
    starts = _block_starts(solver.transition, blocks)
    _add_free_responses(solver, blocks, starts, p_end)
    # Last: row 0 of the force is a step-start force of block 0 until here.
    acc[0] -= solver.rate * v0 + solver.omega**2 * q0
    return q, v, acc


def _local_responses(solver: ModalTransient, blocks, forces, q0, v0) -> None:
    """``x_{j+1} = Phi x_j + g_s p_j + g_e p_{j+1}`` within every block at once, block 0
    from the initial state and the others from rest.

    The force terms ``g_s p_j + g_e p_{j+1}`` do not depend on the state: they are
    written for the whole record first, in bulk, so the sequential loop is left with
    the free propagation ``Phi x_j`` (4 multiply-adds per step instead of 7).
    """
    (f11, f12), (f21, f22) = solver.transition.transpose(1, 2, 0)
    (s_q, s_v), (e_q, e_v) = solver.load_start.T, solver.load_end.T
    bq, bv = blocks
    p_start, p_end = forces
    n_blocks, L, n_modes = bq.shape
    chunk = max(1, _BLOCK_SLICE * 16 // max(n_blocks * n_modes, 1))  # ~2 MB temporaries
    tmp_big = np.empty((n_blocks, min(chunk, L), n_modes))
    for j0 in range(0, L, chunk):
        sl = slice(j0, min(j0 + chunk, L))
        t = tmp_big[:, : sl.stop - sl.start]
        for out, c_s, c_e in ((bq[:, sl], s_q, e_q), (bv[:, sl], s_v, e_v)):
            np.multiply(c_s, p_start[:, sl], out=out)
            np.multiply(c_e, p_end[:, sl], out=t)
            out += t
    prev_q, prev_v = np.zeros((n_blocks, n_modes)), np.zeros((n_blocks, n_modes))
    prev_q[0], prev_v[0] = q0, v0
    tmp = np.empty_like(prev_q)
    for j in range(L):
        if j:
            prev_q, prev_v = bq[:, j - 1], bv[:, j - 1]
        _add_product(bq[:, j], f11, prev_q, tmp)
        _add_product(bq[:, j], f12, prev_v, tmp)
        _add_product(bv[:, j], f21, prev_q, tmp)
        _add_product(bv[:, j], f22, prev_v, tmp)


def _block_starts(transition: np.ndarray, blocks) -> tuple[np.ndarray, np.ndarray]:
    """True states at the starts of blocks 1, 2, ...: block 0 ends on the true state;
    after it ``x_{(b+1)L} = Phi^L x_{bL} + z_{b, L-1}`` (``z``: response from rest)."""
    bq, bv = blocks
    n_blocks, L, n_modes = bq.shape
    (p11, p12), (p21, p22) = np.linalg.matrix_power(transition, L).transpose(1, 2, 0)
    sq, sv = np.empty((n_blocks - 1, n_modes)), np.empty((n_blocks - 1, n_modes))
    if n_blocks > 1:
        sq[0], sv[0] = bq[0, -1], bv[0, -1]
    for b in range(1, n_blocks - 1):
        sq[b] = p11 * sq[b - 1] + p12 * sv[b - 1] + bq[b, -1]
        sv[b] = p21 * sq[b - 1] + p22 * sv[b - 1] + bv[b, -1]
    return sq, sv


def _add_free_responses(solver: ModalTransient, blocks, starts, acc) -> None:
    """Add ``Phi^(j+1) x_{bL}`` to step ``j`` of blocks 1, 2, ..., then turn the force at
    that step into the acceleration ``p - c q' - w^2 q``."""
    bq, bv = blocks
    sq, sv = starts
    minus_c, minus_k = -solver.rate, -(solver.omega**2)
    power = solver.transition.copy()
    tmp = np.empty(bq.shape[::2])
    for j in range(bq.shape[1]):
        (g11, g12), (g21, g22) = power.transpose(1, 2, 0)
        for out, a, b in ((bq[1:, j], g11, g12), (bv[1:, j], g21, g22)):
            _add_product(out, a, sq, tmp[1:])
            _add_product(out, b, sv, tmp[1:])
        _add_product(acc[:, j], minus_c, bv[:, j], tmp)
        _add_product(acc[:, j], minus_k, bq[:, j], tmp)
        power = solver.transition @ power


def _add_product(out: np.ndarray, a: np.ndarray, b: np.ndarray, tmp: np.ndarray) -> None:
    """``out += a * b`` without allocating."""
    np.multiply(a, b, out=tmp)
    out += tmp


def _coupled_step_coefficients(
    omega: np.ndarray, damping: np.ndarray, dt: float, coupling: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``Phi`` (2n, 2n), ``G_s``, ``G_e`` (2n, n) from one ``4n x 4n`` exponential.

    The balanced coordinates of :func:`_step_coefficients`, mode by mode
    (``z = [s q, h q']``, input ``h^2 p / s``); the velocity block is ``-C h`` with no
    further scaling because every velocity carries the same factor ``h``; a stiffness
    coupling ``G`` enters the stiffness block as ``-h^2 G_ij / s_j``, as ``W^2`` does.
    """
    n = omega.size
    i = np.arange(n)
    big_w = omega * dt
    s = np.maximum(big_w, 1.0)
    Z = np.zeros((4 * n, 4 * n))
    Z[i, n + i] = s
    Z[n + i, i] = -big_w**2 / s
    if coupling is not None:
        Z[n : 2 * n, :n] -= dt**2 * coupling / s[None, :]
    Z[n : 2 * n, n : 2 * n] = -dt * damping
    Z[n + i, 2 * n + i] = s
    Z[2 * n + i, 3 * n + i] = 1.0
    E = linalg.expm(Z)
    T = np.concatenate([1.0 / s, np.full(n, 1.0 / dt)])  # x = T z
    transition = T[:, None] * E[: 2 * n, : 2 * n] / T[None, :]
    to_x = T[:, None] * (dt**2 / s)[None, :]  # input u = h^2 p / s
    load_end = to_x * E[: 2 * n, 3 * n :]
    load_start = to_x * (E[: 2 * n, 2 * n : 3 * n] - E[: 2 * n, 3 * n :])
    return transition, load_start, load_end


def _blocked_dense_recurrence(
    solver: CoupledModalTransient, p: np.ndarray, x0: np.ndarray
) -> np.ndarray:
    """States ``x_k`` (time-major, (n_steps, 2 n_modes)) of
    ``x_{k+1} = Phi x_k + f_k``, ``f_k = G_s p_k + G_e p_{k+1}``.

    The blocked evaluation of :func:`_blocked_recurrence` with dense ``Phi``: responses
    from rest inside all blocks at once, the block starts one after another with
    ``Phi^L``, then the free responses ``Phi^(j+1) x_{bL}`` of all blocks advanced
    together. Each of the ``2 L`` steps is one ``(n_b, 2n) @ (2n, 2n)`` product: twice
    the flops of the plain loop, but BLAS-3 and ``2 L + n_b`` Python steps instead of
    ``n_steps``. ``n_b = sqrt(n_steps)`` (fewest Python steps, widest products): against
    the plain loop (``n_b = 1``), 10,000 steps on one core, 3x faster at 3 modes and
    1.0x to 1.7x from 30 to 300 modes, where the doubled flops and BLAS-3 about cancel.
    """
    transition, n_state, m = solver.transition, x0.size, p.shape[1] - 1
    if m == 0:
        return x0[None, :].copy()
    n_blocks = max(int(np.sqrt(m)), 1)
    L = -(-m // n_blocks)
    n_blocks = -(-m // L)
    x = np.zeros((n_blocks * L + 1, n_state))  # rows past m + 1: padding, force zero
    x[0] = x0
    # The force terms do not depend on the state: all steps at once (BLAS-3), written
    # where the states go; the recurrence then adds Phi x_k in place.
    np.matmul(p[:, :-1].T, solver.load_start.T, out=x[1 : m + 1])
    x[1 : m + 1] += p[:, 1:].T @ solver.load_end.T
    blocks = x[1:].reshape(n_blocks, L, n_state)
    phi_t = transition.T  # row states: x_{k+1}^T = x_k^T Phi^T + f_k^T
    prev = np.zeros((n_blocks, n_state))
    prev[0] = x0
    tmp = np.empty_like(prev)
    for j in range(L):
        np.matmul(prev, phi_t, out=tmp)
        blocks[:, j] += tmp
        prev = blocks[:, j]
    if n_blocks > 1:
        phi_l_t = np.linalg.matrix_power(transition, L).T
        starts = np.empty((n_blocks - 1, n_state))  # true states x_{bL}, b = 1, 2, ...
        starts[0] = blocks[0, -1]
        for b in range(1, n_blocks - 1):
            starts[b] = starts[b - 1] @ phi_l_t + blocks[b, -1]
        free = starts
        for j in range(L):
            free = free @ phi_t
            blocks[1:, j] += free
    return x[: m + 1]


# --- Newmark direct integration -----------------------------------------------------


@dataclass(frozen=True)
class DirectResponse:
    """Response of the full model ``M x'' + C x' + K x = F`` at the samples.

    Attributes
    ----------
    t : ndarray, shape (n_steps,)
        Sample times ``k dt`` (s).
    x, xd, xdd : ndarray, shape (n_dof, n_steps)
        Displacement, velocity and acceleration of every DOF (model units per s^0, s^1,
        s^2); transposed views of time-major storage.
    """

    t: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    xdd: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def newmark(
    mass: Any,
    damping: Any,
    stiffness: Any,
    force: np.ndarray,
    dt: float,
    x0: np.ndarray | None = None,
    v0: np.ndarray | None = None,
) -> DirectResponse:
    r"""Average-acceleration Newmark integration of ``M x'' + C x' + K x = F``.

    With ``beta = 1/4``, ``gamma = 1/2`` (the trapezoidal rule):

    .. math::  x_{k+1} = x_k + h v_k + \tfrac{h^2}{4}(a_k + a_{k+1}), \quad
               v_{k+1} = v_k + \tfrac{h}{2}(a_k + a_{k+1}),

    and the equation of motion at ``t_{k+1}``. It is solved for ``a_{k+1}`` with
    ``S = M + (h/2) C + (h^2/4) K``, factorized once (SuperLU for sparse input, LAPACK
    LU for dense), which avoids the cancellation of recovering ``a`` from displacement
    differences. ``a_0`` solves ``M a_0 = F_0 - C v_0 - K x_0``.

    Unconditionally stable and second-order accurate; no numerical damping, and for
    ``C = 0``, ``F = 0`` the energy ``(v^T M v + x^T K x) / 2`` is conserved exactly.
    Its error is a period elongation: mode ``w`` oscillates at ``w_h`` with
    ``tan(w_h h / 2) = w h / 2``, so ``T_h / T - 1 ~ (w h)^2 / 12`` (0.8 % at 20 steps
    per period, 3.3 % at 10). Meant for checking the modal solution, not for
    production runs (Hughes 1987, sec. 9.3).

    Parameters
    ----------
    mass, damping, stiffness : ndarray or sparse, shape (n_dof, n_dof)
        ``M`` (nonsingular: massless DOFs must be condensed first), ``C``, ``K``.
    force : array_like, shape (n_dof, n_steps)
        Forces at the samples ``t_k = k dt``.
    dt : float
        Time step ``h`` (s), > 0.
    x0, v0 : array_like, shape (n_dof,), optional
        Initial displacement and velocity; zero by default.

    Returns
    -------
    DirectResponse

    Raises
    ------
    ModelError
        ``M`` or ``S`` singular.
    """
    M, C, K = _square_matrices(mass, damping, stiffness)
    n_dof = M.shape[0]
    F = finite_array("force", force)
    if F.ndim != 2 or F.shape[0] != n_dof or F.shape[1] < 1:
        raise InputError("force", F.shape, f"must have shape ({n_dof}, n_steps >= 1)")
    h = positive("dt", dt)
    x = np.empty((F.shape[1], n_dof))
    v = np.empty_like(x)
    a = np.empty_like(x)
    x[0], v[0] = _initial("x0", x0, n_dof), _initial("v0", v0, n_dof)
    a[0] = _factorize(M, "mass")(F[:, 0] - C @ v[0] - K @ x[0])
    solve = _factorize(M + (h / 2) * C + (h**2 / 4) * K, "effective mass M + h C/2 + h^2 K/4")
    for k in range(F.shape[1] - 1):
        x_pred = x[k] + h * v[k] + (h**2 / 4) * a[k]
        v_pred = v[k] + (h / 2) * a[k]
        a[k + 1] = solve(F[:, k + 1] - C @ v_pred - K @ x_pred)
        x[k + 1] = x_pred + (h**2 / 4) * a[k + 1]
        v[k + 1] = v_pred + (h / 2) * a[k + 1]
    t = np.arange(F.shape[1]) * h
    return DirectResponse(t=t, x=x.T, xd=v.T, xdd=a.T)


def _square_matrices(*matrices: Any) -> list[Any]:
    """M, C, K as CSR arrays if any is sparse, else dense float arrays, checked."""
    names = ("mass", "damping", "stiffness")
    if any(sparse.issparse(a) for a in matrices):
        out = [sparse.csr_array(a, dtype=float) for a in matrices]
        data = [a.data for a in out]
    else:
        out = [finite_array(name, a) for name, a in zip(names, matrices)]
        data = out
    shape = out[2].shape
    for name, a, values in zip(names, out, data):
        if a.ndim != 2 or a.shape != shape or shape[0] != shape[1] or shape[0] < 1:
            raise InputError(name, a.shape, f"must be square and match stiffness {shape}")
        if not np.all(np.isfinite(values)):
            raise InputError(name, "non-finite entries", "must be finite")
    return out


def _factorize(A: Any, name: str):
    """``b -> A^-1 b`` by SuperLU (sparse) or LAPACK LU (dense); ModelError if singular."""
    message = f"the {name} matrix is singular (massless or unconstrained DOFs)"
    if sparse.issparse(A):
        try:
            lu = splinalg.splu(sparse.csc_array(A))
        except RuntimeError as err:
            raise ModelError(message) from err
        return lu.solve
    with warnings.catch_warnings():
        warnings.simplefilter("error", linalg.LinAlgWarning)
        try:
            factors = linalg.lu_factor(A)
        except (linalg.LinAlgWarning, linalg.LinAlgError) as err:
            raise ModelError(message) from err
    if np.any(np.diag(factors[0]) == 0):
        raise ModelError(message)
    return lambda b: linalg.lu_solve(factors, b)


# --- validation --------------------------------------------------------------------


def _nonnegative_vector(name: str, value: Any) -> np.ndarray:
    array = finite_array(name, value)
    if array.ndim != 1 or array.size < 1:
        raise InputError(name, array.shape, "must be a 1-D array of >= 1 entries")
    if np.any(array < 0):
        raise InputError(name, array, "must be >= 0")
    return array


def _required(name: str, value: Any) -> Any:
    if value is None:
        raise InputError(name, MISSING, "is required")
    return value


def _uncoupled_damping(
    omega: np.ndarray, zeta: Any, rate: Any
) -> tuple[np.ndarray, np.ndarray]:
    """``(zeta, rate)`` of every mode from exactly one of them, checked."""
    if zeta is None and rate is None:
        raise InputError("zeta", MISSING, "is required: give the damping as ratios zeta "
                         "or as rates rate (1/s)")
    if zeta is not None and rate is not None:
        raise InputError("rate", rate, "cannot be given together with zeta: give the "
                         "damping either as ratios zeta or as rates rate (1/s)")
    name, value = ("zeta", zeta) if rate is None else ("rate", rate)
    given = _nonnegative_vector(name, value)
    if given.shape != omega.shape:
        raise InputError(name, given.shape, f"must have the shape of omega {omega.shape}")
    if rate is None:
        return given, 2.0 * given * omega
    # zeta = c / (2 w); a damper without a spring is infinitely overdamped
    ratio = np.divide(given, 2.0 * omega, out=np.where(given > 0, np.inf, 0.0),
                      where=omega > 0)
    return ratio, given


def _damping_matrix(value: Any, n: int) -> np.ndarray:
    """The symmetric part of a modal damping matrix, checked symmetric and semidefinite
    to round-off (:data:`_ROUND_OFF` of its largest entry or eigenvalue)."""
    C = finite_array("damping", value)
    if C.shape != (n, n):
        raise InputError("damping", C.shape,
                         f"must have shape ({n}, {n}): one row and column per mode")
    largest = float(np.max(np.abs(C)))
    asymmetry = float(np.max(np.abs(C - C.T)))
    if asymmetry > _ROUND_OFF * largest:
        raise InputError("damping", f"max |C - C^T| = {asymmetry:.3g}",
                         f"must be symmetric (to {_ROUND_OFF:g} of max |C| = {largest:.3g})")
    C = 0.5 * (C + C.T)
    eigenvalues = linalg.eigvalsh(C)
    if eigenvalues[0] < -_ROUND_OFF * float(np.max(np.abs(eigenvalues))):
        raise InputError("damping", f"smallest eigenvalue {eigenvalues[0]:.3g}",
                         "must be positive semidefinite (a damper only dissipates energy)")
    return C


def _coupling_matrix(value: Any, n: int) -> np.ndarray | None:
    """A modal stiffness coupling (n, n), finite; None stays None."""
    if value is None:
        return None
    G = finite_array("coupling", value)
    if G.shape != (n, n):
        raise InputError("coupling", G.shape,
                         f"must have shape ({n}, {n}): one row and column per mode")
    return G


def _modal_forces(force: Any, n: int) -> np.ndarray:
    p = finite_array("force", force)
    if p.ndim != 2 or p.shape[0] != n or p.shape[1] < 1:
        raise InputError("force", p.shape, f"must have shape ({n}, n_steps >= 1)")
    return p


def _initial(name: str, value: Any, n: int) -> np.ndarray:
    if value is None:
        return np.zeros(n)
    array = finite_array(name, value)
    if array.shape != (n,):
        raise InputError(name, array.shape, f"must have shape ({n},)")
    return array


def _warn_above_nyquist(omega: np.ndarray, dt: float, stacklevel: int) -> None:
    above = np.flatnonzero(omega * dt > _NYQUIST)
    if above.size:
        warnings.warn(
            f"{above.size} mode(s) above the Nyquist frequency pi/dt = {_NYQUIST / dt:.6g} "
            f"rad/s (highest omega = {omega.max():.6g} rad/s): their response at the "
            "samples is exact for the piecewise-linear force, but the samples alias it; "
            "reduce dt unless these modes respond quasi-statically",
            CoarseStepWarning,
            stacklevel=stacklevel,
        )

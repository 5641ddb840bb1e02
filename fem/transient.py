r"""Transient response: exact uncoupled modal equations, and a Newmark check integrator.

Modal equations
---------------
Each mode ``i`` obeys ``q'' + 2 zeta w q' + w^2 q = p(t)`` (``p`` is the modal force per
unit modal mass; for mass-normalized modes ``p = Y^T F``). With the state
``x = [q, q']^T`` this is ``x' = A x + b p`` with

.. math::  A = \begin{bmatrix} 0 & 1 \\ -w^2 & -2 \zeta w \end{bmatrix}, \qquad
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

The exponential exists for every ``w >= 0``, ``zeta >= 0``, so rigid-body modes
(``w = 0``: ``A`` nilpotent, ``q = q_0 + v_0 t + \iint p``), critical damping (``A``
defective) and overdamping need no special-case formulas; the closed forms of Nigam &
Jennings (1969) and Chopra (sec. 5.2) are the underdamped branch of this recurrence.
The result is exact, up to round-off, for a force that really is piecewise linear
between the samples, whatever the step: ``h`` limits only how well the samples
represent the real force and the response (see :class:`CoarseStepWarning`).

The exponentials are taken, batched over modes, in the balanced coordinates
``z = [s q, h q']`` with ``s = max(w h, 1)``, time in steps and input ``h^2 p / s``: for
a stiff mode (``w h > 1``) all entries of the 4x4 matrix are then of size ``w h``, so
scaling-and-squaring loses no relative accuracy; for ``w h < 1`` its norm is ~1 and the
coefficients come out to ~1e-16 relative even at ``w h = 1e-6`` (where closed-form
coefficient formulas lose ``eps / (w h)^2`` to cancellation). ``q'' = p - 2 zeta w q' - w^2 q`` at
each sample follows from the equation of motion (exact given exact ``q``, ``q'``).

The recurrence is evaluated in blocks: the record is cut into ``n_b`` blocks of ``L``
steps (``n_b`` such that one step across all blocks is ~16k numbers, at most
``sqrt(n_steps)``). First the response inside every block, from rest, is advanced for
all blocks at once; then the true block-start states follow one block after another,
``x_{(b+1)L} = Phi^L x_{bL} + (block b's response from rest)``; last ``Phi^j x_{bL}`` is
added to step ``j`` of every block. It is the same linear recurrence re-associated
(round-off of the same size) in ``2 L + n_b`` vectorized numpy steps instead of
``n_steps``: per-call overhead vanishes even for a few modes, and no compiled code is
needed.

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
from fem.errors import InputError, ModelError

# Samples cannot represent an oscillation above the Nyquist frequency: w h > pi.
_NYQUIST = np.pi
# The blocked recurrence works on (n_blocks, n_modes) slices of about this many numbers
# (128 kB): cache-resident, and large enough to amortize numpy's per-call overhead.
_BLOCK_SLICE = 16384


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


@dataclass(frozen=True, eq=False)
class ModalTransient:
    """Set-up-once exact solver for ``q'' + 2 zeta w q' + w^2 q = p(t)``, mode by mode.

    Parameters
    ----------
    omega : array_like, shape (n_modes,)
        Circular frequencies ``w`` (rad/s), finite and >= 0; ``0`` for rigid-body modes.
    zeta : array_like, shape (n_modes,)
        Damping ratios (fraction of critical), finite and >= 0; ``>= 1`` is critically or
        over-damped, handled exactly. Irrelevant for a rigid-body mode.
    dt : float
        Sample spacing ``h`` (s) of the forces, > 0.

    Attributes
    ----------
    transition : ndarray, shape (n_modes, 2, 2)
        ``Phi = exp(A dt)``, mapping ``[q, q']`` at ``t_k`` to ``t_{k+1}`` (free motion).
    load_start, load_end : ndarray, shape (n_modes, 2)
        ``g_s``, ``g_e``: contributions of ``p_k`` and ``p_{k+1}`` to ``[q, q']`` at
        ``t_{k+1}``.

    Warns
    -----
    CoarseStepWarning
        When some ``omega * dt > pi`` (above the Nyquist frequency of the samples).

    Notes
    -----
    The equations must be uncoupled: rigid-body modes coupled by a follower thrust
    (:attr:`fem.eigen.EigenSolution.rigid_coupling` non-zero) are outside this solver.
    :meth:`solve` holds three arrays of the force's size (``q``, ``q'``, ``q''``; the
    force is copied time-major and becomes ``q''`` in place): 2.4 GB for 1,000 modes by
    100,000 steps.

    Examples
    --------
    Unit step force on a 1 rad/s oscillator: ``q = 1 - cos t``.

    >>> import numpy as np
    >>> solver = ModalTransient(np.array([1.0]), np.array([0.0]), dt=0.1)
    >>> res = solver.solve(np.ones((1, 32)))
    >>> bool(np.allclose(res.q[0], 1 - np.cos(res.t), rtol=0, atol=1e-14))
    True
    """

    omega: np.ndarray
    zeta: np.ndarray
    dt: float
    transition: np.ndarray = field(init=False, repr=False)
    load_start: np.ndarray = field(init=False, repr=False)
    load_end: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        omega = _nonnegative_vector("omega", self.omega)
        zeta = _nonnegative_vector("zeta", self.zeta)
        if zeta.shape != omega.shape:
            raise InputError("zeta", zeta.shape, f"must have the shape of omega {omega.shape}")
        dt = positive("dt", self.dt)
        _warn_above_nyquist(omega, dt)
        transition, load_start, load_end = _step_coefficients(omega, zeta, dt)
        for name, value in (
            ("omega", omega), ("zeta", zeta), ("dt", dt), ("transition", transition),
            ("load_start", load_start), ("load_end", load_end),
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
        p = finite_array("force", force)
        if p.ndim != 2 or p.shape[0] != n or p.shape[1] < 1:
            raise InputError("force", p.shape, f"must have shape ({n}, n_steps >= 1)")
        q_start = _initial("q0", q0, n)
        v_start = _initial("v0", v0, n)
        n_steps = p.shape[1]
        q, qd, qdd = _blocked_recurrence(self, p, q_start, v_start)
        t = np.arange(n_steps) * self.dt
        return ModalResponse(t=t, q=q[:n_steps].T, qd=qd[:n_steps].T, qdd=qdd[:n_steps].T)


def solve_modal(
    omega: np.ndarray,
    zeta: np.ndarray,
    force: np.ndarray,
    dt: float,
    q0: np.ndarray | None = None,
    v0: np.ndarray | None = None,
) -> ModalResponse:
    """One-call form of ``ModalTransient(omega, zeta, dt).solve(force, q0, v0)``.

    Set up a :class:`ModalTransient` instead to solve many load cases with one model.
    """
    return ModalTransient(omega, zeta, dt).solve(force, q0, v0)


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
    omega: np.ndarray, zeta: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``Phi``, ``g_s``, ``g_e`` of every mode from one batched 4x4 exponential.

    Balanced coordinates (see the module docstring): ``z = T^-1 x`` with
    ``T = diag(1/s, 1/h)``, time ``h sigma``, input ``u = h^2 p / s``, so that
    ``dz/dsigma = [[0, s], [-W^2/s, -2 zeta W]] z + [0, s]^T u`` with ``W = w h``.
    """
    big_w = omega * dt
    s = np.maximum(big_w, 1.0)
    Z = np.zeros((omega.size, 4, 4))
    Z[:, 0, 1] = s
    Z[:, 1, 0] = -big_w**2 / s
    Z[:, 1, 1] = -2.0 * zeta * big_w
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
    acc[0] -= 2.0 * solver.zeta * solver.omega * v0 + solver.omega**2 * q0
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
    that step into the acceleration ``p - 2 zeta w q' - w^2 q``."""
    bq, bv = blocks
    sq, sv = starts
    minus_c, minus_k = -2.0 * solver.zeta * solver.omega, -(solver.omega**2)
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


def _initial(name: str, value: Any, n: int) -> np.ndarray:
    if value is None:
        return np.zeros(n)
    array = finite_array(name, value)
    if array.shape != (n,):
        raise InputError(name, array.shape, f"must have shape ({n},)")
    return array


def _warn_above_nyquist(omega: np.ndarray, dt: float) -> None:
    above = np.flatnonzero(omega * dt > _NYQUIST)
    if above.size:
        warnings.warn(
            f"{above.size} mode(s) above the Nyquist frequency pi/dt = {_NYQUIST / dt:.6g} "
            f"rad/s (highest omega = {omega.max():.6g} rad/s): their response at the "
            "samples is exact for the piecewise-linear force, but the samples alias it; "
            "reduce dt unless these modes respond quasi-statically",
            CoarseStepWarning,
            stacklevel=4,
        )

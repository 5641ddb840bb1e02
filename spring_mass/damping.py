r"""Dashpot calibration to target modal damping (seed 001 eq. 59) and its check by a
damped (complex) eigen-analysis.

For light damping the damping ratio of mode ``n`` is, to first order,

.. math:: \zeta_n \approx \sum_j c_j \frac{(\phi_n(f_j) - \phi_n(a_j))^2}{2 \omega_n M_n},

linear in the dashpot constants ``c_j``. Given targets for some modes the constants
follow by non-negative least squares (a dashpot cannot create energy), exact when there
are as many independent dashpots as targets. The complex eigenvalues ``s`` of the damped
system then give the true ratios ``-Re s / |s|``; their difference from the targets is
the error of the small-damping approximation (it neglects the modal coupling by a
damping matrix that is not proportional).

Dashpots at fixed positions cannot reach every set of targets. The second model,
:func:`calibrate_modal_damping`, always does: classical modal damping

.. math:: C = M \Phi\, \mathrm{diag}(2 \zeta_n \omega_n)\, \Phi^T M,

with the mass-normalized modes ``Phi`` (``Phi^T M Phi = I``), so that
``Phi^T C Phi = diag(2 zeta_n omega_n)``: the modes stay uncoupled and the complex modes
have exactly the ratios ``zeta_n``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import linalg, optimize

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from spring_mass.chain import Chain, Dashpot, ModalDamping


@dataclass(frozen=True)
class DashpotCalibration:
    """Result of :func:`calibrate_dashpots`.

    Attributes
    ----------
    chain : the chain with the calibrated dashpots
    frequency : (n_targets,) undamped frequencies of the targeted modes (Hz)
    target : (n_targets,) requested damping ratios
    predicted : (n_targets,) ratios eq. 59 predicts with its own fitted constants
        (equal to the targets when the fit is exact)
    achieved : (n_targets,) ratios of the damped complex modes of ``chain``
    constants : (n_dashpots,) the dashpot constants (N s/m), in the order of the pairs
    """

    chain: Chain
    frequency: np.ndarray
    target: np.ndarray
    predicted: np.ndarray
    achieved: np.ndarray
    constants: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def approximation_error(self) -> np.ndarray:
        """``achieved - target``: what remains of the small-damping formula's error."""
        return self.achieved - self.target


def calibrate_dashpots(
    chain: Chain,
    pairs: Sequence[tuple[int, int]],
    zeta: Sequence[float],
    config: str = "launcher",
    refine: int = 0,
) -> DashpotCalibration:
    """Dashpot constants between node ``pairs`` that give the first ``len(zeta)``
    elastic modes of ``config`` the damping ratios ``zeta``.

    With ``refine`` > 0 the fit is corrected that many times by the complex-mode
    ratios (fixed-point iteration on the targets), for damping too heavy or too
    non-proportional for eq. 59 alone; ``predicted`` stays the first, uncorrected fit.

    Raises
    ------
    InputError
        No pair, a pair joining a node to itself, a target outside [0, 1), or more
        targets than the model has elastic modes.
    """
    z = _ratios(zeta)
    pairs = [(int(f), int(a)) for f, a in pairs]
    if not pairs:
        raise InputError("pairs", pairs, "needs at least one dashpot position")
    for f, a in pairs:
        if f == a or not (0 <= f < chain.n and 0 <= a < chain.n):
            raise InputError("pairs", (f, a), f"must join two different nodes in [0, {chain.n})")
    modes = chain.modes(config)
    r = modes.n_rigid
    _check_count(z, chain.n - r)
    phi = modes.shapes[:, r:r + z.size]
    w = modes.omega[r:r + z.size]
    f_idx, a_idx = np.array(pairs).T
    # Influence of dashpot j on mode n: (relative displacement)^2 / (2 w_n M_n), M_n = 1.
    influence = ((phi[f_idx] - phi[a_idx]) ** 2).T / (2 * w[:, None])
    def fit(goal: np.ndarray) -> np.ndarray:
        return _nonnegative_min_norm(influence, goal)

    def attach(c: np.ndarray) -> Chain:
        return chain.with_dashpots([
            Dashpot(f, a, float(cj), f"{chain.names[f]}-{chain.names[a]}")
            for (f, a), cj in zip(pairs, c)])

    c = fit(z)
    predicted = influence @ c
    miss = np.max(np.abs(predicted - z))
    if miss > 1e-3 * max(float(z.max()), 1e-12):
        raise ModelError(
            f"dashpots at these {len(pairs)} positions cannot give the damping ratios {z} "
            f"(the best non-negative fit of eq. 59 gives {np.round(predicted, 5)}): set "
            f"[longitudinal] {DAMPING_MODEL_KEY} = \"modal\" to apply the ratios as modal "
            "damping, or ask for fewer targets"
        )
    achieved = complex_damping(attach(c), config)[r:r + z.size]
    best = (np.max(np.abs(achieved - z)), c, achieved)
    goal = z.copy()
    for _ in range(refine):
        # Fixed-point correction: ask eq. 59 for what the complex modes missed; stop when
        # it no longer improves (heavy damping can make the iteration stall or diverge).
        goal = np.clip(goal + (z - achieved), 0.0, None)
        c = fit(goal)
        if np.max(np.abs(influence @ c - goal)) > 1e-3 * max(float(goal.max()), 1e-12):
            break  # the corrected targets are out of reach
        achieved = complex_damping(attach(c), config)[r:r + z.size]
        err = np.max(np.abs(achieved - z))
        if err >= best[0]:
            break
        best = (err, c, achieved)
    _, c, achieved = best
    if refine and best[0] > 0.02 * float(z.max()):
        warnings.warn(
            f"dashpot calibration reaches damping ratios {np.round(achieved, 5)} for targets "
            f"{z} (complex modes); the damping is too heavy or too non-proportional for "
            f"these dashpot positions (set [longitudinal] {DAMPING_MODEL_KEY} = \"modal\" "
            "to apply the ratios exactly as modal damping)", stacklevel=2)
    return DashpotCalibration(
        chain=attach(c),
        frequency=w / (2 * np.pi),
        target=z,
        predicted=predicted,
        achieved=achieved,
        constants=c,
    )


#: The vehicle-file key (of ``[longitudinal]``) that chooses the damping model; the
#: calibration's failure message names it.
DAMPING_MODEL_KEY = "damping_model"


def _ratios(zeta: Sequence[float]) -> np.ndarray:
    z = np.asarray(zeta, float)
    if z.ndim != 1 or z.size == 0 or not np.all(np.isfinite(z)) or np.any((z < 0) | (z >= 1)):
        raise InputError("zeta", zeta, "needs one or more damping ratios in [0, 1)")
    return z


def _check_count(z: np.ndarray, n_elastic: int) -> None:
    if z.size > n_elastic:
        raise InputError("zeta", z.size, f"asks for more modes than the {n_elastic} elastic ones")


@dataclass(frozen=True)
class ModalDampingCalibration:
    """Result of :func:`calibrate_modal_damping` (the fields of
    :class:`DashpotCalibration` that apply).

    Attributes
    ----------
    chain : the chain with the modal damping (and no dashpots)
    frequency : (n_targets,) undamped frequencies of the targeted modes (Hz)
    target : (n_targets,) requested damping ratios
    achieved : (n_targets,) ratios of the damped complex modes of ``chain`` (equal to
        the targets to round-off)
    damping : the damping matrices the chain carries
    """

    chain: Chain
    frequency: np.ndarray
    target: np.ndarray
    achieved: np.ndarray
    damping: ModalDamping

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def approximation_error(self) -> np.ndarray:
        """``achieved - target``: round-off only (classical damping is exact)."""
        return self.achieved - self.target


def calibrate_modal_damping(chain: Chain, zeta: Sequence[float],
                            config: str = "launcher") -> ModalDampingCalibration:
    """Classical modal damping that gives the first ``len(zeta)`` elastic modes of
    ``config`` the ratios ``zeta`` exactly; it replaces the chain's dashpots.

    Every elastic mode beyond the targets gets the last target ratio. A constant
    extension is the usual choice of loads analysis (a flat damping table): it keeps
    the high modes, which an instantaneous release excites, as lightly damped as the
    targets, where stiffness-proportional damping (growing with frequency) would damp
    them out and lower the release peaks unconservatively.

    The chain carries one matrix on the launcher and one off it
    (:class:`~spring_mass.chain.ModalDamping`): each is built on the modes of its own
    configuration, elastic mode ``n`` of either with the ratio of target ``n`` (the
    rigid-body mode of the free missile undamped: no force resists a rigid translation
    in flight). The targets of ``config`` are exact; the other configuration gets the
    same ratios mode by mode.

    Parameters
    ----------
    chain : the longitudinal model.
    zeta : target ratios of the first elastic modes of ``config``, each in [0, 1).
    config : "launcher" (default, as :func:`calibrate_dashpots`) or "free".

    Raises
    ------
    InputError
        A target outside [0, 1), more targets than the model has elastic modes, or a
        bad ``config``.

    Example
    -------
    >>> from spring_mass.chain import Chain
    >>> ch = Chain.build([("a", 0.0, 1.0), ("b", 1.0, 2.0)], [("a", "b", 1e4)], "b",
    ...                  1e5, "b", gravity=9.80665)
    >>> cal = calibrate_modal_damping(ch, [0.03])
    >>> [round(float(v), 12) for v in complex_damping(cal.chain)]
    [0.03, 0.03]
    """
    z = _ratios(zeta)
    if config not in ("launcher", "free"):
        raise InputError("config", config, "must be 'launcher' or 'free'")
    both = {c: chain.modes(c) for c in ("launcher", "free")}
    _check_count(z, chain.n - both[config].n_rigid)
    matrices, ratios = {}, {}
    for c, modes in both.items():
        r = modes.n_rigid
        per_mode = np.concatenate([np.zeros(r), z, np.full(chain.n - r - z.size, z[-1])])
        MPhi = chain.mass[:, None] * modes.shapes
        C = (MPhi * (2.0 * per_mode * modes.omega)) @ MPhi.T
        matrices[c], ratios[c] = 0.5 * (C + C.T), per_mode
    md = ModalDamping(matrices["launcher"], matrices["free"], ratios["launcher"],
                      ratios["free"])
    damped = chain.undamped().with_modal_damping(md)
    r = both[config].n_rigid
    achieved = complex_damping(damped, config)[r:r + z.size]
    return ModalDampingCalibration(damped, both[config].frequency[r:r + z.size], z,
                                   achieved, md)


def _nonnegative_min_norm(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Non-negative c with A c = b in least squares, of small norm: bounded least squares
    on [A; mu I] c = [b; 0] with mu = 1e-6 |A|. The norm penalty spreads the damping over
    all dashpots instead of the few a plain NNLS picks, which keeps each dashpot light
    and the small-damping formula accurate; at 1e-6 it changes the fit by ~1e-12."""
    mu = 1e-6 * np.linalg.norm(A)
    aug = np.vstack([A, mu * np.eye(A.shape[1])])
    rhs = np.concatenate([b, np.zeros(A.shape[1])])
    return optimize.lsq_linear(aug, rhs, bounds=(0.0, np.inf), tol=1e-12).x


def complex_damping(chain: Chain, config: str = "launcher") -> np.ndarray:
    """Damping ratios of the damped modes, ordered like the undamped modes (rigid-body
    modes: 0).

    The poles ``s`` of the first-order system are matched one-to-one to the undamped
    modes by the mass-weighted projection of their shapes (an assignment problem,
    ``scipy.optimize.linear_sum_assignment``, so no two modes share a pole). An
    underdamped mode is a conjugate pair, ``zeta = -Re s / |s|``; an overdamped one is a
    pair of real poles ``s1, s2``, ``zeta = -(s1 + s2) / (2 sqrt(s1 s2)) >= 1``. The
    ``2 n_rigid`` poles of the rigid-body modes (zero, from the model) are set aside."""
    n = chain.n
    if not chain.is_damped:
        return np.zeros(n)
    K = chain.stiffness(launcher=config == "launcher").toarray()
    C = chain.damping(config).toarray()
    m = chain.mass
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K / m[:, None], -C / m[:, None]]])
    s, V = linalg.eig(A)
    modes = chain.modes(config)
    r = modes.n_rigid
    keep = np.argsort(np.abs(s))[2 * r:]  # the rigid-body poles are the 2r nearest zero
    s, V = s[keep], V[:n, keep]
    # Candidates: one per conjugate pair, and one per pair of real poles (an overdamped
    # mode), the two real poles of a mode paired by the likeness of their shapes.
    groups = [[j] for j in np.flatnonzero(s.imag > 0)] + _pair_real_poles(s, V, m)
    phi = modes.shapes[:, r:]
    shape = np.column_stack([V[:, g[0]] for g in groups])
    proj = np.abs(phi.T @ (m[:, None] * shape))
    proj /= np.linalg.norm(proj, axis=0, keepdims=True)
    rows, cols = optimize.linear_sum_assignment(-proj)
    zeta = np.zeros(n)
    for i, j in zip(rows, cols):
        g = groups[j]
        if len(g) == 1:
            zeta[r + i] = -s[g[0]].real / abs(s[g[0]])
        else:
            s1, s2 = s[g[0]].real, s[g[1]].real
            zeta[r + i] = -(s1 + s2) / (2.0 * np.sqrt(s1 * s2))
    # Dashpots only dissipate: a ratio below zero is round-off of an undamped pole.
    return np.maximum(zeta, 0.0)


def _pair_real_poles(s: np.ndarray, V: np.ndarray, m: np.ndarray) -> list[list[int]]:
    """Group the real poles two by two: the two poles of an overdamped mode share its
    shape, so pair greedily by the largest mass-weighted shape correlation."""
    real = [int(j) for j in np.flatnonzero(s.imag == 0)]
    if len(real) % 2:
        raise ModelError("an odd number of real poles: the damping model is degenerate")
    U = V[:, real].real
    U = U / np.sqrt(np.einsum("ij,i,ij->j", U, m, U))
    corr = np.abs(U.T @ (m[:, None] * U))
    np.fill_diagonal(corr, -1.0)
    pairs, free = [], set(range(len(real)))
    while free:
        idx = sorted(free)
        sub = corr[np.ix_(idx, idx)]
        a, b = np.unravel_index(np.argmax(sub), sub.shape)
        pairs.append([real[idx[a]], real[idx[b]]])
        free -= {idx[a], idx[b]}
    return pairs

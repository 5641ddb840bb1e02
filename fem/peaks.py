r"""True extremes of a linear response between its samples.

Why
---
A response sampled every ``h`` misses a crest that falls between two samples by up to
``h^2 |y''| / 8``: ``1 - cos(pi / 20)`` = 1.2 % of an oscillation sampled 20 times per
period, 5e-4 at 100. The samples of a linear time-invariant system driven by an input
linear between them (first-order hold) are exact, and so is the response *between*
them: this module finds the largest and smallest value of every output over the whole
time line, not over the samples, and when it occurs.

The continuous solution
-----------------------
The system is ``x' = A x + B u`` with ``u`` linear on each step ``[t_k, t_k + h]``. With
the augmented state ``z = [x, u, u']`` (``u'`` the step's constant slope) it is the free
system ``z' = Z z``,

.. math::  Z = \begin{bmatrix} A & B & 0 \\ 0 & 0 & I \\ 0 & 0 & 0 \end{bmatrix},
           \qquad z(t_k + s) = e^{Z s} z_k, \quad 0 \le s \le h

(Van Loan 1978; the recurrence of :class:`fem.transient.ModalTransient` is this at
``s = h``). An output ``y = C x + D u`` (a section moment by mode displacement, or by
mode acceleration, whose quasi-static part is ``D u``) is ``y(t_k + s) = r e^{Z s} z_k``
with the row ``r = [C, D, 0]``, and its derivatives are ``r Z^j e^{Z s} z_k``: exact.

Between samples: a Chebyshev expansion of the exponential
---------------------------------------------------------
``s -> e^{Z s}`` does not depend on the step: it is expanded once per search, on the
step cut into ``p`` pieces of length ``delta = h / p``. On the first piece, in
Chebyshev polynomials of its local variable ``sigma`` in ``[-1, 1]``,
``e^{Z (sigma + 1) delta / 2} = sum_c E_c T_c(sigma)``, from :data:`NODES` (12)
exponentials at the Chebyshev points (``scipy.linalg.expm`` of the balanced matrix).
Each entry is a sum of ``s^m e^{lambda s}``; with ``p`` such that ``rho delta <= 1/2``
(``rho`` the spectral radius of ``A``: one piece at 12.6 or more samples per period of
the fastest mode) the coefficients of such a function fall like
``2 (|lambda| delta / 4)^c / c!`` (the Bessel coefficients of the exponential;
Trefethen 2013, ch. 8), 6e-20 at ``c = 12``: the expansion is the exponential to
round-off. The other pieces need no expansion of their own: ``e^{Z (j delta + s)} =
e^{Z s} e^{Z j delta}``, so piece ``j``'s coefficients are ``E_c P^j`` with
``P = e^{Z delta}``, and ``y`` on piece ``j`` of step ``k`` is the polynomial with
coefficients ``a_c = (r E_c) (P^j z_k)``: the row times the expansion, and the state at
the piece's start, ``j`` products of ``P`` with ``z_k``, made for the steps searched
only. The expansion holds ``(NODES + 3) nz^2`` numbers (``E_c``, ``P``, the bound ``S``
of the screening and ``e^{Zh}``) however many pieces there are, where one expansion per
piece held ``p NODES nz^2`` (2.9 GB for the release of the default vehicle, its liquid
lumped, with all its 163 modes on the step of 10: 328 states, 281 pieces).

Which steps are searched (screening, rigorous)
----------------------------------------------
On a step, ``y`` exceeds the larger of its end values by at most ``h^2 max|y''| / 8``
(the linear interpolant's error), and ``max|y''|`` is bounded from exact derivatives at
the step's ends and sums of coefficient magnitudes (``|T_c| <= 1``; see
:class:`_StepBound`). Only steps that can beat the largest sample by more than the
round-off of the output (:data:`RTOL` of its size, of the size of its terms where they
cancel, and of the largest output of the set) are searched: the one or two next to a
sampled crest, a few per output; the comparison with the samples is the only work done
over all of them. Outputs whose maps agree so closely that they differ by less than
:data:`TWIN_RTOL` of the largest output at every time share one search.

Inside a searched step (branch and bound)
-----------------------------------------
On a piece, with ``d1, d2, d3`` the Chebyshev coefficients of ``y', y'', y'''``
(in ``sigma``), all bounds are sums of coefficient magnitudes:

- ``y <= max(y(-1), y(1)) + sum |d2_c| / 2``: a piece that cannot beat the best value
  found is dropped;
- ``|y'(0)| > sum |d2_c|``: ``y`` is monotone, its extreme is an end;
- ``|y''(0)| > sum |d3_c|``: ``y'`` is monotone, so a crest is the one zero of ``y'``
  where it changes sign from + to -, found by Newton's method kept inside the bracket
  (bisection where a Newton step would leave it) to ``4 eps`` of the piece;
- otherwise the piece is halved (its coefficients re-expanded on each half, exactly) and
  the halves are searched the same way, at most :data:`DEPTH` times.

Coefficients below 1 % of the round-off tolerance are dropped first: they are noise,
which the derivative bounds amplify and a halving does not shrink.
The crest is where ``y' = 0`` to round-off, so its value carries no error of the root's
position (``y'' ds^2 / 2``); the peak is exact to the round-off of the state, ~1e-15 of
the output's size.

Cost: the outputs at the samples (one product of the output rows with the states, which
a caller forms anyway) and two comparisons of them with a threshold; the few steps
searched cost ``p`` 12-term polynomials each. On the default vehicle's release (3320
output histories of 897 samples) 8e-4 of the steps are searched, for the maxima and the
minima; on its distributed-liquid release with all 171 modes (56772 outputs of 2666
samples, 32 pieces a step) 2.3 steps an output, 23 s where the samples alone cost 7 s.

When the extremes are the samples'
----------------------------------
With a :class:`CoarsePeaksWarning`, when the expansion would exceed
:data:`MAX_EXPANSION` numbers (more than 528 states, inputs and their slopes included),
or when the step is so coarse for the fastest rate that ``p`` times the number of
outputs exceeds :data:`MAX_SEARCH`: the search would take minutes (70 s for that
release with all 163 modes, 281 pieces a step for 51508 outputs). The samples
themselves are exact; a step that resolves the fastest rate, or fewer modes, gives the
peaks between them.

References: C. F. Van Loan, "Computing integrals involving the matrix exponential",
*IEEE Trans. Autom. Control* 23 (1978) 395-404; L. N. Trefethen, *Approximation Theory
and Approximation Practice* (SIAM 2013), ch. 3, 8 and 21 (Chebyshev series, their
convergence for entire functions, coefficient bounds); C. Moler & C. Van Loan,
"Nineteen dubious ways to compute the exponential of a matrix, twenty-five years
later", *SIAM Review* 45 (2003) 3-49 (balancing before scaling and squaring).

Units: consistent units; time in the system's time unit (s), outputs in theirs.

Example
-------
A 1 rad/s oscillator released from ``q = 1``: ``q = cos t`` has its first trough at
``t = pi``, between the samples of a 0.3 s grid.

>>> import numpy as np
>>> from fem.peaks import FirstOrderHold, HeldHistory, OutputMap
>>> sys = FirstOrderHold.modal(np.array([1.0]), np.array([0.0]), np.zeros((1, 0)), 0.3)
>>> t = np.arange(12) * 0.3
>>> hist = HeldHistory(sys, np.vstack([np.cos(t), -np.sin(t)]), np.zeros((0, 12)))
>>> low = hist.extremes(OutputMap(np.array([[1.0, 0.0]])))
>>> bool(abs(low.minimum[0] + 1) < 1e-14), bool(abs(low.time_of_minimum[0] - np.pi) < 1e-9)
(True, True)
"""

from __future__ import annotations

import warnings
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.polynomial import chebyshev as cheb
from scipy import linalg

from fem.checks import finite_array, positive
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError

#: Chebyshev points (and coefficients) per piece of a step: with ``rho delta <= 1/2``
#: the next coefficient is below 6e-20 of the exponential (module docstring).
NODES = 12
#: Largest ``rho delta`` of a piece (``rho``: spectral radius of ``A``).
PIECE_RATE = 0.5
#: Outputs whose maps make them differ by less than this fraction of the largest
#: output's size at every time share one search (see _twins).
TWIN_RTOL = 1e-12
#: Largest expansion (numbers) a search sets up: 32 MB (``(NODES + 3) nz^2``: up to
#: 528 states).
MAX_EXPANSION = 1 << 22
#: Largest ``pieces * outputs`` a search takes on: the pieces it would search if every
#: output had one step searched. Outputs have 2 to 7 searched steps each for the maxima
#: and as many for the minima, at ~0.6 us a piece for 330 states: up to ~40 s.
MAX_SEARCH = 1 << 22
#: Halvings of a piece at most before its largest end or midpoint value is taken (never
#: reached in the tests: a crest's ``y''`` settles the monotonicity of ``y'`` at once).
DEPTH = 8
#: Gains below this fraction of an output's size (or of its terms' size, where they
#: cancel) are round-off, not searched.
RTOL = 1e-13
# The screening bound of every step by matrix products when more than 1/_DENSE of the
# steps pass the first test (gathering rows per step costs ~10 times more per step).
_DENSE = 16
# Even derivatives taken exactly at the ends of a screened step (y'', y'''', y^(6)).
_EXACT_ORDERS = 3
# Coefficients below this fraction of the tolerance are dropped (see _chop).
_CHOP = 0.01
# Newton iterations on y' within a bracket; converges in ~5, bisection bounds the rest.
_ITERATIONS = 60
# Newton has converged when its step is this small in sigma (a few ulps of the piece).
_STEP_TOL = 4 * np.finfo(float).eps
# Output rows and candidate steps handled together (bounded work arrays, ~32 MB).
_ROW_VALUES = 1 << 22
_BATCH = 1 << 13


def _chebyshev_tables(m: int):
    """Nodes ``x`` (first kind), the map ``Q`` from values at the nodes to coefficients,
    the basis at -1, 0, 1 and the re-expansions ``H`` on the left and right halves."""
    k = np.arange(m)
    x = np.cos(np.pi * (k + 0.5) / m)
    Q = (2.0 / m) * np.cos(np.pi * np.outer(k + 0.5, k) / m)
    Q[:, 0] *= 0.5
    basis = cheb.chebvander(np.array([-1.0, 0.0, 1.0]), m - 1)  # (3, m): T_c at -1, 0, 1
    halves = tuple(cheb.chebvander(0.5 * (x + sign), m - 1).T @ Q for sign in (-1.0, 1.0))
    # a @ derivative[j]: the coefficients of the (j+1)-th derivative, padded to m
    eye = np.eye(m)
    derivative = np.stack([np.pad(cheb.chebder(eye, j, axis=1), ((0, 0), (0, j)))
                           for j in (1, 2, 3)])
    return x, Q, basis, halves, derivative


_X, _Q, _BASIS, _HALVES, _DERIVATIVE = _chebyshev_tables(NODES)


class CoarsePeaksWarning(UserWarning):
    """The extremes are the samples': the step is so coarse for the system's fastest
    rate that the search would exceed :data:`MAX_SEARCH` pieces, or the system is too
    large to expand the exponential within :data:`MAX_EXPANSION` numbers."""


# --- results ------------------------------------------------------------------------


@dataclass(frozen=True)
class Extremes:
    """Largest and smallest value of each output over a time window, and when.

    Attributes
    ----------
    maximum, minimum : ndarray, shape (...)
        Signed extremes, in the output's units.
    time_of_maximum, time_of_minimum : ndarray, shape (...)
        When they occur (s).
    """

    maximum: np.ndarray
    minimum: np.ndarray
    time_of_maximum: np.ndarray
    time_of_minimum: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def peak(self) -> np.ndarray:
        """Largest magnitude ``max |y|``."""
        return np.maximum(self.maximum, -self.minimum)

    @property
    def time_of_peak(self) -> np.ndarray:
        """When ``|y|`` is largest (the maximum's time on a tie)."""
        return np.where(self.maximum >= -self.minimum, self.time_of_maximum,
                        self.time_of_minimum)

    def reshape(self, shape: tuple[int, ...]) -> Extremes:
        return Extremes(*(np.reshape(v, shape) for v in (
            self.maximum, self.minimum, self.time_of_maximum, self.time_of_minimum)))


def sampled_extremes(values: np.ndarray, t: np.ndarray) -> Extremes:
    """Extremes over the samples only (last axis of ``values`` is time ``t``): for
    histories without an exact description between samples (a Newmark integration)."""
    y = np.asarray(values, float)
    hi, lo = np.argmax(y, axis=-1), np.argmin(y, axis=-1)
    times = np.asarray(t, float)
    return Extremes(np.take_along_axis(y, hi[..., None], -1)[..., 0],
                    np.take_along_axis(y, lo[..., None], -1)[..., 0], times[hi], times[lo])


def combine(parts: Sequence[Extremes]) -> Extremes:
    """Extremes over the union of the windows of ``parts`` (the earlier part on a tie)."""
    if not parts:
        raise InputError("parts", parts, "needs at least one Extremes")
    out = parts[0]
    for p in parts[1:]:
        up, down = p.maximum > out.maximum, p.minimum < out.minimum
        out = Extremes(np.where(up, p.maximum, out.maximum),
                       np.where(down, p.minimum, out.minimum),
                       np.where(up, p.time_of_maximum, out.time_of_maximum),
                       np.where(down, p.time_of_minimum, out.time_of_minimum))
    return out


# --- the system ---------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class FirstOrderHold:
    """``x' = A x + B u`` with ``u`` linear between samples ``dt`` apart: what the exact
    solution between samples needs (:meth:`expansion` expands ``e^{Z s}`` over a step).

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix (1/s).
    B : array_like, shape (n, n_u)
        Input matrix (``n_u = 0``: free motion).
    dt : float
        Sample spacing ``h`` (s), > 0.

    Attributes
    ----------
    generator : ndarray, shape (nz, nz)
        ``Z`` on ``z = [x, u, u']``, ``nz = n + 2 n_u``.

    Notes
    -----
    Setting up is free; the expansion (:meth:`expansion`: an eigenvalue solve and
    ``pieces * NODES`` exponentials of size ``nz``) is made by each search that needs it,
    so that a history nobody asks the peaks of costs nothing. Dense: the search costs
    ``nz`` flops per output and sample; meant for up to a few hundred states.
    """

    A: np.ndarray
    B: np.ndarray
    dt: float
    generator: np.ndarray = field(init=False, repr=False)

    __repr__ = summary_repr  # one line, not the arrays

    def __post_init__(self) -> None:
        A = finite_array("A", self.A)
        if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] < 1:
            raise InputError("A", A.shape, "must be a square matrix")
        B = finite_array("B", self.B)
        if B.ndim != 2 or B.shape[0] != A.shape[0]:
            raise InputError("B", B.shape, f"must have shape ({A.shape[0]}, n_inputs)")
        h = positive("dt", self.dt)
        for name, value in (("A", A), ("B", B), ("dt", h), ("generator", _augmented(A, B))):
            object.__setattr__(self, name, value)
        read_only(self)  # its arrays as read-only views

    @cached_property
    def pieces(self) -> int:
        """Pieces of a step in the expansion, ``ceil(rho h / PIECE_RATE)`` (``rho``: the
        spectral radius of ``A``)."""
        rho = float(np.abs(np.linalg.eigvals(self.A)).max())
        return max(1, int(np.ceil(rho * self.dt / PIECE_RATE)))

    def expansion(self) -> Expansion:
        """The Chebyshev expansion of ``e^{Z s}`` over one step (module docstring)."""
        pieces = self.pieces
        nz = self.generator.shape[0]
        delta = self.dt / pieces
        if (NODES + 3) * nz * nz > MAX_EXPANSION:
            return Expansion(pieces, delta, None, None, None, None)
        return Expansion(pieces, delta, *_expansion(self.generator, delta, pieces))

    @classmethod
    def modal(cls, omega: Any, zeta: Any, forces: Any, dt: float,
              damping: Any = None) -> FirstOrderHold:
        """Uncoupled (or damping-coupled) modes ``q'' + C q' + W^2 q = F u``, state
        ``x = [q, q']``.

        ``omega`` (n,) rad/s (0 for a rigid-body mode); ``zeta`` (n,) damping ratios,
        ``C = diag(2 zeta w)``, unless ``damping``, the (n, n) matrix ``C`` (1/s), is
        given; ``forces`` (n, n_u): the modal force of each input per unit of it.
        """
        w = finite_array("omega", omega)
        if w.ndim != 1 or w.size < 1:
            raise InputError("omega", w.shape, "must be a 1-D array of frequencies")
        n = w.size
        if damping is None:
            z = finite_array("zeta", zeta)
            if z.shape != w.shape:
                raise InputError("zeta", z.shape, f"must have the shape of omega ({n},)")
            C = np.diag(2.0 * z * w)
        else:
            C = finite_array("damping", damping)
            if C.shape != (n, n):
                raise InputError("damping", C.shape, f"must have shape ({n}, {n})")
        F = finite_array("forces", forces)
        if F.ndim != 2 or F.shape[0] != n:
            raise InputError("forces", F.shape, f"must have shape ({n}, n_inputs)")
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(w**2), -C]])
        return cls(A, np.vstack([np.zeros_like(F), F]), dt)

    @property
    def n_states(self) -> int:
        return int(self.A.shape[0])

    @property
    def n_inputs(self) -> int:
        return int(self.B.shape[1])


@dataclass(frozen=True, eq=False)
class Expansion:
    """``e^{Z s}`` on one step: the first piece in Chebyshev polynomials, and the
    exponential over a piece that carries it to the others (module docstring).

    Attributes
    ----------
    pieces : int
        Pieces per step, ``ceil(rho h / PIECE_RATE)`` (1 at 12.6 or more samples per
        period of the fastest rate ``rho`` of ``A``).
    delta : float
        Piece length ``h / pieces`` (s).
    coefficients : ndarray, shape (NODES, nz, nz), or None
        ``E_c``: ``e^{Z (sigma + 1) delta / 2} = sum_c E_c T_c(sigma)`` on the first piece;
        on piece ``j``, ``e^{Z (j + (sigma + 1) / 2) delta} = sum_c E_c P^j T_c(sigma)``.
    propagator : ndarray, shape (nz, nz), or None
        ``P = e^{Z delta}``.
    spread : ndarray, shape (nz, nz), or None
        ``S = (sum_c |E_c|) max_j |P^j|`` (elementwise), so that ``|e^{Z s}| <= S`` on
        the whole step (to round-off).
    end : ndarray, shape (nz, nz), or None
        ``e^{Z h} = (sum_c E_c) P^(pieces - 1)`` (``T_c(1) = 1``).

    All four are None when they would exceed :data:`MAX_EXPANSION` numbers, ``(NODES +
    3) nz^2`` (more than 528 states): the extremes are then the samples', with a
    warning.
    """

    pieces: int
    delta: float
    coefficients: np.ndarray | None
    propagator: np.ndarray | None
    spread: np.ndarray | None
    end: np.ndarray | None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays

    @property
    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:attr:`coefficients`, :attr:`propagator`, :attr:`spread` and :attr:`end`,
        which a search needs (it falls back to the samples without them)."""
        if (self.coefficients is None or self.propagator is None or self.spread is None
                or self.end is None):
            raise ModelError("no expansion of the exponential: it would exceed "
                             "MAX_EXPANSION numbers")
        return self.coefficients, self.propagator, self.spread, self.end


def _augmented(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``Z`` of the module docstring (``A`` itself without inputs)."""
    n, m = B.shape
    Z = np.zeros((n + 2 * m, n + 2 * m))
    Z[:n, :n] = A
    Z[:n, n:n + m] = B
    Z[n:n + m, n + m:] = np.eye(m)
    return Z


def _expansion(Z: np.ndarray, delta: float, pieces: int):
    """``E_c`` (NODES, nz, nz) from ``expm`` at the Chebyshev points of the first piece,
    ``P``, ``S`` and ``e^{Zh}`` of :class:`Expansion`.

    The exponentials are of the balanced matrix ``S^-1 Z S`` (``S`` diagonal, powers of
    2: exact), whose entries are of one size, so that scaling and squaring keeps the
    small entries' relative accuracy (Moler & Van Loan 2003); ``e^{Zs} = S e^{..} S^-1``.

    ``P^j`` is a product of ``j`` factors ``P``, not ``expm(Z j delta)``: both carry the
    round-off of a phase ``rho j delta`` (the argument's own, ``eps rho j delta``), and
    on the release of the default vehicle with every mode (its liquid lumped: 328
    states, 281 pieces) they measure alike against the modes' closed form, ``5e-17 j``
    of the largest entry (balanced) for the products, 1.4e-14 at the last piece, and
    6e-15 to 1.6e-14 for ``expm``, which costs a scaling and squaring per piece (10 s
    there, against 0.9 s for the products of all the pieces; a state needs only products
    with vectors). On the 6-mode beam of the release tests (147 pieces) a trough found
    through the products is 8e-15 of the largest moment off the closed form, through
    ``expm`` at every piece's Chebyshev points (the expansion before) 1.8e-13.
    """
    Zb, (scale, _) = linalg.matrix_balance(Z, permute=False, separate=True)
    s = delta * 0.5 * (_X + 1.0)                                     # (NODES,)
    E = linalg.expm(Zb[None] * s[:, None, None])
    E = np.einsum("mab,mc->cab", E, _Q)
    ends = E.sum(axis=0)                                             # e^{Zb delta}
    spread, power = np.abs(E).sum(axis=0), np.eye(Z.shape[0])
    if pieces > 1:
        propagator = linalg.expm(Zb * delta)
        largest = np.eye(Z.shape[0])
        for _ in range(pieces - 1):
            power = propagator @ power
            largest = np.maximum(largest, np.abs(power))
        spread = spread @ largest
    else:
        propagator = ends
    unbalance = scale[:, None] * (1.0 / scale)[None, :]
    end = ends @ power if pieces > 1 else ends
    return E * unbalance, propagator * unbalance, spread * unbalance, end * unbalance


# --- a history and its outputs ------------------------------------------------------


@dataclass(frozen=True, eq=False)
class OutputMap:
    """Outputs ``y = C x + D u`` of a :class:`FirstOrderHold` system.

    ``C`` (..., n) and ``D`` (..., n_u) (zero when omitted); the leading shape is the
    outputs' (e.g. (n_elements, 2) for section loads at both element ends).
    """

    C: np.ndarray
    D: np.ndarray | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(np.shape(self.C)[:-1])

    def rows(self, n_inputs: int) -> tuple[np.ndarray, np.ndarray]:
        """``C`` and ``D`` flattened to (n_y, n), (n_y, n_u)."""
        C = np.asarray(self.C, float)
        Cf = C.reshape(-1, C.shape[-1])
        if self.D is None:
            return Cf, np.zeros((Cf.shape[0], n_inputs))
        D = np.asarray(self.D, float)
        if D.shape != C.shape[:-1] + (n_inputs,):
            raise InputError("D", D.shape, f"must have shape {C.shape[:-1] + (n_inputs,)}")
        return Cf, D.reshape(Cf.shape[0], n_inputs)


@dataclass(frozen=True, eq=False)
class HeldHistory:
    """The exact solution of a :class:`FirstOrderHold` system at every time, from its
    states and inputs at the samples ``t_k = t0 + k dt``.

    Attributes
    ----------
    system : the system.
    x : ndarray, shape (n, n_steps)
        States at the samples (for :meth:`FirstOrderHold.modal`: ``q`` then ``q'``).
    u : ndarray, shape (n_u, n_steps)
        Inputs at the samples (linear in between).
    t0 : float
        Time of the first sample (s).

    The states are taken as the system's exact solution at the samples (as
    :class:`fem.transient.ModalTransient` or :func:`control.forced_response` compute
    them, the input linear between samples); that is not checked.
    """

    system: FirstOrderHold
    x: np.ndarray
    u: np.ndarray
    t0: float = 0.0

    __repr__ = summary_repr  # one line, not the arrays

    def __post_init__(self) -> None:
        x = finite_array("x", self.x)
        n, m = self.system.n_states, self.system.n_inputs
        if x.ndim != 2 or x.shape[0] != n or x.shape[1] < 1:
            raise InputError("x", x.shape, f"must have shape ({n}, n_steps >= 1)")
        u = finite_array("u", self.u)
        if u.shape != (m, x.shape[1]):
            raise InputError("u", u.shape, f"must have shape ({m}, {x.shape[1]})")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "u", u)
        object.__setattr__(self, "t0", float(self.t0))
        read_only(self)  # its arrays as read-only views

    @property
    def t(self) -> np.ndarray:
        return self.t0 + self.system.dt * np.arange(self.x.shape[1])

    def values(self, output: OutputMap) -> np.ndarray:
        """The outputs at the samples, shape ``output.shape + (n_steps,)``."""
        C, D = output.rows(self.system.n_inputs)
        return (C @ self.x + D @ self.u).reshape(output.shape + (self.x.shape[1],))

    @property
    def t_end(self) -> float:
        return self.t0 + self.system.dt * (self.x.shape[1] - 1)

    def at(self, output: OutputMap, times: Any) -> np.ndarray:
        """The outputs, exactly, each at its own time (``times``: the outputs' shape, or
        one time for all; within ``[t0, t_end]``): e.g. the shear when the moment of the
        same section peaks."""
        C, D = output.rows(self.system.n_inputs)
        tau = np.broadcast_to(np.asarray(times, float), output.shape).reshape(-1)
        if np.any((tau < self.t0 - 1e-9 * self.system.dt)
                  | (tau > self.t_end + 1e-9 * self.system.dt)):
            raise InputError("times", tau, f"must lie in [{self.t0:g}, {self.t_end:g}] s")
        if self.x.shape[1] == 1:
            return (C @ self.x[:, 0] + D @ self.u[:, 0]).reshape(output.shape)
        h = self.system.dt
        ex = self.system.expansion()
        z = self._step_states()
        k = np.clip(np.floor((tau - self.t0) / h), 0, z.shape[1] - 1).astype(int)
        s = np.clip(tau - (self.t0 + k * h), 0.0, h)
        r = np.hstack([C, D, np.zeros_like(D)])
        if ex.coefficients is None:  # too large a system to expand: the exponential itself
            E = linalg.expm(self.system.generator[None] * s[:, None, None])
            return np.einsum("na,nab,bn->n", r, E, z[:, k]).reshape(output.shape)
        E, P, _, _ = ex.matrices
        piece = np.clip(np.floor(s / ex.delta), 0, ex.pieces - 1).astype(int)
        sigma = np.clip(2.0 * (s - piece * ex.delta) / ex.delta - 1.0, -1.0, 1.0)
        w = _piece_starts(P, z, k, piece)
        y = np.empty(tau.size)
        for b in _row_chunks(tau.size, E[:, 0].size):
            a = np.einsum("ncb,bn->nc", _times_expansion(r[b], E), w[:, b])
            y[b] = cheb.chebval(sigma[b], a.T, tensor=False)
        return y.reshape(output.shape)

    def extremes(self, output: OutputMap) -> Extremes:
        """True largest and smallest value of every output over ``[t0, t_end]``, between
        the samples included (module docstring), and when they occur.

        Each extreme is exact to round-off: within :data:`TWIN_RTOL` (1e-12) of the
        largest output of the call (two outputs that close share a search), and within
        :data:`RTOL` of its own size. On a tie (equal crests of an undamped mode) the
        earliest time is reported.

        Warns
        -----
        CoarsePeaksWarning
            The step is too coarse for the fastest rate to search so many outputs, or
            the system too large to expand (module docstring, "When the extremes are the
            samples'"): the extremes are then the samples'.
        """
        C, D = output.rows(self.system.n_inputs)
        if C.shape[1] != self.system.n_states:
            raise InputError("C", np.shape(output.C),
                             f"must end in the number of states {self.system.n_states}")
        z = self._step_states()
        pieces = self.system.pieces
        if self.x.shape[1] > 1 and pieces * C.shape[0] > MAX_SEARCH:
            warnings.warn(f"the step {self.system.dt:g} s is too coarse for the fastest "
                          f"rate of the system to search {C.shape[0]} outputs ({pieces} "
                          "pieces of expansion per step): the extremes are the samples'; "
                          "reduce the step", CoarsePeaksWarning, stacklevel=2)
            return sampled_extremes(self.values(output), self.t)
        ex = self.system.expansion()
        if ex.coefficients is None:
            warnings.warn(f"the system's {self.system.generator.shape[0]} states (with "
                          "the inputs and their slopes) are too many to expand the "
                          "exponential: the extremes are the samples'",
                          CoarsePeaksWarning, stacklevel=2)
            return sampled_extremes(self.values(output), self.t)
        # Gains below RTOL of the largest output of the set (bounded by its terms) are
        # round-off too: an output that should be zero (a free end's moment) has a map
        # of round-off and a history of noise, all of it crests.
        z_max = np.abs(z).max(axis=1) if z.size else np.zeros(z.shape[0])
        terms = np.abs(C) @ z_max[:C.shape[1]] + np.abs(D) @ z_max[C.shape[1]:][:D.shape[1]]
        floor = RTOL * float(terms.max()) if terms.size else 0.0
        E, _, spread, _ = ex.matrices
        keep, back = _twins(C, D, spread, z_max, floor)
        C, D = C[keep], D[keep]
        states = _PieceStates(ex, z)
        parts = [_extremes_of_rows(self, ex, states, C[r], D[r], floor)
                 for r in _row_chunks(C.shape[0], max(self.x.shape[1], E[:, 0].size))]
        out = [np.concatenate([p[i] for p in parts])[back] if parts else np.zeros(0)
               for i in range(4)]
        return Extremes(*out).reshape(output.shape)

    def _step_states(self) -> np.ndarray:
        """``z_k = [x_k, u_k, (u_{k+1} - u_k) / h]`` at the start of every step,
        (nz, n_steps - 1)."""
        h = self.system.dt
        return np.vstack([self.x[:, :-1], self.u[:, :-1], np.diff(self.u, axis=1) / h])


def _twins(C: np.ndarray, D: np.ndarray, spread: np.ndarray, z_max: np.ndarray,
           floor: float) -> tuple[np.ndarray, np.ndarray]:
    """Rows to search and, for every row, the searched row whose extremes it shares.

    ``w = S max_k |z_k|`` bounds the state and input over the whole history (``S`` as in
    :class:`_StepBound`), so two outputs whose maps differ by ``dr`` differ by at most
    ``|dr| w`` at every time: where that is below :data:`TWIN_RTOL` of the largest
    output's size, one search serves both (the moment at both element ends at a node
    without a point load). Candidates are neighbours in the order of a projection of
    the maps; each is checked against its group's first row.
    """
    n_rows = C.shape[0]
    r = np.hstack([C, D])
    if floor <= 0.0 or n_rows < 2:
        return np.arange(n_rows), np.arange(n_rows)
    w = (spread @ z_max)[:r.shape[1]]
    tol = floor * TWIN_RTOL / RTOL
    mix = 1.0 + (np.arange(r.shape[1]) * 0.6180339887498949) % 1.0
    order = np.argsort(r @ (w * mix), kind="stable")
    step = np.abs(np.diff(r[order], axis=0)) @ w
    group = np.concatenate([[0], np.cumsum(step > tol)])
    first = order[np.searchsorted(group, group)]       # each group's first row
    close = np.abs(r[order] - r[first]) @ w <= tol
    lead = np.where(close, first, order)                # a drifting chain keeps its own
    back = np.empty(n_rows, int)
    back[order] = lead
    keep, back = np.unique(back, return_inverse=True)
    return keep, back.reshape(-1)


def _row_chunks(n_rows: int, per_row: int) -> list[slice]:
    """Chunks of rows holding at most ``_ROW_VALUES`` numbers of ``per_row`` each (the
    outputs at the samples, or the rows' expansion coefficients)."""
    size = max(1, _ROW_VALUES // max(per_row, 1))
    return [slice(i, min(i + size, n_rows)) for i in range(0, n_rows, size)]


def _extremes_of_rows(hist: HeldHistory, ex: Expansion, states: _PieceStates,
                      C: np.ndarray, D: np.ndarray, floor: float):
    """(maximum, minimum, time of each) of the outputs ``C x + D u`` (rows); gains
    below ``floor`` are not searched."""
    sys = hist.system
    z = states.z
    t = hist.t
    r = np.hstack([C, D, np.zeros_like(D)])                          # (n_y, nz)
    y = _product(r[:, :z.shape[0] - D.shape[1]], np.vstack([hist.x, hist.u]))
    if t.size == 1 or y.shape[0] == 0:
        e = sampled_extremes(y, t)
        return e.maximum, e.minimum, e.time_of_maximum, e.time_of_minimum
    bound = _StepBound(r, sys, ex, z)
    rows = np.arange(y.shape[0])
    k_hi, k_lo = np.argmax(y, axis=1), np.argmin(y, axis=1)
    top, bottom = y[rows, k_hi], y[rows, k_lo]
    # Round-off of y is eps times its terms |r_i z_i|, not times y: an output that is a
    # small difference of large terms (near a moment node) is searched to that level.
    terms = np.abs(r) @ bound.z_max
    tol = np.maximum(RTOL * np.maximum(np.maximum(np.maximum(top, -bottom), bound.widest),
                                       terms), floor)
    RE: np.ndarray | None = None
    # candidate (row, step) pairs searched together: their coefficients in _ROW_VALUES
    nz, p = z.shape[0], ex.pieces
    batch = max(1, min(_BATCH, _ROW_VALUES // (NODES * (nz + p))))
    out = []
    for sign, best, k in ((1.0, top.copy(), k_hi), (-1.0, -bottom, k_lo)):
        when = t[k]
        j, step = bound.candidates(sign, y, best, tol)
        if j.size and RE is None:
            RE = _times_expansion(r, ex.matrices[0])                 # y's coefficients
        if p > 1:   # by step, so that a batch shares its steps' piece states
            order = np.argsort(step, kind="stable")
            j, step = j[order], step[order]
        for b in range(0, j.size, batch):
            _search(sys, ex, RE, states, sign, j[b:b + batch], step[b:b + batch],
                    hist.t0, best, when, tol)
        out.append((sign * best, when))
    (hi, t_hi), (lo, t_lo) = out
    return hi, lo, t_hi, t_lo


class _StepBound:
    """Which steps can hold an extreme above the samples (the screening of the module
    docstring), for output rows ``r`` (n_y, nz) and step start states ``z`` (nz, n).

    With ``S`` of :class:`Expansion`, ``|e^{Zs}| <= S`` on the whole step, so
    ``|w e^{Zs} z_k| <= |w| S |z_k|`` for any row ``w``. Three tests, each on the steps
    the one before lets through:

    1. the widest margin any step can have, ``h^2 |r Z^2| S max_k|z_k| / 8``: a
       comparison of every sample with the largest one less that margin;
    2. the step's own ``h^2 K_2 / 8``, ``K_{2m} = max(|y^(2m)(0)|, |y^(2m)(h)|) +
       h^2 K_{2m+2} / 8`` (the chord bound applied to ``y^(2m)``, its exact values at
       both ends), down to ``K_8 = |r Z^8| S |z_k|``: that loose bound, loose where
       large state components cancel (a static deflection and its load, a rigid pitch
       and the drift, a fast actuator state), enters at ``(rho h)^8 / 8^4`` only;
    3. the exact slopes ``g_0``, ``g_1`` at the ends: ``y(s) <= min(y_0 + g_0 s +
       K s^2 / 2, y_1 - g_1 (h - s) + K (h - s)^2 / 2)``, whose largest value is at an
       end or where the two parabolas cross (the step beside a sampled crest, away from
       which ``y`` falls, drops out).
    """

    def __init__(self, r: np.ndarray, sys: FirstOrderHold, ex: Expansion,
                 z: np.ndarray) -> None:
        Z = sys.generator
        _, _, spread, end = ex.matrices                              # S, e^{Zh}
        self.h = sys.dt
        self.z, self.absz = z, np.abs(z)
        self.z_max = self.absz.max(axis=1)
        r1 = r @ Z
        self.slope = (r1, r1 @ end)                                  # y' at 0 and h
        Z2 = Z @ Z
        even = [r1 @ Z]                                              # y'', y'''', y^(6)
        for _ in range(_EXACT_ORDERS - 1):
            even.append(even[-1] @ Z2)
        self.even = [(w, w @ end) for w in even]                     # at 0 and h
        self.last = np.abs(even[-1] @ Z2) @ spread
        self.widest = (self.h**2 / 8.0) * (np.abs(even[0]) @ (spread @ self.z_max))
        self._every: np.ndarray | None = None

    def curvature(self, j: np.ndarray, step: np.ndarray) -> np.ndarray:
        """``K_2`` of output rows ``j`` on steps ``step``."""
        if j.size > self.z.shape[1] * len(self.even[0][0]) // _DENSE:
            # most steps: all of them at once, by matrix products (no gathers)
            if self._every is None:
                K = self.last @ self.absz
                for w0, w1 in self.even[::-1]:
                    K = np.maximum(np.abs(w0 @ self.z), np.abs(w1 @ self.z)) \
                        + (self.h**2 / 8.0) * K
                self._every = K
            return self._every[j, step]
        zk = self.z[:, step]
        K = np.einsum("ni,in->n", self.last[j], self.absz[:, step])
        for w0, w1 in self.even[::-1]:
            K = np.maximum(np.abs(np.einsum("ni,in->n", w0[j], zk)),
                           np.abs(np.einsum("ni,in->n", w1[j], zk))) + (self.h**2 / 8.0) * K
        return K

    def candidates(self, sign: float, y: np.ndarray, best: np.ndarray, tol: np.ndarray):
        """Rows and steps that may hold a value of ``sign * y`` above ``best + tol``."""
        n_t, h = y.shape[1], self.h
        level = best + tol - self.widest
        above = np.flatnonzero(y > level[:, None] if sign > 0 else y < -level[:, None])
        j, step = _steps_beside(above, n_t)
        K = self.curvature(j, step)
        y0, y1 = sign * y[j, step], sign * y[j, step + 1]
        near = np.maximum(y0, y1) + (h**2 / 8.0) * K > best[j] + tol[j]
        j, step, K, y0, y1 = j[near], step[near], K[near], y0[near], y1[near]
        zk = self.z[:, step]
        g0, g1 = (sign * np.einsum("ni,in->n", w[j], zk) for w in self.slope)
        with np.errstate(divide="ignore", invalid="ignore"):
            cross = (y1 - y0 - g1 * h + 0.5 * K * h**2) / (g0 - g1 + K * h)
        inside = (cross > 0) & (cross < h)
        s = np.where(inside, cross, 0.0)
        high = np.maximum(np.maximum(y0, y1), np.where(inside, y0 + g0 * s + 0.5 * K * s**2,
                                                       -np.inf))
        keep = high > best[j] + tol[j]
        return j[keep], step[keep]


def _steps_beside(flat: np.ndarray, n_t: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows and steps on either side of the samples ``flat`` (indices into the raveled
    (n_y, n_t) outputs), each pair once."""
    j, k = np.divmod(flat, n_t)
    key = np.unique(np.concatenate([(j * (n_t - 1) + k - 1)[k > 0],
                                    (j * (n_t - 1) + k)[k < n_t - 1]]))
    return np.divmod(key, n_t - 1)


def _product(M: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``M @ X`` over the columns of ``M`` that are not all zero (an output of the
    displacements alone skips the velocities)."""
    used = np.flatnonzero(np.any(M != 0, axis=0))
    if used.size == M.shape[1]:
        return M @ X
    return M[:, used] @ X[used]


def _times_expansion(rows: np.ndarray, E: np.ndarray) -> np.ndarray:
    """``rows E_c`` for every coefficient, (n_y, NODES, nz): one matrix product."""
    m, nz, _ = E.shape
    flat = E.transpose(1, 0, 2).reshape(nz, m * nz)
    return (rows @ flat).reshape(rows.shape[0], m, nz)


def _piece_starts(P: np.ndarray, z: np.ndarray, step: np.ndarray,
                  piece: np.ndarray) -> np.ndarray:
    """``P^j z_k`` for each pair ``(k, j)`` of ``step`` and ``piece``, (nz, n): the state
    at the start of piece ``j`` of step ``k``, by products of ``P`` with the states of
    the steps involved (see _expansion): for values at given times."""
    out = np.empty((z.shape[0], step.size))
    if step.size == 0:
        return out
    steps, which = np.unique(step, return_inverse=True)
    w = z[:, steps]
    last = int(piece.max())
    for j in range(last + 1):
        here = piece == j
        out[:, here] = w[:, which[here]]
        if j < last:
            w = P @ w
    return out


class _PieceStates:
    """``P^j z_k`` for every piece ``j`` of the steps asked for: the states at the starts
    of their pieces, by products of ``P`` with the step's state (see _expansion). A
    search asks for a step's states many times (every output with a crest there, both
    signs, every chunk of rows): the last ones used are kept, up to ``_ROW_VALUES``
    numbers (32 MB; four times as many saved nothing on the 2666 steps of 32 pieces of
    the distributed-liquid release with all modes)."""

    def __init__(self, ex: Expansion, z: np.ndarray) -> None:
        self.z, self.pieces = z, ex.pieces
        self.propagator = ex.matrices[1]
        self.size = max(1, _ROW_VALUES // (z.shape[0] * ex.pieces))
        self.kept: OrderedDict[int, np.ndarray] = OrderedDict()

    def __call__(self, steps: np.ndarray) -> np.ndarray:
        """(n, nz, pieces) for the steps ``steps`` (n,), all different."""
        kept, steps_here = self.kept, steps.tolist()
        new = np.array([k for k in steps_here if k not in kept], int)
        if new.size:
            P = self.propagator
            w = self.z[:, new]
            made = np.empty((new.size, w.shape[0], self.pieces))
            for j in range(self.pieces):
                made[:, :, j] = w.T
                if j + 1 < self.pieces:
                    w = P @ w
            kept.update(zip(new.tolist(), made))
        for k in steps_here:
            kept.move_to_end(k)
        while len(kept) > max(self.size, len(steps_here)):
            kept.popitem(last=False)
        return np.stack([kept[k] for k in steps_here])


def _search(sys: FirstOrderHold, ex: Expansion, RE, states, sign, rows, steps, t0, best,
            when, tol) -> None:
    """Raise ``best`` (of ``sign * y``, per output row) to the largest value in the
    candidate steps ``(rows, steps)``, all their pieces, by branch and bound."""
    p, delta = ex.pieces, ex.delta
    n = rows.size
    piece = np.tile(np.arange(p), n)
    if p == 1:                                                       # a_c = r E_c z_k
        a = sign * np.einsum("ncb,bn->nc", RE[rows], states.z[:, steps])
    else:
        # piece j of pair i: a_c = (r_i E_c) (P^j z_k), by step: (m NODES, nz) (nz, p)
        order = np.argsort(steps, kind="stable")
        rows, steps = rows[order], steps[order]
        each, first = np.unique(steps, return_index=True)
        W = states(each)                                             # (n_k, nz, p)
        R = RE[rows]
        a = np.empty((n, NODES, p))
        for w, lo, hi in zip(W, first, np.append(first[1:], n)):
            a[lo:hi] = (R[lo:hi].reshape(-1, R.shape[2]) @ w).reshape(hi - lo, NODES, p)
        a = sign * a.transpose(0, 2, 1).reshape(n * p, NODES)
    rows, steps = np.repeat(rows, p), np.repeat(steps, p)
    start = t0 + steps * sys.dt + piece * delta
    length = np.full(rows.size, delta)
    for _ in range(DEPTH):
        if rows.size == 0:
            return
        a = _chop(a, tol[rows])
        lo_val, mid_val, hi_val = (a @ _BASIS.T).T
        _raise(best, when, rows, lo_val, start, tol)
        _raise(best, when, rows, hi_val, start + length, tol)
        d1, d2, d3 = a @ _DERIVATIVE                                 # y', y'', y'''
        bound2 = np.abs(d2).sum(axis=1)
        live = np.maximum(lo_val, hi_val) + 0.5 * bound2 > best[rows] + tol[rows]
        slope = d1 @ _BASIS.T                                        # y' at -1, 0, 1
        curve0 = d2 @ _BASIS[1]
        monotone = np.abs(slope[:, 1]) > bound2
        single = np.abs(curve0) > np.abs(d3).sum(axis=1)
        crest = live & ~monotone & single & (slope[:, 0] > 0) & (slope[:, 2] < 0)
        if crest.any():
            c = np.flatnonzero(crest)
            s = _crest(d1[c], d2[c], slope[c, 0], slope[c, 2])
            value = cheb.chebval(s, a[c].T, tensor=False)
            _raise(best, when, rows[c], value, start[c] + 0.5 * (s + 1) * length[c], tol)
        split = np.flatnonzero(live & ~monotone & ~single)
        if split.size == 0:
            return
        halves = [a[split] @ H for H in _HALVES]
        a = np.vstack(halves)
        rows = np.tile(rows[split], 2)
        length = np.tile(0.5 * length[split], 2)
        start = np.concatenate([start[split], start[split] + length[: split.size]])
    # Past DEPTH halvings (a crest where y' and y'' vanish together): the midpoints.
    _raise(best, when, rows, a @ _BASIS[1], start + 0.5 * length, tol)


def _chop(a: np.ndarray, tol: np.ndarray) -> np.ndarray:
    """``a`` without the coefficients below ``CHOP * tol`` (all of them change ``y`` by
    at most ``NODES * CHOP`` = 0.16 of ``tol``). They are round-off, which the derivative
    bounds would amplify like ``c^4`` and a halving does not shrink, whereas the true
    coefficients of a half fall like ``2^-c``: without them the bounds settle."""
    small = np.abs(a) < _CHOP * tol[:, None]
    small[:, 0] = False
    return np.where(small, 0.0, a)


def _raise(best, when, rows, value, time, tol) -> None:
    """``best[rows] = max(best[rows], value)`` and ``when`` the time of the new best. A
    gain within ``tol`` keeps the old best (round-off does not move the reported time);
    of several candidates of one row within ``tol`` of their largest (equal crests of an
    undamped mode), the earliest gives the time."""
    gain = value > best[rows] + tol[rows]
    if not gain.any():
        return
    r, v, t = rows[gain], value[gain], time[gain]
    order = np.lexsort((-v, r))          # per row, the largest value first
    r, v, t = r[order], v[order], t[order]
    first = np.r_[True, r[1:] != r[:-1]]
    top = v[first][np.cumsum(first) - 1]                 # each candidate's row's largest
    near = v >= top - tol[r]
    rn, tn = r[near], t[near]
    order = np.lexsort((tn, rn))         # per row, the earliest near-largest first
    rn, tn = rn[order], tn[order]
    earliest = np.r_[True, rn[1:] != rn[:-1]]
    best[r[first]] = v[first]
    when[rn[earliest]] = tn[earliest]


def _crest(d1: np.ndarray, d2: np.ndarray, g_lo: np.ndarray, g_hi: np.ndarray) -> np.ndarray:
    """The zero in (-1, 1) of ``y'`` (coefficients ``d1``, derivative ``d2``), which is
    monotone and goes from ``g_lo > 0`` to ``g_hi < 0``: Newton's method kept inside the
    bracket, bisection when a step would leave it."""
    lo, hi = -np.ones_like(g_lo), np.ones_like(g_lo)
    s = -1.0 + 2.0 * g_lo / (g_lo - g_hi)                           # regula falsi start
    for _ in range(_ITERATIONS):
        g = cheb.chebval(s, d1.T, tensor=False)
        ahead = g > 0
        lo, hi = np.where(ahead, s, lo), np.where(ahead, hi, s)
        with np.errstate(divide="ignore", invalid="ignore"):
            s_new = s - g / cheb.chebval(s, d2.T, tensor=False)
        # a zero of g is the root itself (the bracket update just put it at an end)
        bad = (~np.isfinite(s_new) | (s_new < lo) | (s_new > hi)) & (g != 0)
        s_new = np.where(bad, 0.5 * (lo + hi), s_new)
        done = np.abs(s_new - s) <= _STEP_TOL
        s = s_new
        if done.all():
            break
    return s


__all__ = ["DEPTH", "MAX_EXPANSION", "MAX_SEARCH", "NODES", "PIECE_RATE", "RTOL",
           "CoarsePeaksWarning", "Expansion", "Extremes", "FirstOrderHold", "HeldHistory",
           "OutputMap", "combine", "sampled_extremes"]

r"""Thrust build-up transient of a missile on its launcher, through release and lift-off.

Equations (seed 001 eq. 58 in matrix form; coordinates from the gravity equilibrium on
the launcher, ``x`` aft positive, so every initial displacement is zero):

.. math:: M \ddot x + C \dot x + K x = -T(t)\, e_T + (W - L)\, e_b,

with ``T`` the thrust on the thrust node, ``W`` the weight and ``L`` the launcher force
on the base node (pushing forward). Three phases:

* **held** (before release): the hold-down makes the launcher spring bilateral,
  ``L = W + K_0 x_b``: a linear system;
* **on the launcher** after release: the same while ``L > 0``;
* **off the launcher**: ``L = 0`` once ``W + K_0 x_b`` reaches zero (lift-off); the
  missile may come back down and touch again when it rises above zero (touch-down).

Each phase is linear and the thrust is linear between its table points, so the default
solution propagates the damped first-order system exactly (matrix exponential, first-order
hold), with steps ending at every thrust breakpoint, at release and at contact events found
by root-finding on the exact solution: no step straddles a kink or a change of phase. An
independent ``solve_ivp`` path checks it.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy import sparse
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.optimize import brentq

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from fem.export import to_frame
from spring_mass.chain import Chain
from spring_mass.thrust import Release, ThrustCurve

HELD, CONTACT, FLIGHT = "held", "on launcher", "off launcher"


@dataclass(frozen=True)
class Transient:
    """Time histories of a thrust build-up transient.

    Attributes
    ----------
    t : (n_t,) s
    x, v, a : (n_t, n_nodes) displacement (m), velocity and acceleration (m/s^2) of each
        node in the inertial frame, aft positive, from the gravity equilibrium on the
        launcher (``a = 0`` at rest on the pad; see :attr:`load_factor` for the sensed
        value)
    spring_load : (n_t, n_springs) axial load in each spring, compression positive,
        including its static (gravity) preload and any dashpot in parallel (N)
    launcher_force : (n_t,) force of the launcher on the base, pushing forward
        positive (a hold-down pull while held is negative)
    thrust : (n_t,) N
    release_time : s
    liftoff_times, touchdown_times : contact events after release (s)
    phases : ((t_start, t_end, phase), ...) with phase "held", "on launcher",
        "off launcher"
    spring_names, spring_stations : name and mid-station of each spring
    peaks : with ``method="peaks"``, the exact extrema of every spring load after the
        release, between output instants included (:class:`SpringPeaks`); None
        otherwise (:meth:`max_compression` reads the output instants only)
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    spring_load: np.ndarray
    launcher_force: np.ndarray
    thrust: np.ndarray
    release_time: float
    liftoff_times: tuple[float, ...]
    touchdown_times: tuple[float, ...]
    phases: tuple[tuple[float, float, str], ...]
    spring_names: tuple[str, ...]
    spring_stations: np.ndarray
    gravity: float
    peaks: SpringPeaks | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def load_factor(self) -> np.ndarray:
        """(n_t, n_nodes) axial load factor ``(g - a) / g``, what an axial accelerometer
        reads in g, forward positive: 1 at rest on the pad, above 1 while the thrust
        accelerates the node forward (the seed's ``x'' + g``, in g)."""
        return (self.gravity - self.a) / self.gravity

    def max_compression(self, after: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Largest compression of each spring (N) and when it occurs (s), optionally only
        after time ``after`` (e.g. the release, for post-launch loads)."""
        return self._extreme(self.spring_load, after)

    def max_tension(self, after: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Largest tension of each spring (N, positive) and when it occurs."""
        value, when = self._extreme(-self.spring_load, after)
        return value, when

    def _extreme(self, load, after):
        keep = np.ones(len(self.t), bool) if after is None else self.t >= after
        if not keep.any():
            raise InputError("after", after, f"is past the end of the record ({self.t[-1]} s)")
        sub, t = load[keep], self.t[keep]
        i = np.argmax(sub, axis=0)
        return sub[i, np.arange(sub.shape[1])], t[i]

    def rows(self) -> list[dict[str, float]]:
        """One row per output instant: time, thrust, launcher force and every spring
        load ``P[name]`` (compression +), as :meth:`to_csv` writes them."""
        names = [f"P[{n}]" for n in self.spring_names]
        return [{"t": float(self.t[k]), "thrust": float(self.thrust[k]),
                 "launcher_force": float(self.launcher_force[k]),
                 **dict(zip(names, map(float, self.spring_load[k])))}
                for k in range(len(self.t))]

    def to_frame(self) -> Any:
        """:meth:`rows` as a ``pandas.DataFrame`` (pandas optional:
        :func:`fem.export.to_frame`), units (SI, as the chain's) in ``attrs``."""
        rows = self.rows()
        return to_frame(rows, {k: "s" if k == "t" else "N" for k in rows[0]})

    def to_csv(self, path: str | Path) -> Path:
        """Time, thrust, launcher force and every spring load (compression +), one row
        per output instant."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["t_s", "thrust_N", "launcher_N", *[f"P[{n}]_N" for n in self.spring_names]])
            for k in range(len(self.t)):
                w.writerow([f"{self.t[k]:.9g}", f"{self.thrust[k]:.9g}",
                            f"{self.launcher_force[k]:.9g}",
                            *(f"{p:.9g}" for p in self.spring_load[k])])
        return path


def simulate(
    chain: Chain,
    thrust: ThrustCurve,
    release: Release,
    duration: float,
    dt: float | None = None,
    method: str = "exact",
    rtol: float = 1e-10,
) -> Transient:
    """Thrust build-up transient, event-accurate through release, lift-off and
    touch-down.

    Parameters
    ----------
    chain : the longitudinal model (dashpots included).
    thrust : thrust history at ``chain.thrust_node``.
    release : hold-down release criterion.
    duration : end time (s).
    dt : output interval (s); default :func:`resolving_step` (a twentieth of the
        period of the chain's highest mode, so that maxima of loads, which a release
        excites in every mode, are read within 1.2 %), with ``method="peaks"``
        :func:`peak_step` (an eighth). Thrust breakpoints, the release and every
        contact event are added to the output instants.
    method : ``"exact"`` (default): each phase is linear and the thrust is linear
        between breakpoints, so the state is propagated exactly by the matrix
        exponential of the damped first-order system (``scipy.linalg.expm`` of an
        augmented matrix, first-order hold; non-proportional damping included), and
        contact events are located by root-finding on that exact solution inside the
        step. ``"ivp"``: ``scipy.integrate.solve_ivp`` (DOP853 at ``rtol``) with
        terminal events, segment by segment -- an independent check, slower for stiff
        chains. ``"peaks"``: the same exact propagation on a coarse grid, in blocks of
        steps (stacked powers of the step's exponential), and the extrema of every
        spring load after the release found between the output instants from the
        exact state (:attr:`Transient.peaks`, :class:`SpringPeaks`): the peaks no
        longer depend on ``dt``, which only sets the output's resolution.

    Notes
    -----
    The exact method detects a contact change when the launcher gap changes sign across
    an output step; a lift-off and a touch-down both within one step (a bounce shorter
    than ``dt``) would be missed. Keep ``dt`` well below the launcher bounce period.
    """
    if not np.isfinite(duration) or duration <= 0:
        raise InputError("duration", duration, "must be finite and > 0")
    if method not in ("exact", "ivp", "peaks"):
        raise InputError("method", method, "must be 'exact', 'ivp' or 'peaks'")
    if dt is None:
        dt = peak_step(chain) if method == "peaks" else resolving_step(chain)
    if not np.isfinite(dt) or not 0 < dt <= duration:
        raise InputError("dt", dt, f"must be in (0, duration = {duration}]")
    t_release = release.instant(thrust)
    if t_release > duration:
        raise InputError("release", t_release,
                         f"happens after the end of the simulation ({duration} s)")
    system = _System.of(chain, thrust)
    grid = np.arange(0.0, duration + 0.5 * dt, dt)
    grid = grid[grid <= duration]
    inner = thrust.time[(thrust.time > 0) & (thrust.time < duration)]
    stops = np.unique(np.concatenate([[0.0, t_release, duration], inner]))
    if method == "peaks":
        return _peaks_result(system, stops, dt, t_release)
    run = _run_exact if method == "exact" else _run_ivp
    t, Y, events, phases = run(system, stops, grid, t_release, duration, rtol)
    return system.result(t, Y, t_release, events[0], events[1], phases)


def resolving_step(chain: Chain, samples_per_period: int = 20) -> float:
    """Output interval that samples the highest mode (launcher or free-free) of the
    chain ``samples_per_period`` times per period: a crest is then read within
    ``1 - cos(pi / samples_per_period)`` (1.2 % for 20)."""
    f_max = max(chain.modes("launcher").frequency.max(), chain.modes("free").frequency.max())
    return 1.0 / (samples_per_period * f_max)


def release_from_hold(chain: Chain, thrust: float, duration: float,
                      dt: float | None = None, method: str = "exact") -> Transient:
    """Release of a missile held down at constant ``thrust`` in static equilibrium (all
    build-up transients gone): the free-free response to removing the hold-down force,
    a step load ``thrust - W`` at the base (seed 001 sec. 5.3.2, case D), propagated
    exactly from the held static state. Time is measured from the release. ``method``
    and ``dt`` as in :func:`simulate` ("exact" or "peaks")."""
    if not np.isfinite(thrust) or thrust <= chain.weight:
        raise InputError("thrust", thrust,
                         f"must exceed the weight {chain.weight:.6g} N for the missile to leave")
    if method not in ("exact", "peaks"):
        raise InputError("method", method, "must be 'exact' or 'peaks'")
    if dt is None:
        dt = peak_step(chain) if method == "peaks" else resolving_step(chain)
    if not np.isfinite(dt) or not 0 < dt <= duration:
        raise InputError("dt", dt, f"must be in (0, duration = {duration}]")
    curve = ThrustCurve(np.array([0.0, duration]), np.array([thrust, thrust]))
    system = _System.of(chain, curve)
    x_held = chain.held_displacement(thrust)
    grid = np.arange(0.0, duration + 0.5 * dt, dt)
    grid = grid[grid <= duration]
    y0 = np.concatenate([x_held, np.zeros(chain.n)])
    if method == "peaks":
        return _peaks_result(system, np.array([0.0, duration]), dt, 0.0, y0=y0,
                             phase0=FLIGHT)
    t, Y, _, phases = _run_exact(system, grid[[0, -1]], grid, 0.0, float(grid[-1]), 0.0,
                                 y0=y0, phase0=FLIGHT)
    return system.result(t, Y, 0.0, (0.0,), (), phases)


# --- method "peaks": coarse output, blocked exact propagation, exact peaks ------------
#
# Why this method: between events the system is linear time-invariant and the thrust is
# linear between its table points, so the augmented exponential (first-order hold) is
# exact over any step; the step length then only matters for reading extrema and for
# spotting contact changes. The output is taken at 8 samples per period of the highest
# mode, propagated in blocks by stacked powers of the step's exponential (one matrix
# product per block instead of one Python step per sample), and the extrema between
# samples come from the exact state: a cubic Hermite from the exact load and load rate
# at the samples picks the intervals that can hold a peak, and those are sub-sampled
# exactly until the local cubic is within 1e-10 of the oscillation's amplitude.

#: Samples per period of the highest mode of method "peaks".
PEAK_SAMPLES_PER_PERIOD = 4
#: (rho delta)^4 / 384 of the refined sub-steps delta: the local cubic's error there, as a
#: fraction of twice the oscillation's amplitude (see _spring_peaks).
PEAK_TOLERANCE = 1e-10


def peak_step(chain: Chain, samples_per_period: int = PEAK_SAMPLES_PER_PERIOD) -> float:
    """Default output interval of ``method="peaks"``: ``samples_per_period`` (8) samples
    per period of the chain's highest mode. The peaks do not depend on it (they are
    found between samples); at 8 the interval's cubic is within 2e-3 of the load range
    of the truth, so few intervals need refining, and contact changes are bracketed with
    the base turning at most 45 degrees of its fastest mode per step."""
    return resolving_step(chain, samples_per_period)


@dataclass(frozen=True)
class SpringPeaks:
    """Extrema of every spring load over ``[start, end of record]``, found between the
    output instants from the exact solution (``method="peaks"`` of :func:`simulate`).

    Attributes
    ----------
    compression, tension : (n_springs,) the largest compression and the largest tension
        (N, each positive where it occurs; a negative largest compression means the
        spring stays in tension), static preload and dashpots in parallel included
    compression_time, tension_time : (n_springs,) when they occur (s)
    start : beginning of the window (s)
    bound : (n_springs,) bound of the error of each extremum (N): the local cubic's
        interpolation error on the refined intervals (round-off aside)
    """

    compression: np.ndarray
    tension: np.ndarray
    compression_time: np.ndarray
    tension_time: np.ndarray
    start: float
    bound: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class _Run:
    """Output samples of a stretch of one phase with a linear thrust: times and the
    augmented states ``z = [x, v, u, du/dt]`` (inputs ``u = [T, w]``)."""

    t: np.ndarray
    z: np.ndarray
    phase: str
    h: float  # the regular step (the times carry its round-off; the states do not)

    def steps(self) -> np.ndarray:
        """Interval lengths, the regular ones exactly ``h``."""
        d = np.diff(self.t)
        return np.where(np.abs(d - self.h) <= 1e-9 * self.h, self.h, d)


class _Augmented:
    """``z' = Z z`` of one phase, ``Z`` the first-order-hold block matrix of
    :class:`_Propagator`: ``expm(Z h) z`` is the exact state after ``h`` while the
    inputs stay linear. Stacks of powers ``expm(Z h)^1..m`` of the regular steps are
    cached; one-off steps (segment ends, events) are not."""

    def __init__(self, system: _System, phase: str) -> None:
        self.prop = _Propagator(*system.state_space(phase))
        self.Z = self.prop.Z
        ns = self.prop.ns
        # Fastest rate of any component of the response (above the largest undamped
        # frequency for an overdamped mode): the spectral radius of the state matrix.
        self.rho = float(np.abs(np.linalg.eigvals(self.Z[:ns, :ns])).max())
        self._powers: dict[tuple[float, int], np.ndarray] = {}

    def powers(self, h: float, m: int, keep: bool = True) -> np.ndarray:
        """(m, nz, nz): ``expm(Z h)^j`` for j = 1..m (products of one exponential: the
        round-off grows like j eps, as stepping would)."""
        key = (h, m)
        if key in self._powers:
            return self._powers[key]
        E = expm(self.Z * h)
        P = np.empty((m,) + E.shape)
        P[0] = E
        for j in range(1, m):
            np.matmul(E, P[j - 1], out=P[j])
        if keep:
            self._powers[key] = P
        return P


def _block_size(nz: int) -> int:
    """Steps per block: the stack of powers costs m nz^3 once and each block one
    matrix-vector product in Python; about 2e4 / nz balances them (256 for small
    chains)."""
    return int(np.clip(20000 // nz, 8, 256))


def _run_blocked(system: _System, aug: dict[str, _Augmented], stops: np.ndarray, h: float,
                 t_release: float, y0: np.ndarray | None = None, phase0: str | None = None):
    """Method "peaks": runs of output samples from segment to segment (the stops are
    the thrust breakpoints, the release and the end), split at contact events."""
    n = system.chain.n
    y = np.zeros(2 * n) if y0 is None else np.asarray(y0, float).copy()
    phase = _initial_phase(system, t_release) if phase0 is None else phase0
    liftoffs: list[float] = [0.0] if phase == FLIGHT and y0 is None else []
    touchdowns: list[float] = []
    runs: list[_Run] = []
    phases: list[tuple[float, float, str]] = []
    start = t = float(stops[0])
    for end in stops[1:]:
        while t < end:
            run, event = _propagate(system, aug[phase], phase, y, t, float(end), h)
            runs.append(run)
            t, y = float(run.t[-1]), run.z[-1, :2 * n].copy()
            if event:
                (liftoffs if phase == CONTACT else touchdowns).append(t)
                phases.append((start, t, phase))
                start, phase = t, (FLIGHT if phase == CONTACT else CONTACT)
        if phase == HELD and abs(t - t_release) <= 1e-12:
            new = system.phase_after_release(y)
            if new == FLIGHT:
                liftoffs.append(t)
            phases.append((start, t, phase))
            start, phase = t, new
    phases.append((start, float(stops[-1]), phase))
    return runs, (tuple(liftoffs), tuple(touchdowns)), tuple(phases)


def _propagate(system: _System, aug: _Augmented, phase: str, y: np.ndarray, t0: float,
               t1: float, h: float) -> tuple[_Run, bool]:
    """Samples from ``(t0, y)`` to ``t1`` in one phase (thrust linear on [t0, t1]), at
    the step that divides the stretch into equal steps of at most ``h``, stopping at the
    first contact change (then True).

    The step is rounded to 12 digits so that stretches of one length (the equal pieces
    of a tabulated thrust curve, whose lengths differ by round-off) share one cached
    stack of exponentials; the last sample's time is then off by at most 1e-11 of a
    step, round-off beside the propagation's own."""
    u0, u1 = system.inputs(t0, phase), system.inputs(t1, phase)
    z = np.concatenate([y, u0, (u1 - u0) / (t1 - t0)])
    nz = z.size
    steps = max(1, int(np.ceil((t1 - t0) / h * (1.0 - 1e-12))))
    step = float(f"{(t1 - t0) / steps:.12g}")
    # At least 16 blocks, so that the product below reads the stack once for 16 or more
    # columns (compute-bound, not memory-bound); and a stack (m nz^3) no dearer than the
    # run's products (steps nz^2): short runs step one by one.
    m = int(np.clip(min(steps // 16, steps // nz), 1, _block_size(nz)))

    P = aug.powers(step, m)
    # Block starts one after the other (z_{(b+1)m} = E^m z_{bm}), then every sample in
    # one matrix product z_{bm+j} = E^j z_{bm}: compute-bound, the stack read once.
    q = -(-steps // m)
    starts = np.empty((q, nz))
    starts[0] = z
    for b in range(1, q):
        starts[b] = P[m - 1] @ starts[b - 1]
    zs = (P.reshape(m * nz, nz) @ starts.T).reshape(m, nz, q).transpose(2, 0, 1)
    zs = zs.reshape(q * m, nz)[:steps]
    ts = t0 + np.arange(1, steps + 1) * step
    ts[-1] = t1
    hit = _first_contact(system, aug, phase, z, zs, t0, ts)
    if hit is None:
        return _Run(np.concatenate([[t0], ts]), np.vstack([z[None, :], zs]), phase, step), False
    j, t_ev, y_ev = hit
    z_ev = np.concatenate([y_ev, system.inputs(t_ev, phase), z[-2:]])
    return _Run(np.concatenate([[t0], ts[:j], [t_ev]]),
                np.vstack([z[None, :], zs[:j], z_ev[None, :]]), phase, step), True


def _first_contact(system, aug, phase, z_prev, zs, t_prev, ts):
    """First contact change within the samples ``zs`` (after ``z_prev`` at ``t_prev``):
    (index of the step, event time, state at the event), or None. The same tests as the
    stepping method: a sign change of the gap, or a turn of the base velocity toward
    the launcher that brings the gap across zero inside the step. A turn is searched
    only where the gap's cubic from its exact value and slope, plus the interpolation
    bound of :func:`_spring_peaks`, can reach zero: in flight the base turns every
    cycle far from the launcher, and each search costs a root-finding on exponentials."""
    if phase == HELD:
        return None
    n, b = system.chain.n, system.chain.base
    sign = -1.0 if phase == CONTACT else 1.0
    T = np.concatenate([[t_prev], ts])
    gap = system.delta0 + np.concatenate([[z_prev[b]], zs[:, b]])
    vb = np.concatenate([[z_prev[n + b]], zs[:, n + b]])
    turn = (sign * vb[:-1] > 0) & (sign * vb[1:] < 0) & ~(sign * gap[1:] > 0)

    def row(k):
        return z_prev if k == 0 else zs[k - 1]

    if turn.any():
        j = np.flatnonzero(turn)
        r1 = aug.Z[n + b]  # gap'' and gap''' from the exact derivatives
        ends = np.array([row(k) for k in np.concatenate([j, j + 1])])
        amp2 = np.hypot(ends @ r1, ends @ (r1 @ aug.Z) / aug.rho).reshape(2, -1)
        h = np.diff(T)[j]
        top, _ = _hermite_max(sign * gap[j], sign * gap[j + 1], sign * vb[j], sign * vb[j + 1], h)
        slack = 2 * aug.rho**2 * np.maximum(amp2[0], amp2[1]) * h**4 / 384.0
        turn[j] = top + slack >= 0
    trig = (sign * gap[1:] > 0) | turn
    prop = aug.prop
    for j in np.flatnonzero(trig):
        hstep = float(T[j + 1] - T[j])
        y0, y1 = row(j)[:2 * n], row(j + 1)[:2 * n]
        bracket = _contact_change(system, prop, phase, sign, y0, y1, T[j], hstep)
        if bracket is not None:
            step = _substep(system, prop, phase, y0, float(T[j]))

            tau = _root(lambda s, step=step: system.gap(step(s)), bracket)
            y_ev = step(tau)
            y_ev[b] = -system.delta0  # exactly at the contact point
            return int(j), float(T[j] + tau), y_ev
    return None


def _hermite_max(p0, p1, d0, d1, h):
    """Largest value on [0, h] of the cubic with values p0, p1 and slopes d0, d1 at its
    ends, and where it is (elementwise over arrays). The interior candidates are the
    roots of the quadratic H'(tau) = a tau^2 + b tau + c (tau = s / h), taken in the
    cancellation-free form q = -(b + sign(b) sqrt(disc)) / 2, roots q / a and c / q."""
    hd0, hd1 = h * d0, h * d1
    a = 6 * (p0 - p1) + 3 * (hd0 + hd1)
    b = 6 * (p1 - p0) - 4 * hd0 - 2 * hd1
    c = hd0
    disc = b * b - 4 * a * c
    best, where = np.maximum(p0, p1), np.where(p1 > p0, 1.0, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        q = -0.5 * (b + np.copysign(np.sqrt(np.maximum(disc, 0.0)), b))
        for tau in (q / a, c / q):
            ok = (disc >= 0) & np.isfinite(tau) & (tau > 0) & (tau < 1)
            tau = np.where(ok, tau, 0.0)
            t2, t3 = tau * tau, tau * tau * tau
            H = ((2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + tau) * hd0
                 + (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * hd1)
            better = ok & (H > best)
            best, where = np.where(better, H, best), np.where(better, tau, where)
    return best, where * h


def _spring_maps(system: _System, aug: dict[str, _Augmented]):
    """Spring loads ``P = S z + preload`` and their first three time derivatives
    ``P^(k) = S Z^k z`` per phase, as linear maps of the augmented state (exact
    derivatives of the exact solution)."""
    ch, n = system.chain, system.chain.n
    eye, zero = np.eye(n), np.zeros((n, n))
    S = np.zeros((len(ch.springs), 2 * n + 4))
    S[:, :n] = ch.spring_compression(eye).T
    S[:, n:2 * n] = ch.spring_compression(zero, eye).T
    maps = {}
    for ph, a in aug.items():
        D1 = S @ a.Z
        D2 = D1 @ a.Z
        maps[ph] = (D1, D2, D2 @ a.Z)
    return S, maps, ch.static_state().spring_preload


def _spring_peaks(system: _System, runs: list[_Run], aug: dict[str, _Augmented],
                  start: float) -> SpringPeaks:
    """Exact extrema of every spring load over [start, end] (see :class:`SpringPeaks`).

    The bound: on an interval of length h the cubic Hermite from exact values and slopes
    misses the load by at most h^4 / 384 max|P''''|. Each mode of the response, of rate
    w <= rho (the spectral radius of the phases), has |P''''| = w^2 |P''|, and
    rho^2 sqrt(P''^2 + (P'''/rho)^2) is at least w^4 times its amplitude at any phase
    (the factor lost to P'''/rho when w < rho is w / rho, regained by rho^2 >= w^2).
    Taken from the exact derivatives at the interval's ends, times 2 for the sum over
    modes (partial cancellation at the ends) and the change within the interval (at most
    45 degrees of the fastest mode at the default step), it bounds |P''''| there. The
    bound is local: an interval on a quasi-static plateau has a negligible one, so only
    intervals near a crest are candidates. An interval whose cubic reaches the best
    sampled value less that bound may hold the peak; it is sub-sampled exactly (stacked
    exponentials) into steps of rho delta = (384 PEAK_TOLERANCE)^(1/4) = 0.014 rad, and
    the largest of the sub-intervals' cubics is the peak, within the same bound
    (:attr:`SpringPeaks.bound`)."""
    S, D, pre = _spring_maps(system, aug)
    rho = max(a.rho for a in aug.values())
    loads = [_loads_of(r, S, D[r.phase], pre, rho, start) for r in runs if r.t[-1] > start]
    t_all = np.concatenate([ld.t for ld in loads])
    P_all = np.vstack([ld.P for ld in loads])
    out = {}
    for sign in (1.0, -1.0):
        V = sign * P_all
        i = np.argmax(V, axis=0)
        best, when = V[i, np.arange(V.shape[1])], t_all[i]
        bound = np.zeros_like(best)
        for ld in loads:
            best, when, bound = _refine(ld, aug[ld.run.phase], sign, S, D[ld.run.phase], pre,
                                        rho, best, when, bound)
        out[sign] = (best, when, bound)
    (c, tc, bc), (t, tt, bt) = out[1.0], out[-1.0]
    return SpringPeaks(c, t, tc, tt, float(start), np.maximum(bc, bt))


@dataclass(frozen=True)
class _RunLoads:
    """The exact spring loads of one run's samples from ``start`` on, their rates, and
    the interpolation bound of each interval (h^4 / 384 times the bound of the load's
    fourth derivative)."""

    run: _Run
    t: np.ndarray  # (k,) samples
    z: np.ndarray  # (k, nz)
    P: np.ndarray  # (k, n_springs)
    dP: np.ndarray
    h: np.ndarray  # (k - 1,) intervals
    slack: np.ndarray  # (k - 1, n_springs)


def _loads_of(run: _Run, S, D, pre, rho, start) -> _RunLoads:
    D1, D2, D3 = D
    keep = run.t >= start
    z = run.z[keep]
    F = z @ np.vstack([S, D1, D2, D3]).T  # one product for the load and 3 derivatives
    ns = S.shape[0]
    P, dP, F2, F3 = (F[:, k * ns:(k + 1) * ns] for k in range(4))
    h = run.steps()[keep[1:]]
    return _RunLoads(run, run.t[keep], z, P + pre, dP, h,
                     _fourth_derivative_bound(F2, F3, rho) * h[:, None] ** 4 / 384.0)


def _fourth_derivative_bound(F2, F3, rho):
    """Bound of the load's fourth derivative on each interval from the exact second
    (F2) and third (F3) derivatives at the samples, (k, n) -> (k - 1, n) (see
    :func:`_spring_peaks`)."""
    amp = np.hypot(F2, F3 / rho)
    return 2.0 * rho**2 * np.maximum(amp[:-1], amp[1:])


def _refine(ld: _RunLoads, aug, sign, S, D, pre, rho, best, when, bound):
    """Peaks of one run (see :func:`_spring_peaks`): screen its intervals, split the
    candidates into SPLIT exact sub-steps, screen those, and so on until the cubic's
    bound on a sub-step, (rho delta)^4 / 384 of the oscillation, is PEAK_TOLERANCE."""
    best, when, bound = best.copy(), when.copy(), bound.copy()
    if ld.h.size == 0:
        return best, when, bound
    D1, D2, D3 = D
    z0, t0, h = ld.z[:-1], ld.t[:-1], ld.h
    P, dP, slack = sign * ld.P, sign * ld.dP, ld.slack
    p0, p1, d0, d1 = P[:-1], P[1:], dP[:-1], dP[1:]
    maps = np.vstack([S, D1, D2, D3]).T
    ns = S.shape[0]
    while True:
        # Cheap screen first: the Hermite basis functions of the slopes stay within
        # 4/27 in magnitude, so the cubic is below max(p0, p1) + 4/27 h (|d0| + |d1|).
        hh = h[:, None]
        cheap = np.maximum(p0, p1) + (4.0 / 27.0) * hh * (np.abs(d0) + np.abs(d1))
        near = np.flatnonzero(np.any(cheap + slack >= best, axis=1))
        if near.size == 0:
            return best, when, bound
        H, s = _hermite_max(p0[near], p1[near], d0[near], d1[near], hh[near])
        if (rho * float(h[near].max())) ** 4 / 384.0 <= PEAK_TOLERANCE:
            # Fine enough: the cubic's maximum is the peak, within its bound.
            j = np.argmax(H, axis=0)
            col = np.arange(ns)
            better = H[j, col] > best
            best = np.where(better, H[j, col], best)
            when = np.where(better, t0[near][j] + s[j, col], when)
            return best, when, np.maximum(bound, np.max(slack[near], axis=0))
        cand = near[np.any(H + slack[near] >= best, axis=1)]
        if cand.size == 0:
            return best, when, bound
        z0, t0, h, F = _split(aug, z0[cand], t0[cand], h[cand], ld.run.h)
        F = F @ maps  # (k, SPLIT + 1, 4 ns): loads and 3 derivatives at the sub-samples
        P, dP = sign * (F[..., :ns] + pre), sign * F[..., ns:2 * ns]
        top = P.reshape(-1, ns)  # the sub-samples are exact values
        i = np.argmax(top, axis=0)
        better = top[i, np.arange(ns)] > best
        tk = (t0.reshape(-1, SPLIT)[:, :1] + h.reshape(-1, SPLIT)[:, :1]
              * np.arange(SPLIT + 1)[None, :]).reshape(-1)
        best = np.where(better, top[i, np.arange(ns)], best)
        when = np.where(better, tk[i], when)
        m4 = _fourth_derivative_bound(F[..., 2 * ns:3 * ns].transpose(1, 0, 2),
                                      F[..., 3 * ns:].transpose(1, 0, 2), rho)
        slack = (m4.transpose(1, 0, 2) * h.reshape(-1, SPLIT)[:, :, None] ** 4
                 / 384.0).reshape(-1, ns)
        p0, p1 = P[:, :-1].reshape(-1, ns), P[:, 1:].reshape(-1, ns)
        d0, d1 = dP[:, :-1].reshape(-1, ns), dP[:, 1:].reshape(-1, ns)


#: Sub-steps per refined interval at each level of the peak search.
SPLIT = 8


def _split(aug: _Augmented, z0, t0, h, h_run):
    """Each interval (start state z0, time t0, length h) into SPLIT exact sub-steps:
    the sub-intervals' start states, times and lengths, flat, and the states at all
    SPLIT + 1 sub-samples, (k, SPLIT + 1, nz). Intervals of the run's regular step
    share one cached stack of exponentials; the others get their own."""
    k, nz = z0.shape
    Zs = np.empty((k, SPLIT + 1, nz))
    Zs[:, 0] = z0
    for hk in np.unique(h):
        rows = np.flatnonzero(h == hk)
        level = np.log(h_run / hk) / np.log(SPLIT)  # the regular step's levels recur
        E = aug.powers(float(hk) / SPLIT, SPLIT, keep=abs(level - round(level)) < 1e-6)

        Zs[rows, 1:] = (E.reshape(SPLIT * nz, nz) @ z0[rows].T).reshape(
            SPLIT, nz, rows.size).transpose(2, 0, 1)
    sub_h = np.repeat(h / SPLIT, SPLIT)
    sub_t = (t0[:, None] + (h / SPLIT)[:, None] * np.arange(SPLIT)[None, :]).reshape(-1)
    return Zs[:, :-1].reshape(-1, nz), sub_t, sub_h, Zs


def _peaks_result(system: _System, stops: np.ndarray, h: float, t_release: float,
                  y0: np.ndarray | None = None, phase0: str | None = None) -> Transient:
    """Method "peaks": the output instants and the exact peaks after the release (a run
    from a given state ``y0`` counts as released, and lifted off, at its start)."""
    aug = {ph: _Augmented(system, ph) for ph in (HELD, CONTACT, FLIGHT)}
    runs, (lift, touch), phases = _run_blocked(system, aug, stops, h, t_release, y0, phase0)
    if y0 is not None and phase0 == FLIGHT:
        lift = (float(stops[0]),) + lift
    t, idx = np.unique(np.concatenate([r.t for r in runs]), return_index=True)
    Y = np.vstack([r.z for r in runs])[idx, :2 * system.chain.n]
    tr = system.result(t, Y, t_release, lift, touch, phases)
    return replace(tr, peaks=_spring_peaks(system, runs, aug, t_release))


def _initial_phase(system: _System, t_release: float) -> str:
    return HELD if t_release > 0 else system.phase_after_release(np.zeros(2 * system.chain.n))


def _run_exact(system, stops, grid, t_release, duration, rtol, y0=None, phase0=None):
    """Exact propagation step by step over the union of output instants and stops.

    The loop is the hot path (up to ~10^6 steps): thrust is interpolated once for all
    instants, and for a run of regular steps the load terms of the recurrence
    ``y_{k+1} = Phi y_k + g_k`` are formed for a whole chunk at once, leaving one small
    matrix-vector product per step."""
    times = np.unique(np.concatenate([grid, stops]))
    thrust = system.curve(times)
    prop = {ph: _Propagator(*system.state_space(ph)) for ph in (HELD, CONTACT, FLIGHT)}
    n, b = system.chain.n, system.chain.base
    nb = n + b  # the base velocity in the state vector
    d0, W = system.delta0, system.chain.weight
    hs = np.diff(times)
    dt = float(np.median(hs)) if len(hs) else duration
    # Output instants from arange differ from dt by round-off of t (~1e-15 s): reusing
    # exp(A dt) there shifts the phase of a 2 kHz mode by ~1e-11 rad per step.
    regular = np.abs(hs - dt) <= 1e-8 * dt
    y = np.zeros(2 * n) if y0 is None else np.asarray(y0, float).copy()
    phase = _initial_phase(system, t_release) if phase0 is None else phase0
    liftoffs, touchdowns = ([0.0] if phase == FLIGHT and y0 is None else []), []
    out_t, out_y, phases, start = [times[0]], [y], [], times[0]
    k, t, T_now = 0, float(times[0]), float(thrust[0])
    last = len(times) - 1
    while k < last:
        P = prop[phase]
        w = W if phase == FLIGHT else 0.0
        Phi, G1, G2 = P.matrices(dt)
        watch = phase in (CONTACT, FLIGHT)
        sign = -1.0 if phase == CONTACT else 1.0  # gap sign that ends the phase
        event = None
        while k < last and event is None:
            if not regular[k] or t != times[k]:  # an irregular step, or resuming at an event
                t1, T1 = times[k + 1], float(thrust[k + 1])
                y1 = P.advance(y, np.array([T_now, w]), np.array([T1, w]), t1 - t)
                if watch:
                    bracket = _contact_change(system, P, phase, sign, y, y1, t, t1 - t)
                    if bracket is not None:
                        event = "liftoff" if phase == CONTACT else "touchdown"
                        break
                t, y, T_now, k = t1, y1, T1, k + 1
                out_t.append(t)
                out_y.append(y)
                if phase == HELD and abs(t - t_release) <= 1e-12:
                    break
                continue
            stop = k
            while stop < last and regular[stop] and stop - k < 4096:
                stop += 1
            if phase == HELD and t < t_release:  # never step past the release in a chunk
                stop = min(stop, int(np.searchsorted(times, t_release)))
            Tc = thrust[k:stop + 1]
            g = (np.outer(G1[:, 0] - G2[:, 0], Tc[:-1]) + np.outer(G2[:, 0], Tc[1:])
                 + (G1[:, 1] * w)[:, None])
            for j in range(stop - k):
                y1 = Phi @ y + g[:, j]
                # Cheap test first: a sign change of the gap, or of the base velocity
                # toward the launcher (a bounce shorter than the step).
                if watch and (sign * (d0 + y1[b]) > 0 or
                              (sign * y[nb] > 0 and sign * y1[nb] < 0)):
                    bracket = _contact_change(system, P, phase, sign, y, y1, times[k],
                                              times[k + 1] - times[k])
                    if bracket is not None:
                        event = "liftoff" if phase == CONTACT else "touchdown"
                        t = float(times[k])
                        break
                y = y1
                out_y.append(y)
                k += 1
                out_t.append(times[k])
            t, T_now = float(times[k]), float(thrust[k])
            if phase == HELD and abs(t - t_release) <= 1e-12:
                break
        if event is not None:
            step = _substep(system, P, phase, y, t)
            tau = _root(lambda s, step=step: system.gap(step(s)), bracket)
            t_ev = t + tau
            y = step(tau)
            y[b] = -d0  # exactly at the contact point (root tolerance ~1e-15 s)
            T_now = float(system.curve(t_ev))
            (liftoffs if event == "liftoff" else touchdowns).append(t_ev)
            phases.append((start, t_ev, phase))
            start, phase, t = t_ev, (FLIGHT if event == "liftoff" else CONTACT), t_ev
            out_t.append(t_ev)
            out_y.append(y)
            continue  # finish the step from the event in the new phase
        if phase == HELD and abs(t - t_release) <= 1e-12:
            new = system.phase_after_release(y)
            if new == FLIGHT:  # thrust already above the weight: lift-off at release
                liftoffs.append(t)
            phases.append((start, t, phase))
            start, phase = t, new
    phases.append((start, duration, phase))
    t_arr, idx = np.unique(np.array(out_t), return_index=True)
    return t_arr, np.array(out_y)[idx], (tuple(liftoffs), tuple(touchdowns)), tuple(phases)


def _contact_change(system, prop, phase, sign, y0, y1, t, h) -> float | None:
    """End of a bracket (0, tau] holding the first contact change in a step from (t, y0)
    to y1, or None. The gap's sign at the step's end tells a crossing; when the base
    velocity turns inside the step, the gap at its extremum (root of the base velocity)
    tells a short bounce that starts and ends within the step."""
    nb = system.chain.n + system.chain.base
    if sign * system.gap(y1) > 0:
        return h
    if not (sign * y0[nb] > 0 and sign * y1[nb] < 0):
        return None
    step = _substep(system, prop, phase, y0, t)
    tau = _root(lambda s: step(s)[nb], h)
    return tau if sign * system.gap(step(tau)) > 0 else None


def _substep(system, prop, phase, y, t):
    """State after a sub-step s from (t, y) within one output step."""
    u0 = system.inputs(t, phase)
    return lambda s: prop.advance(y, u0, system.inputs(t + s, phase), s)


def _root(f, h: float) -> float:
    """First zero of f on (0, h], f(0) on the other side (brentq to ~1e-15 s)."""

    return float(brentq(f, 0.0, h, xtol=1e-15, rtol=4 * np.finfo(float).eps))


class _Propagator:
    """Exact transition over a step h of y' = A y + B u with u linear in the step:
    y(h) = Phi y0 + G1 u0 + G2 (u1 - u0) / h, from the exponential of the augmented
    block matrix Z = [[A, B, 0], [0, 0, I], [0, 0, 0]] h (first-order hold; Van Loan
    1978). Steps of one length share one exponential; a small LRU keeps the irregular
    ones (thrust breakpoints recur in every case; event sub-steps are one-off)."""

    _LRU = 64

    def __init__(self, A: np.ndarray, B: np.ndarray) -> None:
        ns, nu = B.shape
        Z = np.zeros((ns + 2 * nu, ns + 2 * nu))
        Z[:ns, :ns] = A
        Z[:ns, ns:ns + nu] = B
        Z[ns:ns + nu, ns + nu:] = np.eye(nu)
        self.Z, self.ns, self.nu = Z, ns, nu
        self._cache: dict[float, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def matrices(self, h: float):
        """(Phi, G1, G2) of a step of length h."""
        hit = self._cache.pop(h, None)
        if hit is None:

            ns, nu = self.ns, self.nu
            E = expm(self.Z * h)
            # Copies, so that the cache does not keep whole exponentials alive.
            hit = (E[:ns, :ns].copy(), E[:ns, ns:ns + nu].copy(), E[:ns, ns + nu:] / h)
            if len(self._cache) >= self._LRU:
                self._cache.pop(next(iter(self._cache)))
        self._cache[h] = hit  # most recently used last
        return hit

    def advance(self, y, u0, u1, h):
        if h <= 0:
            return y.copy()
        Phi, G1, G2 = self.matrices(h)
        return Phi @ y + G1 @ u0 + G2 @ (np.asarray(u1) - np.asarray(u0))


def _run_ivp(system, stops, grid, t_release, duration, rtol):
    """solve_ivp (DOP853) segment by segment with terminal contact events."""
    y = np.zeros(2 * system.chain.n)
    phase = _initial_phase(system, t_release)
    liftoffs, touchdowns = ([0.0] if phase == FLIGHT else []), []
    ts, ys, phases = [np.array([0.0])], [y[None, :]], []
    t0, start = 0.0, 0.0
    while t0 < duration:
        t1 = stops[np.searchsorted(stops, t0, side="right")]
        t_eval = grid[(grid > t0) & (grid < t1)]
        sol = solve_ivp(system.rhs(phase), (t0, t1), y, method="DOP853", rtol=rtol,
                        atol=system.atol(rtol), t_eval=np.concatenate([t_eval, [t1]]),
                        events=system.event(phase))
        if sol.status < 0:
            raise ModelError(f"integration failed after t = {t0:.6g} s: {sol.message}")
        hit = sol.status == 1
        if not hit:
            t_end, y_end = sol.t[-1], sol.y[:, -1]
        if hit:
            t_end, y_end = float(sol.t_events[0][0]), sol.y_events[0][0]
            # Before the first output instant solve_ivp returns empty lists.
            st = np.asarray(sol.t, float)
            sy = np.asarray(sol.y, float).reshape(len(y), -1)
            keep = st < t_end
            ts.append(np.concatenate([st[keep], [t_end]]))
            ys.append(np.vstack([sy[:, keep].T, y_end[None, :]]))
        else:
            ts.append(sol.t)
            ys.append(sol.y.T)
        new_phase = phase
        if hit:
            new_phase = FLIGHT if phase == CONTACT else CONTACT
            (liftoffs if phase == CONTACT else touchdowns).append(t_end)
        elif np.isclose(t_end, t_release) and phase == HELD:
            new_phase = system.phase_after_release(y_end)
            if new_phase == FLIGHT:
                liftoffs.append(t_end)
        if new_phase != phase:
            phases.append((start, t_end, phase))
            start, phase = t_end, new_phase
        t0, y = t_end, y_end
    phases.append((start, duration, phase))
    t, idx = np.unique(np.concatenate(ts), return_index=True)
    return t, np.vstack(ys)[idx], (tuple(liftoffs), tuple(touchdowns)), tuple(phases)


@dataclass(frozen=True)
class _System:
    chain: Chain
    curve: ThrustCurve
    K_free: sparse.csr_array
    K_held: sparse.csr_array
    C: sparse.csr_array  # on (or held to) the launcher
    delta0: float  # static launcher compression W / K0
    C_free: sparse.csr_array  # off the launcher (differs only with modal damping)

    @classmethod
    def of(cls, chain: Chain, curve: ThrustCurve) -> _System:
        return cls(chain, curve, chain.stiffness(False), chain.stiffness(True),
                   chain.damping("launcher"), chain.weight / chain.launcher_stiffness,
                   chain.damping("free"))

    def damping(self, phase: str) -> sparse.csr_array:
        return self.C_free if phase == FLIGHT else self.C

    def rhs(self, phase: str):
        n, m = self.chain.n, self.chain.mass
        K = self.K_free if phase == FLIGHT else self.K_held
        C, e_t, e_b, W = (self.damping(phase), self.chain.thrust_node, self.chain.base,
                          self.chain.weight)
        curve = self.curve

        def f(t: float, y: np.ndarray) -> np.ndarray:
            x, v = y[:n], y[n:]
            force = -(K @ x) - (C @ v)
            force[e_t] -= curve(t)
            if phase == FLIGHT:
                force[e_b] += W
            return np.concatenate([v, force / m])

        return f

    def event(self, phase: str):
        """Contact events: the launcher force W + K0 x_b reaches zero."""
        if phase == HELD:
            return None
        b, d0 = self.chain.base, self.delta0

        def gap(t: float, y: np.ndarray) -> float:
            return d0 + y[b]

        gap.terminal = True  # type: ignore[attr-defined]  # solve_ivp's event protocol
        gap.direction = -1 if phase == CONTACT else 1  # type: ignore[attr-defined]
        return gap

    def state_space(self, phase: str) -> tuple[np.ndarray, np.ndarray]:
        """First-order form y' = A y + B u with y = [x, v] and inputs u = [T, w]: the
        thrust and the unbalanced weight (w = W off the launcher, 0 on it)."""
        n, m = self.chain.n, self.chain.mass
        K = (self.K_free if phase == FLIGHT else self.K_held).toarray()
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -K / m[:, None]
        A[n:, n:] = -self.damping(phase).toarray() / m[:, None]
        B = np.zeros((2 * n, 2))
        B[n + self.chain.thrust_node, 0] = -1.0 / m[self.chain.thrust_node]
        B[n + self.chain.base, 1] = 1.0 / m[self.chain.base]
        return A, B

    def inputs(self, t: float, phase: str) -> np.ndarray:
        return np.array([float(self.curve(t)), self.chain.weight if phase == FLIGHT else 0.0])

    def gap(self, y: np.ndarray) -> float:
        """Launcher force / K0: positive while the launcher pushes."""
        return self.delta0 + y[self.chain.base]

    def phase_after_release(self, y: np.ndarray) -> str:
        return CONTACT if self.delta0 + y[self.chain.base] > 0 else FLIGHT

    def atol(self, rtol: float) -> np.ndarray:
        """Absolute tolerances scaled to the static deflection (displacements) and to it
        times the highest frequency (velocities)."""
        n = self.chain.n
        scale = max(self.delta0, 1e-12)
        w_max = np.sqrt(np.max(self.K_held.diagonal() / self.chain.mass))
        return np.concatenate([np.full(n, rtol * scale), np.full(n, rtol * scale * w_max)])

    def result(self, t, Y, t_release, liftoffs, touchdowns, phases) -> Transient:
        ch = self.chain
        n = ch.n
        x, v = Y[:, :n], Y[:, n:]
        thrust = self.curve(t)
        held = t < t_release
        on = _on_launcher(t, phases)
        launcher = np.where(held | on, ch.weight + ch.launcher_stiffness * x[:, ch.base], 0.0)
        damp = (self.C @ v.T).T
        if self.chain.modal_damping is not None:  # its own matrix off the launcher
            damp = np.where((held | on)[:, None], damp, (self.C_free @ v.T).T)
        force = -(self.K_free @ x.T).T - damp
        force[:, ch.thrust_node] -= thrust
        force[:, ch.base] += ch.weight - launcher
        a = force / ch.mass
        static = ch.static_state()
        load = static.spring_preload + ch.spring_compression(x, v)
        mid = np.array([0.5 * (ch.station[s.fwd] + ch.station[s.aft]) for s in ch.springs])
        return Transient(t=t, x=x, v=v, a=a, spring_load=load, launcher_force=launcher,
                         thrust=thrust, release_time=t_release, liftoff_times=liftoffs,
                         touchdown_times=touchdowns, phases=phases,
                         spring_names=tuple(s.name for s in ch.springs), spring_stations=mid,
                         gravity=ch.gravity)


def _on_launcher(t: np.ndarray, phases) -> np.ndarray:
    on = np.zeros(len(t), bool)
    for t0, t1, ph in phases:
        if ph in (HELD, CONTACT):
            on |= (t >= t0) & (t <= t1)
    return on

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
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import sparse
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.optimize import brentq

from fem.errors import InputError, ModelError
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
        excites in every mode, are read within 1.2 %). Thrust breakpoints, the release
        and every contact event are added to the output instants.
    method : ``"exact"`` (default): each phase is linear and the thrust is linear
        between breakpoints, so the state is propagated exactly by the matrix
        exponential of the damped first-order system (``scipy.linalg.expm`` of an
        augmented matrix, first-order hold; non-proportional damping included), and
        contact events are located by root-finding on that exact solution inside the
        step. ``"ivp"``: ``scipy.integrate.solve_ivp`` (DOP853 at ``rtol``) with
        terminal events, segment by segment -- an independent check, slower for stiff
        chains.

    Notes
    -----
    The exact method detects a contact change when the launcher gap changes sign across
    an output step; a lift-off and a touch-down both within one step (a bounce shorter
    than ``dt``) would be missed. Keep ``dt`` well below the launcher bounce period.
    """
    if not np.isfinite(duration) or duration <= 0:
        raise InputError("duration", duration, "must be finite and > 0")
    if dt is None:
        dt = resolving_step(chain)
    if not np.isfinite(dt) or not 0 < dt <= duration:
        raise InputError("dt", dt, f"must be in (0, duration = {duration}]")
    if method not in ("exact", "ivp"):
        raise InputError("method", method, "must be 'exact' or 'ivp'")
    t_release = release.instant(thrust)
    if t_release > duration:
        raise InputError("release", t_release,
                         f"happens after the end of the simulation ({duration} s)")
    system = _System.of(chain, thrust)
    grid = np.arange(0.0, duration + 0.5 * dt, dt)
    grid = grid[grid <= duration]
    inner = thrust.time[(thrust.time > 0) & (thrust.time < duration)]
    stops = np.unique(np.concatenate([[0.0, t_release, duration], inner]))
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
                      dt: float | None = None) -> Transient:
    """Release of a missile held down at constant ``thrust`` in static equilibrium (all
    build-up transients gone): the free-free response to removing the hold-down force,
    a step load ``thrust - W`` at the base (seed 001 sec. 5.3.2, case D), propagated
    exactly from the held static state. Time is measured from the release."""
    if not np.isfinite(thrust) or thrust <= chain.weight:
        raise InputError("thrust", thrust,
                         f"must exceed the weight {chain.weight:.6g} N for the missile to leave")
    dt = resolving_step(chain) if dt is None else dt
    curve = ThrustCurve(np.array([0.0, duration]), np.array([thrust, thrust]))
    system = _System.of(chain, curve)
    x_held = chain.held_displacement(thrust)
    grid = np.arange(0.0, duration + 0.5 * dt, dt)
    grid = grid[grid <= duration]
    y0 = np.concatenate([x_held, np.zeros(chain.n)])
    t, Y, _, phases = _run_exact(system, grid[[0, -1]], grid, 0.0, float(grid[-1]), 0.0,
                                 y0=y0, phase0=FLIGHT)
    return system.result(t, Y, 0.0, (0.0,), (), phases)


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
    C: sparse.csr_array
    delta0: float  # static launcher compression W / K0

    @classmethod
    def of(cls, chain: Chain, curve: ThrustCurve) -> _System:
        return cls(chain, curve, chain.stiffness(False), chain.stiffness(True),
                   chain.damping(), chain.weight / chain.launcher_stiffness)

    def rhs(self, phase: str):
        n, m = self.chain.n, self.chain.mass
        K = self.K_free if phase == FLIGHT else self.K_held
        C, e_t, e_b, W = self.C, self.chain.thrust_node, self.chain.base, self.chain.weight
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
        A[n:, n:] = -self.C.toarray() / m[:, None]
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
        force = -(self.K_free @ x.T).T - (self.C @ v.T).T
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

r"""Modal solution of a linear phase of the thrust transient (seed 001 eqs. 62-63).

``x = Phi q`` with the mass-normalized modes of the phase (on the launcher, or free-free
with its rigid-body mode), and uncoupled equations

.. math:: \ddot q_n + 2 \zeta_n \omega_n \dot q_n + \omega_n^2 q_n = \phi_n^T f(t),

integrated exactly for forces linear between samples (:class:`fem.transient.ModalTransient`).
Damping enters as modal ratios: exact when the chain has no dashpots (or proportional
ones); with dashpots the ratios of the damped complex modes are used and the modal
coupling through the damping matrix is neglected (the seed's assumption).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError
from fem.transient import ModalTransient
from spring_mass.chain import Chain
from spring_mass.damping import complex_damping


@dataclass(frozen=True)
class ModalPhase:
    """Response of one linear phase: time (s), node displacement, velocity and
    acceleration (m, m/s, m/s^2; aft positive, from the gravity equilibrium)."""

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    a: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def modal_phase(
    chain: Chain,
    config: str,
    force: np.ndarray,
    dt: float,
    x0: np.ndarray | None = None,
    v0: np.ndarray | None = None,
    zeta: np.ndarray | None = None,
) -> ModalPhase:
    """Modal superposition over all modes of ``config`` ("launcher" or "free").

    Parameters
    ----------
    force : (n_steps, n_nodes) external nodal forces (N, aft positive) at ``t_k = k dt``,
        linear in between (thrust on the thrust node, and ``+W`` on the base off the
        launcher).
    x0, v0 : initial state (zero by default).
    zeta : modal damping ratios, one per mode; default: the ratios of the damped complex
        modes of the chain (zero without dashpots).
    """
    modes = chain.modes(config)
    f = np.asarray(force, float)
    if f.ndim != 2 or f.shape[1] != chain.n:
        raise InputError("force", f.shape, f"must be (n_steps, {chain.n})")
    z = complex_damping(chain, config) if zeta is None else np.asarray(zeta, float)
    phi = modes.shapes
    m = chain.mass
    q0 = None if x0 is None else phi.T @ (m * np.asarray(x0, float))
    qd0 = None if v0 is None else phi.T @ (m * np.asarray(v0, float))
    omega = np.where(np.arange(chain.n) < modes.n_rigid, 0.0, modes.omega)
    res = ModalTransient(omega, z, dt).solve(phi.T @ f.T, q0=q0, v0=qd0)
    return ModalPhase(t=res.t, x=(phi @ res.q).T, v=(phi @ res.qd).T, a=(phi @ res.qdd).T)


def held_static_loads(chain: Chain, thrust: float) -> np.ndarray:
    """Spring loads (compression, N) of the missile held down under constant full
    thrust: gravity preload plus the static response on the bilateral launcher."""
    x = chain.held_displacement(thrust)
    return chain.static_state().spring_preload + chain.spring_compression(x[None, :])[0]


def step_response_loads(chain: Chain, step: float, dt: float, duration: float) -> np.ndarray:
    """Dynamic spring compressions (n_steps, n_springs) of the free-free missile after a
    step force ``step`` (N) pulling the base forward is applied at ``t = 0``: the load
    that releasing a missile held at full thrust removes (seed 001 sec. 5.3.2, case D).
    Damping forces of dashpots in parallel with springs are included."""
    n_steps = int(round(duration / dt)) + 1
    f = np.zeros((n_steps, chain.n))
    f[:, chain.base] = -step
    res = modal_phase(chain, "free", f, dt)
    return chain.spring_compression(res.x, res.v)

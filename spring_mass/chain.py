"""The longitudinal spring-mass analog: masses, springs, dashpots, the launcher spring.

Seed 001 sec. 5.3 (Fig. 21, eqs. 58-61). Conventions, set here once for the package:

* axial displacement ``x`` positive **aft** (the direction of increasing station, down on
  the pad), measured from static equilibrium under gravity on the launcher, so that every
  initial displacement is zero (the seed's choice);
* the thrust acts **forward** (``-x``) on the thrust node; gravity acts aft;
* axial loads are reported as **compression positive**, including the static preload of
  the gravity equilibrium and the dashpot force: a spring between a forward node ``f``
  and an aft node ``a`` carries ``P = P_static + k (x_f - x_a) + c (v_f - v_a)``.

A spring or dashpot may join any two nodes (it may span several masses, as the tank
models do). The launcher spring ``K0`` sits under the base node. Instead of (or besides)
dashpots a chain may carry classical modal damping (:class:`ModalDamping`, built by
:func:`spring_mass.damping.calibrate_modal_damping`): one full damping matrix on the
launcher and one off it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from scipy import sparse

from fem import ElementTable, Supports, assemble, eigensolve, static_solve
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError

_UNIT = np.array([[1.0, -1.0], [-1.0, 1.0]])


@dataclass(frozen=True)
class Spring:
    """Axial spring (N/m) between a forward node and an aft node (indices)."""

    fwd: int
    aft: int
    stiffness: float
    name: str = ""


@dataclass(frozen=True)
class Dashpot:
    """Axial dashpot (N s/m) between two nodes."""

    fwd: int
    aft: int
    damping: float
    name: str = ""


@dataclass(frozen=True)
class ModalDamping:
    """Classical (modal) damping matrices (N s/m), one per configuration: ``launcher``
    acts while the base rests on (or is held to) the launcher, ``free`` off it. Two
    matrices because a damping matrix built on the launcher modes also damps the
    rigid-body translation, which has no physical dashpot once the missile has left;
    ``free`` is built on the free-free elastic modes and leaves that motion undamped.

    It is a model of the dissipation, not an element: its forces are not part of any
    spring's reported load (the loads are recovered from the displacements, as for
    modal damping in NASTRAN).

    Attributes
    ----------
    launcher, free : (n, n) symmetric, positive semi-definite
    zeta_launcher, zeta_free : (n,) the damping ratio of every mode of each
        configuration (rigid-body mode: 0), in the modes' order
    """

    launcher: np.ndarray
    free: np.ndarray
    zeta_launcher: np.ndarray
    zeta_free: np.ndarray

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __post_init__(self) -> None:
        for label in ("launcher", "free", "zeta_launcher", "zeta_free"):
            a = np.array(getattr(self, label), dtype=float)
            if not np.all(np.isfinite(a)):
                raise InputError(f"modal damping {label}", "non-finite entries",
                                 "must be finite")
            object.__setattr__(self, label, a)
        n = self.zeta_launcher.size
        for label in ("launcher", "free"):
            C = getattr(self, label)
            if C.shape != (n, n) or not np.allclose(C, C.T, rtol=0.0,
                                                    atol=1e-12 * np.abs(C).max()):
                raise InputError(f"modal damping {label}", C.shape,
                                 f"must be a symmetric ({n}, {n}) matrix")
        if self.zeta_free.shape != (n,):
            raise InputError("modal damping zeta_free", self.zeta_free.shape, f"must be ({n},)")
        read_only(self)  # its arrays as read-only views

    def matrix(self, config: str) -> np.ndarray:
        return self.launcher if config == "launcher" else self.free


@dataclass(frozen=True)
class Chain:
    """Longitudinal spring-mass model of a vehicle.

    Parameters
    ----------
    mass : (n,) node masses (kg), > 0.
    station : (n,) node stations (m from the nose, positive aft), for reports and plots.
    names : node names (unique).
    springs, dashpots : connections between nodes.
    base : the node resting on the launcher spring.
    launcher_stiffness : ``K0`` (N/m), > 0.
    thrust_node : the node where the thrust acts (the engine mount).
    gravity : standard gravity in the model's units (no default: the core packages
        assume no unit system).
    modal_damping : classical damping matrices added to the dashpots' (None: none).
    """

    mass: np.ndarray
    station: np.ndarray
    names: tuple[str, ...]
    springs: tuple[Spring, ...]
    base: int
    launcher_stiffness: float
    thrust_node: int
    gravity: float
    dashpots: tuple[Dashpot, ...] = ()
    name: str = field(default="", compare=False)
    modal_damping: ModalDamping | None = None

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __post_init__(self) -> None:
        m = np.asarray(self.mass, dtype=float)
        x = np.asarray(self.station, dtype=float)
        n = m.size
        if m.ndim != 1 or n < 1:
            raise InputError("mass", m.shape, "needs at least one node")
        if x.shape != m.shape or len(self.names) != n:
            raise InputError("station/names", (x.shape, len(self.names)),
                             f"need one entry per node ({n})")
        bad = ~np.isfinite(m) | (m <= 0)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise InputError(f"mass[{self.names[i]}]", m[i], "must be finite and > 0")
        if not np.all(np.isfinite(x)):
            raise InputError("station", x, "must be finite")
        if len(set(self.names)) != n:
            raise InputError("names", self.names, "must be unique")
        for s in self.springs:
            self._check_link("spring", s.name, s.fwd, s.aft, s.stiffness, n, strict=True)
            if x[s.fwd] > x[s.aft]:
                raise InputError(f"spring {s.name or (s.fwd, s.aft)}", (x[s.fwd], x[s.aft]),
                                 "its fwd node must not lie aft of its aft node: the "
                                 "compression sign depends on it")
        pairs = {frozenset((s.fwd, s.aft)) for s in self.springs}
        for d in self.dashpots:
            self._check_link("dashpot", d.name, d.fwd, d.aft, d.damping, n, strict=False)
            if frozenset((d.fwd, d.aft)) not in pairs:
                raise InputError(f"dashpot {d.name or (d.fwd, d.aft)}", (d.fwd, d.aft),
                                 "must act in parallel with a spring (same two nodes), so "
                                 "that its force is part of that spring's reported load")
        for label, i in (("base", self.base), ("thrust_node", self.thrust_node)):
            if not (isinstance(i, (int, np.integer)) and 0 <= i < n):
                raise InputError(label, i, f"must be a node index in [0, {n})")
        k0, g = float(self.launcher_stiffness), float(self.gravity)
        if not np.isfinite(k0) or k0 <= 0:
            raise InputError("launcher_stiffness", self.launcher_stiffness,
                             "must be finite and > 0")
        if not np.isfinite(g) or g < 0:
            raise InputError("gravity", self.gravity, "must be finite and >= 0")
        if self.modal_damping is not None and self.modal_damping.zeta_launcher.size != n:
            raise InputError("modal_damping", self.modal_damping.launcher.shape,
                             f"must be ({n}, {n}) matrices, one row per node")
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "station", x)
        check_connected(self)
        read_only(self)  # its arrays as read-only views

    @staticmethod
    def _check_link(kind, name, fwd, aft, value, n, strict) -> None:
        label = f"{kind} {name or (fwd, aft)}"
        for end in (fwd, aft):
            if not (isinstance(end, (int, np.integer)) and 0 <= end < n):
                raise InputError(f"{label} node", end, f"must be a node index in [0, {n})")
        if fwd == aft:
            raise InputError(label, (fwd, aft), "must join two different nodes")
        v = float(value)
        if not np.isfinite(v) or (v <= 0 if strict else v < 0):
            raise InputError(f"{label} constant", value,
                             "must be finite and > 0" if strict else "must be finite and >= 0")

    # --- construction ------------------------------------------------------------

    @classmethod
    def build(
        cls,
        nodes: Sequence[tuple[str, float, float]],
        springs: Sequence[tuple[str, str, float] | tuple[str, str, float, str]],
        base: str,
        launcher_stiffness: float,
        thrust_node: str,
        dashpots: Sequence[tuple[str, str, float]] = (),
        *,
        gravity: float,
        name: str = "",
    ) -> Chain:
        """From named nodes ``(name, station, mass)`` and connections
        ``(fwd_name, aft_name, constant[, connection_name])``."""
        names = tuple(nd[0] for nd in nodes)
        index = {nm: i for i, nm in enumerate(names)}

        def at(nm: str, what: str) -> int:
            if nm not in index:
                raise InputError(what, nm, f"names no node ({', '.join(names)})")
            return index[nm]

        return cls(
            mass=np.array([nd[2] for nd in nodes], float),
            station=np.array([nd[1] for nd in nodes], float),
            names=names,
            springs=tuple(Spring(at(s[0], "spring node"), at(s[1], "spring node"), s[2],
                                 s[3] if len(s) > 3 else f"{s[0]}-{s[1]}")
                          for s in springs),
            dashpots=tuple(Dashpot(at(f, "dashpot node"), at(a, "dashpot node"), c, f"{f}-{a}")
                           for f, a, c in dashpots),
            base=at(base, "base"),
            launcher_stiffness=launcher_stiffness,
            thrust_node=at(thrust_node, "thrust_node"),
            gravity=gravity,
            name=name,
        )

    def with_dashpots(self, dashpots: Sequence[Dashpot]) -> Chain:
        return replace(self, dashpots=tuple(dashpots))

    def with_modal_damping(self, damping: ModalDamping | None) -> Chain:
        return replace(self, modal_damping=damping)

    def undamped(self) -> Chain:
        """The same chain without dashpots or modal damping."""
        return replace(self, dashpots=(), modal_damping=None)

    @property
    def is_damped(self) -> bool:
        return bool(self.dashpots) or self.modal_damping is not None

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise InputError("node", name, f"names no node ({', '.join(self.names)})") from None

    # --- matrices ----------------------------------------------------------------

    @property
    def n(self) -> int:
        return self.mass.size

    @property
    def weight(self) -> float:
        return float(self.mass.sum() * self.gravity)

    def mass_matrix(self) -> sparse.csr_array:
        return sparse.diags_array(self.mass).tocsr()

    def stiffness(self, launcher: bool = False) -> sparse.csr_array:
        """Structural stiffness; with ``launcher=True`` the launcher spring ``K0`` added."""
        K = _links(self.n, [(s.fwd, s.aft, s.stiffness) for s in self.springs])
        if launcher:
            K = K + self._supports().ground_stiffness(self.n)
        return K

    def damping(self, config: str = "launcher") -> sparse.csr_array:
        """Damping matrix in ``config`` ("launcher": on or held to the launcher, "free":
        off it): the dashpots', plus the modal damping's of that configuration."""
        C = _links(self.n, [(d.fwd, d.aft, d.damping) for d in self.dashpots])
        if self.modal_damping is not None:
            C = sparse.csr_array(C + self.modal_damping.matrix(config))
        return C

    def _supports(self) -> Supports:
        return Supports(spring_dofs=np.array([self.base]),
                        spring_stiffness=np.array([float(self.launcher_stiffness)]))

    # --- static state ------------------------------------------------------------

    def static_state(self) -> StaticState:
        """Equilibrium under gravity on the launcher: absolute deflections from the free
        lengths, spring preloads (compression) and the launcher reaction (= weight)."""
        g = self.mass * self.gravity
        X = static_solve(self.stiffness(launcher=True), g).displacement
        return StaticState(
            displacement=X,
            spring_preload=self.spring_compression(X[None, :])[0],
            launcher_compression=float(X[self.base]),
            launcher_force=float(self.launcher_stiffness * X[self.base]),
        )

    def held_displacement(self, thrust: float) -> np.ndarray:
        """Static deflection from the gravity equilibrium of the missile held down
        (bilateral launcher spring) under a constant ``thrust`` (N) on the thrust node."""
        f = np.zeros(self.n)
        f[self.thrust_node] = -thrust
        return static_solve(self.stiffness(launcher=True), f).displacement

    def spring_compression(self, x: np.ndarray, v: np.ndarray | None = None) -> np.ndarray:
        """Axial load ``k (x_f - x_a) [+ c (v_f - v_a)]`` of every spring, compression
        positive, for states ``x`` (and velocities ``v``) of shape (n_t, n); each
        dashpot acts in parallel with a spring and its force is added to that spring's
        (with the spring's orientation). Modal damping forces are not included (see
        :class:`ModalDamping`)."""
        x = np.atleast_2d(x)
        f = np.array([s.fwd for s in self.springs])
        a = np.array([s.aft for s in self.springs])
        k = np.array([s.stiffness for s in self.springs])
        out = (x[:, f] - x[:, a]) * k
        if v is not None and self.dashpots:
            v = np.atleast_2d(v)
            pair = {frozenset((s.fwd, s.aft)): i for i, s in enumerate(self.springs)}
            idx = np.array([pair[frozenset((d.fwd, d.aft))] for d in self.dashpots])
            # Relative velocity taken in the spring's orientation (fwd minus aft).
            df = np.array([self.springs[i].fwd for i in idx])
            da = np.array([self.springs[i].aft for i in idx])
            c = np.array([d.damping for d in self.dashpots])
            # Each dashpot's force onto its spring by a 0/1 incidence product (exact:
            # one term per dashpot, the others add zeros); np.add.at is slow on records.
            onto = np.zeros((len(self.dashpots), len(self.springs)))
            onto[np.arange(len(self.dashpots)), idx] = 1.0
            out = out + ((v[:, df] - v[:, da]) * c) @ onto
        return out


    # --- modes -------------------------------------------------------------------

    def modes(self, config: str = "launcher", n: int | None = None) -> ChainModes:
        """Axial modes on the launcher (``K0`` under the base) or free-free (seed eq. 61).

        ``n`` counts elastic modes (default: all), as :meth:`beams.StickModel.modes`
        does: free-free adds its one rigid-body mode (axial translation, known from the
        model) first, not counted."""
        if config not in ("launcher", "free"):
            raise InputError("config", config, "must be 'launcher' or 'free'")
        supported = config == "launcher"
        n_elastic = self.n - (0 if supported else 1)
        if n is None:
            n = n_elastic  # a one-node chain free-free: its rigid-body mode alone
        elif not isinstance(n, (int, np.integer)) or not 1 <= n <= n_elastic:
            raise InputError("n", n, f"must be an integer in [1, {n_elastic}] (elastic "
                                     f"modes {config})")
        rigid = None if supported else np.ones((self.n, 1))
        sol = eigensolve(self.stiffness(launcher=supported), self.mass_matrix(),
                         n + (0 if supported else 1), rigid=rigid)
        lam = sol.eigenvalues
        return ChainModes(
            frequency=np.sqrt(np.abs(lam)) / (2 * np.pi),
            eigenvalue=lam,
            shapes=sol.vectors,
            generalized_mass=np.einsum("ij,i,ij->j", sol.vectors, self.mass, sol.vectors),
            n_rigid=sol.n_rigid,
            config=config,
        )


@dataclass(frozen=True)
class StaticState:
    """Gravity equilibrium on the launcher (the origin of the transient coordinates).

    Attributes
    ----------
    displacement : (n,) deflection of each node from the unloaded state (m, aft +)
    spring_preload : (n_springs,) compression of each spring (N)
    launcher_compression, launcher_force : the launcher spring's (m, N); the force
        equals the weight
    """

    displacement: np.ndarray
    spring_preload: np.ndarray
    launcher_compression: float
    launcher_force: float

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class ChainModes:
    """Axial modes of a chain, mass-normalized; rigid-body mode first when free."""

    frequency: np.ndarray
    eigenvalue: np.ndarray
    shapes: np.ndarray
    generalized_mass: np.ndarray
    n_rigid: int
    config: str

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def omega(self) -> np.ndarray:
        return 2 * np.pi * self.frequency


def _links(n: int, links) -> sparse.csr_array:
    if not links:
        return sparse.csr_array((n, n))
    dofs = np.array([[f, a] for f, a, _ in links], dtype=np.int64)
    vals = np.array([c for _, _, c in links], float)
    return assemble(n, [ElementTable(dofs, vals[:, None, None] * _UNIT)])


def check_connected(chain: Chain) -> None:
    """Raise if some nodes are joined to the rest by no spring (a mechanism)."""
    parent = list(range(chain.n))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for s in chain.springs:
        parent[root(s.fwd)] = root(s.aft)
    groups = {root(i) for i in range(chain.n)}
    if len(groups) > 1:
        loose = [chain.names[i] for i in range(chain.n) if root(i) != root(chain.base)]
        raise ModelError(f"nodes {loose} are not connected to the base by springs")

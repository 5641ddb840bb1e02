"""Bending-sloshing modes of a stick model: solution and result."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.figure import Figure

from beams import correlation, sampling
from beams.assembly import Assembled, assemble_model
from beams.axial import AxialState, loaded_stiffness
from beams.conventions import MOMENT_CONVENTION, SHEAR_CONVENTION, section_loads
from beams.model import check_station
from fem import DofMap, effective_mass, eigensolve, surviving_rigid_modes
from fem.compare import dataclass_eq, read_only
from fem.errors import InputError, ModelError
from fem.export import to_frame, write_table_csv, write_vtu
from fem.solve import spd_solver

if TYPE_CHECKING:
    from beams.model import StickModel

KINDS = ("rigid", "slosh", "bending")


@dataclass(frozen=True)
class Modes:
    """Modes of a stick model, mass-normalized unless :meth:`normalized` says otherwise.

    Attributes
    ----------
    frequency : (n,) natural frequency in Hz, rigid-body modes first (``sqrt(|lambda|)``;
        their values are round-off).
    eigenvalue : (n,) ``omega^2`` in (rad/s)^2.
    kind : ``"rigid"`` (from the supports), ``"slosh"`` (most of the mode's strain
        energy is in slosh springs) or ``"bending"`` (most is in the beam, joints and
        supports).
    n_rigid : number of rigid-body modes, from the supports.
    x : (n_nodes,) node stations (m).
    deflection, rotation : (n_nodes, n) ``u`` (m) and section rotation ``psi`` (rad; the
        forward section at a joint) per unit modal coordinate.
    slosh_x : (n_slosh,) slosh attachment stations; slosh_names
    slosh_displacement : (n_slosh, n) slosh-mass displacement relative to the beam,
        ``zeta = w - u``.
    element_x : (n_elements, 2) stations of element ends.
    moment, shear : (n_elements, 2, n) modal bending moment (N m) and shear (N) at both
        element ends, recovered from element forces; sign convention in
        :data:`moment_convention` / :data:`shear_convention`.
    generalized_mass : (n,) ``M_n`` of seed 001 eq. 7 for the current normalization.
    effective_mass : (n, 2) modal effective mass for a unit lateral base translation (kg)
        and a unit pitch rotation about the CG (kg m^2), with participation factors
        ``x^T M r`` (fixed DOFs moving with the base, so for a clamped model the
        consistent mass next to the clamp counts, as in ``int rhoA phi dx``).
    participating_mass : (2,) what ``effective_mass`` sums to over *all* modes:
        ``(M r)_f^T M_ff^-1 (M r)_f``. Equal to the total mass and the pitch inertia
        unless DOFs are fixed; a clamp keeps back the mass it carries directly, which
        vanishes as the mesh is refined.
    slosh_energy : (n,) fraction of the mode's strain energy stored in slosh springs.
    slosh_participation : (n_slosh, n) the same per tank: the energy ``k zeta^2`` of each
        tank's slosh spring over the mode's strain energy (each column sums to
        ``slosh_energy``); :attr:`tank` names the largest.
    axial_acceleration, thrust_station, follower : the axial condition solved.
    dofs, vectors, left_vectors : full DOF vectors (right; left for a follower thrust,
        where the problem is non-symmetric and ``left^T M right = I``).
    residual : (n,) relative eigen-residual of each mode.
    sturm_count : eigenvalues found below the checking shift (None if not checked).
    normalization : ``"mass"``, ``"tip"`` (unit nose deflection) or ``"max"``.
    """

    frequency: np.ndarray
    eigenvalue: np.ndarray
    kind: tuple[str, ...]
    n_rigid: int
    x: np.ndarray
    deflection: np.ndarray
    rotation: np.ndarray
    slosh_x: np.ndarray
    slosh_names: tuple[str, ...]
    slosh_displacement: np.ndarray
    element_x: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    generalized_mass: np.ndarray
    effective_mass: np.ndarray
    participating_mass: np.ndarray
    slosh_energy: np.ndarray
    slosh_participation: np.ndarray
    axial_acceleration: float
    thrust_station: float | None
    follower: bool
    dofs: DofMap
    vectors: np.ndarray
    left_vectors: np.ndarray
    residual: np.ndarray
    sturm_count: int | None
    normalization: str = "mass"

    def __post_init__(self) -> None:
        read_only(self)  # modes are shared (memoized per model): nobody may edit them

    moment_convention = MOMENT_CONVENTION
    shear_convention = SHEAR_CONVENTION

    # ==: by value, arrays included (the generated one raises on arrays)
    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        """A summary, not the arrays: counts, the mesh, the frequencies and kinds."""
        shown = ", ".join(f"{f:.4g}" for f in self.frequency[:8])
        more = f", ... ({self.n} in all)" if self.n > 8 else ""
        kinds = {k: self.kind.count(k) for k in ("rigid", "slosh", "bending")}
        axial = ("no axial load" if self.axial_acceleration == 0 else
                 f"axial acceleration {self.axial_acceleration:.4g}"
                 + (" (follower thrust)" if self.follower else ""))
        return (f"Modes({self.n} modes: {kinds['rigid']} rigid, {kinds['slosh']} slosh, "
                f"{kinds['bending']} bending; {self.x.size} nodes, {self.vectors.shape[0]} "
                f"DOFs; {axial}; {self.normalization}-normalized; frequency (Hz) "
                f"[{shown}{more}])")

    @property
    def n(self) -> int:
        return len(self.frequency)

    @property
    def tank(self) -> tuple[str | None, ...]:
        """Per mode, the tank whose slosh spring holds most of its strain energy (by
        :attr:`slosh_participation`, not by the largest slosh displacement, which a
        light, soft tank can win in another tank's mode); None for rigid-body and
        bending modes."""
        if not self.slosh_names:
            return (None,) * self.n
        top = np.argmax(self.slosh_participation, axis=0)
        return tuple(self.slosh_names[int(top[i])] if self.kind[i] == "slosh" else None
                     for i in range(self.n))

    @property
    def omega(self) -> np.ndarray:
        """Circular frequency (rad/s)."""
        return 2 * np.pi * self.frequency

    def normalized(self, to: str) -> Modes:
        """Rescale the shapes: ``"mass"`` (``M_n = 1``), ``"tip"`` (nose deflection 1) or
        ``"max"`` (largest deflection 1, sign kept). Generalized masses follow."""
        if to not in ("mass", "tip", "max"):
            raise InputError("to", to, "must be 'mass', 'tip' or 'max'")
        mass_scale = 1.0 / np.sqrt(self.generalized_mass)  # back to mass-normalized
        u = self.deflection * mass_scale
        if to == "mass":
            ref = np.ones(self.n)
        elif to == "tip":
            ref = u[0]
            zero = np.flatnonzero(np.abs(ref) <= 1e-12 * np.abs(u).max(axis=0))
            if zero.size:
                raise ModelError(f"mode {zero[0] + 1} has no nose deflection; use 'max'")
        else:
            ref = u[np.argmax(np.abs(u), axis=0), np.arange(self.n)]
        s = mass_scale / ref  # multiply current shapes by s
        return replace(
            self,
            deflection=self.deflection * s,
            rotation=self.rotation * s,
            slosh_displacement=self.slosh_displacement * s,
            moment=self.moment * s,
            shear=self.shear * s,
            generalized_mass=self.generalized_mass * s**2,
            vectors=self.vectors * s,
            left_vectors=self.left_vectors / s,
            normalization=to,
        )

    def subset(self, modes) -> Modes:
        """These modes with only the columns ``modes`` (0-based indices, in that order;
        the rigid-body modes, if any, must come first and all). The mesh and the
        whole-model quantities (``participating_mass``, ``sturm_count``) stay."""
        idx = np.asarray(modes, dtype=int).reshape(-1)
        if idx.size == 0 or idx.min() < 0 or idx.max() >= self.n or np.unique(idx).size < idx.size:
            raise InputError("modes", modes, f"must be distinct indices in [0, {self.n})")
        if not np.array_equal(idx[:self.n_rigid], np.arange(self.n_rigid)):
            raise InputError("modes", modes, f"must start with the {self.n_rigid} rigid-body "
                                             "modes 0 ... n_rigid - 1")
        return replace(
            self,
            frequency=self.frequency[idx], eigenvalue=self.eigenvalue[idx],
            kind=tuple(self.kind[i] for i in idx), deflection=self.deflection[:, idx],
            rotation=self.rotation[:, idx], slosh_displacement=self.slosh_displacement[:, idx],
            moment=self.moment[:, :, idx], shear=self.shear[:, :, idx],
            generalized_mass=self.generalized_mass[idx], effective_mass=self.effective_mass[idx],
            slosh_energy=self.slosh_energy[idx],
            slosh_participation=self.slosh_participation[:, idx], vectors=self.vectors[:, idx],
            left_vectors=self.left_vectors[:, idx], residual=self.residual[idx],
        )

    def of_kind(self, kinds) -> Modes:
        """The rigid-body modes and the elastic modes of ``kinds`` (``"bending"``,
        ``"slosh"`` or both), in order."""
        wanted = elastic_kinds(kinds)
        return self.subset([i for i, k in enumerate(self.kind)
                            if i < self.n_rigid or k in wanted])

    # --- comparison (beams.correlation) ------------------------------------------

    def mac(self, other: Modes) -> correlation.ModeCorrelation:
        """MAC between these modes (rows) and ``other`` (columns) on the translations of
        their common DOF set (beam nodes of both meshes, slosh masses by tank). See
        :func:`beams.correlation.mac`."""
        return correlation.mac(self, other)

    def cross_orthogonality(self, other: Modes, model: StickModel,
                            other_model: StickModel | None = None,
                            mass: correlation.Mass = "mean") -> correlation.ModeCorrelation:
        """Normalized mass-weighted cross-orthogonality with ``other``: ``model`` is the
        model these modes were solved on, ``other_model`` ``other``'s (default
        ``model``); ``mass`` ``"mean"`` (of both), ``"first"`` or ``"second"``. See
        :func:`beams.correlation.cross_orthogonality`."""
        return correlation.cross_orthogonality(self, model, other, other_model, mass)

    # --- values anywhere (beams.sampling) -----------------------------------------

    def at(self, stations, model: StickModel,
           what: Sequence[str] | str = sampling.DEFAULT_QUANTITIES, side: str = "aft"
           ) -> sampling.StationValues:
        """Deflection, rotation, slope, moment and/or shear (``what``) of every mode at
        ``stations`` (any, not only nodes; at a node the section just ``side`` of it),
        from the element holding each with its own shape functions and balance;
        ``model`` is the model these modes were solved on (it has the section
        properties the modes lack). Arrays (n_stations, n_modes). See
        :func:`beams.sampling.modes_at`."""
        return sampling.modes_at(self, model, stations, what, side)

    # --- output ------------------------------------------------------------------

    def table(self) -> list[dict[str, Any]]:
        """One row per mode: number, Hz, kind, generalized mass at unit nose deflection,
        effective-mass fractions, slosh energy share and the tank of a slosh mode."""
        tip = self._tip_generalized_mass()
        tank = self.tank
        rows = []
        for i in range(self.n):
            rows.append({
                "mode": i + 1,
                "frequency_hz": float(self.frequency[i]),
                "kind": self.kind[i],
                "generalized_mass_tip": tip[i],
                "effective_mass": float(self.effective_mass[i, 0]),
                "effective_pitch_inertia": float(self.effective_mass[i, 1]),
                "slosh_energy_fraction": float(self.slosh_energy[i]),
                "tank": tank[i],
            })
        return rows

    def _tip_generalized_mass(self) -> list[float | None]:
        """Generalized mass at unit nose deflection (None where the nose does not move)."""
        u0 = self.deflection[0] / np.sqrt(self.generalized_mass)
        big = np.abs(self.deflection).max(axis=0) / np.sqrt(self.generalized_mass)
        return [float(1.0 / u0[i] ** 2) if abs(u0[i]) > 1e-9 * big[i] else None
                for i in range(self.n)]

    def to_frame(self) -> Any:
        """:meth:`table` as a ``pandas.DataFrame`` (pandas optional:
        :func:`fem.export.to_frame`)."""
        return to_frame(self.table(), {"frequency_hz": "Hz"})

    def to_csv(self, path: str | Path) -> Path:
        """Write the mode table (one row per mode) to CSV."""

        return write_table_csv(path, self.table())

    def shapes_to_csv(self, path: str | Path, length_unit: str = "") -> Path:
        """Write deflection and rotation shapes at every node to CSV (one column each);
        ``length_unit`` labels the station column (``x_m``)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        head = ([f"x_{length_unit}" if length_unit else "x"]
                + [f"u_{i + 1}" for i in range(self.n)] + [f"psi_{i + 1}" for i in range(self.n)])
        data = np.column_stack([self.x, self.deflection, self.rotation])
        np.savetxt(path, data, delimiter=",", header=",".join(head), comments="")
        return path

    def to_vtu(self, path: str | Path) -> Path:
        """Write the shapes as a VTU line mesh along x; each mode is a vector field
        ``mode_NN`` (lateral deflection along y) for ParaView's *Warp By Vector*."""

        n_nodes = len(self.x)
        points = np.zeros((n_nodes + len(self.slosh_x), 3))
        points[:n_nodes, 0] = self.x
        points[n_nodes:, 0] = self.slosh_x
        lines = np.column_stack([np.arange(n_nodes - 1), np.arange(1, n_nodes)])
        kinds = np.array(self.dofs.kind)
        slosh_cols = [np.flatnonzero(kinds == f"slosh:{k}")[0] for k in range(len(self.slosh_x))]
        data = {}
        for i in range(self.n):
            vec = np.zeros((len(points), 3))
            vec[:n_nodes, 1] = self.deflection[:, i]
            vec[n_nodes:, 1] = self.vectors[slosh_cols, i]
            data[f"mode_{i + 1:02d}"] = vec
        vertices = np.arange(n_nodes, len(points))
        return write_vtu(path, points, lines, data, vertices=vertices)

    def plot(self, modes: list[int] | None = None, length_unit: str = "") -> Figure:
        """One panel per mode (1-based numbers; default: the elastic modes, at most 12):
        beam deflection and the slosh masses' absolute displacement (markers on stems),
        scaled together to a unit maximum. A pyplot figure (:func:`draw` draws the same
        on a figure of your own)."""
        import matplotlib.pyplot as plt  # noqa: PLC0415 - pyplot only for interactive plots

        numbers = self._plot_numbers(modes)
        cols = 2 if len(numbers) > 1 else 1
        rows = -(-len(numbers) // cols)
        fig = plt.figure(figsize=(5.5 * cols, 1.9 * rows + 0.6), layout="constrained")
        return self.draw(fig, numbers, length_unit)

    def _plot_numbers(self, modes: list[int] | None) -> list[int]:
        if modes is None:
            modes = list(range(self.n_rigid + 1, min(self.n, self.n_rigid + 12) + 1))
        if not modes:
            raise InputError("modes", modes, "no mode to plot")
        return list(modes)

    def draw(self, fig: Figure, modes: list[int] | None = None, length_unit: str = ""
             ) -> Figure:
        """:meth:`plot` on the given (empty) figure; returns it."""
        modes = self._plot_numbers(modes)
        cols = 2 if len(modes) > 1 else 1
        rows = -(-len(modes) // cols)
        axes = fig.subplots(rows, cols, sharex=True, squeeze=False)
        nodes = [int(np.argmin(np.abs(self.x - xs))) for xs in self.slosh_x]
        for ax, m in zip(axes.flat, modes):
            i = m - 1
            u = self.deflection[:, i]
            w = u[nodes] + self.slosh_displacement[:, i]
            scale = max(np.abs(u).max(), np.abs(w).max() if len(w) else 0.0) or 1.0
            ax.plot(self.x, u / scale, color="C0", lw=1.6, label="beam deflection")
            for xs, un, wn in zip(self.slosh_x, u[nodes], w):
                ax.plot([xs, xs], [un / scale, wn / scale], color="C1", lw=0.8)
            if len(w):
                ax.plot(self.slosh_x, w / scale, "o", color="C1", ms=4,
                        label="slosh masses")
            ax.axhline(0, color="0.6", lw=0.6)
            ax.set_ylim(-1.15, 1.15)
            ax.set_title(f"mode {m}: {self.frequency[i]:.3f} Hz ({self.kind[i]})", fontsize=9)
            ax.grid(alpha=0.3)
        axes.flat[0].legend(fontsize=7, loc="lower left")
        for ax in axes.flat[len(modes):]:
            ax.set_visible(False)
        unit = f" ({length_unit})" if length_unit else ""
        for ax in axes[-1]:
            ax.set_xlabel(f"station x from nose{unit}")
        fig.supylabel("deflection (unit max)", fontsize=9)
        return fig


def solve_modes(
    model: StickModel, n: int, axial_acceleration: float = 0.0,
    thrust_station: float | None = None, stations=(), kinds=None,
) -> Modes:
    """The rigid-body modes and the lowest ``n`` elastic modes of ``model``.

    The package's one way to count modes: ``n`` counts *elastic* modes (slosh and
    bending); the rigid-body modes the supports leave (two free-free, none on the
    launcher) always come first and are not counted. ``kinds`` keeps only elastic modes
    of those kinds (``("bending",)``: bending modes only, the slosh modes between them
    skipped), still ``n`` of them.

    Parameters
    ----------
    model : StickModel
    n : number of elastic modes (of ``kinds``), rigid-body modes not counted; 0 keeps
        the rigid-body modes alone (a rigid airframe).
    axial_acceleration : axial acceleration (m/s^2) loading every mass aft: gravity on
        the pad, thrust acceleration ``T/m`` in flight. Zero: no axial load.
    thrust_station : station of the axial reaction. On a supported model (no rigid-body
        modes) a fixed-direction reaction there (default: the aft end); on a free model
        the follower thrust at the engine gimbal (required).
    stations : extra mesh nodes (e.g. the stations of the loads a transient applies;
        :meth:`StickModel.static` with the same loads and ``stations`` meshes alike).
    kinds : None (every elastic mode) or a collection of ``"slosh"``, ``"bending"``.

    Raises
    ------
    InputError
        ``n`` not a non-negative integer (or 0 with no rigid-body mode), or more
        elastic modes (of ``kinds``) than the model has; an unknown kind.
    ModelError
        Axial load past buckling (or a follower thrust past flutter), a vehicle free to
        tip under a fixed-direction axial load, or a mechanism.
    """

    check_mode_count(n)
    wanted = elastic_kinds(kinds)
    a = float(axial_acceleration)
    if not np.isfinite(a):
        raise InputError("axial_acceleration", axial_acceleration, "must be finite")
    extra = tuple(check_station(model, "mesh station", x) for x in stations)
    if thrust_station is not None:
        extra = (check_station(model, "thrust_station", thrust_station),) + extra
    asm = assemble_model(model, extra)
    rigid = surviving_rigid_modes(asm.rigid_body, asm.supports)
    r = rigid.shape[1]
    if n == 0 and r == 0:
        raise InputError("n", n, "the supports leave no rigid-body mode: ask for at "
                                 "least one elastic mode")
    free = asm.supports.free_dofs(asm.n_dof)
    if r + n > free.size:
        raise InputError("n", n, f"the model has only {free.size - r} elastic modes "
                                 f"({free.size} free DOFs, {r} rigid-body modes)")
    K, _, axial = loaded_stiffness(model, asm, a, thrust_station, r)
    Kf, Mf = K[free][:, free], asm.mass[free][:, free]
    symmetric = not (axial is not None and axial.follower)
    slosh_names = tuple(sl.name for sl in model.slosh)
    # Each slosh mass adds one slosh-dominated mode at most below a bending one, so
    # n + n_slosh elastic modes hold n of either kind; the loop is a guard.
    count = r + n + (0 if wanted == ELASTIC_KINDS else len(model.slosh))
    while True:
        count = min(count, free.size)
        sol = eigensolve(Kf, Mf, count, rigid=rigid[free], symmetric=symmetric)
        X = np.zeros((asm.n_dof, sol.vectors.shape[1]))
        Y = np.zeros_like(X)
        X[free], Y[free] = sol.vectors, sol.left_vectors
        modes = _result(asm, axial, sol, X, Y, slosh_names)
        chosen = [i for i in range(r, modes.n) if modes.kind[i] in wanted]
        if len(chosen) >= n or count == free.size:
            break
        count *= 2
    if len(chosen) < n:
        raise InputError("n", n, f"the model has only {len(chosen)} elastic modes of "
                                 f"kinds {wanted}")
    if chosen[:n] == list(range(r, r + n)) and modes.n == r + n:
        return modes
    return modes.subset(list(range(r)) + chosen[:n])


def check_mode_count(n) -> int:
    """``n`` as the package counts modes: elastic modes, an integer >= 0."""
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 0:
        raise InputError("n", n, "must be an integer >= 0 (elastic modes; 0: the "
                                 "rigid-body modes alone)")
    return int(n)


#: The kinds of elastic mode (:attr:`Modes.kind` besides ``"rigid"``).
ELASTIC_KINDS = ("slosh", "bending")


def elastic_kinds(kinds) -> tuple[str, ...]:
    """The elastic kinds ``kinds`` names (None: all), in :data:`ELASTIC_KINDS` order."""
    if kinds is None:
        return ELASTIC_KINDS
    names = (kinds,) if isinstance(kinds, str) else tuple(kinds)
    bad = [k for k in names if k not in ELASTIC_KINDS]
    if bad or not names:
        raise InputError("kinds", kinds, f"must name some of {ELASTIC_KINDS} (rigid-body "
                                         "modes are always kept)")
    return tuple(k for k in ELASTIC_KINDS if k in names)


def _result(asm: Assembled, axial: AxialState | None, sol, X, Y, slosh_names) -> Modes:
    mesh = asm.mesh
    r = sol.n_rigid
    lam = sol.eigenvalues
    u_dofs, psi_dofs = mesh.node_dofs("u"), mesh.node_dofs("psi")

    # Modal acceleration of each column: K X = M X S with S = blockdiag(A, Lambda).
    acc = -X * lam
    if r:
        acc[:, :r] = -X[:, :r] @ sol.rigid_coupling
    k_el = asm.k_element + (axial.k_element if axial is not None else 0.0)
    d = X[mesh.element_dofs]           # (n_el, 4, n)
    dd = acc[mesh.element_dofs]
    forces = k_el @ d + asm.m_element @ dd
    moment, shear = section_loads(forces)

    K_elastic = asm.stiffness + asm.supports.ground_stiffness(asm.n_dof)
    strain = np.einsum("ij,ij->j", X, K_elastic @ X)
    slosh = np.einsum("ij,ij->j", X, asm.slosh_stiffness @ X)
    share = np.divide(slosh, strain, out=np.zeros_like(slosh), where=strain > 0)
    kind = tuple("rigid" if i < r else ("slosh" if share[i] > 0.5 else "bending")
                 for i in range(len(lam)))

    M = asm.mass
    trans = asm.rigid_body[:, 0]
    cg = float(trans @ (M @ asm.rigid_body[:, 1]) / (trans @ (M @ trans)))
    motions = np.column_stack([trans, asm.rigid_body[:, 1] - cg * trans])
    left = None if sol.symmetric else Y
    MX = M @ X
    m_eff = effective_mass(X, M, motions, left_vectors=left, mass_vectors=MX)
    free = asm.supports.free_dofs(asm.n_dof)
    Mr = (M @ motions)[free]
    participating = np.einsum("ij,ij->j", Mr, spd_solver(M[free][:, free])(Mr))

    slosh_x = mesh.x[asm.slosh_nodes]
    zeta = X[asm.slosh_dofs] - X[u_dofs[asm.slosh_nodes]]
    # each tank's spring joins its slosh mass to the beam's u at one node, so it stores
    # k zeta^2 (k the slosh DOF's own diagonal: nothing else acts on that DOF)
    k_tank = asm.slosh_stiffness.diagonal()[asm.slosh_dofs]
    per_tank = np.divide(k_tank[:, None] * zeta**2, strain, out=np.zeros_like(zeta),
                         where=strain > 0)
    return Modes(
        frequency=np.sqrt(np.abs(lam)) / (2 * np.pi),
        eigenvalue=lam,
        kind=kind,
        n_rigid=r,
        x=mesh.x,
        deflection=X[u_dofs],
        rotation=X[psi_dofs],
        slosh_x=slosh_x,
        slosh_names=slosh_names,
        slosh_displacement=zeta,
        element_x=np.column_stack([mesh.x[:-1], mesh.x[1:]]),
        moment=moment,
        shear=shear,
        generalized_mass=np.einsum("ij,ij->j", X, MX),
        effective_mass=m_eff,
        participating_mass=participating,
        slosh_energy=share,
        slosh_participation=per_tank,
        axial_acceleration=0.0 if axial is None else axial.acceleration,
        thrust_station=None if axial is None else axial.reaction_station,
        follower=bool(axial is not None and axial.follower),
        dofs=mesh.dofs,
        vectors=X,
        left_vectors=Y,
        residual=sol.residual,
        sturm_count=sol.sturm_count,
    )

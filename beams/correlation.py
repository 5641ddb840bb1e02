r"""Comparing modes of different configurations: MAC, cross-orthogonality, tracking.

Each configuration of a vehicle (a flight time, a fill level, a point of a parameter
sweep) has its own mesh: slosh masses move as the tanks drain, so the node stations and
the DOF numbering differ. The modes are therefore compared on a *common DOF set*
(:func:`common_dofs`), and tracked from one configuration to the next by their shapes
(:func:`track_modes`), not by their order.

Common DOF set
    Beam deflection ``u`` and section rotation ``psi`` at the union of both meshes'
    nodes (``psi_aft`` too where either has a joint), then one DOF per slosh mass,
    matched by tank name (its absolute lateral displacement ``w``, which is what the
    mass matrix weights; the attachment station moves as the tank drains and is not
    compared). A station that is not a node of one mesh gets that mesh's field inside
    the element there, from the element's cubic Hermite shape functions with the
    section rotation as the slope (:func:`beams.element.shape_functions` at ``Phi = 0``),
    not a straight line, which would put a kink and a false rotation at every missing
    node. With shear deformation on, the element's own interpolation differs from it by
    ``gamma L (H_2 + H_4)`` (constant shear strain ``gamma``, ``|H_2 + H_4| < 0.1``),
    zero at the nodes and the midpoint; the modes carry no shear parameter, and so the
    MAC (which needs no model) and the cross-orthogonality interpolate alike. Measured
    on the default vehicle (t = 0 s, the stations the 60 s mesh adds): against a solve
    with those stations in the mesh, the interpolated deflections of modes 3-9 are
    within 0.4 % of their maximum, of modes 10-12 within 2 % (the mesh's own
    discretization error there), and the cross-orthogonality between the two solves is
    above 0.998 for all 12.
    A DOF that one configuration does not have -- the slosh mass of a tank drained away
    (or filled, in a sweep of fill levels), the beam aft of a dropped stage -- is zero in
    it: it has no partner, adds to its own configuration's norm only, and so lowers the
    correlation of the mode that moves it (a drained tank's slosh mode correlates with
    nothing; dropping the DOF instead would compare only its small beam motion, and the
    normalization would blow that up into a false match).

MAC (Allemang & Brown, "A correlation coefficient for modal vector analysis", 1st IMAC,
1982)
    ``MAC_ij = |phi_ai^T phi_bj|^2 / ((phi_ai^T phi_ai)(phi_bj^T phi_bj))`` on the
    translational DOFs of the common set (beam ``u`` and slosh ``w``): mixing in
    rotations would make it depend on the length unit (``u`` scales with it, ``psi``
    does not). It weighs every DOF alike, so a region with more nodes counts more, and
    on the beam deflection alone the slosh modes of different tanks all look alike;
    the slosh DOFs tell them apart. Even within one configuration it is no
    orthogonality check: off-diagonal terms of 0.3-0.6 are usual (the default vehicle
    in flight), so it is a diagnostic; tracking uses the cross-orthogonality.

Cross-orthogonality (Ewins, *Modal Testing*, 2nd ed., 2000, sec. 8.3; NASA-STD-5002,
sec. 4.2: test-analysis correlation)
    ``X_ij = phi_ai^T M phi_bj / sqrt((phi_ai^T M phi_ai)(phi_bj^T M phi_bj))``: the
    cosine between two shapes in the kinetic-energy inner product, in [-1, 1]. The
    test-analysis convention weights with the analysis mass and divides by nothing (the
    analysis modes are normalized on that mass, the test modes are scaled to it).
    Between two analyses that is not enough: each set is normalized on its own mass, so
    for a shape unchanged while 20 % of the propellant burns, ``phi_a^T M_a phi_b`` is
    about ``1/sqrt(0.8) = 1.12``; dividing by both norms in the same ``M`` removes
    scale and leaves shape. ``M`` is, by default, the mean of the two configurations'
    consistent masses, each assembled on the union of stations and mapped to the common
    set: then ``X(a, b) = X(b, a)^T`` (tracking forward and backward pairs alike), and a
    DOF with mass in either configuration is weighted (with one configuration's mass, a
    tank that fills in the other carries none, its slosh mode reduces to its beam motion
    and is normalized into a false match). ``mass="first"`` or ``"second"`` gives the
    test-analysis convention with that configuration as the analysis. For a symmetric
    problem (no axial load, or the launcher's fixed-direction gravity) ``X(a, a)`` is
    the identity. Under a follower thrust the problem is not symmetric: the right
    eigenvectors are not ``M``-orthogonal (only ``left^T M right = I``), and ``X(a, a)``
    shows it (0.1-0.3 between close slosh modes of the default vehicle); its diagonal is
    still 1 and each mode still pairs with itself.

Tracking
    Between consecutive configurations the pairs are the linear assignment that
    maximizes the sum of ``|X_ij|`` (Kuhn 1955, Jonker-Volgenant as in
    :func:`scipy.optimize.linear_sum_assignment`): each mode gets at most one partner,
    so two close modes that swap order are followed, and one mode cannot be claimed
    twice. A pair with ``|X|`` below ``threshold`` (0.9 by default) is no pair: the mode
    is *lost* there and the other one *born*, a new track. A mode near the top of the
    solved set may have its partner above it in the next configuration: solve a few
    more modes than you track.

Units: consistent (those of the modes); frequencies in Hz; MAC and cross-orthogonality
are dimensionless.

Examples
--------
MAC and cross-orthogonality between two configurations, the default vehicle at
lift-off and at 60 s (rigid-body modes 1-2, slosh 3-6, bending from 7):

>>> from loads.vehicle import default_vehicle
>>> vehicle = default_vehicle()
>>> t0, t60 = (vehicle.configuration("flight", t) for t in (0.0, 60.0))
>>> a, b = t0.modes(10), t60.modes(10)                 # 10 elastic + the rigid pair
>>> x = a.cross_orthogonality(b, t0.model, t60.model)   # mass-weighted
>>> [(i, j, round(v, 2)) for i, j, v in x.pairs()][4:10]  # (mode at 0 s, at 60 s, |X|)
[(5, 5, 0.98), (6, 6, 0.99), (7, 7, 0.95), (8, 8, 0.88), (9, 9, 0.76), (10, 11, 0.44)]
>>> mac = a.mac(b)                                      # needs no model
>>> round(float(mac.values[6, 6]), 2)
0.95
>>> fig = x.plot(("0 s", "60 s"))                       # |X| as an image

Modes against flight time, tracked by shape, and the frequency plot. The report's
flight times (0, 60, 100 s) are too far apart to follow the bending modes above the
second (their shapes change: ``|X|`` 0.88 and 0.76 above); 10 s steps follow nine:

>>> import numpy as np
>>> from beams import track_modes
>>> times = np.arange(0.0, 101.0, 10.0)                 # s
>>> configs = [vehicle.configuration("flight", t) for t in times]
>>> tracks = track_modes([c.modes(10) for c in configs], [c.model for c in configs],
...                      times)
>>> tracks  # doctest: +ELLIPSIS
ModeTracks(16 tracks through 11 configurations, ...; 9 complete, 4 lost, 4 born; ...)
>>> round(tracks.min_link, 2)   # every tracked pair has |X| >= 0.9
0.92
>>> [(g.step, g.mode, g.side) for g in tracks.gaps][:4]   # step 4 is t = 40 s
[(4, 10, 'lost'), (4, 11, 'lost'), (5, 10, 'born'), (5, 11, 'born')]
>>> rows = tracks.table()                          # one row per track and time
>>> fig = tracks.plot()                            # a matplotlib Figure
>>> fig.savefig("modes_vs_time.png")  # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, get_args

import numpy as np
from matplotlib.figure import Figure
from scipy import sparse
from scipy.optimize import linear_sum_assignment

from beams import element
from beams.assembly import assemble_model
from beams.mesh import MERGE_TOL
from beams.model import StickModel
from fem import checks
from fem.compare import dataclass_eq, read_only
from fem.errors import InputError, ModelError
from fem.export import to_frame, write_table_csv

if TYPE_CHECKING:
    from beams.modes import Modes

Mass = Literal["mean", "first", "second"]
MASS_CHOICES: tuple[str, ...] = get_args(Mass)
#: ``|X|`` below which two modes are not partners (:func:`track_modes`). NASA-STD-5002
#: asks 0.9 on the diagonal of a test-analysis cross-orthogonality.
TRACK_THRESHOLD = 0.9


# --- the common DOF set ----------------------------------------------------------------

@dataclass(frozen=True)
class CommonDofs:
    """The DOFs two sets of modes are compared on (see the module docstring).

    Attributes
    ----------
    x : (n_nodes,) union of both meshes' node stations, ascending.
    node : (n_dof,) node (index into ``x``) of each DOF; -1 for a slosh DOF.
    kind : (n_dof,) ``"u"``, ``"psi"``, ``"psi_aft"`` (a joint node's aft section, in
        either mesh) or ``"slosh"``; beam DOFs node by node, then the slosh DOFs.
    tanks : names of the slosh masses, one per slosh DOF, in DOF order: those of the
        first set, then those only the second has.
    """

    x: np.ndarray
    node: np.ndarray
    kind: tuple[str, ...]
    tanks: tuple[str, ...]

    def __post_init__(self) -> None:
        read_only(self)

    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        return (f"CommonDofs({self.x.size} stations {self.x[0]:g} to {self.x[-1]:g}, "
                f"{self.n_dof} DOFs, slosh: {', '.join(self.tanks) or 'none'})")

    @property
    def n_dof(self) -> int:
        return len(self.kind)

    @property
    def translational(self) -> np.ndarray:
        """DOFs that are lengths (beam ``u``, slosh ``w``): the MAC's."""
        k = np.array(self.kind)
        return np.flatnonzero((k == "u") | (k == "slosh"))

    def slosh_index(self, tank: str) -> int:
        """The slosh DOF of ``tank``."""
        return self.n_dof - len(self.tanks) + self.tanks.index(tank)


def common_dofs(a: Modes, b: Modes) -> CommonDofs:
    """The common DOF set of two sets of modes (either order; the stations merge within
    the mesh's round-off tolerance, :data:`beams.mesh.MERGE_TOL` of the span)."""
    tanks_a, tanks_b = _tank_names(a, "a"), _tank_names(b, "b")
    x = _union(a.x, b.x)
    joints = np.concatenate([_nodes_of(x, m.x[_joint_nodes(m)]) for m in (a, b)])
    per_node = np.where(np.isin(np.arange(x.size), joints), 3, 2)
    node = np.repeat(np.arange(x.size), per_node)
    start = np.concatenate([[0], np.cumsum(per_node)[:-1]])
    kind = np.array(["psi"] * node.size, dtype=object)
    kind[start] = "u"
    kind[start[per_node == 3] + 2] = "psi_aft"
    tanks = tanks_a + tuple(t for t in tanks_b if t not in tanks_a)
    return CommonDofs(
        x=x, node=np.concatenate([node, np.full(len(tanks), -1)]),
        kind=tuple(kind.tolist()) + ("slosh",) * len(tanks), tanks=tanks)


def shapes_on(dofs: CommonDofs, modes: Modes) -> np.ndarray:
    """The shapes of ``modes`` on the common DOF set, shape ``(n_dof, n)``: exact at
    their own nodes, the element's cubic between them, zero on DOFs they do not have
    (module docstring)."""
    V = modes.vectors
    out = np.zeros((dofs.n_dof, V.shape[1]))
    u, psi, aft = _beam_dofs(modes)
    tol = MERGE_TOL * _span(dofs.x)
    own = _nodes_of(modes.x, dofs.x)  # nearest own node of each common station
    at_node = np.abs(modes.x[own] - dofs.x) <= tol
    inside = (dofs.x > modes.x[0] + tol) & (dofs.x < modes.x[-1] - tol) & ~at_node
    kind, node = np.array(dofs.kind), dofs.node
    rows_u = np.flatnonzero(kind == "u")        # one per common node, in node order
    rows_psi = np.flatnonzero(kind == "psi")
    # the aft section's rotation: its own DOF at a joint, else the (only) rotation
    rows_aft = rows_psi.copy()
    is_aft = kind == "psi_aft"
    rows_aft[node[is_aft]] = np.flatnonzero(is_aft)
    n = np.flatnonzero(at_node)
    out[rows_u[n]] = V[u[own[n]]]
    out[rows_psi[n]] = V[psi[own[n]]]
    out[rows_aft[n]] = V[aft[own[n]]]
    i = np.flatnonzero(inside)
    if i.size:
        e = np.searchsorted(modes.x, dofs.x[i]) - 1  # element holding the station
        L = modes.x[e + 1] - modes.x[e]
        xi = (dofs.x[i] - modes.x[e]) / L
        d = V[np.stack([u[e], aft[e], u[e + 1], psi[e + 1]], axis=1)]  # (k, 4, n)
        Nu, Npsi = _hermite(L, xi)
        out[rows_u[i]] = np.einsum("kd,kdn->kn", Nu, d)
        out[rows_psi[i]] = out[rows_aft[i]] = np.einsum("kd,kdn->kn", Npsi, d)
    for k, name in enumerate(modes.slosh_names):
        out[dofs.slosh_index(name)] = V[modes.dofs.of_kind(f"slosh:{k}")[0]]
    return out


def mass_on(dofs: CommonDofs, modes: Modes, model: StickModel) -> sparse.csr_array:
    """Consistent mass of ``model`` (whose modes ``modes`` are) on the common DOF set:
    assembled on a mesh with a node at every common station on the beam, each of its
    DOFs mapped to the common one (zero rows and columns for DOFs it does not have).

    Raises
    ------
    InputError
        ``model`` is not the model ``modes`` were solved on (another mesh, other slosh
        masses, or a mass matrix that does not give their generalized masses).
    """
    check_model(modes, model)
    tol = MERGE_TOL * _span(dofs.x)
    on_beam = dofs.x[(dofs.x >= model.stations[0] - tol) & (dofs.x <= model.stations[-1] + tol)]
    asm = assemble_model(model, tuple(on_beam.tolist()))
    mesh = asm.mesh
    nodes = _nodes_of(dofs.x, mesh.x)
    if np.any(np.abs(dofs.x[nodes] - mesh.x) > tol) or len(mesh.x) != len(on_beam):
        raise InputError("model", model, "meshes to nodes that are not the common stations")
    names = [s.name for s in model.slosh]
    where = {(k, int(nd)): i for i, (k, nd) in enumerate(zip(dofs.kind, dofs.node))}
    target = np.array([
        dofs.slosh_index(names[int(k[6:])]) if k.startswith("slosh:")
        else where[k, int(nodes[nd])]
        for nd, k in zip(mesh.dofs.node, mesh.dofs.kind)])
    n_own = mesh.dofs.n_dof
    P = sparse.csr_array((np.ones(n_own), (np.arange(n_own), target)),
                         shape=(n_own, dofs.n_dof))
    return sparse.csr_array(P.T @ asm.mass @ P)


def check_model(modes: Modes, model: StickModel, field: str = "model") -> None:
    """Raise :class:`InputError` (naming ``field``) unless ``modes`` were solved on
    ``model``: the same mesh and slosh masses, and a mass matrix that reproduces their
    generalized masses (to 1e-8)."""
    if not isinstance(model, StickModel):
        raise InputError(field, type(model).__name__, "must be a StickModel")
    names = tuple(s.name for s in model.slosh)
    if names != modes.slosh_names:
        raise InputError(field, model, f"has slosh masses {names}, the modes "
                                       f"{modes.slosh_names}: not the model they came from")
    asm = assemble_model(model, tuple(modes.x.tolist()))
    if (asm.mesh.x.shape != modes.x.shape or asm.mesh.dofs.kind != modes.dofs.kind
            or not np.allclose(asm.mesh.x, modes.x, rtol=0.0, atol=MERGE_TOL * model.length)):
        raise InputError(field, model, f"meshes to {asm.mesh.x.size} nodes and "
                                       f"{asm.n_dof} DOFs, the modes have {modes.x.size} "
                                       f"and {modes.vectors.shape[0]}: not their model")
    V = modes.vectors
    gm = np.einsum("ij,ij->j", V, asm.mass @ V)
    if not np.allclose(gm, modes.generalized_mass, rtol=1e-8, atol=0.0):
        raise InputError(field, model, "its mass matrix does not give the modes' "
                                       "generalized masses: not the model they came from")


# --- MAC and cross-orthogonality --------------------------------------------------------

@dataclass(frozen=True)
class ModeCorrelation:
    """MAC or cross-orthogonality between modes ``a`` (rows) and ``b`` (columns).

    Attributes
    ----------
    values : (n_a, n_b) MAC (in [0, 1]) or cross-orthogonality (in [-1, 1]; the sign
        follows the arbitrary signs of the shapes).
    measure : ``"mac"`` or ``"cross_orthogonality"``.
    mass : the mass weighting (``"mean"``, ``"first"``, ``"second"``; ``""`` for MAC).
    frequency_a, frequency_b : (n_a,), (n_b,) Hz.
    kind_a, kind_b : ``"rigid"``, ``"slosh"`` or ``"bending"`` per mode.
    dofs : the common DOF set.
    """

    values: np.ndarray
    measure: str
    mass: str
    frequency_a: np.ndarray
    frequency_b: np.ndarray
    kind_a: tuple[str, ...]
    kind_b: tuple[str, ...]
    dofs: CommonDofs

    def __post_init__(self) -> None:
        read_only(self)

    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        """Size, measure and the paired diagonal, not the matrix."""
        pairs = self.pairs()
        low = min(p[2] for p in pairs)
        what = "MAC" if self.measure == "mac" else f"cross-orthogonality ({self.mass} mass)"
        return (f"ModeCorrelation({what}, {self.values.shape[0]} x {self.values.shape[1]} "
                f"modes on {self.dofs.n_dof} common DOFs; best pairs: lowest {low:.3f})")

    def pairs(self) -> list[tuple[int, int, float]]:
        """The one-to-one pairing that maximizes the sum of ``|values|`` (linear
        assignment): ``(mode of a, mode of b, |value|)``, 1-based, by mode of a."""
        rows, cols = linear_sum_assignment(np.abs(self.values), maximize=True)
        return [(int(i) + 1, int(j) + 1, float(abs(self.values[i, j])))
                for i, j in zip(rows, cols)]

    def table(self) -> list[dict[str, Any]]:
        """One row per mode of ``a``: its assigned partner in ``b`` (:meth:`pairs`), the
        value and both frequencies."""
        return [{"mode_a": i, "frequency_a_hz": float(self.frequency_a[i - 1]),
                 "kind_a": self.kind_a[i - 1], "mode_b": j,
                 "frequency_b_hz": float(self.frequency_b[j - 1]),
                 "kind_b": self.kind_b[j - 1], self.measure: v}
                for i, j, v in self.pairs()]

    def to_frame(self) -> Any:
        """:meth:`table` as a ``pandas.DataFrame`` (pandas optional:
        :func:`fem.export.to_frame`)."""
        return to_frame(self.table())

    def to_csv(self, path: str | Path) -> Path:
        """Write :meth:`table` to CSV."""
        return write_table_csv(path, self.table())

    def plot(self, labels: tuple[str, str] = ("a", "b")) -> Figure:
        """The matrix of ``|values|`` as an image, modes labelled with their frequency;
        a new :class:`matplotlib.figure.Figure` (no pyplot state)."""

        n_a, n_b = self.values.shape
        fig = Figure(figsize=(1.6 + 0.42 * n_b, 1.2 + 0.36 * n_a), layout="constrained")
        ax = fig.subplots()
        im = ax.imshow(np.abs(self.values), vmin=0.0, vmax=1.0, cmap="Greys")
        ax.set_xticks(range(n_b), _tick_labels(self.frequency_b, self.kind_b), rotation=90,
                      fontsize=7)
        ax.set_yticks(range(n_a), _tick_labels(self.frequency_a, self.kind_a), fontsize=7)
        ax.set_xlabel(f"{labels[1]}: mode, frequency (Hz)")
        ax.set_ylabel(f"{labels[0]}: mode, frequency (Hz)")
        fig.colorbar(im, ax=ax, label="MAC" if self.measure == "mac"
                     else "|cross-orthogonality|")
        return fig


def mac(a: Modes, b: Modes) -> ModeCorrelation:
    """Modal assurance criterion between the shapes of ``a`` and ``b`` on the
    translational DOFs of their common set (module docstring).

    Raises
    ------
    InputError
        Slosh masses without distinct names (they could not be matched).
    ModelError
        A mode with no translation (it cannot be compared on them).
    """
    dofs = common_dofs(a, b)
    t = dofs.translational
    A, B = shapes_on(dofs, a)[t], shapes_on(dofs, b)[t]
    values = _cosines(A.T @ B, np.einsum("ij,ij->j", A, A), np.einsum("ij,ij->j", B, B),
                      "translations") ** 2
    return _correlation(values, "mac", "", a, b, dofs)


def cross_orthogonality(a: Modes, model_a: StickModel, b: Modes,
                        model_b: StickModel | None = None, mass: Mass = "mean"
                        ) -> ModeCorrelation:
    """Normalized mass-weighted cross-orthogonality between ``a`` and ``b``.

    Parameters
    ----------
    a, model_a : modes and the model they were solved on (for its mass matrix).
    b, model_b : the other modes and their model (default ``model_a``: two sets of modes
        of one model, e.g. at two axial loads).
    mass : weighting: ``"mean"`` of both configurations' masses (default), or the mass
        of the ``"first"`` or the ``"second"`` (the test-analysis convention with that
        one as the analysis). See the module docstring for why the mean.

    Raises
    ------
    InputError
        A model that is not the one its modes were solved on, or an unknown ``mass``.
    ModelError
        A mode with no norm in the weighting (it moves no DOF with mass).
    """
    checks.choice("mass", mass, MASS_CHOICES)
    model_b = model_a if model_b is None else model_b
    dofs = common_dofs(a, b)
    A, B = shapes_on(dofs, a), shapes_on(dofs, b)
    # both are checked whatever the weighting: a wrong pairing is a mistake either way
    M_a, M_b = mass_on(dofs, a, model_a), mass_on(dofs, b, model_b)
    M = {"mean": 0.5 * (M_a + M_b), "first": M_a, "second": M_b}[mass]
    MB = M @ B
    values = _cosines(A.T @ MB, np.einsum("ij,ij->j", A, M @ A),
                      np.einsum("ij,ij->j", B, MB), f"{mass} mass")
    return _correlation(values, "cross_orthogonality", mass, a, b, dofs)


def _cosines(G: np.ndarray, norm_a: np.ndarray, norm_b: np.ndarray, what: str
             ) -> np.ndarray:
    """``G_ij / sqrt(norm_a_i norm_b_j)``; a mode with no norm (it moves only DOFs that
    the weighting ignores) is an error, not a NaN."""
    for name, norm in (("a", norm_a), ("b", norm_b)):
        zero = np.flatnonzero(norm <= 0.0)
        if zero.size:
            raise ModelError(f"mode {zero[0] + 1} of {name} has no norm on the common "
                             f"DOFs ({what}): it cannot be compared")
    return G / np.sqrt(np.outer(norm_a, norm_b))


def _tick_labels(frequency: np.ndarray, kind: tuple[str, ...]) -> list[str]:
    """``"3: 0.627"``; a rigid-body mode's frequency is round-off: ``"1: rigid"``."""
    return [f"{i + 1}: " + ("rigid" if k == "rigid" else f"{f:.3g}")
            for i, (f, k) in enumerate(zip(frequency, kind))]


def _correlation(values, measure, mass, a: Modes, b: Modes, dofs) -> ModeCorrelation:
    return ModeCorrelation(values=values, measure=measure, mass=mass,
                           frequency_a=a.frequency, frequency_b=b.frequency,
                           kind_a=a.kind, kind_b=b.kind, dofs=dofs)


# --- tracking ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Gap:
    """A mode with no partner in the neighbouring configuration.

    Attributes
    ----------
    step : index of the configuration the mode belongs to.
    mode : its 1-based number there.
    side : ``"lost"`` (no partner in the next configuration) or ``"born"`` (none in the
        previous one).
    best : the largest ``|X|`` it has with any mode there (below the threshold, or
        taken by a better pair).
    track : the track it ends (lost) or starts (born).
    """

    step: int
    mode: int
    side: str
    best: float
    track: int


@dataclass(frozen=True)
class ModeTracks:
    """Modes followed through a sequence of configurations by shape.

    Attributes
    ----------
    parameter : (n_steps,) what the configurations are a sequence of (flight time,
        fill level, ...), labelled ``parameter_name``.
    number : (n_tracks, n_steps) 1-based mode number of each track in each
        configuration; 0 where the track has no mode (before it is born, after it is
        lost). Tracks are ordered by their first step, then by mode number.
    link : (n_tracks, n_steps) ``|X|`` between the track's mode and its partner in the
        previous configuration; 0 where there is none (first step, birth, absent).
    frequency : per configuration, the (n,) frequencies (Hz) of its modes.
    kind : per configuration, the kinds of its modes.
    gaps : the modes with no partner (:class:`Gap`), in step order.
    threshold : ``|X|`` below which two modes are not partners.
    mass : the mass weighting of the cross-orthogonality.
    """

    parameter: np.ndarray
    parameter_name: str
    number: np.ndarray
    link: np.ndarray
    frequency: tuple[np.ndarray, ...]
    kind: tuple[tuple[str, ...], ...]
    gaps: tuple[Gap, ...]
    threshold: float
    mass: str

    def __post_init__(self) -> None:
        read_only(self)

    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        p = self.parameter
        whole = int(np.count_nonzero(np.all(self.number > 0, axis=1)))
        lost = sum(g.side == "lost" for g in self.gaps)
        low = self.min_link
        return (f"ModeTracks({self.n_tracks} tracks through {p.size} configurations, "
                f"{self.parameter_name} {p[0]:g} to {p[-1]:g}; {whole} complete, "
                f"{lost} lost, {len(self.gaps) - lost} born; lowest tracked |X| "
                + (f"{low:.3f}" if low is not None else "-")
                + f", threshold {self.threshold:g})")

    @property
    def n_tracks(self) -> int:
        return self.number.shape[0]

    @property
    def min_link(self) -> float | None:
        """The lowest ``|X|`` of any tracked pair (None when nothing was paired)."""
        paired = self.link[self.link > 0]
        return float(paired.min()) if paired.size else None

    def points(self, track: int) -> tuple[np.ndarray, np.ndarray]:
        """``(parameter, frequency in Hz)`` of ``track`` (0-based) where it has a mode."""
        checks.integer("track", track, minimum=0)
        if track >= self.n_tracks:
            raise InputError("track", track, f"there are {self.n_tracks} tracks")
        steps = np.flatnonzero(self.number[track] > 0)
        f = [self.frequency[s][self.number[track, s] - 1] for s in steps]
        return self.parameter[steps], np.array(f)

    def table(self) -> list[dict[str, Any]]:
        """One row per track and configuration where it has a mode: track (0-based),
        parameter (``parameter_name``), mode number, frequency, kind, ``|X|`` to the
        previous configuration's partner (None at its first point)."""
        rows = []
        for t in range(self.n_tracks):
            for s in np.flatnonzero(self.number[t] > 0):
                m = int(self.number[t, s])
                link = float(self.link[t, s])
                rows.append({"track": t, "parameter": float(self.parameter[s]),
                             "mode": m, "frequency_hz": float(self.frequency[s][m - 1]),
                             "kind": self.kind[s][m - 1],
                             "cross_orthogonality": link if link > 0 else None})
        return rows

    def to_frame(self) -> Any:
        """:meth:`table` as a ``pandas.DataFrame`` (pandas optional:
        :func:`fem.export.to_frame`)."""
        return to_frame(self.table())

    def to_csv(self, path: str | Path) -> Path:
        """Write :meth:`table` to CSV."""
        return write_table_csv(path, self.table())

    def plot(self, log: bool = True) -> Figure:
        """Frequency against the parameter along every elastic track (rigid-body modes,
        whose frequencies are round-off, left out), on a log frequency axis unless
        ``log`` is False; modes with no partner marked (lost: hollow down-triangle, born:
        hollow up-triangle). A new :class:`matplotlib.figure.Figure` (no pyplot state)."""

        fig = Figure(figsize=(6.5, 4.5), layout="constrained")
        ax = fig.subplots()
        for t in range(self.n_tracks):
            s = np.flatnonzero(self.number[t] > 0)
            if all(self.kind[k][self.number[t, k] - 1] == "rigid" for k in s):
                continue
            p, f = self.points(t)
            ax.plot(p, f, "o-", ms=3.5, lw=1.2)
        for side, marker in (("lost", "v"), ("born", "^")):
            hits = [g for g in self.gaps if self.kind[g.step][g.mode - 1] != "rigid"]
            hits = [g for g in hits if g.side == side]
            if hits:
                ax.plot([self.parameter[g.step] for g in hits],
                        [self.frequency[g.step][g.mode - 1] for g in hits], marker,
                        ms=9, mfc="none", mec="k", ls="none",
                        label=f"no partner {'after' if side == 'lost' else 'before'}")
        if log:
            ax.set_yscale("log")
        ax.set_xlabel(self.parameter_name)
        ax.set_ylabel("frequency (Hz)")
        ax.set_title(f"modes tracked by shape (|X| >= {self.threshold:g})", fontsize=10)
        ax.grid(alpha=0.3, which="both")
        if self.gaps:
            ax.legend(fontsize=8)
        return fig


def track_modes(modes: Sequence[Modes], models: Sequence[StickModel],
                parameter: Sequence[float], threshold: float = TRACK_THRESHOLD,
                parameter_name: str = "time (s)", mass: Mass = "mean") -> ModeTracks:
    """Follow modes through a sequence of configurations by shape.

    Parameters
    ----------
    modes : the modes of each configuration, in sequence order.
    models : the model each was solved on (for the mass matrices).
    parameter : the value each configuration is at (flight time, fill level, ...),
        labelled ``parameter_name`` in tables and plots.
    threshold : ``|X|`` (in (0, 1]) below which two modes are not partners.
    mass : weighting of the cross-orthogonality (:func:`cross_orthogonality`).

    Returns
    -------
    ModeTracks

    Raises
    ------
    InputError
        Sequences of different lengths or fewer than one configuration, a threshold
        outside (0, 1], a model that is not its modes'.
    ModelError
        A mode with no norm in the weighting (:func:`cross_orthogonality`).
    """
    p = checks.finite_array("parameter", parameter)
    if p.ndim != 1 or p.size < 1:
        raise InputError("parameter", parameter, "needs one value per configuration")
    if len(modes) != p.size or len(models) != p.size:
        raise InputError("models", len(models), f"needs one model and one set of modes per "
                         f"parameter value ({p.size}; got {len(modes)} sets of modes)")
    thr = checks.ratio("threshold", threshold, 0.0, 1.0, closed_high=True)
    if thr == 0.0:
        raise InputError("threshold", threshold, "must lie in (0, 1]")
    checks.choice("mass", mass, MASS_CHOICES)

    track_of = [np.arange(modes[0].n)]  # track of each mode, per step
    n_tracks = modes[0].n
    links: list[dict[int, float]] = [{}]
    gaps: list[Gap] = []
    for k in range(1, p.size):
        X = np.abs(cross_orthogonality(modes[k - 1], models[k - 1], modes[k], models[k],
                                       mass).values)
        pairs = _assign(X, thr)
        current = np.full(modes[k].n, -1)
        link = {}
        for i, j in pairs:
            current[j] = track_of[k - 1][i]
            link[int(current[j])] = float(X[i, j])
        for i in sorted(set(range(modes[k - 1].n)) - {i for i, _ in pairs}):
            gaps.append(Gap(k - 1, i + 1, "lost", float(X[i].max(initial=0.0)),
                            int(track_of[k - 1][i])))
        for born in np.flatnonzero(current < 0):
            current[born] = n_tracks
            n_tracks += 1
            gaps.append(Gap(k, int(born) + 1, "born", float(X[:, born].max(initial=0.0)),
                            int(current[born])))
        track_of.append(current)
        links.append(link)

    number = np.zeros((n_tracks, p.size), dtype=int)
    link_arr = np.zeros((n_tracks, p.size))
    for k, tracks in enumerate(track_of):
        number[tracks, k] = np.arange(1, len(tracks) + 1)
        for t, v in links[k].items():
            link_arr[t, k] = v
    gaps.sort(key=lambda g: (g.step, g.side != "lost", g.mode))
    return ModeTracks(parameter=p, parameter_name=str(parameter_name), number=number,
                      link=link_arr, frequency=tuple(m.frequency for m in modes),
                      kind=tuple(m.kind for m in modes), gaps=tuple(gaps), threshold=thr,
                      mass=mass)


def _assign(X: np.ndarray, threshold: float) -> list[tuple[int, int]]:
    """Pairs ``(i, j)`` of the assignment maximizing ``sum X_ij``, kept where
    ``X_ij >= threshold``."""
    rows, cols = linear_sum_assignment(X, maximize=True)
    return [(int(i), int(j)) for i, j in zip(rows, cols) if X[i, j] >= threshold]


# --- helpers ----------------------------------------------------------------------------

def _hermite(L: np.ndarray, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the cubic Hermite interpolation of ``u`` and its slope at ``xi`` of
    elements of length ``L``, acting on ``[u1, psi1, u2, psi2]`` (the element's shape
    functions at ``Phi = 0``, one point per element)."""
    Nu, _, Nu_x = element.shape_functions(np.zeros_like(L), L, xi)  # (k, k, 4)
    k = np.arange(L.size)
    return Nu[k, k], Nu_x[k, k]


def _beam_dofs(modes: Modes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per node: its ``u`` DOF, its ``psi`` DOF (forward section) and the rotation DOF
    of the section aft of it (``psi_aft`` at a joint, else ``psi``)."""
    dofs = modes.dofs
    u, psi = dofs.of_kind("u"), dofs.of_kind("psi")
    aft = psi.copy()
    at_joint = dofs.of_kind("psi_aft")
    aft[dofs.node[at_joint]] = at_joint
    return u, psi, aft


def _joint_nodes(modes: Modes) -> np.ndarray:
    return modes.dofs.node[modes.dofs.of_kind("psi_aft")]


def _tank_names(modes: Modes, which: str) -> tuple[str, ...]:
    names = modes.slosh_names
    if len(set(names)) != len(names):
        raise InputError(f"{which}.slosh_names", names,
                         "slosh masses are matched by name: they must be distinct")
    return names


def _span(x: np.ndarray) -> float:
    return float(x[-1] - x[0])


def _union(x_a: np.ndarray, x_b: np.ndarray) -> np.ndarray:
    """Sorted stations of both meshes, round-off neighbours merged (the first mesh's
    kept)."""
    pts = np.concatenate([x_a, x_b])
    order = np.argsort(pts, kind="stable")  # x_a's copy first among equals
    pts = pts[order]
    tol = MERGE_TOL * (pts[-1] - pts[0])
    keep = np.concatenate([[True], np.diff(pts) > tol])
    return pts[keep]


def _nodes_of(x: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Index of the station of ``x`` nearest to each point."""
    i = np.clip(np.searchsorted(x, points), 1, max(len(x) - 1, 1))
    left = np.abs(points - x[i - 1]) <= np.abs(x[np.minimum(i, len(x) - 1)] - points)
    return np.where(left, i - 1, np.minimum(i, len(x) - 1))

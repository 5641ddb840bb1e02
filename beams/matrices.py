r"""Mass and stiffness matrices of a stick model, on the mesh and DOFs its modes use.

The modes of :func:`beams.modes.solve_modes` are the lowest eigenpairs of

.. math::

    K_{ff}\, x_f = \lambda\, M_{ff}\, x_f, \qquad \lambda = \omega^2, \qquad
    K = K_s + K_a + K_t,

on the free DOFs ``f`` (every DOF but the ``fixed`` ones of the clamps, which are held
at zero: ``x_s = 0``), where

* ``M``: consistent mass of the shear-deformable beam (rotary inertia distributed),
  point masses and their pitch inertia, slosh masses;
* ``K_s`` (``K_structural``): elastic stiffness of the Timoshenko elements, the
  rotational joints, the slosh springs and the springs to ground of the supports;
* ``K_a`` (``K_axial``): what the axial load ``P(x) = a m_fwd(x) - T H(x - x_r)``
  adds, symmetric: the geometric stiffness ``-int P u'^2 / 2`` on the total slope
  (seed 001 eq. 6) and the slosh coupling ``a m_j psi(l_j) zeta_j`` (seed eqs. 1-2);
* ``K_t`` (``K_follower``): the follower thrust at the gimbal of a free vehicle, the one
  entry ``K[u_r, psi_r] = T`` (Beal, AIAA J. 3(3), 1965): zero on the launcher, where
  gravity and the support reaction keep their directions (:mod:`beams.axial`).

With a follower thrust ``K`` is not symmetric: the modes carry right vectors ``X`` and
left vectors ``Y`` with ``Y^T K = Lambda Y^T M`` and ``Y^T M X = I``, and the rigid-body
pair is defective (``K X_r = M X_r A``, ``A`` nilpotent: rotation drives translation),
so a general eigen-solver returns it only to ``sqrt(eps)``.

:func:`model_matrices` takes the same condition as :meth:`StickModel.modes` (and shares
its assembly); :func:`matrices_of` rebuilds the matrices a :class:`~beams.Modes` was
solved from, on that result's own mesh. Export: ``.npz`` (:meth:`ModelMatrices.to_npz`,
read back by :func:`read_npz`), Matrix Market (:meth:`ModelMatrices.to_matrix_market`)
and NASTRAN OUTPUT4 (:meth:`ModelMatrices.to_op4`, through pyNastran, the ``[nastran]``
extra).

Example
-------
>>> import numpy as np
>>> from scipy import linalg
>>> from beams import StickModel
>>> from beams.matrices import model_matrices
>>> m = StickModel.uniform(length=10.0, n_elements=10, EI=1e7, KAG=np.inf, rhoA=50.0)
>>> mm = model_matrices(m.clamp(10.0))
>>> M, K = mm.free_part()
>>> lam = linalg.eigh(K.toarray(), M.toarray(), eigvals_only=True)
>>> bool(np.isclose(lam[0], m.clamp(10.0).modes(1).eigenvalue[0], rtol=1e-9))
True

Units: consistent, as the model (SI for the default vehicle); nothing converts. The
DOFs ``u`` and ``slosh:<k>`` are lateral displacements (length), ``psi`` and
``psi_aft`` section rotations (rad), so entries of ``M`` are a mass, mass x length or
mass x length^2 and those of ``K`` a force/length, force or force x length, by DOF pair.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy import io as spio
from scipy import sparse

from beams.assembly import Assembled, assemble_model
from beams.axial import axial_condition, axial_state
from beams.mesh import station_key
from beams.model import check_station
from fem import DofMap, checks, surviving_rigid_modes
from fem.compare import dataclass_eq, read_only, same
from fem.errors import InputError, ModelError
from fem.export import write_table_csv

if TYPE_CHECKING:
    from beams.model import StickModel
    from beams.modes import Modes

__all__ = ["ModelMatrices", "matrices_of", "model_matrices", "read_npz"]

NASTRAN_EXTRA = "missile-dynamics[nastran]"
UNITS = ("consistent units of the model (SI for the default vehicle: kg, m, s, N); "
         "DOFs u and slosh:<k> are lateral displacements (length), psi and psi_aft "
         "section rotations (rad); M entries are mass, mass*length or mass*length^2 and "
         "K entries force/length, force or force*length by DOF pair")
#: The matrices of every export, in this order: field name -> OP4 name (8 characters
#: at most, upper case as NASTRAN writes DMIG/OUTPUT4 names).
MATRICES = {"M": "M", "K": "K", "K_structural": "KSTRUCT", "K_axial": "KAXIAL",
            "K_follower": "KFOLLOW"}
NPZ_FORMAT = "missile-dynamics model matrices v1"
# The OP4 text format writes each value as %23.16E: 17 significant digits, which
# round-trips every double exactly, but only with a two-digit exponent (a third digit
# overflows the 23-character field of a negative value).
OP4_MAGNITUDE = (1e-99, 1e99)


@dataclass(frozen=True)
class ModelMatrices:
    """Mass and stiffness of a stick model under one axial condition, on every DOF.

    Attributes
    ----------
    M : (n_dof, n_dof) sparse CSR mass matrix, symmetric.
    K_structural : elastic stiffness: beam elements, joints, slosh springs and the
        springs to ground of the supports (symmetric).
    K_axial : geometric stiffness of the axial load plus the slosh coupling (symmetric;
        zero without axial acceleration).
    K_follower : the follower-thrust term ``K[u_r, psi_r] = T`` (non-symmetric; zero
        unless ``follower``).
    K : ``K_structural + K_axial + K_follower``: what the modes solve with ``M``.
    dofs : the DOF map of the modes (:attr:`beams.Modes.dofs`): node and kind of each
        DOF (``u``, ``psi``, ``psi_aft`` at a joint, ``slosh:<k>``).
    station : (n_dof,) station of each DOF's node (length).
    labels : one readable name per DOF, e.g. ``"psi node 3 x=2.5"``.
    fixed, free : DOFs the clamps hold at zero and the others, ascending; the modes
        solve ``K[free][:, free] x = lambda M[free][:, free] x`` (:meth:`free_part`).
    n_rigid : rigid-body modes the supports leave (from the supports, not a threshold).
    axial_acceleration : ``a`` of the condition (0: no axial load).
    thrust_station : station of the axial reaction (None without axial load).
    follower : whether the reaction is a follower thrust (``K`` non-symmetric).

    Every array is read-only (the sparse matrices' buffers included).
    """

    M: sparse.csr_array
    K_structural: sparse.csr_array
    K_axial: sparse.csr_array
    K_follower: sparse.csr_array
    K: sparse.csr_array
    dofs: DofMap
    station: np.ndarray
    labels: tuple[str, ...]
    fixed: np.ndarray
    free: np.ndarray
    n_rigid: int
    axial_acceleration: float
    thrust_station: float | None
    follower: bool

    def __post_init__(self) -> None:
        read_only(self)
        for name in MATRICES:
            _freeze(getattr(self, name))

    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        """Sizes and symmetry, not the entries."""
        axial = ("no axial load" if self.axial_acceleration == 0 else
                 f"axial acceleration {self.axial_acceleration:.4g}, reaction at x="
                 f"{self.thrust_station:.4g}" + (" (follower thrust)" if self.follower else ""))
        return (f"ModelMatrices({self.n_dof} DOFs: {self.fixed.size} fixed, "
                f"{self.free.size} free, {self.n_rigid} rigid-body modes; K "
                f"{'symmetric' if self.symmetric else 'non-symmetric'}, nnz M {self.M.nnz}, "
                f"K {self.K.nnz}; {axial})")

    @property
    def n_dof(self) -> int:
        return self.dofs.n_dof

    @property
    def symmetric(self) -> bool:
        """Whether ``K`` is exactly symmetric (False with a follower thrust)."""
        return _is_symmetric(self.K)

    def free_part(self) -> tuple[sparse.csr_array, sparse.csr_array]:
        """``(M_ff, K_ff)``: the pencil the modes solve, fixed DOFs removed (a mode's
        ``vectors[free]``)."""
        f = self.free
        return (sparse.csr_array(self.M[f][:, f]), sparse.csr_array(self.K[f][:, f]))

    def dof_table(self) -> list[dict[str, Any]]:
        """One row per DOF: index (0-based), node, station, kind, unit, fixed, label."""
        held = np.zeros(self.n_dof, dtype=bool)
        held[self.fixed] = True
        return [{"dof": i, "node": int(self.dofs.node[i]), "station": float(self.station[i]),
                 "kind": self.dofs.kind[i], "unit": _unit(self.dofs.kind[i]),
                 "fixed": bool(held[i]), "label": self.labels[i]}
                for i in range(self.n_dof)]

    # --- export ------------------------------------------------------------------

    def to_npz(self, path: str | Path) -> Path:
        """Write a compressed ``.npz``: the matrices as dense arrays (``M``, ``K``,
        ``K_structural``, ``K_axial``, ``K_follower``), the DOF table (``dof_node``,
        ``dof_kind``, ``dof_station``, ``dof_label``), ``fixed``, ``free``, the
        condition, ``units`` and the package ``version``. Loads with ``numpy.load``
        (no pickle); :func:`read_npz` rebuilds this object."""
        path = _output(path, ".npz")
        # Dense: what np.load users expect, and small for a stick model (banded, so the
        # compressed file is a few times the non-zeros); scipy.sparse.save_npz holds one
        # matrix per file.
        arrays: dict[str, Any] = {name: getattr(self, name).toarray() for name in MATRICES}
        arrays.update(
            dof_node=np.asarray(self.dofs.node, np.int64),
            dof_kind=np.array(self.dofs.kind, dtype=str),
            dof_station=self.station, dof_label=np.array(self.labels, dtype=str),
            fixed=self.fixed, free=self.free, n_rigid=np.int64(self.n_rigid),
            axial_acceleration=np.float64(self.axial_acceleration),
            # (0,) without a reaction: an absent value, not a NaN to be mistaken for one
            thrust_station=np.array([] if self.thrust_station is None
                                    else [self.thrust_station], float),
            follower=np.bool_(self.follower),
            units=np.str_(UNITS), version=np.str_(_package_version()),
            format=np.str_(NPZ_FORMAT),
        )
        np.savez_compressed(path, **arrays)
        return path

    def to_matrix_market(self, folder: str | Path) -> Path:
        """Write one Matrix Market file per matrix (``M.mtx``, ``K.mtx``,
        ``K_structural.mtx``, ``K_axial.mtx``, ``K_follower.mtx``; coordinate format,
        ``symmetric`` storage where the matrix is exactly symmetric) and the DOF table
        ``dofs.csv`` (:meth:`dof_table`) into ``folder``; returns the folder.

        Values are written in the shortest form that reads back to the same double
        (scipy's writer), so ``scipy.io.mmread`` returns the matrices exactly."""
        folder = Path(folder)
        if folder.exists() and not folder.is_dir():
            raise InputError("folder", str(folder), "is a file, not a folder")
        folder.mkdir(parents=True, exist_ok=True)
        for name in MATRICES:
            A = getattr(self, name)
            note = (f" {name} of a stick model, {self.n_dof} DOFs in the order of dofs.csv\n"
                    f" {UNITS}\n missile-dynamics {_package_version()}")
            spio.mmwrite(folder / f"{name}.mtx", sparse.coo_array(A), comment=note,
                         symmetry="symmetric" if _is_symmetric(A) else "general")
        write_table_csv(folder / "dofs.csv", self.dof_table())
        return folder

    def to_op4(self, path: str | Path) -> Path:
        """Write the matrices to a NASTRAN OUTPUT4 file (text, double precision), with
        pyNastran (the ``[nastran]`` extra), and the DOF table beside it
        (``<stem>_dofs.csv``: an OP4 holds matrices only).

        Names: ``M``, ``K``, ``KSTRUCT``, ``KAXIAL``, ``KFOLLOW`` (:data:`MATRICES`);
        form 6 (symmetric) or 1 (square, non-symmetric). The text format, not binary:
        pyNastran 1.4's binary writer is unfinished (its column records are malformed),
        and its text writer's ``%23.16E`` keeps 17 significant digits, so every value
        reads back exactly. Dense columns from the first to the last non-zero row: for
        a stick model's banded matrices that is as compact as sparse storage.

        Raises
        ------
        ModuleNotFoundError
            pyNastran is not installed.
        ModelError
            An entry needs a three-digit exponent, which the text format cannot hold.
        """
        for name in MATRICES:
            _check_op4_range(name, getattr(self, name))
        write_op4 = _pynastran_op4().write_op4
        path = _output(path, ".op4")
        mats = {}
        for field_name, op4_name in MATRICES.items():
            A = getattr(self, field_name)
            mats[op4_name] = (6 if _is_symmetric(A) else 1, A.toarray())
        write_op4(str(path), mats, name_order=list(mats), precision="double",
                  is_binary=False)
        write_table_csv(path.with_name(f"{path.stem}_dofs.csv"), self.dof_table())
        return path


def model_matrices(
    model: StickModel, axial_acceleration: float = 0.0,
    thrust_station: float | None = None, stations=(),
) -> ModelMatrices:
    r"""The matrices :meth:`StickModel.modes` solves with the same arguments:

    .. math::  K_{ff} x_f = \omega^2 M_{ff} x_f, \quad y_f^T K_{ff} = \omega^2 y_f^T M_{ff},
               \quad K = K_s + K_a + K_t, \quad x_s = 0,

    on the free DOFs ``f`` (the fixed ones ``s`` held), right vectors ``x`` and, where
    the follower term ``K_t`` makes ``K`` non-symmetric, left vectors ``y`` with
    ``Y^T M X = I`` (the module docstring derives each term).

    Same mesh (nodes at every attachment, at ``thrust_station`` and at ``stations``),
    same DOFs and the same axial condition as :func:`beams.modes.solve_modes`: a
    fixed-direction reaction at ``thrust_station`` (default the aft end) on a supported
    model, a follower thrust there on a free one. For a vehicle configuration:
    ``model_matrices(cfg.model, cfg.axial_acceleration, cfg.thrust_station)`` are the
    matrices of ``cfg.modes()``.

    Raises
    ------
    InputError
        Non-finite acceleration, a station off the beam, a free vehicle under axial
        load without ``thrust_station`` (or decelerating).
    ModelError
        A vehicle free to tip under a fixed-direction axial load.
    """
    a = checks.finite("axial_acceleration", axial_acceleration)
    extra = tuple(check_station(model, "mesh station", x) for x in stations)
    if thrust_station is not None:
        extra = (check_station(model, "thrust_station", thrust_station),) + extra
    return _matrices(model, assemble_model(model, extra), a, thrust_station)


def matrices_of(modes: Modes, model: StickModel) -> ModelMatrices:
    """The matrices ``modes`` were solved from: on their own mesh (``modes.x``, so the
    extra stations they were solved with need not be known) and under their axial
    condition (``modes.axial_acceleration``, ``modes.thrust_station``).

    ``model`` is the model the modes were solved on. Checked: the mesh and DOF map come
    out equal to the modes' (exactly), and so do the rigid-body count, the follower
    flag and the fixed DOFs (where every mode is zero); otherwise :class:`InputError`.
    """
    # Every node of the modes' mesh as an extra station rebuilds exactly that mesh:
    # their subdivision points coincide with nodes (dropped as duplicates) and every
    # node is kept exactly (beams.mesh.build_mesh).
    asm = assemble_model(model, station_key(modes.x))
    if not (np.array_equal(asm.mesh.x, modes.x) and same(asm.mesh.dofs, modes.dofs)):
        raise InputError("model", model.name or repr(model),
                         f"does not mesh like the modes ({modes.x.size} nodes, "
                         f"{modes.vectors.shape[0]} DOFs): pass the model they were solved on")
    out = _matrices(model, asm, modes.axial_acceleration, modes.thrust_station)
    if (out.n_rigid != modes.n_rigid or out.follower != modes.follower
            or np.any(modes.vectors[out.fixed] != 0)):
        raise InputError("model", model.name or repr(model),
                         "is supported differently from the model the modes were solved "
                         f"on ({out.n_rigid} rigid-body modes vs {modes.n_rigid}, fixed DOFs "
                         f"{out.fixed.tolist()})")
    return out


def read_npz(path: str | Path) -> ModelMatrices:
    """Read a file written by :meth:`ModelMatrices.to_npz` (equal to what was written)."""
    with np.load(Path(path), allow_pickle=False) as f:
        if "format" not in f or str(f["format"]) != NPZ_FORMAT:
            raise InputError("path", str(path), f"is not a {NPZ_FORMAT!r} file")
        mats = {name: sparse.csr_array(f[name]) for name in MATRICES}
        ts = f["thrust_station"]
        return ModelMatrices(
            **mats,
            dofs=DofMap(node=f["dof_node"], kind=tuple(str(k) for k in f["dof_kind"])),
            station=f["dof_station"], labels=tuple(str(s) for s in f["dof_label"]),
            fixed=f["fixed"], free=f["free"], n_rigid=int(f["n_rigid"]),
            axial_acceleration=float(f["axial_acceleration"]),
            thrust_station=float(ts[0]) if ts.size else None,
            follower=bool(f["follower"]),
        )


# --- building ------------------------------------------------------------------------


def _matrices(model: StickModel, asm: Assembled, a: float,
              thrust_station: float | None) -> ModelMatrices:
    """The split stiffness of ``asm`` under acceleration ``a``, as solve_modes builds it."""
    n = asm.n_dof
    r = surviving_rigid_modes(asm.rigid_body, asm.supports).shape[1]
    K_s = sparse.csr_array(asm.stiffness + asm.supports.ground_stiffness(n))
    K_a = K_t = sparse.csr_array((n, n))
    station, follower = None, False
    if a != 0.0:
        # axial_condition is the modes' own (memoized) state and raises their errors.
        axial = axial_condition(model, asm, a, thrust_station, r)
        station, follower = axial.reaction_station, axial.follower
        K_a = axial.stiffness
        if follower:
            # The same state without the thrust entry is the exact symmetric part; the
            # entry itself (K[u_r, psi_r] = T, beams.axial) is then K_follower alone.
            K_a = axial_state(asm, asm.rhoA, a, station, follower=False).stiffness
            node = asm.mesh.node_at(station)
            u_r, psi_r = asm.mesh.dofs.index(node, "u"), asm.mesh.dofs.index(node, "psi")
            K_t = sparse.csr_array(([axial.reaction], ([u_r], [psi_r])), shape=(n, n))
    # Copies: the assembly is shared (memoized per model) and these are frozen.
    K_a, M = sparse.csr_array(K_a, copy=True), sparse.csr_array(asm.mass, copy=True)
    free = asm.supports.free_dofs(n)
    fixed = np.setdiff1d(np.arange(n), free)
    return ModelMatrices(
        M=M, K_structural=K_s, K_axial=K_a, K_follower=K_t,
        K=sparse.csr_array(K_s + K_a + K_t),
        dofs=asm.mesh.dofs, station=asm.mesh.x[asm.mesh.dofs.node],
        labels=_labels(asm, tuple(s.name for s in model.slosh)),
        fixed=fixed, free=free, n_rigid=r, axial_acceleration=a,
        thrust_station=station, follower=follower,
    )


def _labels(asm: Assembled, slosh_names: tuple[str, ...]) -> tuple[str, ...]:
    x, dofs = asm.mesh.x, asm.mesh.dofs
    out = []
    for node, kind in zip(dofs.node.tolist(), dofs.kind):
        name = ""
        if kind.startswith("slosh:") and slosh_names[int(kind[6:])]:
            name = f" ({slosh_names[int(kind[6:])]})"
        out.append(f"{kind}{name} node {node} x={x[node]:.6g}")
    return tuple(out)


def _unit(kind: str) -> str:
    return "rad" if kind in ("psi", "psi_aft") else "length"


def _is_symmetric(A: sparse.csr_array) -> bool:
    return bool((A != A.T).nnz == 0)


def _freeze(A: sparse.csr_array) -> None:
    """Make a CSR matrix's buffers read-only (an in-place edit then raises)."""
    for buf in (A.data, A.indices, A.indptr):
        buf.setflags(write=False)


# --- files ---------------------------------------------------------------------------


def _output(path: str | Path, suffix: str) -> Path:
    p = Path(path)
    if p.suffix.lower() != suffix:
        raise InputError("path", str(p), f"must end in {suffix}")
    if p.is_dir():
        raise InputError("path", str(p), "is a directory")
    p.parent.mkdir(parents=True, exist_ok=True)
    return p


def _check_op4_range(name: str, A: sparse.csr_array) -> None:
    v = np.abs(A.data[A.data != 0])
    low, high = OP4_MAGNITUDE
    if v.size and (v.min() < low or v.max() >= high):
        raise ModelError(f"{name} holds entries of magnitude {v.min():.3g} to {v.max():.3g}: "
                         f"the OP4 text format holds {low:g} to {high:g} (two-digit "
                         "exponents); use to_npz or to_matrix_market")


def _pynastran_op4() -> Any:
    try:
        return importlib.import_module("pyNastran.op4.op4")
    except ImportError as err:
        raise ModuleNotFoundError(
            f"OP4 export needs pyNastran: pip install '{NASTRAN_EXTRA}' ({err})") from None


def _package_version() -> str:
    try:
        return version("missile-dynamics")
    except PackageNotFoundError:  # a source tree on the path, not installed
        return "unknown"

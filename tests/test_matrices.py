"""Model matrices: the exported M and K reproduce the modes; exports read back exactly.

Reproduction. The exported matrices are read back with numpy/scipy alone (``np.load``,
``scipy.io.mmread``), the eigenproblem on the free DOFs is solved with scipy, and the
result is compared with the package's modes.

* Symmetric pencils are solved inverted, ``M x = mu K x`` (``mu = 1/lambda``; scipy
  ``eigh``), whose backward error ``~ n eps mu_max`` is relative to the *lowest* mode,
  so the low modes keep ~1e-13 to 1e-11 relative accuracy (measured: 1.1e-11 at most,
  default vehicle on the launcher) instead of the ``eps lambda_max / lambda_i`` ~ 1e-7
  of the direct pencil (``lambda_max / lambda_1 = 2e9`` there).
* The follower pencil is solved by scipy ``eig`` (QZ; measured 1.3e-11 on the elastic
  eigenvalues of the default vehicle in flight). Both are checked at
  ``RTOL_EIGENVALUE = 1e-9``. The rigid-body pair is a Jordan block (rotation drives
  translation), which any eigen-solver splits to ``~ sqrt(eps)``: it is checked by
  invariance, ``K X_r = M X_r A`` with ``A`` nilpotent, not by eigenvalues.
* Shapes, after mass normalization and the sign of the largest entry: an eigenvector's
  error is about the backward error over the relative gap to its neighbours (>= 3e-3
  for the close slosh modes), ~3e-9; measured 3e-11. ``ATOL_SHAPE = 1e-7`` of the
  largest entry.

Files. ``.npz`` holds the float64 arrays themselves and Matrix Market is written in the
shortest decimal form that reads back to the same double: both round-trip exactly. The
OP4 text format writes ``%23.16E`` (17 significant digits, enough for every double):
exact as well, checked with ``np.array_equal``.
"""

from __future__ import annotations

import csv
import doctest
import sys
from dataclasses import replace

import numpy as np
import pytest
from scipy import io as spio
from scipy import linalg, sparse

import beams.matrices
from beams import StickModel, matrices_of, model_matrices
from beams.assembly import assemble_model
from beams.axial import axial_condition
from beams.matrices import MATRICES, read_npz
from fem.compare import same
from fem.errors import InputError, ModelError
from loads.vehicle import default_vehicle
from loads.vehicle.configuration import configuration

RTOL_EIGENVALUE = 1e-9
ATOL_SHAPE = 1e-7


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


@pytest.fixture(scope="module")
def launcher(vehicle):
    return configuration(vehicle, "launcher")


@pytest.fixture(scope="module")
def flight(vehicle):
    return configuration(vehicle, "flight", 60.0)


def _clamped_tower() -> StickModel:
    """Two bays with a joint, a point mass, a line mass and a slosh mass, clamped at the
    aft end: every kind of DOF, and fixed ones."""
    return (StickModel(stations=np.array([0.0, 4.0, 10.0]), EI=np.array([4e7, 9e7]),
                       KAG=np.array([2e8, 5e8]), rhoA=np.array([60.0, 90.0]),
                       rhoI=np.array([3.0, 5.0]), elements_per_bay=6)
            .add_mass(1.0, 150.0, 20.0).add_joint(4.0, 3e7)
            .add_line_mass(5.0, 8.0, 40.0, 2.0).add_slosh(6.5, 300.0, 2e4, name="LOX")
            .clamp(10.0))


def _normalized(X: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Mass-normalized columns, largest entry positive (as the modes are)."""
    big = np.argmax(np.abs(X), axis=0)
    X = X * np.sign(X[big, np.arange(X.shape[1])])
    return X / np.sqrt(np.einsum("ij,ij->j", X, M @ X))


def _assert_shapes(X: np.ndarray, ref: np.ndarray) -> None:
    np.testing.assert_allclose(X, ref, rtol=0, atol=ATOL_SHAPE * np.abs(ref).max())


def _free_from_csv(path) -> np.ndarray:
    with open(path, newline="") as fh:
        return np.array([int(r["dof"]) for r in csv.DictReader(fh) if r["fixed"] == "False"])


# --- reproduction ------------------------------------------------------------------


def test_launcher_matrices_reproduce_the_modes(launcher, tmp_path):
    """Default vehicle on the launcher (springs to ground, gravity as a fixed-direction
    axial load), from the Matrix Market files: frequencies and shapes to round-off."""
    md = launcher.modes()
    mm = model_matrices(launcher.model, launcher.axial_acceleration, launcher.thrust_station)
    assert mm.symmetric and mm.K_follower.nnz == 0 and mm.n_rigid == md.n_rigid == 0
    folder = mm.to_matrix_market(tmp_path / "mtx")
    M = spio.mmread(folder / "M.mtx").toarray()
    K = spio.mmread(folder / "K.mtx").toarray()
    f = _free_from_csv(folder / "dofs.csv")
    mu, V = linalg.eigh(M[np.ix_(f, f)], K[np.ix_(f, f)])
    lam, X = 1.0 / mu[::-1][:md.n], V[:, ::-1][:, :md.n]
    np.testing.assert_allclose(lam, md.eigenvalue, rtol=RTOL_EIGENVALUE)
    _assert_shapes(_normalized(X, M[np.ix_(f, f)]), md.vectors[f])


def test_clamped_model_matrices_reproduce_modes_on_their_own_mesh(tmp_path):
    """Modes solved with an extra mesh station and gravity: ``matrices_of`` rebuilds
    their mesh without being told the station, and the fixed DOFs are the clamp's."""
    m = _clamped_tower()
    md = m.modes(8, axial_acceleration=9.81, stations=(3.3,))
    mm = matrices_of(md, m)
    assert mm == model_matrices(m, 9.81, stations=(3.3,))  # the condition-level twin
    assert same(mm.dofs, md.dofs) and np.array_equal(mm.station[mm.dofs.node == 0], [0, 0])
    assert 3.3 in mm.station and mm.fixed.size == 2
    assert {mm.dofs.kind[i] for i in mm.fixed} == {"u", "psi"}
    assert np.all(mm.station[mm.fixed] == 10.0)
    assert np.array_equal(np.sort(np.concatenate([mm.fixed, mm.free])), np.arange(mm.n_dof))

    data = np.load(mm.to_npz(tmp_path / "tower.npz"))
    f = data["free"]
    M, K = data["M"][np.ix_(f, f)], data["K"][np.ix_(f, f)]
    mu, V = linalg.eigh(M, K)
    lam, X = 1.0 / mu[::-1][:md.n], V[:, ::-1][:, :md.n]
    np.testing.assert_allclose(lam, md.eigenvalue, rtol=RTOL_EIGENVALUE)
    _assert_shapes(_normalized(X, M), md.vectors[f])
    assert np.all(md.vectors[mm.fixed] == 0)


def test_follower_thrust_matrices_reproduce_right_and_left_vectors(flight, tmp_path):
    """Default vehicle in flight (free-free, follower thrust), from the npz: elastic
    eigenvalues and right vectors by scipy's QZ, left vectors biorthonormal and left
    eigenvectors of the exported pencil, the rigid-body pair an invariant Jordan pair."""
    md = flight.modes()
    mm = model_matrices(flight.model, flight.axial_acceleration, flight.thrust_station)
    assert not mm.symmetric and mm.follower and mm.n_rigid == md.n_rigid == 2
    data = np.load(mm.to_npz(tmp_path / "flight.npz"))
    f, r = data["free"], md.n_rigid
    M, K = data["M"][np.ix_(f, f)], data["K"][np.ix_(f, f)]

    w, V = linalg.eig(K, M)
    order = np.argsort(np.abs(w))
    w, V = w[order][r:md.n], V[:, order][:, r:md.n]  # the Jordan pair comes first
    assert np.all(w.imag == 0)
    np.testing.assert_allclose(w.real, md.eigenvalue[r:], rtol=RTOL_EIGENVALUE)
    _assert_shapes(_normalized(V.real, M), md.vectors[f][:, r:])

    X, Y = md.vectors[f], md.left_vectors[f]
    np.testing.assert_allclose(Y.T @ M @ X, np.eye(md.n), atol=1e-10)
    lam = md.eigenvalue[r:]
    left_residual = np.linalg.norm(K.T @ Y[:, r:] - M.T @ Y[:, r:] * lam, axis=0)
    assert np.all(left_residual <= 1e-10 * np.linalg.norm(K) * np.linalg.norm(Y[:, r:], axis=0))
    # K X_r = M X_r A, A = Y_r^T K X_r nilpotent: rotation drives translation only.
    A = Y[:, :r].T @ K @ X[:, :r]
    np.testing.assert_allclose(K @ X[:, :r], M @ X[:, :r] @ A,
                               atol=1e-10 * np.linalg.norm(K) * np.linalg.norm(X[:, :r]))
    assert abs(A[0, 1]) > 1.0 and np.abs(A[[0, 1, 1], [0, 0, 1]]).max() < 1e-8 * abs(A[0, 1])


def test_stiffness_parts(flight, launcher):
    """K_follower is the single thrust entry T = a m at (u, psi) of the gimbal; K_axial
    and K_structural are exactly symmetric; the parts add up to the modes' stiffness."""
    mm = model_matrices(flight.model, flight.axial_acceleration, flight.thrust_station)
    T = flight.axial_acceleration * flight.mass
    (i,), (j,) = mm.K_follower.nonzero()
    assert mm.K_follower.nnz == 1 and mm.K_follower[i, j] == pytest.approx(T, rel=1e-12)
    assert (mm.dofs.kind[i], mm.dofs.kind[j]) == ("u", "psi")
    assert mm.station[i] == mm.station[j] == mm.thrust_station == pytest.approx(27.8)
    for part in (mm.M, mm.K_structural, mm.K_axial):
        assert (part != part.T).nnz == 0
    asm = assemble_model(flight.model, (flight.thrust_station,))
    axial = axial_condition(flight.model, asm, flight.axial_acceleration,
                            flight.thrust_station, 2)
    diff = mm.K_axial + mm.K_follower - axial.stiffness
    assert abs(diff).max() <= 4 * np.finfo(float).eps * T
    assert (mm.K - (mm.K_structural + mm.K_axial + mm.K_follower)).count_nonzero() == 0

    ml = model_matrices(launcher.model, launcher.axial_acceleration, launcher.thrust_station)
    asm = assemble_model(launcher.model, (launcher.thrust_station,))
    ground = asm.supports.ground_stiffness(asm.n_dof)
    assert ml.K_follower.nnz == 0 and ml.fixed.size == 0
    assert (ml.K_structural - asm.stiffness - ground).count_nonzero() == 0
    none = model_matrices(launcher.model)
    assert none.K_axial.nnz == 0 and none.thrust_station is None


# --- files -------------------------------------------------------------------------


def test_npz_round_trip_is_exact(flight, tmp_path):
    mm = model_matrices(flight.model, flight.axial_acceleration, flight.thrust_station)
    path = mm.to_npz(tmp_path / "out" / "m.npz")
    back = read_npz(path)
    assert back == mm and back.labels == mm.labels and back.thrust_station == mm.thrust_station
    with np.load(path, allow_pickle=False) as data:  # plain arrays, no pickle
        for name in MATRICES:
            assert np.array_equal(data[name], getattr(mm, name).toarray())
        assert "rad" in str(data["units"]) and str(data["version"])
        assert list(data["dof_kind"][:2]) == ["u", "psi"]
    supported = model_matrices(_clamped_tower())
    assert read_npz(supported.to_npz(tmp_path / "s.npz")) == supported  # no reaction
    np.savez(tmp_path / "other.npz", M=np.eye(2))
    with pytest.raises(InputError, match="path"):
        read_npz(tmp_path / "other.npz")


def test_matrix_market_round_trip_is_exact(flight, tmp_path):
    mm = model_matrices(flight.model, flight.axial_acceleration, flight.thrust_station)
    folder = mm.to_matrix_market(tmp_path / "mm")
    for name in MATRICES:
        back = sparse.csr_array(spio.mmread(folder / f"{name}.mtx"))
        assert back.shape == (mm.n_dof, mm.n_dof)
        assert (back != getattr(mm, name)).nnz == 0
    assert "symmetric" in (folder / "M.mtx").read_text().splitlines()[0]
    assert "general" in (folder / "K.mtx").read_text().splitlines()[0]
    with open(folder / "dofs.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == mm.n_dof and rows[1]["kind"] == "psi" and rows[1]["unit"] == "rad"
    slosh = [r for r in rows if r["kind"].startswith("slosh:")]
    assert len(slosh) == len(flight.model.slosh) and all(r["unit"] == "length" for r in slosh)


def test_op4_round_trip_is_exact(launcher, flight, tmp_path):
    """Text OP4, double precision: %23.16E keeps 17 digits, so values read back exactly."""
    pytest.importorskip("pyNastran", reason="pyNastran (the [nastran] extra) is not "
                        "installed: it pins numpy < 2, so .ci/run tests it apart")
    from pyNastran.op4.op4 import read_op4

    for cfg in (launcher, flight):
        mm = model_matrices(cfg.model, cfg.axial_acceleration, cfg.thrust_station)
        path = mm.to_op4(tmp_path / f"{cfg.config}.op4")
        back = read_op4(str(path), precision="double")
        assert list(back) == list(MATRICES.values())
        for name, op4_name in MATRICES.items():
            A = getattr(mm, name)
            assert back[op4_name].form == (6 if (A != A.T).nnz == 0 else 1)
            assert back[op4_name].data.dtype == np.float64
            assert np.array_equal(back[op4_name].data, A.toarray())
        assert (tmp_path / f"{cfg.config}_dofs.csv").exists()


def test_op4_without_pynastran_names_the_extra(launcher, tmp_path, monkeypatch):
    mm = model_matrices(launcher.model)
    monkeypatch.setitem(sys.modules, "pyNastran.op4.op4", None)  # import fails
    with pytest.raises(ModuleNotFoundError, match=r"missile-dynamics\[nastran\]"):
        mm.to_op4(tmp_path / "m.op4")


def test_op4_refuses_three_digit_exponents():
    m = _clamped_tower()
    mm = model_matrices(m)
    tiny = sparse.csr_array(([1e-120], ([0], [0])), shape=mm.M.shape)
    bad = replace(mm, K_follower=tiny)
    with pytest.raises(ModelError, match="two-digit exponents"):
        bad.to_op4("never.op4")


# --- the object --------------------------------------------------------------------


def test_read_only_repr_labels_and_equality(flight):
    mm = model_matrices(flight.model, flight.axial_acceleration, flight.thrust_station)
    with pytest.raises(ValueError, match="read-only"):
        mm.K.data[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        mm.station[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        mm.free[0] = 1
    text = repr(mm)
    assert f"{mm.n_dof} DOFs" in text and "non-symmetric" in text and "follower" in text
    assert len(text) < 300
    assert mm.labels[0] == "u node 0 x=0" and mm.labels[1] == "psi node 0 x=0"
    named = model_matrices(_clamped_tower())
    assert any("slosh:0 (LOX) node" in s for s in named.labels)
    assert mm == model_matrices(flight.model, flight.axial_acceleration, flight.thrust_station)
    assert mm != named and mm != "matrices"
    M_ff, K_ff = mm.free_part()
    assert M_ff.shape == K_ff.shape == (mm.free.size, mm.free.size)
    # the shared (memoized) assembly is left writable: only copies were frozen
    assert assemble_model(flight.model, (flight.thrust_station,)).mass.data.flags.writeable


# --- bad input ---------------------------------------------------------------------


def test_wrong_model_for_the_modes_is_refused():
    m = _clamped_tower()
    md = m.modes(6)
    with pytest.raises(InputError, match="does not mesh like the modes"):
        matrices_of(md, m.refined(7))
    pinned = replace(m, clamps=()).pin(10.0)  # same mesh, one rigid-body mode
    with pytest.raises(InputError, match="supported differently"):
        matrices_of(md, pinned)


def test_bad_conditions_and_paths(flight, tmp_path):
    m = _clamped_tower()
    with pytest.raises(InputError, match="axial_acceleration"):
        model_matrices(m, float("nan"))
    with pytest.raises(InputError, match="thrust_station"):
        model_matrices(m, 9.81, thrust_station=11.0)
    with pytest.raises(InputError, match="mesh station"):
        model_matrices(m, stations=(-1.0,))
    with pytest.raises(InputError, match="thrust_station"):  # free vehicle, no gimbal
        model_matrices(flight.model, flight.axial_acceleration)
    mm = model_matrices(m)
    with pytest.raises(InputError, match="must end in .npz"):
        mm.to_npz(tmp_path / "m.txt")
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="is a file"):
        mm.to_matrix_market(tmp_path / "file")


def test_module_example_runs():
    assert doctest.testmod(beams.matrices, verbose=False).failed == 0


def test_a_configuration_gives_the_matrices_its_modes_solve():
    """Configuration.matrices() is model_matrices on its own axial condition: its
    generalized eigenproblem on the free DOFs gives the configuration's frequencies."""
    cfg = default_vehicle().configuration("launcher")
    mm = cfg.matrices()
    M, K = mm.free_part()
    lam = np.sort(linalg.eigvals(K.toarray(), M.toarray()).real)[:6]
    # QZ of the dense pair against the sparse solve: 1e-10 measured (a Cholesky-based
    # eigh loses 6e-9 on the lowest modes to the condition of M)
    np.testing.assert_allclose(lam, cfg.modes(6).eigenvalue, rtol=1e-9)

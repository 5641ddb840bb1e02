"""fem core: assembly, supports, eigen-solver (rigid-body aware, Sturm-checked), statics.

Reference solutions are dense LAPACK solves of the same small matrices (an independent
method) and closed forms of spring-mass chains.
"""

import numpy as np
import pytest
from scipy import linalg, sparse

from fem import (
    ElementTable,
    InputError,
    ModelError,
    Supports,
    assemble,
    eigensolve,
    static_solve,
    surviving_rigid_modes,
)
from fem.eigen import count_eigenvalues_below


def chain(n, k=1000.0, masses=None):
    """Free spring-mass chain: n masses joined by n-1 springs."""
    m = np.linspace(1.0, 3.0, n) if masses is None else np.asarray(masses, float)
    kk = np.full(n - 1, k)
    K = sparse.diags([np.r_[kk, 0] + np.r_[0, kk], -kk, -kk], [0, 1, -1]).tocsr()
    return K, sparse.diags(m).tocsr()


def test_assembly_sums_overlapping_entries():
    unit = np.array([[1.0, -1.0], [-1.0, 1.0]])
    table = ElementTable(np.array([[0, 1], [1, 2]]), np.stack([2.0 * unit, 3.0 * unit]))
    K = assemble(3, [table]).toarray()
    expected = np.array([[2.0, -2.0, 0.0], [-2.0, 5.0, -3.0], [0.0, -3.0, 3.0]])
    assert np.array_equal(K, expected)  # exact: integer-valued sums


def test_assembly_rejects_bad_tables():
    with pytest.raises(InputError, match="ElementTable"):
        ElementTable(np.array([[0, 1]]), np.zeros((1, 3, 3)))
    with pytest.raises(InputError, match="finite"):
        ElementTable(np.array([[0, 1]]), np.full((1, 2, 2), np.nan))
    with pytest.raises(InputError, match="dofs"):
        assemble(2, [ElementTable(np.array([[0, 5]]), np.ones((1, 2, 2)))])


@pytest.mark.parametrize("n", [50, 600])  # dense path and sparse (ARPACK) path
def test_free_chain_matches_dense_lapack(n):
    K, M = chain(n)
    sol = eigensolve(K, M, 6, rigid=np.ones((n, 1)))
    ref = linalg.eigh(K.toarray(), M.toarray(), eigvals_only=True)[:6]
    assert sol.n_rigid == 1
    # Rigid mode: round-off relative to the first elastic eigenvalue.
    assert abs(sol.eigenvalues[0]) < 1e-10 * ref[1]
    # Elastic: both solvers are backward stable; 1e-9 covers the conditioning of a
    # 600-mass chain (eigenvalue spread ~1e6).
    np.testing.assert_allclose(sol.eigenvalues[1:], ref[1:], rtol=1e-9)
    X = sol.vectors
    np.testing.assert_allclose(X.T @ M @ X, np.eye(6), atol=1e-10)
    assert np.all(sol.residual < 1e-12)


def test_sparse_path_sturm_count_equals_modes_found():
    K, M = chain(800)
    K = K + sparse.diags(np.r_[1.0, np.zeros(799)])  # grounded: no rigid-body mode
    sol = eigensolve(K, M, 10)
    assert sol.sturm_count == 10
    shift = 0.5 * (sol.eigenvalues[-1] + linalg.eigh(
        K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[10, 10])[0])
    assert count_eigenvalues_below(K, M, shift) == 10


def test_very_soft_mode_is_elastic_not_rigid():
    """A spring 1e-10 times the others (a slow slosh mode) is not a rigid-body mode:
    the rigid count comes from the supports, so the soft mode is returned as elastic."""
    n = 30
    K, M = chain(n)
    soft = sparse.lil_array((n + 1, n + 1))
    soft[:n, :n] = K
    k_soft = 1e-7
    soft[0, 0] += k_soft
    soft[n, n] += k_soft
    soft[0, n] -= k_soft
    soft[n, 0] -= k_soft
    Mx = sparse.block_diag([M, sparse.diags([2.0])]).tocsr()
    rigid = np.ones((n + 1, 1))
    sol = eigensolve(sparse.csr_array(soft), Mx, 3, rigid=rigid)
    ref = linalg.eigh(soft.toarray(), Mx.toarray(), eigvals_only=True)
    assert sol.n_rigid == 1
    np.testing.assert_allclose(sol.eigenvalues[1], ref[1], rtol=1e-8)
    assert sol.eigenvalues[1] > 0


def test_rigid_modes_survive_supports_by_geometry():
    # Beam-like rigid vectors: translation and rotation of 5 "nodes" (u, psi pairs).
    x = np.arange(5.0)
    R = np.zeros((10, 2))
    R[0::2, 0] = 1.0
    R[0::2, 1] = x
    R[1::2, 1] = 1.0
    assert surviving_rigid_modes(R, Supports()).shape[1] == 2
    # One lateral spring: rotation about that point survives.
    one = surviving_rigid_modes(R, Supports(spring_dofs=np.array([4]),
                                            spring_stiffness=np.array([1e3])))
    assert one.shape[1] == 1
    assert abs(one[4, 0]) < 1e-14 and abs(one[6, 0] - one[8, 0] + one[1, 0]) < 1e-14
    # A rotational spring only: translation survives.
    rot = surviving_rigid_modes(R, Supports(spring_dofs=np.array([1]),
                                            spring_stiffness=np.array([1e3])))
    assert rot.shape[1] == 1 and np.allclose(rot[1::2, 0], 0.0)
    # Two lateral supports: nothing survives.
    assert surviving_rigid_modes(R, Supports(fixed=np.array([0, 8]))).shape[1] == 0


def test_massless_dofs_match_static_condensation():
    """A chain where every other mass is zero: the eigen-solution must equal the one of
    the statically condensed model (Guyan reduction is exact for massless DOFs)."""
    n = 601
    masses = np.where(np.arange(n) % 2 == 0, 2.0, 0.0)
    K, M = chain(n, masses=masses)
    K = K + sparse.diags(np.r_[5.0, np.zeros(n - 1)])
    sol = eigensolve(K, M, 6)
    a = np.flatnonzero(masses > 0)
    b = np.flatnonzero(masses == 0)
    Kd = K.toarray()
    Kc = Kd[np.ix_(a, a)] - Kd[np.ix_(a, b)] @ np.linalg.solve(Kd[np.ix_(b, b)], Kd[np.ix_(b, a)])
    ref = linalg.eigh(Kc, np.diag(masses[a]), eigvals_only=True)[:6]
    np.testing.assert_allclose(sol.eigenvalues, ref, rtol=1e-9)
    assert np.all(np.isfinite(sol.vectors))


def test_nonsymmetric_matches_lapack_and_is_biorthonormal():
    n = 500
    K, M = chain(n)
    K = K + sparse.diags(np.r_[1.0, np.zeros(n - 1)])
    Kn = K.tolil()
    Kn[0, 3] += 30.0  # a follower-like non-symmetric term
    Kn = sparse.csr_array(Kn)
    sol = eigensolve(Kn, M, 5, symmetric=False)
    ref = np.sort(linalg.eigvals(Kn.toarray(), M.toarray()).real)[:5]
    np.testing.assert_allclose(sol.eigenvalues, ref, rtol=1e-9)
    Y, X = sol.left_vectors, sol.vectors
    np.testing.assert_allclose(Y.T @ M @ X, np.eye(5), atol=1e-9)
    np.testing.assert_allclose(Y.T @ Kn @ X, np.diag(sol.eigenvalues), atol=1e-9 * ref[-1])


def test_negative_stiffness_is_reported_as_buckling():
    K, M = chain(20)
    K = K + sparse.diags(np.r_[-1.0, np.zeros(19)])  # destabilizing spring to ground
    with pytest.raises(ModelError, match="buckling"):
        eigensolve(K, M, 3)
    K, M = chain(600)
    K = K + sparse.diags(np.r_[-1.0, np.zeros(599)])
    with pytest.raises(ModelError, match="buckling|Sturm"):
        eigensolve(K, M, 3)


def test_undeclared_mechanism_is_an_error():
    K, M = chain(600)  # free chain, but no rigid-body vector declared
    with pytest.raises(ModelError, match="mechanism|buckling"):
        eigensolve(K, M, 3)


def test_load_on_rigid_motion_is_refused():
    K, M = chain(10)
    K = K + sparse.diags(np.r_[1.0, np.zeros(9)])  # supported, yet declared free
    with pytest.raises(ModelError, match="rigid-body motion"):
        eigensolve(K, M, 3, rigid=np.ones((10, 1)))


def test_eigensolve_bad_inputs():
    K, M = chain(5)
    with pytest.raises(InputError, match="n ="):
        eigensolve(K, M, 0)
    with pytest.raises(InputError, match="mass"):
        eigensolve(K, M[:4, :4], 2)
    with pytest.raises(InputError, match="rigid"):
        eigensolve(K, M, 2, rigid=np.ones((4, 1)))


def test_static_supported_and_inertia_relief():
    n = 40
    K, M = chain(n)
    Ks = K + sparse.diags(np.r_[1e3, np.zeros(n - 1)])
    F = np.zeros(n)
    F[-1] = 5.0
    x = static_solve(Ks, F).displacement
    # Series springs: every spring carries the 5 N end load.
    np.testing.assert_allclose(np.diff(x), 5.0 / 1000.0, rtol=1e-12)
    # Free chain: the load accelerates the whole chain (a = F / m_total); spring i
    # carries the inertia of the masses up to it.
    sol = static_solve(K, F, mass=M, rigid=np.ones((n, 1)))
    m = M.diagonal()
    a = 5.0 / m.sum()
    np.testing.assert_allclose(sol.rigid_acceleration, [a], rtol=1e-12)
    tension = -np.cumsum(m * a)[:-1]
    np.testing.assert_allclose(np.diff(sol.displacement) * 1000.0, -tension, rtol=1e-9)
    assert abs(m @ sol.displacement) < 1e-12  # mean-axis condition R^T M x = 0


def test_static_singular_is_an_error():
    K, M = chain(10)
    with pytest.raises(ModelError, match="singular"):
        static_solve(K, np.ones(10))
    with pytest.raises(InputError, match="load"):
        static_solve(K, np.full(10, np.inf))


def test_supports_validation():
    with pytest.raises(InputError, match="spring_stiffness"):
        Supports(spring_dofs=np.array([0]), spring_stiffness=np.array([-1.0]))
    with pytest.raises(InputError, match="spring_stiffness"):
        Supports(spring_dofs=np.array([0, 1]), spring_stiffness=np.array([1.0]))


def test_dof_maps_compare_by_value():
    """Two maps built apart are equal when their DOFs are (the generated == raised on the
    node array), and differ when a node does."""
    from fem.dofs import DofMap

    a = DofMap(np.array([0, 0, 1]), ("u", "psi", "u"))
    assert a == DofMap(np.array([0, 0, 1]), ("u", "psi", "u"))
    assert a != DofMap(np.array([0, 0, 2]), ("u", "psi", "u"))
    assert a != DofMap(np.array([0, 0, 1]), ("u", "psi", "w"))

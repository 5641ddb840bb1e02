r"""Generalized eigen-solution ``K x = lambda M x`` for the lowest modes, rigid-body aware.

Method
------
The rigid-body vectors ``R`` that survive the supports are known from the model
(:func:`fem.supports.surviving_rigid_modes`); they are not detected. They are
M-orthonormalized and checked to be invariant, ``K R = M R A`` with ``A = R^T K R``
(``A = 0`` for a symmetric stiffness; a nilpotent coupling for a follower thrust, where
rigid rotation drives lateral translation). The elastic modes are then the eigenpairs
of the problem constrained to ``R^T M x = 0``, solved through the bordered matrix

.. math::  B = \begin{bmatrix} K & M R \\ R^T M & 0 \end{bmatrix},

which is non-singular even though ``K`` is singular, so shift-invert needs no shift
(sigma = 0 targets the lowest modes directly). A singular ``M`` (massless DOFs) is
harmless: its infinite eigenvalues map to zero under shift-invert and are never
returned. ``B`` also gives left eigenvectors (``B^T``) for non-symmetric stiffness.

For a symmetric stiffness the result is verified by a Sturm-sequence count (the
number of negative pivots of ``K - s M``, Sylvester's law of inertia) at a shift ``s``
between the last returned and the next eigenvalue: it must equal the number of modes
returned, so no mode is missed and an axial load past buckling (a negative
eigenvalue) cannot hide.

References: Bathe, *Finite Element Procedures* (1996) sec. 11.6 (Sturm sequence
check); Lehoucq, Sorensen & Yang, *ARPACK Users' Guide* (1998) (shift-invert, singular
``M``); Golub & Van Loan, *Matrix Computations* (2013) sec. 12.1 (constrained
eigenproblems by bordering).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg, sparse
from scipy.sparse import linalg as splinalg

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from fem.solve import banded_cholesky

_RIGID_ROUND_OFF = 1e-4
# A dense solve is cheaper and more robust than ARPACK below this many DOFs.
_DENSE_LIMIT = 400
# K R must lie in range(M R): its residual is round-off, ~eps * ||K|| * ||R|| * (a few
# hundred terms); 1e-8 leaves a wide margin while a load that really does work on a
# rigid-body motion gives a residual of order one.
_RIGID_INVARIANCE_TOL = 1e-8


@dataclass(frozen=True)
class EigenSolution:
    """Lowest modes of ``K x = lambda M x``.

    Attributes
    ----------
    eigenvalues : ndarray, shape (n,)
        ``lambda = omega^2`` in (rad/s)^2: the ``n_rigid`` rigid-body modes first (their
        values are round-off residuals, exactly zero in exact arithmetic), then the
        elastic modes ascending.
    vectors : ndarray, shape (n_dof, n)
        Right eigenvectors, mass-normalized: ``x_i^T M x_i = 1``. Rigid-body columns are
        M-orthonormal.
    left_vectors : ndarray, shape (n_dof, n)
        Left eigenvectors scaled so that ``Y^T M X = I`` (biorthonormal). Equal to
        ``vectors`` for a symmetric stiffness.
    n_rigid : int
        Number of rigid-body modes, from the supports (never from a threshold).
    rigid_coupling : ndarray, shape (n_rigid, n_rigid)
        ``A = R^T K R`` in the rigid-body basis: zero (round-off) for a symmetric
        stiffness; for a follower thrust the entry that makes rotation drive translation.
    residual : ndarray, shape (n,)
        Backward error ``|K x - lambda M x| / ((|K| + |lambda| |M|) |x|)`` of each mode
        (round-off is ~1e-15 to 1e-12).
    symmetric : bool
        Whether the stiffness was symmetric.
    sturm_count : int or None
        Number of eigenvalues below the checking shift, which lies in the first gap after
        mode ``n`` (so it is ``n``, or more when mode ``n`` is repeated);
        None when no Sturm check applies (non-symmetric stiffness, or a dense solve
        that computed the whole spectrum).
    """

    eigenvalues: np.ndarray
    vectors: np.ndarray
    left_vectors: np.ndarray
    n_rigid: int
    rigid_coupling: np.ndarray
    residual: np.ndarray
    symmetric: bool
    sturm_count: int | None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def eigensolve(
    stiffness: sparse.sparray,
    mass: sparse.sparray,
    n: int,
    rigid: np.ndarray | None = None,
    symmetric: bool | None = None,
) -> EigenSolution:
    """Lowest ``n`` modes (rigid-body modes included) of ``K x = lambda M x``.

    Parameters
    ----------
    stiffness, mass : sparse (n_dof, n_dof)
        Stiffness (supports and springs included, fixed DOFs already removed) and
        symmetric positive semi-definite mass.
    n : int
        Number of modes wanted, rigid-body modes included.
    rigid : ndarray, shape (n_dof, r), optional
        The rigid-body motions that survive the supports. Their number is the number of
        rigid-body modes returned.
    symmetric : bool, optional
        Whether ``K`` is symmetric; detected exactly when omitted.

    Returns
    -------
    EigenSolution

    Raises
    ------
    ModelError
        Stiffness singular beyond the declared rigid-body modes (a mechanism), a load
        that does work on a rigid-body motion, a negative eigenvalue (axial load past
        buckling), a complex eigenvalue (follower load past flutter), a Sturm count
        that shows a missed mode, or rigid-body eigenvalues far above round-off (a
        stiffness too ill-conditioned for double precision).
    """
    K = sparse.csr_array(stiffness, dtype=float)
    M = sparse.csr_array(mass, dtype=float)
    n_dof = K.shape[0]
    _check_inputs(K, M, n)
    R = np.zeros((n_dof, 0)) if rigid is None else np.asarray(rigid, dtype=float)
    if R.shape[0] != n_dof:
        raise InputError("rigid", R.shape, f"must have {n_dof} rows")
    if symmetric is None:
        symmetric = (K - K.T).count_nonzero() == 0

    R, A = _rigid_basis(K, M, R)
    r = R.shape[1]
    if n <= r:
        return _rigid_only(K, M, R, A, n, symmetric)
    n_elastic = n - r
    if n_elastic > n_dof - r:
        raise InputError("n", n, f"the model has only {n_dof} DOFs ({r} rigid)")

    dense = n_dof <= _DENSE_LIMIT or n_elastic + 2 >= n_dof - r
    if dense:
        _, X, Y = _elastic_dense(K, M, R, A, n_elastic, symmetric)
        sturm = None
    else:
        _, X, Y, sturm = _elastic_sparse(K, M, R, A, n_elastic, symmetric)

    vectors = np.hstack([R, X])
    left = vectors if symmetric else np.hstack([_left_rigid(K, M, R, A), Y])
    KX, MX = K @ vectors, M @ vectors
    # Two-sided Rayleigh quotients y^T K x / y^T M x of the elastic modes: the inverse
    # formulation (mu = 1/lambda) resolves the low modes best; the quotient, second-order
    # accurate in the vector error, restores full relative accuracy to the highest ones.
    quotient = np.einsum("ij,ij->j", left, KX) / np.einsum("ij,ij->j", left, MX)
    eigenvalues = np.concatenate([np.diag(A), quotient[r:]])
    _check_rigid_round_off(np.diag(A), eigenvalues[r])
    return EigenSolution(
        eigenvalues=eigenvalues,
        vectors=vectors,
        left_vectors=left,
        n_rigid=r,
        rigid_coupling=A,
        residual=_residual(vectors, KX, MX, eigenvalues, A, K, M),
        symmetric=bool(symmetric),
        sturm_count=sturm,
    )


def count_eigenvalues_below(
    stiffness: sparse.sparray, mass: sparse.sparray, shift: float
) -> int:
    """Number of eigenvalues of a symmetric pencil below ``shift`` (Sturm count).

    Factorizes ``K - shift M = L D L^T`` in the given DOF order without pivoting (an
    LU whose ``U`` diagonal is ``D``) and counts negative pivots (Sylvester's law of
    inertia). Banded DOF ordering keeps this cheap.
    """
    A = sparse.csc_array(stiffness - shift * mass)
    for _ in range(3):
        try:
            lu = splinalg.splu(
                A, permc_spec="NATURAL", diag_pivot_thresh=0.0,
                options={"SymmetricMode": True},
            )
        except RuntimeError:
            lu = None
        identity = np.arange(A.shape[0])
        if lu is not None and np.array_equal(lu.perm_r, identity) and np.array_equal(
            lu.perm_c, identity
        ):
            return int(np.count_nonzero(lu.U.diagonal() < 0))
        # A zero pivot forced a row exchange: move the shift off it by a relative
        # 1e-9, far less than any gap the count is meant to resolve.
        shift *= 1 + 1e-9
        A = sparse.csc_array(stiffness - shift * mass)
    raise ModelError(f"Sturm count failed: zero pivots at shift {shift:.6g}")


# --- rigid-body subspace -----------------------------------------------------------


def _rigid_basis(K: sparse.csr_array, M: sparse.csr_array, R: np.ndarray):
    """M-orthonormalize the rigid-body vectors and check that K maps them into M R."""
    r = R.shape[1]
    if r == 0:
        return R, np.zeros((0, 0))
    G = R.T @ (M @ R)
    try:
        chol = linalg.cholesky(G, lower=True)
    except linalg.LinAlgError:
        raise ModelError("a rigid-body motion carries no mass; the model is degenerate") from None
    R = linalg.solve_triangular(chol, R.T, lower=True).T
    KR = K @ R
    A = R.T @ KR
    invariance = np.linalg.norm(KR - M @ (R @ A))
    scale = sparse.linalg.norm(K) * np.linalg.norm(R)
    if invariance > _RIGID_INVARIANCE_TOL * scale:
        raise ModelError(
            "the stiffness resists a rigid-body motion that no support holds "
            f"(|K R - M R A| / (|K| |R|) = {invariance / scale:.2e}); an axial load that "
            "does work on a rigid-body motion (e.g. gravity on a vehicle free to tip) "
            "makes the model unstable: add the missing support"
        )
    return R, A


def _rigid_only(K, M, R, A, n, symmetric):
    # The left vectors need the whole rigid-body subspace (the Jordan pair under a
    # follower thrust couples its members): compute them all, then truncate.
    left = R[:, :n] if symmetric else _left_rigid(K, M, R, A)[:, :n]
    R, A = R[:, :n], A[:n, :n]
    lam = np.diag(A)
    residual = _residual(R, K @ R, M @ R, lam, A, K, M)
    return EigenSolution(lam, R, left, n, A, residual, bool(symmetric), None)


def _left_rigid(K, M, R, A):
    """Left rigid-body vectors L with K^T L = M L A^T and L^T M R = I.

    A is strictly upper triangular up to round-off (translation is null, rotation
    drives translation), so the columns are found from the last to the first, each by
    one solve with the transposed bordered matrix; the round-off diagonal is dropped.
    """
    r = R.shape[1]
    lu = _factor_bordered(K, M, R)
    n_dof = K.shape[0]
    L = np.zeros((n_dof, r))
    for j in range(r - 1, -1, -1):
        rhs = M @ (L[:, j + 1:] @ A[j, j + 1:]) if j + 1 < r else np.zeros(n_dof)
        e = np.zeros(r)
        e[j] = 1.0
        L[:, j] = lu.solve(np.concatenate([rhs, e]), trans="T")[:n_dof]
    return L


# --- elastic modes -----------------------------------------------------------------


def _factor_bordered(K, M, R):
    n_dof, r = R.shape
    MR = M @ R
    B = sparse.block_array(
        [[K, sparse.csr_array(MR)], [sparse.csr_array(MR.T), None]], format="csc"
    ) if r else sparse.csc_array(K)
    try:
        return splinalg.splu(B)
    except RuntimeError as err:
        raise ModelError(
            "the stiffness is singular beyond the declared rigid-body modes: the model "
            "has a mechanism (an unsupported direction, a zero-stiffness connection)"
        ) from err


def _elastic_sparse(K, M, R, A, n_elastic, symmetric):
    n_dof, r = R.shape
    solve = _constrained_solver(K, M, R, symmetric)

    op = splinalg.LinearOperator((n_dof, n_dof), matvec=solve, dtype=float)
    # One mode more than asked: the gap it leaves places the Sturm-check shift. If the
    # last wanted eigenvalue is repeated (identical tanks), ask for more until a gap
    # shows, so that the shift never lands above an eigenvalue not computed.
    k_max = n_dof - r - 2
    k = min(n_elastic + 1, k_max)
    while True:
        lam, Z = _arpack(K, M, op, k, symmetric)
        if not symmetric or k >= k_max or _gap_index(lam, n_elastic) is not None:
            break
        k = min(k + 4, k_max)
    _check_positive(lam[:n_elastic])
    # One inverse-iteration step (x <- lambda (K)^-1 M x) purifies any component in
    # the null space of a singular M and sharpens the converged vectors.
    Z = solve(M @ Z[:, :n_elastic]) * lam[:n_elastic]
    X = _restore_rigid_part(K, R, A, lam[:n_elastic], Z)
    if symmetric:
        Y = X
        sturm = _sturm_check(K, M, lam, n_elastic, r)
    else:
        Y = _left_elastic(K, M, R, lam[:n_elastic])
        sturm = None
    X, Y = _normalize(M, X, Y, symmetric)
    return lam[:n_elastic], X, Y, sturm


def _arpack(K, M, op, k, symmetric):
    """k eigenpairs of largest 1/lambda (lowest lambda), ascending in lambda."""
    try:
        if symmetric:
            lam, Z = splinalg.eigsh(K, k=k, M=M, sigma=0.0, which="LM", OPinv=op)
        else:
            lam, Z = splinalg.eigs(K, k=k, M=M, sigma=0.0, which="LM", OPinv=op)
            _check_real(lam)
            lam, Z = lam.real, Z.real
    except splinalg.ArpackError as err:
        raise ModelError(
            f"the eigen-solver did not converge ({err}); asking for more modes than the "
            "model has with mass, or a badly conditioned model, causes this"
        ) from err
    order = np.argsort(lam)
    return lam[order], Z[:, order]


def _gap_index(lam: np.ndarray, n_elastic: int) -> int | None:
    """First computed eigenvalue clearly above the last wanted one (relative 1e-8: a
    repeated eigenvalue agrees to round-off, a distinct one differs by far more)."""
    above = np.flatnonzero(lam[n_elastic:] > lam[n_elastic - 1] * (1 + 1e-8))
    return int(above[0]) + n_elastic if above.size else None


def _constrained_solver(K, M, R, symmetric):
    """``solve(b)``: x with K x + M R mu = b and R^T M x = 0 (b of shape (n,) or (n, k)).

    For a symmetric, positive (semi-)definite, narrow-band stiffness -- every stick model
    -- this is a banded Cholesky (LAPACK pbtrf/pbtrs, about 6x faster per solve than
    SuperLU on a bandwidth-4 beam). A free structure's singular K is handled without the
    bordered matrix: with R M-orthonormal and K R = 0, mu = R^T b makes the load
    self-equilibrated; it is solved with r temporarily fixed DOFs (chosen by pivoted QR
    so that R restricted to them is well conditioned; the fixed DOFs carry no reaction
    under a self-equilibrated load) and the rigid part is projected out. Otherwise the
    bordered matrix is factorized by SuperLU.
    """
    n_dof, r = R.shape
    banded = banded_cholesky(K, R) if symmetric else None
    if banded is None:
        lu = _factor_bordered(K, M, R)

        def bordered(b: np.ndarray) -> np.ndarray:
            pad = np.zeros((r, *b.shape[1:]))
            return lu.solve(np.concatenate([b, pad]))[:n_dof]

        return bordered
    if r == 0:
        return banded
    MR = M @ R

    def projected(b: np.ndarray) -> np.ndarray:
        y = banded(b - MR @ (R.T @ b))
        return y - R @ (MR.T @ y)

    return projected


def _left_elastic(K, M, R, lam):
    """Left eigenvectors for known eigenvalues by shifted inverse iteration on the
    transposed bordered problem (the constraint R^T M y = 0 holds for every elastic left
    vector by biorthogonality with the rigid-body modes). With the shift equal to the
    eigenvalue to round-off, two steps from a random start converge."""
    n_dof, r = R.shape
    rng = np.random.default_rng(0)
    Y = np.empty((n_dof, len(lam)))
    for i, li in enumerate(lam):
        lu = _factor_bordered(K - li * M, M, R)
        y = rng.standard_normal(n_dof)
        for _ in range(2):
            y = lu.solve(np.concatenate([M @ y, np.zeros(r)]), trans="T")[:n_dof]
            y /= np.linalg.norm(y)
        Y[:, i] = y
    return Y


def _elastic_dense(K, M, R, A, n_elastic, symmetric):
    """All-modes dense solve on the constraint subspace (small models)."""
    n_dof, r = R.shape
    Kd, Md = K.toarray(), M.toarray()
    # Orthonormal basis Z of the constraint R^T M x = 0.
    Q, _ = np.linalg.qr(M @ R, mode="complete") if r else (np.eye(n_dof), None)
    Z = Q[:, r:]
    Kc, Mc = Z.T @ Kd @ Z, Z.T @ Md @ Z
    mass_definite = _is_positive_definite(0.5 * (Mc + Mc.T))
    if symmetric:
        lam, V = _dense_symmetric(0.5 * (Kc + Kc.T), 0.5 * (Mc + Mc.T), mass_definite)
        W = V
    else:
        mu, W, V = linalg.eig(Mc, Kc, left=True, right=True)
        order = np.argsort(np.abs(mu))[::-1]
        mu, W, V = mu[order], W[:, order], V[:, order]
        n_finite = len(mu) if mass_definite else _finite_count(np.abs(mu))
        mu, W, V = mu[:n_finite], W[:, :n_finite], V[:, :n_finite]
        _check_real(1.0 / mu)
        lam, W, V = 1.0 / mu.real, W.real, V.real
    if n_elastic > len(lam):
        raise InputError("n", n_elastic + r, f"the model has only {len(lam) + r} modes with mass")
    lam, V, W = lam[:n_elastic], V[:, :n_elastic], W[:, :n_elastic]
    _check_positive(lam)
    X = Z @ V
    if symmetric:
        Y = X
    else:
        Y = Z @ W
        X = _restore_rigid_part(K, R, A, lam, X)
    X, Y = _normalize(M, X, Y, symmetric)
    return lam, X, Y


def _dense_symmetric(Kc, Mc, mass_definite):
    """Eigenpairs ascending. The inverse pencil (Mc, Kc), mu = 1/lambda, resolves the low
    modes to full relative accuracy and tolerates a singular M; the standard pencil
    (Kc, Mc) resolves the high ones. With M definite both are solved and joined at the
    geometric middle of the spectrum, so every mode keeps an error of at most ~eps times
    the square root of the spectral spread instead of eps times the whole spread."""
    if not _is_positive_definite(Kc):
        n_neg = int(np.sum(np.linalg.eigvalsh(Kc) < 0))
        raise ModelError(_negative_message(n_neg))
    mu, V = linalg.eigh(Mc, Kc)
    mu, V = mu[::-1], V[:, ::-1]
    if mass_definite:
        try:
            lam_std, W = linalg.eigh(Kc, Mc)
        except linalg.LinAlgError:  # M definite only to round-off
            mass_definite = False
    if not mass_definite:
        n_finite = _finite_count(mu)
        return 1.0 / mu[:n_finite], V[:, :n_finite]
    # Each pencil is trusted only at its own end of the spectrum: the low end from the
    # inverse one, the high end from the standard one (its low eigenvalues can even
    # come out negative when M is badly conditioned).
    split = np.sqrt(lam_std[-1] / mu[0])
    n_low = int(np.count_nonzero(mu * split >= 1.0))
    lam = np.concatenate([1.0 / mu[:n_low], lam_std[n_low:]])
    return lam, np.hstack([V[:, :n_low], W[:, n_low:]])


def _finite_count(mu_abs_desc: np.ndarray) -> int:
    """Eigenvalues of a pencil with singular M that are finite: mu = 1/lambda above
    round-off (n eps mu_max); the rest are the infinite eigenvalues of massless DOFs."""
    return int(np.sum(mu_abs_desc > mu_abs_desc[0] * len(mu_abs_desc) * np.finfo(float).eps))


def _is_positive_definite(a: np.ndarray) -> bool:
    try:
        linalg.cholesky(a)
    except linalg.LinAlgError:
        return False
    return True


def _restore_rigid_part(K, R, A, lam, Z):
    """Turn constrained solutions z (K z = lambda M z + M R c) into true eigenvectors
    x = z + R a with a = (lambda I - A)^-1 c; a = 0 when K is symmetric (c = 0)."""
    r = R.shape[1]
    if r == 0:
        return Z
    C = R.T @ (K @ Z)
    a = np.column_stack(
        [np.linalg.solve(lam[i] * np.eye(r) - A, C[:, i]) for i in range(Z.shape[1])]
    )
    return Z + R @ a


def _normalize(M, X, Y, symmetric):
    """Mass-normalize right vectors (x^T M x = 1, largest entry positive) and scale the
    left ones for y^T M x = 1."""
    big = np.argmax(np.abs(X), axis=0)
    X = X * np.sign(X[big, np.arange(X.shape[1])])
    X = X / np.sqrt(np.einsum("ij,ij->j", X, M @ X))
    if symmetric:
        return X, X
    Y = Y / np.einsum("ij,ij->j", Y, M @ X)
    return X, Y


def _sturm_check(K, M, lam, n_elastic, r):
    """Count eigenvalues below a shift in the first gap after the last returned mode;
    it must equal the rigid-body modes plus the eigenvalues computed below the shift."""
    j = _gap_index(lam, n_elastic)
    if j is None:  # every DOF was asked for: no gap beyond the spectrum's end
        shift = lam[-1] * 1.5
    else:
        shift = 0.5 * (lam[j - 1] + lam[j])
    expected = r + int(np.count_nonzero(lam < shift))
    count = count_eigenvalues_below(K, M, shift)
    if count != expected:
        raise ModelError(
            f"Sturm check failed: {count} eigenvalues lie below {shift:.6g} but the solver "
            f"found {expected}; modes were missed (or the axial load is past buckling)"
        )
    return count


def _check_rigid_round_off(rigid: np.ndarray, first_elastic: float) -> None:
    """The rigid-body Rayleigh quotients measure the absolute round-off of the low
    eigenvalues (1e-13 to 1e-9 of the first elastic one on sound models). Above 1e-4 the
    stiffness is so ill-conditioned that the lowest elastic mode is no longer good to
    1e-4: refuse, rather than return modes that may be wrong."""
    if rigid.size and np.max(np.abs(rigid)) > _RIGID_ROUND_OFF * first_elastic:
        raise ModelError(
            f"rigid-body eigenvalues {np.abs(rigid).max():.3g} are not round-off against "
            f"the first elastic one {first_elastic:.6g}: the stiffness is too "
            "ill-conditioned for double precision (a sliver element between nearly "
            "coincident stations, or an extreme stiffness contrast); move or merge them"
        )


def _check_real(lam: np.ndarray) -> None:
    # LAPACK/ARPACK return real eigenvalues with an imaginary part of exactly zero.
    if np.any(np.imag(lam) != 0):
        worst = lam[np.argmax(np.abs(np.imag(lam)))]
        raise ModelError(
            f"complex eigenvalue {worst:.6g}: the non-conservative (follower) load is "
            "at or past flutter; no real modes exist"
        )


def _check_positive(lam: np.ndarray) -> None:
    n_neg = int(np.count_nonzero(lam <= 0))
    if n_neg:
        raise ModelError(_negative_message(n_neg))


def _negative_message(n_neg: int) -> str:
    return (
        f"{n_neg} elastic eigenvalue(s) <= 0: the stiffness is not positive definite on "
        "the elastic modes -- an axial load past buckling, a mechanism, or round-off in "
        "an ill-conditioned model (sliver elements); no stable modes exist"
    )


def _residual(X, KX, MX, lam, A, K, M):
    """Backward errors |K x - lambda M x| / ((|K| + |lambda| |M|) |x|) (Frobenius norms)
    from the products K X, M X; for the rigid-body columns (the first r) the target is
    the coupling M R A instead of lambda M x. Round-off level is ~1e-15 to 1e-12."""
    r = A.shape[0]
    target = MX * lam
    target[:, :r] = MX[:, :r] @ A
    num = np.linalg.norm(KX - target, axis=0)
    scale = sparse.linalg.norm(K) + np.abs(lam) * sparse.linalg.norm(M)
    return num / (scale * np.linalg.norm(X, axis=0))


def _check_inputs(K, M, n):
    if K.shape != M.shape or K.shape[0] != K.shape[1]:
        raise InputError("mass", M.shape, f"must be square and match stiffness {K.shape}")
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise InputError("n", n, "must be an integer >= 1")
    for name, mat in (("stiffness", K), ("mass", M)):
        if not np.all(np.isfinite(mat.data)):
            raise InputError(name, "non-finite entries", "must be finite")

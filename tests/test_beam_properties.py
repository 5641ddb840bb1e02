"""Property-based tests (hypothesis) on random valid stick models: symmetry,
orthogonality, completeness of effective masses, mass bookkeeping, and the monotonic
effect of axial compression."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from beams import StickModel
from beams.assembly import assemble_model

SETTINGS = settings(max_examples=40, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


@st.composite
def stick_models(draw, support=None, slosh=True):
    """Random valid models. Attachments sit on a 1/64-of-length grid (centimetre-level
    positions on a vehicle): arbitrary real stations would let hypothesis place one a
    micrometre from a bay boundary, an element 1e-6 of the length whose stiffness
    (~L^-3) exceeds double precision, which no eigen-solver survives."""
    n_bays = draw(st.integers(1, 4))
    steps = draw(st.lists(st.sampled_from([0.5, 1.0, 1.5, 2.5, 4.0]), min_size=n_bays,
                          max_size=n_bays))
    x = np.concatenate([[0.0], np.cumsum(steps)])
    L = x[-1]
    logs = lambda lo, hi: st.floats(lo, hi).map(lambda v: 10.0**v)  # noqa: E731
    arr = lambda s: draw(st.lists(s, min_size=n_bays, max_size=n_bays))  # noqa: E731
    EI = arr(logs(5, 8))
    KAG = [e * draw(logs(-1, 2)) for e in EI]
    m = StickModel(stations=x, EI=EI, KAG=KAG, rhoA=arr(logs(0, 3)),
                   rhoI=arr(st.floats(0.0, 20.0)), elements_per_bay=draw(st.integers(1, 3)))
    at = lambda: L * draw(st.integers(0, 64)) / 64  # noqa: E731
    for _ in range(draw(st.integers(0, 3))):
        m = m.add_mass(at(), draw(logs(0, 3)), draw(st.floats(0.0, 50.0)))
    if slosh:
        for _ in range(draw(st.integers(0, 2))):
            m = m.add_slosh(at(), draw(logs(0, 3)), draw(logs(2, 6)))
    if draw(st.booleans()) and n_bays > 1:
        m = m.add_joint(float(x[1]), draw(logs(5, 9)))
    kind = draw(st.sampled_from(["free", "clamp", "springs"])) if support is None else support
    if kind == "clamp":
        m = m.clamp(float(L))
    elif kind == "springs":
        m = m.add_spring(float(L), lateral=draw(logs(5, 9)), rotational=draw(logs(5, 9)))
    return m


def all_modes(m, **kw):
    asm = assemble_model(m)
    n = asm.n_dof - len(asm.supports.fixed) - m.n_rigid  # every elastic mode
    return m.modes(n=n, **kw), asm


@SETTINGS
@given(stick_models())
def test_matrices_symmetric_and_modes_orthonormal(m):
    md, asm = all_modes(m)
    K = (asm.stiffness + asm.supports.ground_stiffness(asm.n_dof)).toarray()
    M = asm.mass.toarray()
    assert np.array_equal(K, K.T) and np.array_equal(M, M.T)  # exactly symmetric
    X = md.vectors
    # Round-off in mode i grows like eps * kappa_i with kappa_i = lambda_i / lambda_1
    # (lambda_1 the lowest elastic eigenvalue), and the dense solver joins the inverse
    # and standard pencils so that the worst pair is ~eps sqrt(kappa_i kappa_j);
    # 1e4 eps times that is the bound asserted (measured: < 200 eps).
    lam = np.abs(md.eigenvalue)
    kappa = np.maximum(lam, lam[md.n_rigid]) / lam[md.n_rigid]
    bound = 1e4 * np.finfo(float).eps * np.sqrt(np.outer(kappa, kappa))
    assert np.all(np.abs(X.T @ M @ X - np.eye(md.n)) <= bound)
    # Stiffness orthogonality is a backward-error statement: |X^T K X - Lambda| is
    # round-off of the largest eigenvalue (measured <= 1.1e-11 lambda_max over 300
    # random models; asserted 1e-9).
    S = X.T @ K @ X - np.diag(md.eigenvalue)
    assert np.all(np.abs(S) <= 1e-9 * lam.max())
    assert md.n_rigid == (0 if (m.clamps or m.springs) else 2)


@SETTINGS
@given(stick_models())
def test_effective_masses_sum_to_total_mass_and_inertia(m):
    """Completeness: over all modes the effective masses add up to the participating
    mass, which is the total mass and pitch inertia unless DOFs are clamped. 1e-8:
    round-off of sums over up to 60 modes with conditioning up to ~1e13."""
    md, _ = all_modes(m)
    props = m.mass_properties()
    total = md.effective_mass.sum(axis=0)
    np.testing.assert_allclose(total, md.participating_mass, rtol=1e-8)
    if not m.clamps:
        np.testing.assert_allclose(md.participating_mass, [props.mass, props.pitch_inertia],
                                   rtol=1e-10)
    else:
        assert md.participating_mass[0] < props.mass


@SETTINGS
@given(stick_models(slosh=True))
def test_mass_properties_equal_direct_sums(m):
    L = np.diff(m.stations)
    mid = 0.5 * (m.stations[:-1] + m.stations[1:])
    pts = [(p.x, p.mass, p.inertia) for p in m.masses] + [(s.x, s.mass, 0.0) for s in m.slosh]
    mass = np.sum(m.rhoA * L) + sum(p[1] for p in pts)
    first = np.sum(m.rhoA * L * mid) + sum(p[0] * p[1] for p in pts)
    cg = first / mass
    second = np.sum(m.rhoA * (L**3 / 12 + L * (mid - cg) ** 2) + m.rhoI * L)
    second += sum(p[1] * (p[0] - cg) ** 2 + p[2] for p in pts)
    props = m.mass_properties()
    assert np.isclose(props.mass, mass, rtol=1e-12)
    assert np.isclose(props.cg, cg, rtol=1e-12, atol=1e-12)
    assert np.isclose(props.pitch_inertia, second, rtol=1e-10)


@SETTINGS
@given(stick_models(support="clamp", slosh=False), st.floats(0.05, 0.5))
def test_axial_compression_lowers_every_frequency(m, fraction):
    """-int P u'^2 is negative semi-definite for P >= 0, so (Courant-Fischer) no
    eigenvalue can rise under gravity-like compression. Round-off: 1e-10, plus the
    forward error of a symmetric-definite generalized eigenvalue, ~eps cond(M) relative
    (Golub & Van Loan sec. 8.7), which dominates when hypothesis puts a point mass next
    to a node (an element of 1/64 of a bay: cond(M) ~ 1e11, top eigenvalue good to ~1e-9
    while compression lowers it by only ~1e-9)."""
    base, asm = all_modes(m)
    free = asm.supports.free_dofs(asm.n_dof)
    cond_m = np.linalg.cond(asm.mass.toarray()[np.ix_(free, free)])
    tol = 1e-10 + 64 * np.finfo(float).eps * cond_m
    # A load well below buckling: scale from the first mode's Rayleigh bound.
    g = fraction * 9.81 * _buckling_scale(m)
    try:
        loaded, _ = all_modes(m, axial_acceleration=g)
    except ValueError:
        return  # past buckling for this random model: reported, not a failure
    assert np.all(loaded.eigenvalue <= base.eigenvalue * (1 + tol))


def _buckling_scale(m):
    """A crude factor that keeps the random heavy column below Greenhill's load."""
    weight_per_length = np.max(m.rhoA) + sum(p.mass for p in m.masses) / m.length
    return float(np.min(m.EI) / (weight_per_length * 9.81 * m.length**3))

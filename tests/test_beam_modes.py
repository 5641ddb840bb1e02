"""Modes of stick models against closed forms and lumped models."""

import numpy as np
import pytest
from scipy import linalg

from beams import StickModel
from beams.assembly import assemble_model
from beams.axial import axial_state
from fem import InputError, ModelError, eigensolve, surviving_rigid_modes

# Euler-Bernoulli roots beta_n L.
CANTILEVER = np.array([1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349])
FREE_FREE = np.array([4.7300407449, 7.8532046241, 10.9956078380, 14.1371654913])


def eb_omega(beta_l, EI, rhoA, L):
    return beta_l**2 * np.sqrt(EI / (rhoA * L**4))


@pytest.mark.parametrize("bc", ["cantilever", "free-free"])
def test_euler_bernoulli_limit_converges_at_fourth_order(bc):
    """KAG = inf, rhoI = 0 against the classical roots; consistent-mass cubic elements
    converge at O(h^4) in frequency: fitted slope within (3.7, 4.3)."""
    EI, rhoA, L = 3e8, 120.0, 25.0
    roots = CANTILEVER if bc == "cantilever" else FREE_FREE
    errs = []
    ns = (8, 16, 32)
    for n in ns:
        m = StickModel.uniform(length=L, n_elements=n, EI=EI, KAG=np.inf, rhoA=rhoA)
        if bc == "cantilever":
            m = m.clamp(0.0)
        md = m.modes(n=4 + md_rigid(m))
        w = md.omega[md.n_rigid:]
        errs.append(abs(w[2] / eb_omega(roots[2], EI, rhoA, L) - 1))
    slope = np.polyfit(np.log(ns), np.log(errs), 1)[0]
    assert -4.3 < slope < -3.7, slope


def md_rigid(m):
    return 2 if not (m.clamps or m.springs) else 0


def test_attachment_gets_its_own_node_exactly():
    m = StickModel.uniform(length=10.0, n_elements=3, EI=1e8, KAG=1e8, rhoA=10.0)
    m = m.add_mass(x=np.pi, mass=5.0).add_slosh(x=7.123456789, mass=3.0, stiffness=50.0)
    md = m.modes(n=3)
    assert np.pi in md.x and 7.123456789 in md.x
    assert md.slosh_x[0] == 7.123456789


def test_rigid_vehicle_with_one_slosh_mass_closed_form():
    """Stiff beam + slosh mass m, spring k at distance l from the body CG. In the rigid
    limit the only flexible mode has omega^2 = k (1/m + 1/M + l^2/I) (rank-one stiffness
    k e e^T, eigenvalue k e^T M^-1 e). Beam flexibility perturbs it by c/EI: the error
    must fall tenfold for a tenfold EI, and the Richardson limit must match the closed
    form to 1e-8 (the O(1/EI^2) remainder is ~1e-9; round-off ~1e-10 at these EI)."""
    L, rhoA = 10.0, 100.0
    ms, ks, xs = 500.0, 2.0e4, 3.0
    Mb, Ib, l = rhoA * L, rhoA * L**3 / 12, xs - L / 2
    exact = ks * (1 / ms + 1 / Mb + l**2 / Ib)
    lam = []
    for EI in (1e9, 1e10):
        m = StickModel.uniform(length=L, n_elements=8, EI=EI, KAG=EI, rhoA=rhoA)
        md = m.add_slosh(x=xs, mass=ms, stiffness=ks).modes(n=4)
        assert md.kind[:3] == ("rigid", "rigid", "slosh")
        assert md.slosh_energy[2] > 0.999
        lam.append(md.eigenvalue[2])
    ratio = (lam[0] - exact) / (lam[1] - exact)
    assert 9.5 < ratio < 10.5, ratio
    richardson = (10 * lam[1] - lam[0]) / 9
    assert richardson == pytest.approx(exact, rel=1e-8)


def test_two_bodies_joined_by_rotational_spring_closed_form():
    """Nike-Tomahawk-like: two stiff bodies, rotational joint k. Lumped 3-DOF model
    (hinge translation, two rotations); K = k e e^T is rank one, so
    omega^2 = k e^T M^-1 e exactly. Joint compliance dominates the beam's by 1e7."""
    L, xj, rhoA, k = 10.0, 4.0, 100.0, 3.4e5
    m = StickModel.uniform(length=L, n_elements=20, EI=1e13, KAG=1e13, rhoA=rhoA)
    md = m.add_joint(x=xj, stiffness=k).modes(n=3)
    m1, c1, m2, c2 = rhoA * xj, xj / 2, rhoA * (L - xj), (L - xj) / 2
    J1, J2 = m1 * xj**2 / 12, m2 * (L - xj) ** 2 / 12
    M = np.array([[m1 + m2, -m1 * c1, m2 * c2],
                  [-m1 * c1, m1 * c1**2 + J1, 0.0],
                  [m2 * c2, 0.0, m2 * c2**2 + J2]])
    e = np.array([0.0, -1.0, 1.0])
    assert md.eigenvalue[2] == pytest.approx(k * e @ np.linalg.solve(M, e), rel=1e-6)


def test_massless_bays_with_point_masses_match_lumped_flexibility():
    """Two point masses without rotary inertia on a near-massless cantilever: the FE
    modes must match the 2-DOF lumped model built from the Timoshenko flexibility
    (bending + shear). The bays' own mass (1e-9 of the point masses) perturbs the
    frequencies by ~1e-9."""
    L, EI, KAG = 6.0, 4e7, 2e7
    m1, m2 = 200.0, 120.0
    m = (StickModel.uniform(length=L, n_elements=12, EI=EI, KAG=KAG, rhoA=1e-7, rhoI=0.0)
         .clamp(0.0).add_mass(L / 2, m1).add_mass(L, m2))
    md = m.modes(n=2)

    def flex(a, b):  # deflection at a from a unit load at b (cantilever, Timoshenko)
        lo, hi = min(a, b), max(a, b)
        return lo**2 * (3 * hi - lo) / (6 * EI) + lo / KAG

    F = np.array([[flex(L / 2, L / 2), flex(L / 2, L)], [flex(L, L / 2), flex(L, L)]])
    lam = np.sort(1.0 / linalg.eigvals(F @ np.diag([m1, m2])).real)
    np.testing.assert_allclose(md.eigenvalue, lam, rtol=1e-7)


def test_free_vehicle_follower_thrust_keeps_rigid_modes_at_zero():
    """Free uniform beam, follower thrust at the aft end: the two rigid-body modes stay at
    zero (round-off), the left/right vectors are biorthonormal, and the symmetric
    approximation (no follower term) shows a spurious pitch divergence instead."""
    L, EI, rhoA = 20.0, 1e8, 100.0
    T = 40 * EI / L**2
    a = T / (rhoA * L)
    m = StickModel.uniform(length=L, n_elements=60, EI=EI, KAG=np.inf, rhoA=rhoA)
    md = m.modes(n=3, axial_acceleration=a, thrust_station=L)  # 3 elastic + 2 rigid
    assert md.follower and md.n_rigid == 2 and md.n == 5
    w1 = md.eigenvalue[2]
    assert np.all(np.abs(md.eigenvalue[:2]) < 1e-10 * w1)
    np.testing.assert_allclose(md.left_vectors.T @ _mass(m) @ md.vectors, np.eye(5), atol=1e-8)

    asm = assemble_model(m, (L,))
    sym = axial_state(asm, m.rhoA[asm.mesh.bay], a, L, follower=False)
    with pytest.raises(ModelError):  # rotation is no longer a zero-energy motion
        eigensolve(asm.stiffness + sym.stiffness, asm.mass, 5,
                   rigid=surviving_rigid_modes(asm.rigid_body, asm.supports))
    # With translation as the only rigid mode the symmetric problem has a negative
    # eigenvalue (divergence), which the solver reports as an instability.
    with pytest.raises(ModelError, match="buckling|Sturm"):
        eigensolve(asm.stiffness + sym.stiffness, asm.mass, 5, rigid=asm.rigid_body[:, :1])


def _mass(m):
    return assemble_model(m, (m.stations[-1],)).mass


def test_heavy_column_frequency_falls_to_zero_at_greenhill_load():
    """Standing cantilever under its own weight (EB): frequency drops toward zero as the
    weight approaches Greenhill's 7.837 EI/L^3 per length, and past it the solver raises.
    omega^2 is close to linear in g near the critical load."""
    L, EI, rhoA = 20.0, 1e8, 100.0
    g_cr = 7.8373 * EI / (rhoA * L**3)
    m = StickModel.uniform(length=L, n_elements=60, EI=EI, KAG=np.inf, rhoA=rhoA).clamp(L)
    w0 = m.modes(n=1).eigenvalue[0]
    w_half = m.modes(n=1, axial_acceleration=0.5 * g_cr).eigenvalue[0]
    w_99 = m.modes(n=1, axial_acceleration=0.99 * g_cr).eigenvalue[0]
    assert w0 == pytest.approx(eb_omega(CANTILEVER[0], EI, rhoA, L) ** 2, rel=1e-8)
    assert 0 < w_99 < 0.03 * w0 and w_half < w0
    with pytest.raises(ModelError, match="buckling"):
        m.modes(n=1, axial_acceleration=1.01 * g_cr)


def test_axial_load_bookkeeping_includes_point_and_slosh_masses():
    """P at the aft end equals a times the whole mass; on a free vehicle P vanishes at
    both ends (thrust balances inertia)."""
    L = 10.0
    m = (StickModel.uniform(length=L, n_elements=10, EI=1e9, KAG=1e9, rhoA=50.0)
         .add_mass(2.0, 300.0).add_slosh(6.5, 200.0, 1e4))
    asm = assemble_model(m, (9.0,))
    a = 12.0
    supported = axial_state(asm, m.rhoA[asm.mesh.bay], a, L, follower=False)
    assert supported.compression[-1, 1] == pytest.approx(a * (500.0 + 300 + 200), rel=1e-12)
    free = axial_state(asm, m.rhoA[asm.mesh.bay], a, 9.0, follower=True)
    assert free.compression[0, 0] == 0.0
    assert abs(free.compression[-1, 1]) < 1e-9 * free.reaction
    i = int(np.searchsorted(asm.mesh.x, 9.0))  # element starting at the gimbal
    jump = free.compression[i - 1, 1] - free.compression[i, 0]
    assert jump == pytest.approx(free.reaction, rel=1e-12)


def test_generalized_mass_and_normalizations():
    m = StickModel.uniform(length=12.0, n_elements=24, EI=5e8, KAG=2e8, rhoA=80.0, rhoI=20.0)
    md = m.modes(n=5)
    np.testing.assert_allclose(md.generalized_mass, 1.0, rtol=1e-12)
    tip = md.normalized("tip")
    np.testing.assert_allclose(tip.deflection[0], 1.0, rtol=1e-12)
    # M_n scales as 1 / u_tip^2 of the mass-normalized shape.
    np.testing.assert_allclose(tip.generalized_mass, 1 / md.deflection[0] ** 2, rtol=1e-12)
    back = tip.normalized("mass")  # keeps the tip-positive sign
    sign = np.sign(md.deflection[0])
    np.testing.assert_allclose(back.deflection * sign, md.deflection, rtol=1e-10, atol=1e-14)
    with pytest.raises(InputError, match="to ="):
        md.normalized("unit")


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(stations=[0.0, 2.0, 1.0]), "unsorted"),
        (dict(stations=[0.0, 1.0, 1.0]), "duplicate"),
        (dict(EI=[1.0, -1.0]), r"EI\[1\]"),
        (dict(EI=[1.0, np.inf]), r"EI\[1\]"),
        (dict(KAG=[0.0, 1.0]), r"KAG\[0\]"),
        (dict(rhoA=[1.0, 0.0]), r"rhoA\[1\]"),
        (dict(rhoI=[-1.0, 0.0]), r"rhoI\[0\]"),
        (dict(rhoA=[1.0, np.nan]), r"rhoA\[1\]"),
        (dict(EI=[1.0, 2.0, 3.0]), "one value per bay"),
        (dict(stations=[0.0, np.nan, 2.0]), r"stations\[1\]"),
    ],
)
def test_bad_station_tables(kwargs, match):
    base = dict(stations=[0.0, 1.0, 2.0], EI=[1.0, 1.0], KAG=[1.0, 1.0], rhoA=[1.0, 1.0],
                rhoI=[0.0, 0.0])
    base.update(kwargs)
    with pytest.raises(InputError, match=match):
        StickModel(**base)


def test_bad_attachments_and_conditions():
    m = StickModel.uniform(length=5.0, n_elements=5, EI=1e6, KAG=1e6, rhoA=1.0)
    with pytest.raises(InputError, match="PointMass x"):
        m.add_mass(x=6.0, mass=1.0)
    with pytest.raises(InputError, match="mass"):
        m.add_mass(x=1.0, mass=-1.0)
    with pytest.raises(InputError, match="stiffness"):
        m.add_slosh(x=1.0, mass=1.0, stiffness=0.0)
    with pytest.raises(InputError, match="joint"):
        m.add_joint(x=0.0, stiffness=1.0)
    with pytest.raises(InputError, match="spring"):
        m.add_spring(x=1.0)
    with pytest.raises(InputError, match="n ="):
        m.modes(n=-1)
    with pytest.raises(InputError, match="thrust_station"):
        m.modes(n=3, axial_acceleration=10.0)  # free vehicle: where does the thrust act?
    with pytest.raises(InputError, match="axial_acceleration"):
        m.modes(n=3, axial_acceleration=np.inf)
    with pytest.raises(ModelError, match="tips over"):
        m.add_spring(x=5.0, lateral=1e6).modes(n=3, axial_acceleration=9.81)


def test_modal_moments_converge_to_the_exact_cantilever_mode():
    """Euler-Bernoulli cantilever, mode 2: the modal bending moment recovered from element
    forces (elastic + element inertia) must converge to EI phi'' of the exact
    mass-normalized mode, be continuous across nodes, and vanish (with the shear) at
    the free end. Measured: 1e-5, 7e-7, 4e-8 of the peak at 16, 32, 64 elements, an
    O(h^4) rate; asserted: < 1e-6 at 64 and a fitted rate > 3.5."""
    EI, rhoA, L = 3e8, 120.0, 25.0
    b = CANTILEVER[1] / L
    sigma = (np.cosh(b * L) + np.cos(b * L)) / (np.sinh(b * L) + np.sin(b * L))
    # Clamped at station 0: phi(x) = cosh - cos - sigma (sinh - sin), whose integral of
    # phi^2 over the span is exactly L, so the mass-normalized mode is phi / sqrt(rhoA L).
    phi_L = np.cosh(b * L) - np.cos(b * L) - sigma * (np.sinh(b * L) - np.sin(b * L))
    c = 1 / np.sqrt(rhoA * L)
    errors = []
    for n in (16, 32, 64):
        m = StickModel.uniform(length=L, n_elements=n, EI=EI, KAG=np.inf, rhoA=rhoA).clamp(0.0)
        md = m.modes(n=3)
        x = md.element_x[:, 0]
        curv = b**2 * (np.cosh(b * x) + np.cos(b * x) - sigma * (np.sinh(b * x) + np.sin(b * x)))
        exact = EI * c * curv * np.sign(md.deflection[-1, 1] * phi_L)
        errors.append(np.abs(md.moment[:, 0, 1] - exact).max() / np.abs(exact).max())
        assert abs(md.moment[-1, 1, 1]) < 1e-9 * np.abs(exact).max()  # free end
        assert abs(md.shear[-1, 1, 1]) < 1e-9 * np.abs(exact).max() / L
        # Continuity at interior nodes (no lumped items): aft end of e = fwd end of e+1.
        np.testing.assert_allclose(md.moment[:-1, 1, 1], md.moment[1:, 0, 1],
                                   atol=1e-9 * np.abs(exact).max())
    rate = np.log2(errors[0] / errors[-1]) / 2
    assert errors[-1] < 1e-6
    assert rate > 3.5, rate


def test_modal_moment_jumps_by_the_point_inertia_couple():
    """Free body of a node carrying a point mass m with pitch inertia J: in mode
    (u, psi, lambda) the section loads just aft and just forward of it differ by the
    node's inertia, V+ - V- = m u'' = -lambda m u and M+ - M- = J psi'' = -lambda J psi
    (convention of beams.conventions). Round-off only."""
    m = (StickModel.uniform(length=10.0, n_elements=10, EI=1e8, KAG=5e7, rhoA=50.0)
         .clamp(0.0).add_mass(x=5.0, mass=300.0, inertia=80.0))
    md = m.modes(n=2)
    node = int(np.flatnonzero(md.x == 5.0)[0])
    e = node - 1  # element ending at the mass
    lam, psi, u = md.eigenvalue[1], md.rotation[node, 1], md.deflection[node, 1]
    # Free body of the node: M_aft - M_fwd is the couple of the node's inertia.
    dM = md.moment[e + 1, 0, 1] - md.moment[e, 1, 1]
    dV = md.shear[e + 1, 0, 1] - md.shear[e, 1, 1]
    assert dM == pytest.approx(-lam * 80.0 * psi, rel=1e-8)
    assert dV == pytest.approx(-lam * 300.0 * u, rel=1e-8)


def test_repeated_slosh_eigenvalue_passes_the_sturm_check():
    """Four identical slosh masses at one station give a triple eigenvalue: the Sturm
    check must place its shift in a real gap (review finding), for any n."""
    m = StickModel.uniform(length=20.0, n_elements=300, EI=2e9, KAG=4e8, rhoA=300.0)
    for _ in range(4):
        m = m.add_slosh(8.0, 400.0, 2e4)
    for n in (3, 4, 5, 6):
        md = m.modes(n=n)
        assert md.sturm_count >= n
    assert md.eigenvalue[2] == pytest.approx(md.eigenvalue[4], rel=1e-8)  # triple root


def test_small_request_under_follower_thrust_keeps_biorthogonality():
    """No, one or two elastic modes with a follower thrust (the rigid pair added): the
    left vectors still satisfy Y^T M X = I."""
    m = StickModel.uniform(length=20.0, n_elements=40, EI=1e8, KAG=np.inf, rhoA=100.0)
    for n in (0, 1, 2):  # 0: the rigid pair alone
        md = m.modes(n=n, axial_acceleration=30.0, thrust_station=18.0)
        assert md.n == n + 2
        M = assemble_model(m, (18.0,)).mass
        np.testing.assert_allclose(md.left_vectors.T @ M @ md.vectors, np.eye(md.n),
                                   atol=1e-10)
    np.testing.assert_allclose(md.effective_mass[0, 0], 2000.0, rtol=1e-10)


def test_sliver_element_is_refused_not_silently_wrong():
    """Two exact stations 1e-6 m apart without shear make a stiffness too ill-conditioned
    for double precision: the solver must refuse (rigid-body canary), not return wrong
    low modes."""
    x = np.array([0.0, 8.0, 8.000001, 20.0])
    m = StickModel(stations=x, EI=2e9, KAG=np.inf, rhoA=300.0, rhoI=0.0, elements_per_bay=20)
    with pytest.raises(ModelError, match="ill-conditioned"):
        m.modes(n=6)


def test_attachment_near_a_subdivision_point_moves_the_subdivision():
    """An attachment 0.1 mm from a subdivision point must not create a sliver element:
    the free subdivision point is dropped, and the frequencies equal those with the
    attachment on the node (to the physical effect of a 0.1 mm shift, ~1e-6)."""
    base = StickModel.uniform(length=20.0, n_elements=100, EI=2e9, KAG=np.inf, rhoA=300.0)
    on = base.add_mass(8.0, 500.0, 10.0).modes(n=6)
    off = base.add_mass(8.0001, 500.0, 10.0).modes(n=6)
    assert np.min(np.diff(off.x)) > 0.2 * 20.0 / 100
    np.testing.assert_allclose(off.frequency[2:], on.frequency[2:], rtol=1e-5)


def test_negative_acceleration_on_a_free_vehicle_is_refused():
    m = StickModel.uniform(length=10.0, n_elements=10, EI=1e8, KAG=1e8, rhoA=10.0)
    with pytest.raises(InputError, match="axial_acceleration"):
        m.modes(n=4, axial_acceleration=-5.0, thrust_station=10.0)


def test_bad_mode_counts_name_the_count():
    """n counts elastic modes: negative, non-integer, 0 with no rigid-body mode, more than
    the free DOFs leave, or an unknown kind are refused before any solve."""
    m = StickModel.uniform(length=10.0, n_elements=4, EI=1e6, KAG=np.inf, rhoA=10.0)
    pad = m.add_spring(x=10.0, lateral=1e6, rotational=1e6)
    for model, n, match in ((m, -1, "n = -1: must be an integer >= 0"),
                            (m, 2.0, "n = 2.0: must be an integer"),
                            (pad, 0, "n = 0: the supports leave no rigid-body mode"),
                            (m, 9, "n = 9: the model has only 8 elastic modes")):
        with pytest.raises(InputError, match=match):
            model.modes(n)
    with pytest.raises(InputError, match="kinds = .torsion."):
        m.modes(1, kinds="torsion")
    assert m.modes(0).n == m.modes(0).n_rigid == 2 and m.modes(8).n == 10


def test_slosh_participation_is_each_tanks_spring_energy():
    """Per tank, k zeta^2 over the mode's strain energy x^T K x, computed here from the
    model's own slosh stiffnesses and the assembled K: equal to round-off (1e-12, a
    ratio of two sums of a few hundred terms); the tanks add up to slosh_energy; a
    subset keeps its columns and a renormalization leaves the ratios alone."""
    m = StickModel.uniform(length=20.0, n_elements=20, EI=5e8, KAG=np.inf, rhoA=200.0)
    m = m.add_slosh(x=5.0, mass=300.0, stiffness=1.2e4, name="forward") \
         .add_slosh(x=14.0, mass=500.0, stiffness=3.0e4, name="aft")
    md = m.modes(6)
    asm = assemble_model(m)
    X = md.vectors
    strain = np.einsum("ij,ij->j", X, asm.stiffness @ X)
    k = np.array([s.stiffness for s in m.slosh])
    expected = k[:, None] * md.slosh_displacement**2 / np.where(strain > 0, strain, 1.0)
    expected[:, :md.n_rigid] = 0.0  # rigid-body modes store no strain energy
    np.testing.assert_allclose(md.slosh_participation, expected, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(md.slosh_participation.sum(axis=0), md.slosh_energy,
                               rtol=1e-12, atol=1e-15)
    # the two slosh modes, one per tank, each named by its own spring (the softer,
    # lighter forward tank first: sqrt(k/m) = 6.3 against 7.7 rad/s)
    assert md.kind[2:4] == ("slosh", "slosh") and md.tank[2:4] == ("forward", "aft")
    assert md.tank[:2] == (None, None) and set(md.tank[4:]) == {None}
    sub = md.subset([0, 1, 3])
    np.testing.assert_array_equal(sub.slosh_participation, md.slosh_participation[:, [0, 1, 3]])
    np.testing.assert_allclose(md.normalized("tip").slosh_participation,
                               md.slosh_participation, rtol=1e-12, atol=1e-15)
    assert md.table()[2]["tank"] == "forward"

"""Line masses on the stick model: every consumer of ``rhoA``/``rhoI`` sees them.

Tolerances. Where two constructions give the same mesh and the same element values
(a line mass against the same mass written into the bay table) the matrices agree to
round-off of one addition, so modes and loads agree to ``RTOL_SAME = 1e-10`` (the
eigen-solver's own round-off on ~50 DOFs is ~1e-13; the margin is for the rigid-body
deflation under axial load). Mass properties against hand integrals: the consistent mass
reproduces rigid motion exactly, so only the summation round-off (~1e-15 per term) and
the cancellation in ``I_cg = int m x^2 - M x_cg^2`` (amplification ``int m x^2 / I_cg``
below 10 here) remain: ``RTOL_EXACT = 1e-12``.
"""

from __future__ import annotations

import numpy as np
import pytest

from beams import LineMass, StickModel
from beams.assembly import assemble_model
from beams.axial import axial_condition
from fem.errors import InputError

RTOL_SAME = 1e-10
RTOL_EXACT = 1e-12

STATIONS = np.array([0.0, 10.0, 20.0, 30.0])
EI = np.array([4e9, 2e9, 3e9])
KAG = np.array([8e8, 5e8, 6e8])
RHOA = np.array([250.0, 400.0, 300.0])
RHOI = np.array([20.0, 35.0, 25.0])


def _three_bays(stations=STATIONS, rhoA=RHOA, rhoI=RHOI, n=4, **kw) -> StickModel:
    bays = np.searchsorted(STATIONS, 0.5 * (stations[:-1] + stations[1:])) - 1
    return StickModel(stations=stations, EI=EI[bays], KAG=KAG[bays], rhoA=rhoA,
                      rhoI=rhoI, elements_per_bay=n, **kw)


# --- validation ------------------------------------------------------------------------


@pytest.mark.parametrize("args, field", [
    ((5.0, 5.0, 10.0), "x1"),
    ((6.0, 5.0, 10.0), "x1"),
    ((np.nan, 5.0, 10.0), "x0"),
    ((1.0, np.inf, 10.0), "x1"),
    ((1.0, 5.0, 0.0), "mass_per_length"),
    ((1.0, 5.0, -3.0), "mass_per_length"),
    ((1.0, 5.0, np.nan), "mass_per_length"),
    ((1.0, 5.0, 10.0, -1.0), "rotary_per_length"),
    ((1.0, 5.0, 10.0, np.inf), "rotary_per_length"),
    ((1.0, 5.0, "10"), "mass_per_length"),
])
def test_bad_line_masses_are_refused_naming_the_field(args, field):
    with pytest.raises(InputError) as err:
        LineMass(*args, name="lox")
    assert err.value.field.startswith(field)
    assert "lox" in err.value.field


@pytest.mark.parametrize("x0, x1, field", [(-1.0, 5.0, "LineMass x0"),
                                           (25.0, 31.0, "LineMass x1"),
                                           (10.0, 10.0 + 1e-9, "LineMass x1")])
def test_line_mass_off_the_beam_or_shorter_than_the_merge_tolerance(x0, x1, field):
    """Ends must lie on the beam; ends within the mesh's merge tolerance (1e-9 of the
    length) would share a node and the line would cover no element."""
    with pytest.raises(InputError) as err:
        _three_bays().add_line_mass(x0, x1, 100.0)
    assert err.value.field.startswith(field)


def test_add_line_mass_keeps_the_model_and_adds_nodes_at_both_ends():
    base = _three_bays()
    m = base.add_line_mass(3.3, 17.1, 50.0, 2.0, "tank")
    assert base.line_masses == ()
    assert m.line_masses == (LineMass(3.3, 17.1, 50.0, 2.0, "tank"),)
    x = assemble_model(m).mesh.x
    assert np.any(x == 3.3) and np.any(x == 17.1)


# --- the same mass written as a line mass or into the bay table -------------------------


def _doubled_bay() -> tuple[StickModel, StickModel]:
    """A line mass equal to bay 2's own rhoA and rhoI, against bay 2 with both doubled."""
    line = _three_bays().add_line_mass(10.0, 20.0, RHOA[1], RHOI[1])
    table = _three_bays(rhoA=RHOA * [1, 2, 1], rhoI=RHOI * [1, 2, 1])
    return line, table


@pytest.mark.parametrize("support", ["free", "clamped"])
def test_line_mass_equal_to_the_bay_mass_gives_the_doubled_bay(support):
    line, table = _doubled_bay()
    if support == "clamped":
        line, table = line.clamp(30.0), table.clamp(30.0)
    a, b = line.modes(8), table.modes(8)
    np.testing.assert_allclose(a.frequency[a.n_rigid:], b.frequency[b.n_rigid:],
                               rtol=RTOL_SAME)
    assert a.n_rigid == b.n_rigid
    # Mode shapes up to sign, and the modal loads that read the element mass.
    sign = np.sign(np.sum(a.deflection * b.deflection, axis=0))
    r = a.n_rigid
    np.testing.assert_allclose(a.deflection[:, r:] * sign[r:], b.deflection[:, r:],
                               atol=RTOL_SAME * np.abs(b.deflection).max())
    np.testing.assert_allclose(a.moment[..., r:] * sign[r:], b.moment[..., r:],
                               atol=RTOL_SAME * np.abs(b.moment[..., r:]).max())


@pytest.mark.parametrize("config", ["launcher", "flight"])
def test_line_mass_under_axial_acceleration_gives_the_doubled_bay(config):
    """Axial load on a supported beam (fixed-direction reaction) and the follower
    thrust of a free one: both read the element mass per length."""
    line, table = _doubled_bay()
    if config == "launcher":
        kw = dict(axial_acceleration=9.80665, thrust_station=30.0)
        line, table = line.clamp(30.0), table.clamp(30.0)
    else:
        kw = dict(axial_acceleration=25.0, thrust_station=29.0)
    a, b = line.modes(8, **kw), table.modes(8, **kw)
    np.testing.assert_allclose(a.frequency[a.n_rigid:], b.frequency[b.n_rigid:],
                               rtol=RTOL_SAME)
    # The axial load lowers the frequencies: it is not silently off.
    assert np.all(a.frequency[a.n_rigid:] < line.modes(8).frequency[a.n_rigid:])


def _partial() -> tuple[StickModel, StickModel]:
    """A line mass over [5, 25] across the bay boundaries at 10 and 20, partly covering
    the first and last bays; the reference puts the same mass into a station table with
    bays split at 5 and 25 (one element per bay in both, so the meshes coincide)."""
    mu, r = 180.0, 12.0
    line = _three_bays(n=1).add_line_mass(5.0, 25.0, mu, r)
    st = np.array([0.0, 5.0, 10.0, 20.0, 25.0, 30.0])
    inside = np.array([0, 1, 1, 1, 0])
    bays = [0, 0, 1, 2, 2]
    table = _three_bays(stations=st, rhoA=RHOA[bays] + mu * inside,
                        rhoI=RHOI[bays] + r * inside, n=1)
    return line, table


def test_line_mass_across_bay_boundaries_and_partial_bays():
    line, table = _partial()
    np.testing.assert_array_equal(assemble_model(line).mesh.x, assemble_model(table).mesh.x)
    a, b = line.modes(8), table.modes(8)
    np.testing.assert_allclose(a.frequency[2:], b.frequency[2:], rtol=RTOL_SAME)
    pa, pb = line.mass_properties(), table.mass_properties()
    np.testing.assert_allclose([pa.mass, pa.cg, pa.pitch_inertia],
                               [pb.mass, pb.cg, pb.pitch_inertia], rtol=RTOL_EXACT)


def test_static_inertia_relief_sees_the_line_mass():
    """A free beam under a lateral force accelerates as a rigid body, ``a(x) = F/M +
    alpha (x - x_cg)`` with ``alpha = F (x_F - x_cg) / I_cg``, and the section loads
    include the d'Alembert load of the line mass: both equal the table construction."""
    line, table = _partial()
    F, xF = 1.0e4, 3.0
    sa, sb = line.static(forces=[(xF, F)]), table.static(forces=[(xF, F)])
    p = line.mass_properties()
    alpha = F * (xF - p.cg) / p.pitch_inertia
    np.testing.assert_allclose(sa.lateral_acceleration, F / p.mass + alpha * (sa.x - p.cg),
                               rtol=RTOL_SAME)
    np.testing.assert_allclose(sa.moment, sb.moment, atol=RTOL_SAME * np.abs(sb.moment).max())
    np.testing.assert_allclose(sa.deflection, sb.deflection,
                               atol=RTOL_SAME * np.abs(sb.deflection).max())


# --- closed forms ------------------------------------------------------------------------


def test_mass_properties_against_hand_integrals():
    """Uniform beam (L, rhoA, rhoI), two overlapping line masses (mu_k, r_k on
    [a_k, b_k]) and a point mass (m_p, J_p at x_p):
    M = rhoA L + sum mu_k (b_k - a_k) + m_p,
    S1 = rhoA L^2/2 + sum mu_k (b_k^2 - a_k^2)/2 + m_p x_p,
    S2 = rhoA L^3/3 + rhoI L + sum [mu_k (b_k^3 - a_k^3)/3 + r_k (b_k - a_k)]
         + m_p x_p^2 + J_p,
    x_cg = S1/M, I_cg = S2 - M x_cg^2."""
    L, rhoA, rhoI = 30.0, 300.0, 40.0
    lines = [(4.2, 13.7, 820.0, 95.0), (11.0, 19.5, 400.0, 0.0)]
    mp, xp, Jp = 900.0, 26.0, 150.0
    m = StickModel.uniform(L, 12, EI=1e10, KAG=2e9, rhoA=rhoA, rhoI=rhoI)
    for a, b, mu, r in lines:
        m = m.add_line_mass(a, b, mu, r)
    m = m.add_mass(xp, mp, Jp)
    M = rhoA * L + sum(mu * (b - a) for a, b, mu, _ in lines) + mp
    S1 = rhoA * L**2 / 2 + sum(mu * (b**2 - a**2) / 2 for a, b, mu, _ in lines) + mp * xp
    S2 = (rhoA * L**3 / 3 + rhoI * L
          + sum(mu * (b**3 - a**3) / 3 + r * (b - a) for a, b, mu, r in lines)
          + mp * xp**2 + Jp)
    cg = S1 / M
    p = m.mass_properties()
    np.testing.assert_allclose([p.mass, p.cg, p.pitch_inertia], [M, cg, S2 - M * cg**2],
                               rtol=RTOL_EXACT)
    # Rotary inertia off removes the line masses' rotary inertia with the bays'.
    q = m.without_rotary_inertia().mass_properties()
    np.testing.assert_allclose(q.pitch_inertia, S2 - M * cg**2 - rhoI * L - 95.0 * 9.5,
                               rtol=RTOL_EXACT)


def test_axial_force_of_a_line_mass_against_the_closed_form():
    """Beam clamped at its aft end L, axial acceleration a, reaction at L: the
    compression at x is a times the mass forward of x,
    ``P(x) = a (rhoA x + mu clip(x - x0, 0, x1 - x0))``, at every element end."""
    L, rhoA, mu, x0, x1, a = 30.0, 300.0, 1200.0, 7.3, 18.9, 9.80665
    m = (StickModel.uniform(L, 10, EI=1e10, KAG=2e9, rhoA=rhoA)
         .add_line_mass(x0, x1, mu).clamp(L))
    asm = assemble_model(m)
    P = axial_condition(m, asm, a, None, n_rigid=0).compression
    ends = np.column_stack([asm.mesh.x[:-1], asm.mesh.x[1:]])
    closed = a * (rhoA * ends + mu * np.clip(ends - x0, 0.0, x1 - x0))
    np.testing.assert_allclose(P, closed, rtol=RTOL_EXACT, atol=RTOL_EXACT * closed.max())


def test_follower_thrust_carries_the_line_mass():
    """On a free vehicle the thrust at the gimbal x_g is ``T = a M`` with ``M`` including
    the line mass: the compression just forward of the gimbal is
    ``a (rhoA x_g + mu (x1 - x0))`` and vanishes at the aft end (nothing is left aft of
    it to accelerate)."""
    L, rhoA, mu, a, x_g = 30.0, 300.0, 1200.0, 20.0, 27.0
    m = StickModel.uniform(L, 10, EI=1e10, KAG=2e9, rhoA=rhoA).add_line_mass(12.0, 19.0, mu)
    asm = assemble_model(m, (x_g,))
    state = axial_condition(m, asm, a, x_g, n_rigid=2)
    np.testing.assert_allclose(state.reaction, a * (rhoA * L + mu * 7.0), rtol=RTOL_EXACT)
    e = int(np.flatnonzero(asm.mesh.x[1:] == x_g)[0])  # the element ending at the gimbal
    np.testing.assert_allclose(state.compression[e, 1], a * (rhoA * x_g + mu * 7.0),
                               rtol=RTOL_EXACT)
    assert abs(state.compression[-1, 1]) < RTOL_EXACT * state.reaction


# --- NASTRAN deck --------------------------------------------------------------------------


def test_nastran_deck_carries_the_line_mass(tmp_path):
    """The elements under a line mass get a PBAR with NSM = the line mass per length;
    the deck's mass properties are ours (tolerances of tests/test_nastran.py: 1e-10 on
    mass and CG, 1e-9 on the inertia, from 16-character fields)."""
    pytest.importorskip("pyNastran", reason="pyNastran (the [nastran] extra) is not "
                        "installed: it pins numpy < 2, so .ci/run tests it apart")
    from beams.nastran import read_back, write_bdf

    line, table = _partial()
    line = StickModel(stations=line.stations, EI=line.EI, KAG=line.KAG, rhoA=line.rhoA,
                      rhoI=line.rhoI, EA=np.full(3, 1e10), elements_per_bay=1,
                      line_masses=line.line_masses)
    ours = line.mass_properties()
    r = read_back(write_bdf(line, tmp_path / "line.bdf"))
    np.testing.assert_allclose([r.mass, r.cg], [ours.mass, ours.cg], rtol=1e-10)
    np.testing.assert_allclose(r.pitch_inertia, ours.pitch_inertia, rtol=1e-9)
    # Bays first, then one PBAR per (bay, line mass) the line covers: bays 1, 2, 3.
    np.testing.assert_allclose(r.rhoA, np.concatenate([RHOA, RHOA + 180.0]), rtol=1e-10)
    np.testing.assert_allclose(r.rotary_inertia, RHOI @ np.diff(STATIONS) + 12.0 * 20.0,
                               rtol=1e-10)

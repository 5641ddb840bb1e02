"""The distributed fixed liquid of a tank (beams.liquid) against its analog and a fine
reference beam.

Tolerances. The pieces' moments are sums of two or three closed-form terms, each
computed about the CG (no cancellation): ``RTOL_MOMENTS = 1e-12`` relative to ``m0``,
``m0 * span`` and ``I0`` is ~100 ulp. Frequencies: see each test.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from beams import StickModel
from beams.liquid import FixedLiquid, distributed_liquid, lumped_liquid, tank_liquid
from beams.slosh import cylindrical_tank_slosh
from fem.errors import InputError

RTOL_MOMENTS = 1e-12
R, DENSITY, ACCEL = 1.45, 1141.0, 9.80665
BOTTOM = 20.0


def _analog(h_over_r: float):
    return cylindrical_tank_slosh(R, h_over_r * R, DENSITY, ACCEL)


def _moments(liq: FixedLiquid, cg: float) -> tuple[float, float, float]:
    """Mass, first moment about ``cg`` and pitch inertia about ``cg`` of the pieces, by
    hand integration of the uniform pieces (``int (x - cg)^k dx`` in closed form)."""
    m = s1 = s2 = 0.0
    for p in liq.lines:
        a, b = p.x0 - cg, p.x1 - cg
        m += p.mass_per_length * (b - a)
        s1 += p.mass_per_length * (b**2 - a**2) / 2
        s2 += p.mass_per_length * (b**3 - a**3) / 3 + p.rotary_per_length * (b - a)
    return m, s1, s2


FILLS = np.geomspace(0.02, 10.0, 31)


@pytest.mark.parametrize("tank_length", [10.5 * R, 20.0 * R])
@pytest.mark.parametrize("h_over_r", FILLS)
def test_pieces_match_the_fixed_mass_cg_and_inertia(h_over_r, tank_length):
    """Fills h/R from 0.02 to 10 in a tank longer than every fill (the shallow fills'
    CG lies above the free surface, up to 3 h): mass, CG and I0 exact, masses and rotary
    inertias non-negative, every piece inside the tank."""
    an = _analog(h_over_r)
    h = an.fill_height
    assert h < tank_length
    cg = BOTTOM - an.fixed_height
    liq = tank_liquid(an, BOTTOM, BOTTOM - tank_length)
    assert liq.form == "distributed" and liq.point is None
    m, s1, s2 = _moments(liq, cg)
    span = max(p.x1 for p in liq.lines) - min(p.x0 for p in liq.lines)
    assert abs(m / an.fixed_mass - 1) < RTOL_MOMENTS
    assert abs(s1) < RTOL_MOMENTS * an.fixed_mass * span
    assert abs(s2 / an.fixed_inertia - 1) < RTOL_MOMENTS
    assert all(p.mass_per_length > 0 and p.rotary_per_length >= 0 for p in liq.lines)
    assert min(p.x0 for p in liq.lines) >= BOTTOM - tank_length
    assert max(p.x1 for p in liq.lines) <= BOTTOM


@pytest.mark.parametrize("h_over_r", [3.0, 5.0, 10.0])
def test_deep_fills_stay_in_the_wetted_column_and_shrink_toward_the_cg(h_over_r):
    """Deep tanks: the CG lies in the lower half (z0 < h/2) and I0 < m0 V (the spread of
    the two blocks over the column): the blocks shrink by s = sqrt(I0 / (m0 V)) inside
    the wetted column, carry no rotary inertia, and meet at the CG."""
    an = _analog(h_over_r)
    h, z0, m0, i0 = an.fill_height, an.fixed_height, an.fixed_mass, an.fixed_inertia
    assert z0 < h / 2
    s = np.sqrt(i0 / (m0 * z0 * (h - z0) / 3))
    assert s < 1
    liq = tank_liquid(an, BOTTOM, BOTTOM - h)
    assert [p.rotary_per_length for p in liq.lines] == [0.0, 0.0]
    (fwd, aft) = liq.lines
    np.testing.assert_allclose([fwd.x0, fwd.x1, aft.x1],
                               [BOTTOM - z0 - s * (h - z0), BOTTOM - z0, BOTTOM - z0 + s * z0],
                               rtol=1e-14)
    assert fwd.x0 > BOTTOM - h and aft.x1 < BOTTOM


@pytest.mark.parametrize("h_over_r", [0.02, 0.1, 0.3])
def test_shallow_fills_are_one_uniform_block_below_twice_the_cg(h_over_r):
    """Shallow fills: the CG is above the free surface (z0 > h); the liquid is one
    uniform block [0, 2 z0], its inertia m0 (2 z0)^2/12 is below I0 and the remainder is
    rotary inertia per length."""
    an = _analog(h_over_r)
    z0, m0, i0 = an.fixed_height, an.fixed_mass, an.fixed_inertia
    assert z0 > an.fill_height
    (block,) = tank_liquid(an, BOTTOM, BOTTOM - 7.5).lines
    np.testing.assert_allclose([block.x0, block.x1], [BOTTOM - 2 * z0, BOTTOM], rtol=1e-15)
    np.testing.assert_allclose(block.rotary_per_length * 2 * z0, i0 - m0 * z0**2 / 3,
                               rtol=1e-12)
    assert block.rotary_per_length > 0


def test_distribution_is_continuous_where_the_cg_crosses_the_free_surface():
    """At the fill where z0 = h (h/R ~ 0.70) a column-confined rule would collapse onto
    the free surface; this one changes by O(delta) when the fill changes by delta."""
    crossing = brentq(lambda r: _analog(r).fixed_height - r * R, 0.5, 1.0, xtol=1e-12)
    delta = 1e-6
    below, above = (tank_liquid(_analog(crossing * (1 + d)), BOTTOM, BOTTOM - 7.5)
                    for d in (-delta, delta))
    ends = [np.array([below.lines[0].x0, below.lines[-1].x1]),
            np.array([above.lines[0].x0, above.lines[-1].x1])]
    # Ends are O(R) = 1 m apart from each other; a jump would be of that size.
    np.testing.assert_allclose(ends[0], ends[1], atol=10 * delta * R)
    mu = [np.array([p.mass_per_length for p in liq.lines]).max() for liq in (below, above)]
    np.testing.assert_allclose(mu[0], mu[1], rtol=10 * delta)


def test_the_tank_top_caps_the_spread():
    """A shallow fill in a short tank: 2 z0 is beyond the top, so the blocks are
    [0, z0] and [z0, H] with the tank length H, and still match exactly."""
    an = _analog(0.3)
    z0 = an.fixed_height
    tank = 1.5 * z0
    liq = tank_liquid(an, BOTTOM, BOTTOM - tank)
    assert len(liq.lines) == 2
    np.testing.assert_allclose([liq.lines[0].x0, liq.lines[0].x1, liq.lines[1].x1],
                               [BOTTOM - tank, BOTTOM - z0, BOTTOM], rtol=1e-15)
    m, s1, s2 = _moments(liq, BOTTOM - z0)
    np.testing.assert_allclose([m, s2], [an.fixed_mass, an.fixed_inertia], rtol=RTOL_MOMENTS)


@pytest.mark.parametrize("cg, inertia, why", [
    (12.0, 50.0, "forward of the tank top"),
    (11.0, 50.0, "forward of the tank top"),
    (20.0, 50.0, "aft of the tank bottom"),
    (21.0, 50.0, "aft of the tank bottom"),
    (17.0, 0.0, "inertia is zero"),
])
def test_falls_back_to_the_lumped_mass_when_nothing_fits(cg, inertia, why):
    liq = distributed_liquid(300.0, cg, inertia, bottom=20.0, surface=16.0, top=12.0,
                             name="lox")
    assert liq.lines == () and liq.form == "lumped"
    assert liq.point == lumped_liquid(300.0, cg, inertia, "lox")
    assert why in liq.reason


def test_lumped_form_is_the_point_mass_of_the_analog():
    an = _analog(2.0)
    liq = tank_liquid(an, BOTTOM, BOTTOM - 7.5, liquid="lumped", name="fuel")
    assert liq.point is not None and liq.lines == ()
    p = liq.point
    assert (p.x, p.mass, p.inertia, p.name) == (BOTTOM - an.fixed_height, an.fixed_mass,
                                                an.fixed_inertia, "fuel")
    model = liq.add_to(StickModel.uniform(30.0, 10, EI=1e10, KAG=2e9, rhoA=300.0))
    assert model.masses == (p,) and model.line_masses == ()


@pytest.mark.parametrize("kwargs, field", [
    (dict(mass=0.0), "mass"),
    (dict(mass=np.nan), "mass"),
    (dict(inertia=-1.0), "inertia"),
    (dict(cg=np.inf), "cg"),
    (dict(surface=20.0), "surface"),
    (dict(surface=21.0), "surface"),
    (dict(top=16.5), "top"),
    (dict(bottom="20"), "bottom"),
])
def test_bad_inputs_are_refused_naming_the_field(kwargs, field):
    args = dict(mass=300.0, cg=17.0, inertia=40.0, bottom=20.0, surface=16.0, top=12.0)
    with pytest.raises(InputError) as err:
        distributed_liquid(**(args | kwargs))
    assert err.value.field == field


def test_bad_liquid_form_is_refused():
    with pytest.raises(InputError) as err:
        tank_liquid(_analog(1.0), BOTTOM, BOTTOM - 7.5, liquid="smeared")  # type: ignore[arg-type]
    assert err.value.field == "liquid"


# --- convergence against a fine reference beam -------------------------------------------

L_BEAM, EI, RHOA, TANK = 30.0, 1e10, 300.0, 7.5


def _reference(liq: FixedLiquid, n_bays: int = 400) -> StickModel:
    """The same pieces written as bay properties of a station table of ``n_bays`` short
    bays plus the piece ends (grid points within a quarter bay of an end dropped, so no
    sliver bay), one element per bay; no LineMass involved."""
    ends = np.array(sorted({x for p in liq.lines for x in (p.x0, p.x1)}))
    grid = np.linspace(0.0, L_BEAM, n_bays + 1)
    far = np.min(np.abs(grid[:, None] - ends[None, :]), axis=1) > 0.25 * L_BEAM / n_bays
    st = np.unique(np.concatenate([[0.0, L_BEAM], grid[far], ends]))
    mid = 0.5 * (st[:-1] + st[1:])
    rhoA, rhoI = np.full(mid.size, RHOA), np.zeros(mid.size)
    for p in liq.lines:
        inside = (mid > p.x0) & (mid < p.x1)
        rhoA[inside] += p.mass_per_length
        rhoI[inside] += p.rotary_per_length
    return StickModel(stations=st, EI=EI, KAG=np.inf, rhoA=rhoA, rhoI=rhoI)


@pytest.mark.parametrize("h_over_r", [0.3, 1.0, 5.0])
def test_first_bending_frequency_converges_to_the_fine_reference(h_over_r):
    """Free-free Euler-Bernoulli beam (30 m, EI 1e10, rhoA 300) with the fixed liquid of a
    tank (R 1.45 m, 7.5 m long, bottom at 20 m) as line masses on ``n`` elements, against
    the same distribution written into 400 short bays. The reference carries the
    analog's mass, CG and inertia (checked first, 1e-12). Cubic elements converge at
    O(h^4); the piece ends add nodes at arbitrary places, so the mesh is not uniform.
    Measured slopes 3.3-3.8 over n = 4..32 and errors < 6e-7 at n = 32; asserted:
    slope < -3 and error < 2e-6 at n = 32."""
    an = _analog(h_over_r)
    liq = tank_liquid(an, BOTTOM, BOTTOM - TANK)
    ref = _reference(liq)
    p = ref.mass_properties()
    liquid_cg = BOTTOM - an.fixed_height
    mass = RHOA * L_BEAM + an.fixed_mass
    cg = (RHOA * L_BEAM * L_BEAM / 2 + an.fixed_mass * liquid_cg) / mass
    inertia = (RHOA * L_BEAM**3 / 12 + RHOA * L_BEAM * (L_BEAM / 2 - cg) ** 2
               + an.fixed_inertia + an.fixed_mass * (liquid_cg - cg) ** 2)
    np.testing.assert_allclose([p.mass, p.cg, p.pitch_inertia], [mass, cg, inertia],
                               rtol=1e-12)
    f_ref = ref.modes(3).frequency[2]
    ns = np.array([4, 8, 16, 32])
    errors = []
    for n in ns:
        beam = StickModel.uniform(L_BEAM, int(n), EI=EI, KAG=np.inf, rhoA=RHOA)
        errors.append(abs(liq.add_to(beam).modes(3).frequency[2] / f_ref - 1))
    slope = np.polyfit(np.log(ns), np.log(errors), 1)[0]
    assert slope < -3.0, (slope, errors)
    assert errors[-1] < 2e-6, errors

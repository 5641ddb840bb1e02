"""Values anywhere (:mod:`beams.sampling`): fields and section loads of modes and static
responses at stations that are not nodes, and sensor tables.

Closed forms first: the free-free Euler-Bernoulli beam's modes (deflection, rotation,
moment, shear), the cantilever under a uniform load, the free beam balanced by inertia
relief. Then a Timoshenko beam against a 512-element solve, the element's own balance
(``dV/dx`` and ``dM/dx`` inside an element), nodes, joints, the axial condition of a
static response, and the default vehicle in flight (follower thrust) against a mesh
refined 8 times. Stations are put off every node of every mesh used.

Cost: a dozen eigen-solves of beams of 4-512 elements and two of the default vehicle;
about 3 s.
"""

import doctest

import numpy as np
import pytest

import beams.sampling
from beams import SensorTable, StationValues, StickModel, sensor_table
from fem.errors import InputError
from loads.vehicle import default_vehicle

LENGTH, EI, RHOA = 10.0, 2.0e9, 100.0
#: Off every node of 4..512 equal elements on [0, LENGTH] (an irrational offset).
STATIONS = (np.arange(40) + 0.5 + 0.1 * np.sqrt(2)) * LENGTH / 41
MESHES = (4, 8, 16, 32)
QUANTITIES = ("deflection", "rotation", "moment", "shear")
BETA_L = (4.730040744862704, 7.853204624095838)  # free-free: cos(bL) cosh(bL) = 1


def free_free_mode(k: int, x: np.ndarray) -> tuple[np.ndarray, ...]:
    """Elastic mode ``k`` (0-based) of the uniform free-free Euler-Bernoulli beam,
    mass-normalized: ``u``, ``psi = u'``, ``M = EI u''``, ``V = -EI u'''``
    (:mod:`beams.conventions`: ``M = EI psi'``, ``dM/dx = -V``)."""
    b = BETA_L[k] / LENGTH
    s = (np.cosh(b * LENGTH) - np.cos(b * LENGTH)) / (np.sinh(b * LENGTH) - np.sin(b * LENGTH))

    def shape(x, n):  # n-th derivative of cosh + cos - s (sinh + sin)
        ch, c = np.cosh(b * x), np.cos(b * x)
        sh, sn = np.sinh(b * x), np.sin(b * x)
        terms = [(ch + c - s * (sh + sn)), (sh - sn - s * (ch + c)),
                 (ch - c - s * (sh - sn)), (sh + sn - s * (ch - c))]
        return b**n * terms[n]

    g, w = np.polynomial.legendre.leggauss(60)
    xg = 0.5 * LENGTH * (g + 1)
    scale = 1.0 / np.sqrt(RHOA * np.sum(0.5 * LENGTH * w * shape(xg, 0) ** 2))
    return (scale * shape(x, 0), scale * shape(x, 1), scale * EI * shape(x, 2),
            -scale * EI * shape(x, 3))


def rate(errors) -> float:
    """Fitted log-log slope of the error against the element count."""
    return -float(np.polyfit(np.log(MESHES), np.log(errors), 1)[0])


def beam(n: int, KAG: float = np.inf, rhoI: float = 0.0) -> StickModel:
    return StickModel.uniform(LENGTH, n, EI=EI, KAG=KAG, rhoA=RHOA, rhoI=rhoI)


def errors_of(model: StickModel, reference, x: np.ndarray) -> dict[tuple[str, int], float]:
    """Largest error at ``x`` of elastic modes 1-2 of ``model``, relative to the
    reference's largest value there, per quantity; signs matched to the reference."""
    modes = model.modes(4)
    v = modes.at(x, model)
    out = {}
    for k in (0, 1):
        ref = reference(k, x)
        sign = np.sign(v.deflection[:, 2 + k] @ ref[0])
        for q, r in zip(QUANTITIES, ref):
            out[q, k] = float(np.abs(sign * getattr(v, q)[:, 2 + k] - r).max() / np.abs(r).max())
    return out


# --- modes: convergence -----------------------------------------------------------------

def test_euler_modes_between_nodes_converge_to_the_closed_form_at_the_element_rate():
    """Hermite element (shear off, no rotary inertia), consistent mass: the interior
    deflection and the equilibrium-recovered moment and shear converge at 4 like the
    nodal values, the rotation at 3 (the slope of a cubic); measured 3.9, 2.9, 3.8-3.9,
    3.7-3.9. Straight lines between nodes converge at 2: at 16 elements they put the
    deflection off by 0.9-2.6 % of its largest value (400-1000 times the element's
    error) and the rotation by 0.5-2.1 % (27-29 times)."""
    errs = [errors_of(beam(n), free_free_mode, STATIONS) for n in MESHES]
    bounds = {"deflection": (3.7, 4.3), "rotation": (2.7, 3.3), "moment": (3.6, 4.3),
              "shear": (3.6, 4.3)}
    for q, (low, high) in bounds.items():
        for k in (0, 1):
            assert low < rate([e[q, k] for e in errs]) < high, (q, k)
            assert errs[2][q, k] < (1e-3 if q == "rotation" else 1e-4), (q, k)
    model = beam(16)
    modes = model.modes(4)
    for k in (0, 1):
        u, psi, _, _ = free_free_mode(k, STATIONS)
        sign = np.sign(modes.at(STATIONS, model).deflection[:, 2 + k] @ u)
        for q, ref in (("deflection", u), ("rotation", psi)):
            line = np.interp(STATIONS, modes.x, getattr(modes, q)[:, 2 + k])
            assert np.abs(sign * line - ref).max() / np.abs(ref).max() > 20 * errs[2][q, k]


def test_timoshenko_modes_between_nodes_follow_the_nodal_values():
    """Shear on (``Phi = 0.3`` at 8 elements) and rotary inertia, against a 512-element
    solve sampled the same way. The interdependent element's nodal values converge more
    slowly than the Hermite element's here (its frequency error falls 7.5, 5.5, 4.4, 4.1
    times per halving: ``Phi ~ 1/L^2`` grows as elements shrink, and the element tends to
    a linear-rotation one, ``O(L^2)``); the interior values follow them (within 4 times
    the nodal error, fitted rates 2.3-2.8)."""
    KAG, rhoI = 12 * EI / (0.3 * 1.25**2), 2.0
    fine = beam(512, KAG, rhoI)
    fine_modes = fine.modes(4)

    def reference(k, x):
        v = fine_modes.at(x, fine)
        return tuple(getattr(v, q)[:, 2 + k] for q in QUANTITIES)

    inside, nodes = [], []
    for n in MESHES:
        model = beam(n, KAG, rhoI)
        inside.append(errors_of(model, reference, STATIONS))
        nodes.append(errors_of(model, reference, np.linspace(0.0, LENGTH, n + 1)))
    for key in inside[0]:
        assert all(i[key] < 4 * nd[key] for i, nd in zip(inside, nodes)), key
        assert rate([i[key] for i in inside]) > 2.2, key


def test_section_loads_inside_an_element_balance_its_inertia():
    """Inside an element the recovered loads obey the element's equilibrium with its
    own inertia field: ``dV/dx = rhoA u''`` and ``dM/dx = -V + rhoI psi''`` with, for an
    elastic mode, ``u'' = -omega^2 u`` (the accelerations solved from the element's
    balance are ``-omega^2`` times the shape)."""
    rhoI = 3.0
    model = beam(6, KAG=5.0e9, rhoI=rhoI)
    modes = model.modes(5)
    h = 1e-4
    x = np.array([0.8, 2.9, 5.3, 9.1])
    lam = modes.eigenvalue[2:]
    mid, ahead, behind = (modes.at(x + d, model) for d in (0.0, h, -h))
    dV = (ahead.shear - behind.shear)[:, 2:] / (2 * h)
    dM = (ahead.moment - behind.moment)[:, 2:] / (2 * h)
    np.testing.assert_allclose(dV, -RHOA * lam * mid.deflection[:, 2:], rtol=1e-6,
                               atol=1e-6 * np.abs(dV).max())
    np.testing.assert_allclose(dM, -mid.shear[:, 2:] - rhoI * lam * mid.rotation[:, 2:],
                               rtol=1e-6, atol=1e-6 * np.abs(dM).max())


# --- modes: nodes, joints, sides ----------------------------------------------------------

def test_values_at_nodes_are_the_nodal_and_element_end_values():
    """At a node, ``side`` picks the element: aft gives its forward end, fwd the
    previous element's aft end; at a joint the rotation of each section, at the slosh
    mass and the point mass the shear on each side of the jump."""
    model = (beam(8, KAG=5.0e9, rhoI=1.0).add_joint(5.0, 3.0e7)
             .add_mass(2.5, 400.0, 50.0).add_slosh(7.5, 300.0, 2.0e5))
    modes = model.modes(6)
    aft, fwd = modes.at(modes.x, model), modes.at(modes.x, model, side="fwd")
    scale = {q: np.abs(getattr(modes, q)).max() for q in QUANTITIES}
    for v in (aft, fwd):
        np.testing.assert_allclose(v.deflection, modes.deflection, atol=1e-14 * scale["deflection"])
    for q in ("moment", "shear"):
        end = getattr(modes, q)
        np.testing.assert_allclose(getattr(aft, q)[:-1], end[:, 0], atol=1e-12 * scale[q])
        np.testing.assert_allclose(getattr(fwd, q)[1:], end[:, 1], atol=1e-12 * scale[q])
    joint = int(np.argmin(np.abs(modes.x - 5.0)))
    psi_aft = modes.vectors[modes.dofs.index(joint, "psi_aft")]
    np.testing.assert_allclose(fwd.rotation[joint], modes.rotation[joint], rtol=1e-12)
    np.testing.assert_allclose(aft.rotation[joint], psi_aft, rtol=1e-12)
    # the joint's spring carries the moment across it: M = k (psi_aft - psi)
    np.testing.assert_allclose(aft.moment[joint], fwd.moment[joint], atol=1e-12 * scale["moment"])
    np.testing.assert_allclose(aft.moment[joint], 3.0e7 * (aft.rotation - fwd.rotation)[joint],
                               rtol=1e-8, atol=1e-9 * scale["moment"])
    # the forward part gains the point mass across its node: V_aft - V_fwd = m u''
    mass = int(np.argmin(np.abs(modes.x - 2.5)))
    np.testing.assert_allclose(aft.shear[mass] - fwd.shear[mass],
                               -400.0 * modes.eigenvalue * modes.deflection[mass],
                               rtol=1e-8, atol=1e-9 * scale["shear"])
    # a station a round-off away from a node is that node
    near = modes.at([2.5 * (1 + 1e-13)], model, side="fwd")
    assert near.xi[0] == 1.0 and near.element[0] == mass - 1


# --- static responses -------------------------------------------------------------------

def test_cantilever_tip_load_is_exact_between_nodes():
    """No load inside the elements: the shape functions are the exact Timoshenko
    solution, so at any station ``u = P x^2 (3L - x) / 6EI + P x / KAG``,
    ``psi = P (2Lx - x^2) / 2EI``, ``M = P (L - x)``, ``V = P``, to round-off."""
    L, EIs, KAG, P = 4.0, 2.0e7, 5.0e6, 1500.0
    model = StickModel.uniform(L, 3, EI=EIs, KAG=KAG, rhoA=10.0).clamp(0.0)
    x = STATIONS * L / LENGTH
    v = model.static(forces=[(L, P)]).at(x, model)
    np.testing.assert_allclose(v.deflection, P * x**2 * (3 * L - x) / (6 * EIs) + P * x / KAG,
                               rtol=1e-12)
    np.testing.assert_allclose(v.rotation, P * (2 * L * x - x**2) / (2 * EIs), rtol=1e-12)
    np.testing.assert_allclose(v.moment, P * (L - x), rtol=1e-12, atol=1e-12 * P * L)
    np.testing.assert_allclose(v.shear, P, rtol=1e-12)


@pytest.mark.parametrize("KAG", [5.0e6, np.inf])
def test_cantilever_under_uniform_load_between_nodes(KAG):
    """Clamped at 0, uniform ``q``: ``M = q (L - x)^2 / 2`` and ``V = q (L - x)`` at any
    station to round-off (the balance is exact for a linear load); deflection
    ``q x^2 (6L^2 - 4Lx + x^2) / 24EI + q (Lx - x^2/2) / KAG`` and rotation
    ``q (3L^2 x - 3L x^2 + x^3) / 6EI`` at the element's rate: rotation 3; deflection 4
    without shear, 2 with it (the element's shear strain is constant, the true one
    linear), measured 4.0, 3.0 and 2.0."""
    L, EIs, q = 4.0, 2.0e7, 300.0
    x = STATIONS * L / LENGTH
    errs = []
    for n in (2, 4, 8, 16):
        model = StickModel.uniform(L, n, EI=EIs, KAG=KAG, rhoA=10.0).clamp(0.0)
        s = model.static(distributed=([0.0, L], [q, q]))
        v = s.at(x, model)
        np.testing.assert_allclose(v.moment, q * (L - x) ** 2 / 2, rtol=1e-12,
                                   atol=1e-12 * q * L**2)
        np.testing.assert_allclose(v.shear, q * (L - x), rtol=1e-12, atol=1e-12 * q * L)
        u = q * x**2 * (6 * L**2 - 4 * L * x + x**2) / (24 * EIs) + q * (L * x - x**2 / 2) / KAG
        psi = q * (3 * L**2 * x - 3 * L * x**2 + x**3) / (6 * EIs)
        errs.append([np.abs(v.deflection - u).max() / u.max(),
                     np.abs(v.rotation - psi).max() / psi.max()])
    slopes = -np.polyfit(np.log([2, 4, 8, 16]), np.log(errs), 1)[0]
    assert slopes[0] == pytest.approx(2.0 if np.isfinite(KAG) else 4.0, abs=0.15)
    assert slopes[1] == pytest.approx(3.0, abs=0.15)


def test_free_beam_section_loads_between_nodes_are_those_of_inertia_relief():
    """A free beam with a nose force ``F``, balanced by ``a = F/m``, ``alpha =
    -6F/(rhoA L^2)``: ``V = -F - int q``, ``M = x F - int (s - x) q`` with the inertia
    load ``q = -rhoA (a + alpha (s - L/2))``, exact at any station."""
    L, rhoA, F = 4.0, 50.0, 800.0
    model = StickModel.uniform(L, 8, EI=2.0e7, KAG=5.0e6, rhoA=rhoA)
    v = model.static(forces=[(0.0, F)]).at(STATIONS * L / LENGTH, model)
    x = STATIONS * L / LENGTH
    a, alpha = F / (rhoA * L), -6 * F / (rhoA * L**2)
    c0, c1 = -rhoA * (a - alpha * L / 2), -rhoA * alpha
    np.testing.assert_allclose(v.shear, -F - (c0 * x + c1 * x**2 / 2), atol=1e-12 * F)
    np.testing.assert_allclose(v.moment, x * F - (c0 * (-x**2 / 2) + c1 * (-x**3 / 6)),
                               atol=1e-12 * F * L)


def test_static_axial_condition_is_checked_and_slope_is_rotation_plus_shear_strain():
    """A cantilever with a heavy nose mass under axial acceleration (beam-column): the
    values at the nodes are the response's; without the axial condition it was solved
    with, its element forces do not balance and the call is refused. Without axial load
    and with no load between nodes, the shear strain is ``du/dx - psi = V / KAG`` at any
    station (under axial load ``V`` is in fixed axes and also carries the compression on
    the deflected axis, ``-P du/dx``: :mod:`beams.conventions`)."""
    L, EIs, KAG, mass = 4.0, 2.0e7, 5.0e6, 2000.0
    model = StickModel.uniform(L, 8, EI=EIs, KAG=KAG, rhoA=10.0).clamp(L).add_mass(0.0, mass)
    a = 0.3 * np.pi**2 * EIs / (4 * L**2) / mass      # 30 % of the buckling load
    s = model.static(forces=[(0.0, 100.0)], axial_acceleration=a)
    at_nodes = s.at(s.x, model, axial_acceleration=a)
    np.testing.assert_allclose(at_nodes.moment[:-1], s.moment[:, 0],
                               atol=1e-12 * np.abs(s.moment).max())
    with pytest.raises(InputError, match="axial_acceleration"):
        s.at([1.1], model)
    plain = model.static(forces=[(0.0, 100.0)])
    v = plain.at(STATIONS * L / LENGTH, model, what=("rotation", "slope", "shear"))
    assert v.deflection is None and v.moment is None
    np.testing.assert_allclose(v.slope - v.rotation, v.shear / KAG, rtol=1e-9)


# --- the default vehicle in flight ----------------------------------------------------------

@pytest.fixture(scope="module")
def flight():
    cfg = default_vehicle().configuration("flight", 0.0)
    return cfg, cfg.modes(10)   # 10 elastic + the rigid pair


def test_default_vehicle_in_flight_between_nodes_matches_a_refined_mesh(flight):
    """Follower thrust (non-symmetric, a coupled rigid-body pair): at stations inside
    elements, bending modes 1-4 (7-10) differ from a solve on a mesh refined 8 times no
    more than the nodal values do (the interpolation adds nothing to the mesh's own
    error); straight lines between the nodes put the rotation further off."""
    cfg, modes = flight
    x = modes.x
    longest = int(np.argmax(np.diff(x)))
    stations = np.array([x[longest] + 0.37 * (x[longest + 1] - x[longest]), 9.1, 14.3])
    fine = cfg.model.refined(8 * cfg.model.elements_per_bay)
    # Configuration.modes takes no stations: the model's modes with its axial condition
    ref = fine.modes(10, cfg.axial_acceleration, cfg.thrust_station, stations=stations)
    common = [int(np.argmin(np.abs(ref.x - v))) for v in x]
    sign = np.sign(np.einsum("ij,ij->j", modes.deflection, ref.deflection[common]))
    at = [int(np.argmin(np.abs(ref.x - v))) for v in stations]
    v = modes.at(stations, cfg.model)
    bending = slice(6, 10)
    for q in QUANTITIES:
        mine, theirs = getattr(modes, q), sign * getattr(ref, q)
        if q in ("moment", "shear"):          # element-end values: the aft sections
            mine, theirs = mine[:, 0], theirs[:, 0]
            nodal = np.abs(mine - theirs[common[:-1]]).max(axis=0)
            inside = np.abs(getattr(v, q) - theirs[at]).max(axis=0)
        else:
            nodal = np.abs(mine - theirs[common]).max(axis=0)
            inside = np.abs(getattr(v, q) - theirs[at]).max(axis=0)
        assert np.all(inside[bending] <= 1.5 * nodal[bending]), q
    line = np.column_stack([np.interp(stations, x, modes.rotation[:, j]) for j in range(12)])
    line_err = np.abs(line - sign * ref.rotation[at]).max(axis=0)
    elem_err = np.abs(v.rotation - sign * ref.rotation[at]).max(axis=0)
    assert np.all(line_err[bending] > 1.4 * elem_err[bending])
    assert line_err[bending].sum() > 2 * elem_err[bending].sum()


def test_default_vehicle_static_in_flight_between_nodes(flight):
    """Inertia relief and the follower thrust together, loads of every kind: at the
    nodes the values are the response's, and between them continuous across a station
    (the pieces forward and aft of it balance alike); an axial acceleration 1 % off is
    refused."""
    cfg, _ = flight
    model, a, gimbal = cfg.model, cfg.axial_acceleration, cfg.thrust_station
    s = model.static(forces=[(3.3, 1.0e4)], moments=[(12.0, 5.0e3)],
                     distributed=([2.0, 20.0], [300.0, 900.0]), axial_acceleration=a,
                     thrust_station=gimbal)
    aft = s.at(s.x, model, axial_acceleration=a, thrust_station=gimbal)
    fwd = s.at(s.x, model, side="fwd", axial_acceleration=a, thrust_station=gimbal)
    for q in ("moment", "shear"):
        end, size = getattr(s, q), np.abs(getattr(s, q)).max()
        np.testing.assert_allclose(getattr(aft, q)[:-1], end[:, 0], atol=1e-12 * size)
        np.testing.assert_allclose(getattr(fwd, q)[1:], end[:, 1], atol=1e-12 * size)
    x = np.array([5.5, 17.2, 25.1])
    h = 1e-7 * model.length
    near = [s.at(x + d, model, axial_acceleration=a, thrust_station=gimbal) for d in (-h, h)]
    for q in QUANTITIES:
        size = np.abs(getattr(aft, q)).max()
        np.testing.assert_allclose(getattr(near[0], q), getattr(near[1], q), atol=1e-5 * size)
    with pytest.raises(InputError, match="axial_acceleration"):
        s.at(x, model, axial_acceleration=1.01 * a, thrust_station=gimbal)


# --- sensor tables, results, errors ------------------------------------------------------

def test_sensor_table(flight, tmp_path):
    cfg, modes = flight
    stations, names = [4.15, 17.3, 22.46], ("gyro", "acc_fwd", "acc_aft")
    table = sensor_table(modes, cfg.model, stations, names)
    assert isinstance(table, SensorTable)
    v = modes.at(stations, cfg.model)
    np.testing.assert_array_equal(table.deflection, v.deflection)
    np.testing.assert_array_equal(table.rotation, v.rotation)
    rows = table.rows()
    assert len(rows) == 12 * 3 and rows[4].mode == 2 and rows[4].sensor == "acc_fwd"
    assert rows[4].rotation == table.rotation[1, 1]
    frame = table.to_frame()
    assert list(frame.columns) == ["mode", "frequency_hz", "kind", "sensor", "station",
                                   "deflection", "rotation"]
    assert table.to_csv(tmp_path / "sensors.csv").read_text().count("\n") == 37
    assert repr(table).startswith("SensorTable(3 sensors: gyro at 4.15, acc_fwd at 17.3")
    with pytest.raises(ValueError):
        table.deflection[0, 0] = 1.0
    assert sensor_table(modes, cfg.model, [3.0]).names == ("x=3",)
    with pytest.raises(InputError, match="names"):
        sensor_table(modes, cfg.model, stations, names[:2])
    with pytest.raises(InputError, match="distinct"):
        sensor_table(modes, cfg.model, stations, ("a", "a", "b"))


def test_station_values_result():
    model = beam(4)
    modes = model.modes(1)   # and the rigid pair: 3 modes
    v = modes.at(3.3, model, what="slope")
    assert isinstance(v, StationValues) and v.quantities == ("slope",)
    assert v.slope.shape == (1, 3) and v.deflection is None
    assert repr(v) == "StationValues(1 stations x 3 modes: slope)"
    with pytest.raises(ValueError):
        v.slope[0, 0] = 1.0
    assert v == modes.at([3.3], model, what=("slope",))


def test_bad_input_names_the_field():
    model = beam(4)
    modes = model.modes(3)
    with pytest.raises(InputError, match=r"stations\[1\] = 10\.5: must lie on the beam"):
        modes.at([1.0, 10.5], model)
    with pytest.raises(InputError, match=r"stations\[0\] = nan"):
        modes.at([np.nan], model)
    with pytest.raises(InputError, match="stations"):
        modes.at([], model)
    with pytest.raises(InputError, match="what"):
        modes.at([1.0], model, what=("curvature",))
    with pytest.raises(InputError, match="side"):
        modes.at([1.0], model, side="left")
    with pytest.raises(InputError, match="model"):
        modes.at([1.0], beam(5))
    with pytest.raises(InputError, match=r"model = 'misfit .* in mode 3'"):
        modes.at([1.0], StickModel.uniform(LENGTH, 4, EI=1.1 * EI, KAG=np.inf, rhoA=RHOA))
    s = model.clamp(0.0).static(forces=[(LENGTH, 1.0)])
    with pytest.raises(InputError, match="model"):
        s.at([1.0], beam(5).clamp(0.0))
    with pytest.raises(InputError, match="model"):
        s.at([1.0], beam(4, KAG=1e6).clamp(0.0))   # same mesh, other stiffness


def test_module_example_runs():
    result = doctest.testmod(beams.sampling, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0


def test_a_configuration_solves_its_modes_with_extra_stations():
    """Configuration.modes(stations=...) adds the nodes, as StickModel.modes does, and the
    frequencies move only by the finer mesh (the first bending mode, 1e-4)."""
    from loads.vehicle import default_vehicle

    cfg = default_vehicle().configuration("flight", 60.0)
    fine = cfg.modes(8, stations=(16.123,))
    assert np.any(np.isclose(fine.x, 16.123))
    coarse = cfg.modes(8)
    el = fine.n_rigid
    np.testing.assert_allclose(fine.frequency[el:], coarse.frequency[el:], rtol=1e-4)

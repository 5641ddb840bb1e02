"""Values anywhere for transients (:func:`loads.response.recovery.transient_at`): moment,
shear and elastic deflection histories at stations that are not nodes, from the modal and
pseudostatic fields at each station (:mod:`beams.sampling`), summed as :func:`recover`
sums them at the element ends.

At the nodes: :func:`recover`'s element-end histories, both methods, both sides, with
and without a follower thrust. Between them: convergence to a fine mesh at the element's
rate (4 for the Hermite element with consistent mass; straight lines between nodes at
2), the element's balance ``dM/dx = -V``, and both methods' deflection equal with every
mode kept. Then bad input, refused before any work.

Cost: about 30 small eigen-solves (8-256 elements); about 3 s.
"""

import dataclasses
import doctest
import warnings

import numpy as np
import pytest

import loads.response.recovery as recovery
from beams import StickModel
from beams.assembly import assemble_model
from fem import CoarseStepWarning
from fem.errors import InputError
from loads.response.recovery import (
    METHODS,
    StationHistories,
    integrate,
    load_case,
    modal_system,
    recover,
    transient_at,
)

L, EI, KAG, RHOA = 10.0, 2.0e7, 5.0e8, 120.0   # the stocky free beam of test_recovery
A_X, GIMBAL = 30.0, L                           # follower thrust ~3 g, gimbal at the aft end
ENGINE = dict(forces=[(L, 1.0e3)])              # lateral engine force at the aft end
SPREAD = dict(moments=[(6.0, 500.0)], distributed=([1.0, 7.0], [100.0, 300.0]))
#: Inside elements of every mesh used here (8..256 equal elements on [0, 10]).
INSIDE = np.array([0.7, 3.3, 4.6, 7.1, 9.6])


def beam(n_el: int = 12, rhoI: float = 0.3) -> StickModel:
    return StickModel.uniform(L, n_el, EI, KAG, RHOA, rhoI=rhoI).add_mass(2.0, 50.0, 4.0)


def transient(model, n_modes, patterns, a=0.0, gimbal=None, complete=False):
    """System, two-pattern case (a ramp, a sine) and the modal history, 0.2 s."""
    if complete:  # every mode: no truncation
        n_dof = assemble_model(model, (L,) if gimbal is not None else ()).n_dof
        n_modes = n_dof - model.n_rigid
    system = modal_system(model, n_modes, patterns, a, gimbal)
    t = np.linspace(0.0, 0.2, 401)
    histories = np.vstack([np.clip(t / 0.01, 0.0, 1.0), np.sin(40.0 * t)])[:len(patterns)]
    case = load_case(model, patterns, histories, t)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)  # every mode: exact anyway
        history = integrate(system, case, 0.03)
    return system, case, history


@pytest.fixture(scope="module", params=["ground", "flight"])
def loaded(request):
    """12 elements, 8 elastic modes, an engine force and a spread pattern; free, or in
    flight with the follower thrust (left vectors, the rigid pair integrated)."""
    a, gimbal = (0.0, None) if request.param == "ground" else (A_X, GIMBAL)
    return transient(beam(), 8, [ENGINE, SPREAD], a, gimbal)


# --- at the nodes: recover's element-end histories ---------------------------------------

@pytest.mark.parametrize("method", METHODS)
def test_at_every_node_equal_to_recovers_element_end_histories(loaded, method):
    """Aft of a node the station is the forward end of its element (``xi = 0``): the
    fields' end values themselves, summed in recover's order, so equal to round-off
    (measured: 0). Forward of it it is the aft end of the previous element, where
    the piece balanced over the whole element meets the element's end forces: measured
    within 4e-13 of the peak in flight, 6e-15 on the ground; 1e-11 allows for the
    sub-element integrals' round-off on other meshes. Under a follower thrust this
    includes the rigid pair's loads and the left-mean-axes shift of the static loads."""
    system, case, history = loaded
    rec = recover(system, case, history, method)
    x = system.modes.x
    aft = transient_at(system, case, history, x, method, side="aft")
    fwd = transient_at(system, case, history, x, method, side="fwd")
    assert aft.moment.shape == (x.size, case.t.size) and aft.deflection is None
    for name in ("moment", "shear"):
        end = getattr(rec, name)
        size = np.abs(end).max()
        assert np.abs(getattr(aft, name)[:-1] - end[:, 0]).max() <= 1e-13 * size, name
        assert np.abs(getattr(fwd, name)[1:] - end[:, 1]).max() <= 1e-11 * size, name
        # the ends of the beam have one section: both sides give it
        assert np.abs(getattr(aft, name)[-1] - end[-1, 1]).max() <= 1e-11 * size, name
        assert np.abs(getattr(fwd, name)[0] - end[0, 0]).max() <= 1e-13 * size, name
    # a node passed with round-off on it is that node (beams.mesh.MERGE_TOL)
    near = transient_at(system, case, history, [x[5] * (1 + 1e-13)], method)
    assert near.xi[0] == 0.0 and near.element[0] == 5
    # one row through the matrix products instead of all: another summation order
    np.testing.assert_allclose(near.moment[0], aft.moment[5], rtol=0,
                               atol=1e-13 * np.abs(aft.moment).max())
    # a tuple of arrays (frozen, read-only: results are shared)
    assert isinstance(aft, StationHistories) and not aft.moment.flags.writeable


def test_deflection_at_nodes_is_the_elastic_modal_sum(loaded):
    """Mode displacement's deflection at the nodes is ``X_e q_e`` of the kept modes, the
    same product of the same numbers: 1e-13 of the peak (summation order only)."""
    system, case, history = loaded
    el = system.elastic
    v = transient_at(system, case, history, system.modes.x, "mode_displacement",
                     n_modes=5, what=("deflection", "rotation"))
    for name in ("deflection", "rotation"):
        ref = getattr(system.modes, name)[:, el][:, :5] @ history.q[:5]
        assert np.abs(getattr(v, name) - ref).max() <= 1e-13 * np.abs(ref).max(), name


@pytest.mark.parametrize("flying", [False, True])
def test_every_mode_kept_both_methods_deflect_alike_between_nodes(flying):
    """With every mode kept, mode acceleration's ``x_s g - X_e c`` is ``X_e q_e``
    (``c = Lambda^-1 p - q`` by the equation of motion, ``x_s = X_e Lambda^-1 Y_e^T F``
    on the mean axes): the deflection, rotation and slope of both methods agree at any
    station. Round-off of a sum over every mode scaled by 1 / w^2: measured 2e-14
    (ground) to 7e-14 (flight) of the peak; 1e-11. In flight the static deflection must
    be moved to the left mean axes: the shift ``X_r beta`` is far above that."""
    a, gimbal = (A_X, GIMBAL) if flying else (0.0, None)
    model = beam()
    system, case, history = transient(model, 0, [ENGINE], a, gimbal, complete=True)
    what = ("deflection", "rotation", "slope")
    ma = transient_at(system, case, history, INSIDE, what=what)
    md = transient_at(system, case, history, INSIDE, "mode_displacement", what=what)
    for name in what:
        size = np.abs(getattr(md, name)).max()
        assert np.abs(getattr(ma, name) - getattr(md, name)).max() <= 1e-11 * size, name
    if flying:
        md_ = system.modes
        x_b = model.static(**ENGINE, axial_acceleration=a, thrust_station=gimbal,
                           stations=tuple(md_.x.tolist())).vector
        beta = md_.left_vectors[:, :2].T @ (system.assembled.mass @ x_b)
        shift = md_.at(INSIDE, model, "deflection").deflection[:, :2] @ beta
        # measured 2.8e-3 of the peak deflection: 1e8 times the tolerance above
        assert np.abs(shift).max() >= 1e-4 * np.abs(ma.deflection).max()


# --- between the nodes: the element's rate ------------------------------------------------

def euler_moment(n_el: int, stations):
    """Euler-Bernoulli free beam (no shear deformation, no rotary inertia), engine force
    ramped over 20 ms then held, 4 elastic modes, mode acceleration: the moment history
    at ``stations`` and, for comparison, straight lines between the nodes' histories."""
    model = StickModel.uniform(L, n_el, EI=EI, KAG=np.inf, rhoA=RHOA)
    system = modal_system(model, 4, [ENGINE])
    t = np.arange(0.0, 0.3, 5e-4)
    case = load_case(model, [ENGINE], np.clip(t / 0.02, 0.0, 1.0), t)
    history = integrate(system, case, 0.02)
    v = transient_at(system, case, history, stations, what="moment")
    rec = recover(system, case, history).moment
    nodes = np.vstack([rec[:, 0], rec[-1:, 1]])      # the nodes' aft sections, then the end
    line = np.array([np.interp(stations, system.modes.x, nodes[:, j])
                     for j in range(t.size)]).T
    return v.moment, line


def test_moment_between_nodes_converges_at_the_elements_rate():
    """Expected order 4. The Hermite element with consistent mass gets eigenvalues and
    equilibrium-recovered modal loads at O(h^4) (beams.sampling measures 3.8-3.9 inside
    elements for modes), and the modal histories follow the eigenvalues and modal forces
    at the same order (the time integration is exact, the step the same on every mesh);
    the pseudostatic part, a nodal force balanced by a linear inertia load, is exact.
    Differentiating the cubic (``EI u''``) would give O(h^2); so do straight lines between
    the nodes (error ``h^2 M'' / 8``, ``M'' = rhoA u''`` the inertia load). Errors are
    the largest over the history, relative to the peak moment anywhere (the moment
    vanishes at the free ends). Reference: 256 elements, ~1e-4 of the 32-element error
    at this rate. Measured over 8-32 elements, per station: fitted rates 3.86-3.92
    (halvings 3.76-3.97), 5.7e-6 of the peak on 32; straight lines 1.88-2.27 and 10-2600
    times worse."""
    meshes = np.array([8, 16, 32])
    ref, _ = euler_moment(256, INSIDE)
    scale = np.abs(ref).max()
    err, line_err = [], []
    for n in meshes:
        moment, line = euler_moment(int(n), INSIDE)
        err.append(np.abs(moment - ref).max(axis=1) / scale)          # per station
        line_err.append(np.abs(line - ref).max(axis=1) / scale)
    err, line_err = np.array(err), np.array(line_err)
    slope = -np.polyfit(np.log(meshes), np.log(err), 1)[0]
    line_slope = -np.polyfit(np.log(meshes), np.log(line_err), 1)[0]
    assert np.all((3.6 < slope) & (slope < 4.2)), slope   # 4, less the pre-asymptotic 8
    # 2, the interpolant's; the station 0.7 m in the nose element, where M ~ x^2, wanders
    assert np.all((1.6 < line_slope) & (line_slope < 2.5)), line_slope
    assert err[-1].max() < 1e-5                            # measured 5.7e-6 (on 32)
    assert np.all(err < line_err / 5), line_err / err     # measured 10 times at least


def test_moment_slope_is_minus_the_shear_inside_an_element():
    """:mod:`beams.conventions`: ``dM/dx = -V`` with no distributed couple (no rotary
    inertia here; a distributed lateral load and inertia change ``V``, not this). The
    station recovery balances the piece ``[x_1, x]`` exactly, so this holds inside the
    element up to the central difference's own error, ``h^2 |M'''| / 6`` (``|M'''|``
    estimated from a wide third difference in the same element) plus the round-off of
    dividing by ``2h`` (``|M| eps / h``); both are taken twice. Measured: 3.8e-7 N against
    a bound of 7.7e-7 N (the truncation term, as expected), shear up to 560 N; with the
    beam's rotary inertia back the residual is ``rhoI psi''``, 0.6 N."""
    model = beam(rhoI=0.0)
    system, case, history = transient(model, 8, [ENGINE, SPREAD])
    x0, h, H = 4.6, 1e-4, 0.05   # element [4.17, 5.0] (12 elements, a node at 2.0)
    xs = x0 + np.array([-2 * H, -H, -h, 0.0, h, H, 2 * H])
    v = transient_at(system, case, history, xs)
    assert np.unique(v.element).size == 1                 # one element: no kink between
    M, V = v.moment, v.shear
    dM = (M[4] - M[2]) / (2 * h)
    third = np.abs(M[6] - 2 * M[5] + 2 * M[1] - M[0]) / (2 * H**3)
    bound = 2 * (h**2 / 6 * third + np.abs(M).max() * np.finfo(float).eps / h)
    assert np.all(np.abs(dM + V[3]) <= bound + 1e-12 * np.abs(V).max())
    assert np.abs(V[3]).max() > 1e4 * bound.max()           # the check is not vacuous


# --- bad input, before any work -----------------------------------------------------------

@pytest.mark.parametrize("change, field", [
    (dict(stations=[3.3, 11.0]), "stations[1]"),
    (dict(stations=[-0.5]), "stations[0]"),
    (dict(stations=[1.0, np.nan]), "stations[1]"),
    (dict(stations=[]), "stations"),
    (dict(method="direct"), "method"),
    (dict(n_modes=9), "n_modes"),
    (dict(n_modes=-1), "n_modes"),
    (dict(n_modes=2.5), "n_modes"),
    (dict(n_modes=float("nan")), "n_modes"),
    (dict(what="torque"), "what"),
    (dict(what=()), "what"),
    (dict(side="up"), "side"),
])
def test_bad_input_is_refused_by_name_before_any_work(loaded, monkeypatch, change, field):
    system, case, history = loaded

    def no_work(*args, **kwargs):
        raise AssertionError("computed before the input was checked")

    monkeypatch.setattr(recovery, "modes_at", no_work)
    monkeypatch.setattr(recovery, "_pattern_statics", no_work)
    args = dict(stations=[3.3], method="mode_acceleration", n_modes=None,
                what=("moment", "shear"), side="aft") | change
    with pytest.raises(InputError) as err:
        transient_at(system, case, history, **args)
    assert err.value.field == field and str(err.value).startswith(field)


def test_mismatched_case_history_and_system_are_refused(loaded, monkeypatch):
    """A case with the wrong patterns, a history of other modes or of other samples, a
    flight system's history without its rigid pair: named, before any work; a system
    whose static loads are not its model's, named once they are re-solved."""
    system, case, history = loaded
    monkeypatch.setattr(recovery, "modes_at", lambda *a, **k: pytest.fail("computed"))
    one = load_case(system.model, [ENGINE], case.histories[0], case.t)
    with pytest.raises(InputError, match="^case"):
        transient_at(system, one, history, [3.3])
    with pytest.raises(InputError, match=r"^history\.q "):
        transient_at(system, case, dataclasses.replace(history, q=history.q[:4]), [3.3])
    short = load_case(system.model, system.patterns, case.histories[:, :-1], case.t[:-1])
    with pytest.raises(InputError, match=r"^history\.q "):
        transient_at(system, short, history, [3.3])
    if system.modes.follower:
        with pytest.raises(InputError, match=r"^history\.q_rigid"):
            transient_at(system, case, dataclasses.replace(history, q_rigid=None), [3.3])
    monkeypatch.undo()
    other = dataclasses.replace(system, static_moment=1.01 * system.static_moment)
    with pytest.raises(InputError, match=r"^system\.static_moment"):
        transient_at(system=other, case=case, history=history, stations=[3.3])
    # mode displacement needs no static loads: the same system is fine there
    assert transient_at(other, case, history, [3.3], "mode_displacement").moment.shape == (
        1, case.t.size)


def test_doctests_run():
    """pytest here collects no doctests: the module's example runs here."""
    assert doctest.testmod(recovery, verbose=False).failed == 0

"""Launchers with several supports and the sequential release of a rail
(loads.analyses.release: release_schedule, release_phases, phased_response)."""

import re
import warnings
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sl
from scipy.integrate import solve_ivp

from beams import StickModel
from beams.assembly import assemble_model
from beams.conventions import node_section, section_loads
from beams.loading import checked, load_vectors
from fem import CoarseStepWarning
from fem.errors import InputError
from loads.analyses.release import (
    SupportRelease,
    launch_in_wind,
    launch_release,
    liftoff_acceleration,
    release_schedule,
)
from loads.report.release import release_lines
from loads.vehicle import default_vehicle, load_vehicle
from loads.vehicle.model import Launcher, Support
from tests.conftest import vehicle_copy

# A small uniform beam on two rail shoes (lateral springs only): 14 DOF, so that an
# explicit solve_ivp of the whole model at tight tolerance runs in about a second.
L, EI, KAG, RHOA, RHOI = 10.0, 1.0e7, 1.0e12, 100.0, 25.0
X_FWD, X_AFT, K_SHOE = 3.0, 8.0, 1.0e7
W = 100.0  # N/m along the whole beam
T_FWD, T_AFT = 0.05, 0.10  # s: release times of the two shoes


def rail_beam(n_el: int = 6) -> StickModel:
    return (StickModel.uniform(L, n_el, EI, KAG, RHOA, RHOI)
            .add_spring(X_FWD, K_SHOE).add_spring(X_AFT, K_SHOE))


def drag(model: StickModel):
    return checked(model, distributed=([0.0, L], [W, W]))


def n_free_elastic(model: StickModel, loads) -> int:
    return assemble_model(model.free(), loads.stations() + (X_FWD, X_AFT)).n_dof - 2


SCHEDULE = (SupportRelease(T_FWD, (X_FWD,), ("forward shoe",)),
            SupportRelease(T_AFT, (X_AFT,), ("aft shoe",)))


# --- the rail vehicle: the default vehicle on two shoes --------------------------------

RAIL_TOML = """[launcher]
height = 3.0
release = "sequential"

[[launcher.support]]
name = "forward shoe"
x = 12.0
lateral = 2.0e8
travel = 0.5

[[launcher.support]]
name = "aft shoe"
x = 30.0
lateral = 1.0e9
axial = 1.76e9
travel = 1.0
"""


def with_launcher(text: str, launcher: str = RAIL_TOML) -> str:
    """The default vehicle file with its single-support [launcher] table replaced."""
    new, n = re.subn(r"\[launcher\]\n(?:[a-z]+ = .*\n)+", launcher, text)
    assert n == 1
    return new


def rail_vehicle(release: str = "sequential", fwd_travel: float = 0.5,
                 aft_travel: float = 1.0):
    rail = Launcher((Support(12.0, lateral=2.0e8, travel=fwd_travel, name="forward shoe"),
                     Support(30.0, lateral=1.0e9, axial=1.76e9, travel=aft_travel,
                             name="aft shoe")), height=3.0, release=release)
    return replace(default_vehicle(), launcher=rail)


@pytest.fixture(scope="module")
def rail_study():
    v = rail_vehicle()
    return v, launch_in_wind(v, n_modes=4, constrained_modes=0, undamped=False,
                             duration=1.0)


# --- the schedule ------------------------------------------------------------------


def test_release_times_are_those_of_constant_acceleration(rail_study):
    """t = sqrt(2 d / a), a = (T - m g) / m with the first stage's thrust and the lift-off
    mass; the transient's phases switch at those times, on the supports not yet
    released, and the output names them."""
    v, st = rail_study
    m = v.configuration("launcher").model.mass_properties().mass
    a = (v.stages[0].thrust - m * v.g) / m
    assert st.liftoff_acceleration == pytest.approx(a, rel=1e-12)
    assert [ev.time for ev in st.schedule] == pytest.approx(
        [np.sqrt(2 * 0.5 / a), np.sqrt(2 * 1.0 / a)], rel=1e-12)
    assert [ev.names for ev in st.schedule] == [("forward shoe",), ("aft shoe",)]
    assert [(p.start, p.held) for p in st.phases] == [
        (0.0, (12.0, 30.0)), (st.schedule[0].time, (30.0,)), (st.schedule[1].time, ())]
    text = "\n".join(release_lines(st))
    assert "sequential release" in text
    for ev in st.schedule:
        assert f"t = {ev.time:.4g} s: {ev.names[0]}" in text


def test_the_release_report_names_the_times_supports_and_phases(rail_study, tmp_path):
    from loads.report.release import release_output

    _, st = rail_study
    out = release_output(st, "rail", tmp_path)
    assert out.data["release"] == "sequential"
    assert [(r["time_s"], r["supports"]) for r in out.data["releases"]] == [
        (ev.time, list(ev.names)) for ev in st.schedule]
    assert [p["held_stations"] for p in out.data["phases"]] == [[12.0, 30.0], [30.0], []]
    assert any(line.startswith("sequential release") for line in out.summary)
    assert (tmp_path / "release.png").stat().st_size > 0


def test_a_file_rail_gives_the_same_schedule_as_the_constructor(tmp_path):
    v_file = load_vehicle(vehicle_copy(tmp_path, with_launcher))
    v = rail_vehicle()
    assert v_file.launcher == v.launcher
    assert release_schedule(v_file.launcher, 3.0) == release_schedule(v.launcher, 3.0)


def test_intermediate_phase_has_the_modes_of_the_vehicle_on_the_aft_shoe(rail_study):
    """Between the two releases the vehicle rides on the aft shoe alone: its phase's
    modes are those of the stick model with that spring only (no axial load), which
    rocks about it (one rigid-body mode). Same solver on the same mesh: 1e-9."""
    v, st = rail_study
    mid = st.phases[1]
    free = v.configuration("launcher").model.free()
    n_elastic = mid.system.modes.n - mid.system.modes.n_rigid
    alone = free.add_spring(30.0, 1.0e9).modes(n_elastic, stations=(12.0, 30.0)
                                               + st.system.patterns[0].stations())
    assert mid.system.modes.n_rigid == alone.n_rigid == 1
    np.testing.assert_allclose(mid.frequencies, alone.frequency[1:], rtol=1e-9)
    # and not those of the two-shoe phase (the test could tell the supports apart)
    k = min(st.phases[0].frequencies.size, mid.frequencies.size)
    assert np.max(np.abs(st.phases[0].frequencies[:k] / mid.frequencies[:k] - 1)) > 0.1


def test_intermediate_phase_frequencies_against_a_dense_eigensolution():
    """The beam on its aft shoe alone: the elastic frequencies of the phase against
    scipy.linalg.eigh of K + k e e^T (the spring added by hand) and M, the zero
    eigenvalue of the rocking about the shoe left out. Different LAPACK drivers on a
    14-DOF problem: round-off, 1e-9 relative."""
    model = rail_beam()
    ld = drag(model)
    st = launch_release(model, ld, n_modes=n_free_elastic(model, ld), dampings=(0.0,),
                        constrained_modes=0, duration=0.2, dt=1e-3, schedule=SCHEDULE)
    mid = st.phases[1]
    asm = assemble_model(model.free(), ld.stations() + (X_FWD, X_AFT))
    K = asm.stiffness.toarray()
    dof = asm.mesh.node_dofs("u")[int(np.argmin(np.abs(asm.mesh.x - X_AFT)))]
    K[dof, dof] += K_SHOE
    lam = sl.eigh(K, asm.mass.toarray(), eigvals_only=True)
    assert abs(lam[0]) < 1e-9 * lam[1] and lam[1] > 0       # one rigid-body mode
    f = np.sqrt(lam[1:]) / (2 * np.pi)
    assert mid.system.modes.n_rigid == 1
    np.testing.assert_allclose(mid.frequencies, f[: mid.frequencies.size], rtol=1e-9)


# --- the transient -----------------------------------------------------------------


def test_sequential_release_at_lift_off_is_the_simultaneous_release():
    """Every support let go at t = 0 through the phase machinery (closed-form modal
    response) against the simultaneous release (fem.solve_modal's exact recurrence):
    the same modes, the same start, two exact solutions: round-off over ~2000 steps
    (measured 1e-13), bound 1e-10 of the largest moment."""
    model = rail_beam(10)
    ld = drag(model)
    kw = dict(n_modes=8, dampings=(0.0, 0.02), constrained_modes=1, duration=0.3)
    simultaneous = launch_release(model, ld, **kw)
    sequential = launch_release(model, ld, **kw,
                                schedule=(SupportRelease(0.0, (X_FWD, X_AFT)),))
    assert not simultaneous.sequential and sequential.sequential
    assert sequential.dt == simultaneous.dt and sequential.duration == simultaneous.duration
    for key, a in simultaneous.responses.items():
        b = sequential.responses[key]
        scale = np.abs(a.loads.moment).max()
        assert np.abs(a.loads.moment - b.loads.moment).max() <= 1e-10 * scale
        assert np.abs(a.loads.shear - b.loads.shear).max() <= 1e-10 * np.abs(
            a.loads.shear).max()
        assert np.abs(a.peak_moment - b.peak_moment).max() <= 1e-10 * scale
        np.testing.assert_allclose(b.coefficients, a.coefficients, rtol=1e-12,
                                   atol=1e-12 * np.abs(a.coefficients).max())


def test_a_rail_whose_shoes_all_travel_zero_is_the_simultaneous_release():
    """Through the vehicle: release = "sequential" with every travel 0 is one group at
    t = 0, the same loads as release = "simultaneous" (round-off, as above)."""
    kw = dict(n_modes=4, constrained_modes=0, duration=0.2)
    a = launch_in_wind(rail_vehicle("simultaneous"), **kw)
    b = launch_in_wind(rail_vehicle("sequential", 0.0, 0.0), **kw)
    assert [ev.time for ev in b.schedule] == [0.0] and b.sequential
    for key, ra in a.responses.items():
        rb = b.responses[key]
        scale = np.abs(ra.loads.moment).max()
        assert np.abs(ra.loads.moment - rb.loads.moment).max() <= 1e-10 * scale


def test_a_vanishing_first_phase_carries_the_state_across_exactly():
    """Every mode kept: a first shoe released 1e-12 s after lift-off gives, from the
    first sample on, the simultaneous release. The state handed over is X_s + Phi (q -
    Q/w^2) projected with M, exact when no mode is truncated; the time shift of 1e-12 s
    at the highest mode's rate (7e3 rad/s) is ~1e-8 of the moments: bound 1e-7."""
    model = rail_beam()
    ld = drag(model)
    n = n_free_elastic(model, ld)
    kw = dict(n_modes=n, dampings=(0.0,), constrained_modes=0, duration=0.1, dt=1e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)  # exact at the samples
        a = launch_release(model, ld, **kw)
        b = launch_release(model, ld, **kw, schedule=(
            SupportRelease(1e-12, (X_FWD,)), SupportRelease(1e-12, (X_AFT,))))
    ma = a.responses[("steady wind", 0.0)].loads.moment[:, :, 1:]
    mb = b.responses[("steady wind", 0.0)].loads.moment[:, :, 1:]
    assert np.abs(ma - mb).max() <= 1e-7 * np.abs(ma).max()


def _direct_release(model, ld, start, t, zeta):
    """Moments (n_el, 2, n_t) of the whole model integrated by solve_ivp (DOP853, rtol
    1e-10) phase by phase, the shoes' springs added by hand and switched off at the
    release times; damping C = M Phi diag(2 zeta w) Phi^T M from each phase's complete
    dense eigensolution; loads k d + m a* - f with a* = M^-1 (F - K x), as mode
    acceleration recovers them."""
    asm = assemble_model(model.free(), ld.stations() + (X_FWD, X_AFT))
    n = asm.n_dof
    M, K0 = asm.mass.toarray(), asm.stiffness.toarray()
    M_inv = np.linalg.inv(M)
    F, f_el = load_vectors(asm, ld)
    u = asm.mesh.node_dofs("u")
    X, A = np.zeros((n, t.size)), np.zeros((n, t.size))
    y = np.concatenate([start, np.zeros(n)])
    for a, b, held in ((0.0, T_FWD, (X_FWD, X_AFT)), (T_FWD, T_AFT, (X_AFT,)),
                       (T_AFT, np.inf, ())):
        K = K0.copy()
        for x in held:
            dof = u[int(np.argmin(np.abs(asm.mesh.x - x)))]
            K[dof, dof] += K_SHOE
        lam, V = sl.eigh(K, M)
        MV = M @ V
        C = (MV * (2 * zeta * np.sqrt(np.clip(lam, 0.0, None)))) @ MV.T
        J = np.block([[np.zeros((n, n)), np.eye(n)], [-M_inv @ K, -M_inv @ C]])
        c = np.concatenate([np.zeros(n), M_inv @ F])
        sol = solve_ivp(lambda _, s, J=J, c=c: J @ s + c, (a, min(b, t[-1])), y,
                        method="DOP853", rtol=1e-10, atol=1e-14, dense_output=True)
        inside = (t >= a) & (t < b)
        Y = sol.sol(t[inside])
        X[:, inside] = Y[:n]
        A[:, inside] = M_inv @ (F[:, None] - K @ Y[:n])
        y = sol.y[:, -1]
    d, dd = X[asm.mesh.element_dofs], A[asm.mesh.element_dofs]
    end = (np.einsum("eij,ejt->eit", asm.k_element, d)
           + np.einsum("eij,ejt->eit", asm.m_element, dd) - f_el[:, :, None])
    return section_loads(end)[0]


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_two_shoe_release_matches_a_direct_integration_of_the_model(zeta):
    """Every mode kept in every phase, the phased modal solution is exact: against
    solve_ivp of M x'' + C x' + K(t) x = F with the shoes switched off at 0.05 and
    0.10 s, the peak base moment (just forward of the aft shoe) and the moment history
    between the shoes (x = 5) agree to 1e-7 of the peak (measured 1e-9: solve_ivp's
    rtol over ~500 cycles of the highest mode). A simultaneous release differs by
    > 1 %: the test sees the phases."""
    model = rail_beam()
    ld = drag(model)
    n = n_free_elastic(model, ld)
    kw = dict(n_modes=n, dampings=(zeta,), constrained_modes=0, duration=0.2, dt=5e-4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)  # exact at the samples
        st = launch_release(model, ld, **kw, schedule=SCHEDULE)
        sim = launch_release(model, ld, **kw)
    r = st.response("steady wind", zeta)
    ref = _direct_release(model, ld, r.start.displacement, r.loads.t, zeta)
    peak = np.abs(ref).max()
    base = node_section(st.element_x, X_AFT, "fwd")
    # the reported peak is the true one, between samples: the direct solution's dense
    # output 64x finer around it reaches it (the samples alone miss it by 3e-5)
    tp = float(r.peak_moment_time[-1][base])
    fine = np.linspace(max(tp - 5e-4, 0.0), min(tp + 5e-4, r.loads.t[-1]), 129)
    t_all = np.union1d(r.loads.t, fine)
    dense = _direct_release(model, ld, r.start.displacement, t_all, zeta)[base]
    near = dense[np.isin(t_all, fine)]
    assert r.peak_moment[-1][base] == pytest.approx(np.abs(near).max(), abs=1e-7 * peak)
    mid = node_section(st.element_x, 5.0)
    assert np.abs(r.loads.moment[mid] - ref[mid]).max() <= 1e-7 * peak
    assert np.abs(r.loads.moment - ref).max() <= 1e-7 * peak
    other = sim.response("steady wind", zeta).loads.moment
    assert np.abs(other[mid] - ref[mid]).max() > 1e-2 * peak


def test_the_held_phase_keeps_the_pre_release_moment_until_the_first_release():
    """Rest at the static state of the launcher model without axial load: until the
    forward shoe lets go, nothing moves (round-off), after it the moments change."""
    model = rail_beam()
    ld = drag(model)
    st = launch_release(model, ld, n_modes=6, dampings=(0.0,), constrained_modes=0,
                        duration=0.2, schedule=SCHEDULE)
    r = st.response("steady wind", 0.0)
    before = r.loads.t < T_FWD
    pre = r.start.moment[:, :, None]
    scale = np.abs(pre).max()
    assert np.abs(r.loads.moment[:, :, before] - pre).max() <= 1e-9 * scale
    assert np.abs(r.loads.moment[:, :, ~before] - pre).max() > 0.05 * scale


# --- bad inputs --------------------------------------------------------------------


def one_line(err: pytest.ExceptionInfo) -> str:
    text = str(err.value)
    assert "\n" not in text
    return text


def test_sequential_release_needs_thrust_above_the_weight():
    v = rail_vehicle()
    weak = replace(v, stages=(replace(v.stages[0], thrust=9.0e5),) + v.stages[1:])
    with pytest.raises(InputError) as err:
        launch_in_wind(weak, n_modes=4, constrained_modes=0)
    text = one_line(err)
    assert "thrust = 900000.0" in text and "weight" in text
    with pytest.raises(InputError, match="thrust"):
        liftoff_acceleration(1.0e3, 200.0, 9.80665)


def test_sequential_release_needs_thrust_above_the_weight_from_a_file(tmp_path):
    path = vehicle_copy(tmp_path, lambda s: with_launcher(s).replace(
        "thrust = 1.44e6", "thrust = 1.0e6", 1))
    v = load_vehicle(path)
    with pytest.raises(InputError) as err:
        launch_in_wind(v, n_modes=4, constrained_modes=0)
    assert "[[stage]] #1" in one_line(err) and "thrust = 1000000.0" in one_line(err)


def test_negative_travel_is_refused():
    with pytest.raises(InputError) as err:
        Support(12.0, lateral=1.0e8, travel=-1.0)
    assert "travel = -1.0" in one_line(err)


def test_negative_travel_is_refused_from_a_file(tmp_path):
    path = vehicle_copy(tmp_path, lambda s: with_launcher(s).replace(
        "travel = 0.5", "travel = -0.5"))
    with pytest.raises(InputError) as err:
        load_vehicle(path)
    assert "[[launcher.support]] #1 travel = -0.5" in one_line(err)


def test_sequential_release_needs_two_supports():
    with pytest.raises(InputError) as err:
        Launcher((Support(30.0, lateral=1.0e9),), release="sequential")
    assert "release = 'sequential'" in one_line(err)


def test_sequential_release_needs_two_supports_from_a_file(tmp_path):
    path = vehicle_copy(tmp_path, lambda s: s.replace(
        "[launcher]\n", '[launcher]\nrelease = "sequential"\n', 1))
    with pytest.raises(InputError) as err:
        load_vehicle(path)
    assert "[launcher] release = 'sequential'" in one_line(err)


@pytest.mark.parametrize("schedule, field", [
    ((SupportRelease(0.1, (5.0,)), SupportRelease(0.2, (X_FWD, X_AFT))), "stations"),
    ((SupportRelease(0.1, (X_FWD,)),), "never released"),
    ((SupportRelease(0.2, (X_FWD,)), SupportRelease(0.1, (X_AFT,))), "schedule[1] time"),
    ((SupportRelease(0.1, (X_FWD,)), SupportRelease(0.2, (X_FWD, X_AFT))), "stations"),
])
def test_bad_schedule_names_the_field(schedule, field):
    model = rail_beam()
    with pytest.raises(InputError, match=re.escape(field)):
        launch_release(model, drag(model), n_modes=4, schedule=schedule)


def test_bad_support_release_names_the_field():
    with pytest.raises(InputError, match="time"):
        SupportRelease(-1.0, (X_FWD,))
    with pytest.raises(InputError, match="stations"):
        SupportRelease(0.0, ())
    with pytest.raises(InputError, match="names"):
        SupportRelease(0.0, (X_FWD, X_AFT), ("one",))

"""Launch in a wind: modal expansion of the pre-release state and the free-free
transient (loads.analyses.release)."""

import warnings

import numpy as np
import pytest

from beams import StickModel
from beams.assembly import assemble_model
from beams.loading import checked
from fem import CoarseStepWarning
from fem.errors import InputError
from loads.analyses.release import launch_release
from loads.response.recovery import LoadCase, direct

L, EI, KAG, RHOA = 10.0, 1.0e7, 1.0e12, 100.0
W = 100.0  # N/m on the forward half: its inertia-relief moment is not zero


def cantilever(n_el: int) -> StickModel:
    """Uniform beam standing on a clamp at its base (x = L)."""
    return StickModel.uniform(L, n_el, EI, KAG, RHOA).clamp(L)


def forward_load(model: StickModel):
    return checked(model, distributed=([0.0, L / 2], [W, W]))


def release(model, n_modes, **kw):
    kw.setdefault("dampings", (0.0,))
    kw.setdefault("constrained_modes", 0)
    return launch_release(model, forward_load(model), n_modes=n_modes, **kw)


def test_pre_release_moment_is_the_cantilever_closed_form():
    """The start: M(x) = W x^2 / 2 forward of L/2, W L/2 (x - L/4) aft of it (aft part
    on forward part, this package's sign)."""
    st = release(cantilever(20), 4, duration=0.01)
    x = st.element_x[:, 1]
    exact = np.where(x <= L / 2, W * x**2 / 2, W * L / 2 * (x - L / 4))
    m = st.starts[0].moment[:, 1]
    assert np.allclose(m, exact, rtol=1e-10, atol=1e-9 * exact.max())


def test_complete_expansion_reproduces_the_initial_moment_away_from_the_base():
    """Sum a_n m_n over every free-free mode is k X0 + m A0 with A0 = -M^-1 K X0, the
    state just after release; it differs from the pre-release moment only by the
    consistent-mass share of the vanished base reaction, m_el (M^-1 R)_el, which decays
    by ~3.7 per element from the base (ten elements away: < 1e-5 of the peak), and the
    like share of the load's step at L/2, of the same size there."""
    model = cantilever(20)
    n_dof = assemble_model(model.free()).n_dof
    st = release(model, n_dof - 2, duration=0.01)
    r = st.responses[("steady wind", 0.0)]
    pre = r.start.moment[:, 1]
    err = np.abs(r.expansion_moment[-1][:, 1] - pre) / np.abs(pre).max()
    x = st.element_x[:, 1]
    assert err[x <= L / 2].max() < 1e-5
    aft = err[11:19]                     # from one element aft of the step at L/2
    ratio = aft[1:] / aft[:-1]           # growth toward the base, element by element
    assert np.all(ratio > 3.0), ratio


def test_expansion_converges_like_one_over_n():
    """Free-free modes carry no moment at the base, where the start's moment is largest,
    so the truncated expansion converges like a sine series of a function that does not
    vanish at the boundary: pointwise error ~ 1/N along the whole vehicle (seed 001
    Fig. 19 shows the same slow approach). Fitted slope over N = 5..38: -1 +- 0.4."""
    st = release(cantilever(40), 38, duration=0.01)
    r = st.responses[("steady wind", 0.0)]
    pre = r.start.moment[:, 1]
    fwd = st.element_x[:, 1] <= 0.3 * L
    n_list = np.array([5, 10, 20, 30, 38])
    errs = np.array([np.abs(r.expansion_moment[n - 1][fwd, 1] - pre[fwd]).max()
                     for n in n_list]) / np.abs(pre).max()
    assert np.all(np.diff(errs) < 0), errs
    slope = np.polyfit(np.log(n_list), np.log(errs), 1)[0]
    assert -1.4 < slope < -0.6, slope


def test_moments_oscillate_about_the_inertia_relief_moment():
    """Undamped: each mode swings about p_n / w_n^2, so the time average of M(x, t) is the
    inertia-relief static moment up to the unfinished cycles, bounded by
    sum |m_n (a_n - p_n/w_n^2)| * 2 / (w_n T). Damped: the transient dies and M -> M_s."""
    model = cantilever(20)
    st = release(model, 10, dampings=(0.0, 0.2), duration=20.0)
    ms = st.system.static_moment[:, :, 0]
    md = st.system.modes
    el = st.system.elastic
    undamped = st.responses[("steady wind", 0.0)]
    amp = np.abs(undamped.coefficients - st.system.modal_force[el, 0] / md.omega[el] ** 2)
    T = undamped.loads.t[-1]
    bound = np.einsum("ejn,n->ej", np.abs(md.moment[:, :, el]), amp * 2 / (md.omega[el] * T))
    mean_err = np.abs(undamped.loads.moment.mean(axis=-1) - ms)
    assert np.all(mean_err <= bound + 1e-9 * np.abs(ms).max())
    damped = st.responses[("steady wind", 0.2)]
    assert np.abs(damped.loads.moment[:, :, -1] - ms).max() <= 1e-9 * np.abs(ms).max()


def test_released_vibration_conserves_the_initial_strain_energy():
    """From a launcher-mode start with no load and no damping, the free-free elastic
    energy sum 1/2 w_n^2 a_n^2 over all modes is the strain energy 1/2 X0^T K X0 of the
    start in the free structure (rigid-body motion stores none)."""
    model = cantilever(12).add_mass(3.0, 40.0, 2.0)
    n_dof = assemble_model(model.free()).n_dof
    st = launch_release(model, forward_load(model), n_modes=n_dof - 2, dampings=(0.0,),
                        constrained_modes=2, duration=0.01)
    K = assemble_model(model.free(), forward_load(model).stations()).stiffness
    for s in st.starts[1:]:
        r = st.responses[(s.name, 0.0)]
        energy = 0.5 * np.sum((st.system.modes.omega[st.system.elastic] * r.coefficients) ** 2)
        assert energy == pytest.approx(0.5 * s.displacement @ (K @ s.displacement), rel=1e-9)
        # bent so that its base moment is the drag start's
        assert s.moment[-1, 1] == pytest.approx(st.starts[0].moment[-1, 1], rel=1e-12)


def test_modal_release_with_every_mode_matches_direct_integration():
    """The whole model integrated by Newmark from the same start and load, every mode
    damped at 2 %: against the modal solution with every mode kept, peak moments agree to
    1e-3 of the largest peak. Basis: Newmark's period error (w dt)^2 / 12 at 40 steps
    per period of the highest mode is 2 % for that mode alone; the modes near the top,
    which carry ~1/n each of the release wave, are damped out within the 0.2 s run,
    so they perturb the peaks by a small fraction of that."""
    model = cantilever(12)
    n_dof = assemble_model(model.free()).n_dof
    st = release(model, n_dof - 2, dampings=(0.02,), duration=0.2)
    r = st.responses[("steady wind", 0.02)]
    sub = 2
    n = (len(r.loads.t) - 1) * sub + 1
    case = LoadCase(st.system.patterns, np.ones((1, n)), st.dt / sub)
    d = direct(st.system, case, 0.02, x0=r.start.displacement)
    peak_modal = np.abs(r.loads.moment).max(axis=-1)
    peak_direct = np.abs(d.moment[:, :, ::sub]).max(axis=-1)
    assert np.abs(peak_direct - peak_modal).max() <= 1e-3 * peak_modal.max()


@pytest.mark.parametrize("kwargs, field", [
    (dict(n_modes=0), "n_modes"),
    (dict(dampings=(-0.01,)), "dampings"),
    (dict(dampings=(1.0,)), "dampings"),
    (dict(duration=-1.0), "duration"),
    (dict(dt=0.0), "dt"),
    (dict(constrained_modes=-1), "constrained_modes"),
])
def test_bad_release_input_names_the_field(kwargs, field):
    model = cantilever(6)
    args = dict(n_modes=4) | kwargs
    with pytest.raises(InputError, match=field):
        launch_release(model, forward_load(model), **args)


def test_free_model_is_refused():
    model = cantilever(6).free()
    with pytest.raises(InputError, match="model"):
        launch_release(model, forward_load(model), n_modes=4)


def test_coarse_step_warns():
    model = cantilever(6)
    with pytest.warns(CoarseStepWarning):
        release(model, 6, dt=0.05, duration=0.5)


def test_default_time_step_resolves_every_kept_mode():
    with warnings.catch_warnings():
        warnings.simplefilter("error", CoarseStepWarning)
        st = release(cantilever(10), 8, duration=0.05)
    assert st.dt * st.free_modes.frequency[-1] == pytest.approx(1 / 20)


def test_cli_release_writes_envelope_consistent_with_the_api(tmp_path, capsys):
    import json

    from loads.analyses.release import launch_in_wind
    from loads.cli import main
    from loads.vehicle import default_vehicle

    args = ["release", "--out", str(tmp_path), "-n", "6", "--constrained", "1",
            "--duration", "0.3", "--speed", "20"]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "launch in a wind" in text and "constrained-mode swing" in text
    for name in ("release_envelope.csv", "release.png", "release_envelope.vtu"):
        assert (tmp_path / name).stat().st_size > 0
    assert main(args + ["--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    api = launch_in_wind(default_vehicle(), speed=20.0, n_modes=6, constrained_modes=1,
                         duration=0.3)
    rows = api.envelope_table()
    key = "steady wind, zeta=0.02"
    assert [r["station"] for r in data["envelope"]] == [r["station"] for r in rows]
    np.testing.assert_allclose([r[key][-1] for r in data["envelope"]],
                               [r[key][-1] for r in rows], rtol=1e-12)
    import meshio

    vtu = meshio.read(tmp_path / "release_envelope.vtu")
    nodes = vtu.points[:, 0]
    for r in data["envelope"]:
        i = int(np.argmin(np.abs(nodes - r["station"])))
        assert vtu.point_data["pre_release_moment_N_m"][i] == pytest.approx(
            r["pre_release_moment"], rel=1e-12, abs=1e-9)
    # the drag moment at the base scales with the speed squared (20 vs 26.8 m/s)
    base = data["envelope"][-1]["pre_release_moment"]
    ref = launch_in_wind(default_vehicle(), n_modes=6, constrained_modes=0, duration=0.05)
    assert base == pytest.approx(ref.envelope_table()[-1]["pre_release_moment"]
                                 * (20.0 / 26.8224) ** 2, rel=1e-6)


def test_cli_release_bad_option_is_a_clear_error(tmp_path, capsys):
    from loads.cli import main

    assert main(["release", "--out", str(tmp_path), "--speed", "-3"]) == 2
    assert "speed" in capsys.readouterr().err


def test_ground_wind_swing_amplitude_is_three_sigma_of_the_lift_response():
    """The constrained-mode start of the default vehicle is its launcher mode at 3 times
    the rms modal coordinate of the ground-wind lift response (same wind)."""
    from loads.analyses.ground_wind import ground_wind_loads
    from loads.analyses.release import launch_in_wind
    from loads.vehicle import default_vehicle

    v = default_vehicle()
    st = launch_in_wind(v, n_modes=4, constrained_modes=1, duration=0.05)
    start = st.starts[1]
    j = int(start.name.split()[2]) - 1
    n = st.launcher_modes.n
    gw = ground_wind_loads(v, n_modes=n)  # the same (default) wind
    rms = np.sqrt(gw.lift.covariance.c0[j, j])
    # the start is that mode scaled: its modal coordinate is +-3 rms
    md = st.launcher_modes
    q = md.vectors[:, j] @ (assemble_model(v.configuration("launcher").model,
                                           st.system.patterns[0].stations()).mass
                            @ start.displacement)
    assert abs(q) == pytest.approx(3 * rms, rel=1e-10)


def test_pre_release_state_is_the_ground_wind_steady_state():
    """Launch in a wind starts from the steady-drag state the ground-wind analysis
    reports for the same wind: the same static solution, to round-off."""
    from loads.analyses.ground_wind import ground_wind_loads
    from loads.analyses.release import launch_in_wind
    from loads.vehicle import default_vehicle

    v = default_vehicle()
    st = launch_in_wind(v, n_modes=4, constrained_modes=0, duration=0.05)
    gw = ground_wind_loads(v)
    assert st.wind.describe("m") == gw.wind.describe("m") == "uniform 26.82 m/s"
    pre = st.starts[0].moment
    assert pre.shape == gw.steady.moment.shape
    np.testing.assert_allclose(pre, gw.steady.moment, rtol=0, atol=1e-10 * np.abs(pre).max())

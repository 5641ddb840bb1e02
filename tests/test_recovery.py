"""Mode-displacement and mode-acceleration load recovery (loads.response.recovery)."""

import warnings

import numpy as np
import pytest

from beams import StickModel
from beams.assembly import assemble_model
from fem import CoarseStepWarning
from fem.errors import InputError
from loads.response.recovery import direct, integrate, load_case, modal_system, recover
from validation.reference.state_space import state_space_moments

L, EI, KAG, RHOA = 10.0, 2.0e7, 5.0e8, 120.0  # a stocky free-free beam: shear matters
ENGINE = dict(forces=[(L, 1.0e3)])             # lateral engine force at the aft end


def beam(n_el: int = 16) -> StickModel:
    return StickModel.uniform(L, n_el, EI, KAG, RHOA, rhoI=0.3).add_mass(2.0, 50.0, 4.0)


def ramp_step(t: np.ndarray, rise: float) -> np.ndarray:
    return np.clip(t / rise, 0.0, 1.0)


def complete(model: StickModel, patterns):
    n_dof = assemble_model(model).n_dof
    return modal_system(model, n_dof - model.n_rigid, patterns)  # every mode


def test_complete_mode_acceleration_equals_full_state_space_solution():
    """With every mode kept, mode acceleration is the exact solution of the full model.
    Reference: scipy's lsim (linear interpolation between samples, exact matrix
    exponential of the whole state space, no modes) with the element-end forces as
    outputs. Both are exact for the sampled force, so they agree to round-off; 1e-8 of
    the peak allows for the conditioning of the 2n-state exponential. The outputs use
    the acceleration of the elastic and applied forces, ``M^-1 (F - K x)``: the modal
    damping force belongs to no section (see loads.response.recovery)."""
    model = beam(16)
    system = complete(model, [ENGINE])
    md = system.modes
    t = np.linspace(0.0, 0.2, 401)
    case = load_case(model, [ENGINE], ramp_step(t, 0.01), t)
    zeta = 0.03
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)  # top modes: exact anyway
        hist = integrate(system, case, zeta)
    ma = recover(system, case, hist, "mode_acceleration")
    md_all = recover(system, case, hist, "mode_displacement")

    el = system.elastic
    moment, _ = state_space_moments(model, case.patterns[0], case.histories[0], t,
                                    md.vectors[:, el], md.omega[el], zeta)
    asm = assemble_model(model, case.stations())
    scale = np.abs(moment).max()
    assert np.abs(ma.moment - moment).max() <= 1e-8 * scale
    # Mode displacement with every mode differs only by the consistent-mass share of the
    # concentrated force, m_el (M^-1 F)_el, which lives in the elements next to the
    # force (M^-1 decays by ~3.7 per element): 8 elements away that is ~3e-5 of the
    # force times an element length, well below 1e-5 of the peak moment (F L / 4).
    far = asm.mesh.x[1:] <= 0.5 * L
    assert np.abs(md_all.moment - moment)[far].max() <= 1e-5 * scale


def _errors(system, case, hist, ref, stations, n_list, method):
    out = []
    for n in n_list:
        r = recover(system, case, hist, method, n)
        out.append(max(np.abs(r.moment_at(s) - ref.moment_at(s)).max()
                       / np.abs(ref.moment_at(s)).max() for s in stations))
    return np.array(out)


def test_mode_acceleration_converges_faster_than_mode_displacement():
    """Engine force on the free-free beam. Mode displacement's error is the quasi-static
    tail ``sum_{n>N} m_n p_n / w_n^2``, terms ~ n^-2 (m_n ~ n^2, p_n ~ 1, w_n^2 ~ n^4):
    error ~ N^-2. Mode acceleration keeps that tail in the static part; what is left is
    the dynamic residue of modes that follow the 20 ms ramp almost statically, at least
    a further 1/(w_n tau) ~ n^-2 smaller. So: mode acceleration below mode displacement /
    5 from N = 4 on, and its log-log slope (N = 4..16) steeper by at least 0.8 (the
    asymptotic difference of 2 is not reached yet at these N)."""
    model = beam(32)
    system = complete(model, [ENGINE])
    t = np.linspace(0.0, 0.3, 1501)
    case = load_case(model, [ENGINE], ramp_step(t, 0.02), t)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)
        hist = integrate(system, case, 0.02)
    ref = recover(system, case, hist, "mode_acceleration")
    stations = (2.5, 5.0, 7.5)
    n_list = np.array([4, 6, 8, 12, 16])
    e_ma = _errors(system, case, hist, ref, stations, n_list, "mode_acceleration")
    e_md = _errors(system, case, hist, ref, stations, n_list, "mode_displacement")
    assert np.all(e_ma < e_md / 5), (e_ma, e_md)
    slope_ma = np.polyfit(np.log(n_list), np.log(e_ma), 1)[0]
    slope_md = np.polyfit(np.log(n_list), np.log(e_md), 1)[0]
    assert slope_md < -1.5 and slope_ma < slope_md - 0.8, (slope_ma, slope_md)


def test_slow_load_is_quasi_static():
    """A load applied over 50 periods of the first mode: mode acceleration with no mode
    at all (the pseudostatic inertia-relief moment) is already the answer, to the
    dynamic amplification of a slow ramp, ~(T1 / rise)^2 -> 4e-4 of the moment."""
    model = beam(16)
    system = modal_system(model, 8, [ENGINE])
    f1 = system.modes.frequency[2]
    rise = 50 / f1
    t = np.linspace(0.0, rise, 4001)
    g = 0.5 * (1 - np.cos(np.pi * t / rise))
    case = load_case(model, [ENGINE], g, t)
    hist = integrate(system, case, 0.02)
    full = recover(system, case, hist, "mode_acceleration")
    static = recover(system, case, hist, "mode_acceleration", n_modes=0)
    scale = np.abs(full.moment).max()
    assert np.abs(full.moment - static.moment).max() <= 1e-3 * scale


def test_direct_newmark_matches_modal_solution():
    """Newmark on the whole model (C from the same modal damping) against exact modal
    integration with every mode: the difference is Newmark's period error
    (w dt)^2 / 12 on the modes that carry the load; at 200 steps per period of the
    fourth bending mode that is ~1e-4, so 2e-3 of the peak moment is a safe bound."""
    model = beam(8)
    system = complete(model, [ENGINE])
    f4 = system.modes.frequency[5]
    t = np.arange(0.0, 0.15, 1 / (200 * f4))
    case = load_case(model, [ENGINE], ramp_step(t, 0.01), t)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseStepWarning)
        modal = recover(system, case, integrate(system, case, 0.02))
    dirct = direct(system, case, 0.02)
    assert np.abs(dirct.moment - modal.moment).max() <= 2e-3 * np.abs(modal.moment).max()


def test_supported_model_recovers_plain_static_moment():
    """A cantilever (no rigid-body modes) under a slowly applied tip force: the moment at
    the root is F L (inertia relief does not apply)."""
    model = StickModel.uniform(L, 10, EI, KAG, RHOA).clamp(L)
    tip = dict(forces=[(0.0, 500.0)])
    system = modal_system(model, 4, [tip])
    t = np.linspace(0.0, 1.0, 11)
    case = load_case(model, [tip], np.ones(11), t)
    with warnings.catch_warnings():
        # dt = 0.1 s aliases the modes, but with n_modes=0 only the static part is used
        warnings.simplefilter("ignore", CoarseStepWarning)
        hist = integrate(system, case, 0.05)
    r = recover(system, case, hist, n_modes=0)
    assert r.moment[-1, 1, 0] == pytest.approx(500.0 * L, rel=1e-10)


@pytest.mark.parametrize("kwargs, field", [
    (dict(histories=np.ones((2, 5))), "histories"),
    (dict(t=[0.0, 0.1, 0.3, 0.4, 0.5]), "t"),
    (dict(t=[0.0, 0.2, 0.1, 0.3, 0.4]), "t"),
    (dict(t=np.linspace(0, 1, 4)), "t"),
    (dict(histories=[1.0, np.nan, 1.0, 1.0, 1.0]), "histories"),
])
def test_bad_load_case_names_the_field(kwargs, field):
    model = beam(4)
    args = dict(histories=np.ones(5), t=np.linspace(0, 0.4, 5)) | kwargs
    with pytest.raises(InputError, match=field):
        load_case(model, [ENGINE], args["histories"], args["t"])


def test_bad_recovery_input_names_the_field():
    model = beam(4)
    system = modal_system(model, 4, [ENGINE])   # 4 elastic modes
    f_top = system.modes.frequency[-1]
    t = np.arange(11) / (20 * f_top)
    case = load_case(model, [ENGINE], np.ones(11), t)
    hist = integrate(system, case, 0.02)
    with pytest.raises(InputError, match="method"):
        recover(system, case, hist, "force_summation")
    with pytest.raises(InputError, match="n_modes"):
        recover(system, case, hist, n_modes=5)
    with pytest.raises(InputError, match="zeta"):
        integrate(system, case, -0.01)
    with pytest.raises(InputError, match="station"):
        recover(system, case, hist).moment_at(3.3)


def test_coarse_step_for_kept_modes_warns():
    model = beam(4)
    system = modal_system(model, 4, [ENGINE])   # 4 elastic modes
    f_top = system.modes.frequency[-1]
    t = np.arange(12) * (0.7 / f_top)  # w dt = 4.4 > pi
    case = load_case(model, [ENGINE], np.ones(12), t)
    with pytest.warns(CoarseStepWarning):
        integrate(system, case, 0.02)

"""In-flight coupled model (loads.flight*): closed forms, independent integration, mode
acceleration against mode displacement, rms by Lyapunov, bad input, CLI; the open-loop
model (fin-stabilized, uncontrolled, coasting) against a hand-derived short period."""

import json
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import solve_continuous_lyapunov

from beams import StickModel
from fem.errors import InputError, ModelError
from loads.analyses.flight import flight_analysis
from loads.environment.gusts import discrete_gust
from loads.environment.spectra import GustSpectrum
from loads.flight.actuator import RateDamping
from loads.flight.model import build, flight_model
from loads.flight.response import gust_response, random_gust_loads
from loads.flight.stability import stability
from loads.vehicle import Actuator, ControlSystem, default_vehicle, load_vehicle
from tests.conftest import vehicle_copy
from validation.cases.flight_dynamics import hand_rigid_roots

DEFAULT = default_vehicle()
COND = DEFAULT.flight_condition()  # the default vehicle's max q: t = 60 s, 350 m/s, 0.44
CONTROL = DEFAULT.control  # the default vehicle's autopilot and actuator
#: The default vehicle's discrete gust: 1-cosine, 9 m/s over 60 m.
GUST = ("1-cosine", 9.0, 60.0)


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


@pytest.fixture(scope="module")
def fm(vehicle):
    # 4 slosh modes + first bending: enough to exercise every coupling, and fast.
    return flight_model(vehicle, n_modes=5)


def rigid_cubic(m):
    """Uncontrolled rigid vehicle, eqs 14, 15, 17 with delta = 0, q = 0 (derived by hand):
    (M s + N/V) v + (N + T) theta = 0 and (N l_a / V) v - (I s^2 - N l_a) theta = 0 give
    s^3 + N/(M V) s^2 - mu_a s + mu_a T/(M V) = 0."""
    MV = m.mass * m.condition.velocity
    return np.roots([1.0, m.normal_force / MV, -m.mu_alpha, m.mu_alpha * m.thrust / MV])


def test_rigid_body_equations_give_the_closed_form_divergence_roots(fm):
    # The rigid partition (y, theta) of the assembled second-order matrices with the
    # modes and the engine frozen: its roots are the cubic's plus y's exact zero.
    Mz, Kz, Cz = (a[:2, :2] for a in (fm.mass_matrix, fm.stiffness, fm.damping))
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(Mz, Kz), -np.linalg.solve(Mz, Cz)]])
    got = np.sort_complex(np.linalg.eigvals(A))
    want = np.sort_complex(np.append(rigid_cubic(fm), 0.0))
    # round-off only: 4x4 eigenproblem of O(1) entries
    np.testing.assert_allclose(got, want, atol=1e-9 * fm.mu_alpha)
    # Simplest form: the statically unstable missile diverges at +-sqrt(mu_alpha). The
    # drift terms a = N/(M V), b = T/(M V) move both roots by -(a + b)/2 and leave a slow
    # drift root at b, to first order in (a + b) / sqrt(mu_alpha) = 0.06; the second-order
    # remainder is below (a + b)^2.
    MV = fm.mass * fm.condition.velocity
    a_, b_ = fm.normal_force / MV, fm.thrust / MV
    roots = np.sort(rigid_cubic(fm).real)
    first_order = np.array([-np.sqrt(fm.mu_alpha), b_, np.sqrt(fm.mu_alpha)])
    first_order[[0, 2]] -= (a_ + b_) / 2
    np.testing.assert_allclose(roots, first_order, atol=(a_ + b_) ** 2)
    # mu_alpha from its definition: N_alpha (x_cg - x_cp) / I, cp forward of the CG.
    assert fm.center_of_pressure < fm.cg
    np.testing.assert_allclose(fm.mu_alpha, fm.normal_force * (fm.cg - fm.center_of_pressure)
                               / fm.inertia, rtol=1e-12)


def test_slender_body_normal_force_is_two_q_s(fm):
    # Munk: int 2 q dS/dx = 2 q S_max (telescoping; exact).
    np.testing.assert_allclose(fm.normal_force, 2 * COND.dynamic_pressure * np.pi * 3.0**2 / 4,
                               rtol=1e-12)


def stiff_rigid_vehicle(Kt=1.5, KR=0.8):
    """Very stiff tube with the default nose profile, a 1 kg engine and a stiff servo."""
    st = [0.0, 1.5, 3.5, 30.0]
    model = StickModel(stations=st, EI=1e15, KAG=1e15, rhoA=2500.0, rhoI=50.0,
                       diameter=[1.0, 2.3, 3.0], elements_per_bay=3)
    model = model.add_mass(28.6, 1.0, 0.1, "engine")
    act = Actuator(loop_gain=1e4, valve_delay=0.0, stiffness=1e9, area_arm=0.005)
    ctrl = ControlSystem(gyro_station=10.0, attitude_gain=Kt, rate_gain=KR,
                         compensation=((1.0,), (1.0,)), actuator=act,
                         engine_damping=2 * 0.7 * np.sqrt(1e9 * 0.74))
    return build(model, 1.44e6, 27.8, COND, ctrl, n_modes=2)


def test_stiff_actuator_rigid_vehicle_matches_classic_attitude_loop():
    m = stiff_rigid_vehicle()
    c = m.control
    poles = np.asarray(m.closed_loop().poles())
    slow = poles[np.argsort(np.abs(poles))][:3]
    # Classic loop with drift, delta = (K_theta + K_R s) theta, derived by hand:
    # det [[M s + N/V, N + T + T_c (Kt + KR s)], [M_a / V, I s^2 + M_a + T_c l_c (Kt + KR s)]]
    N, V, M, I, T = m.normal_force, m.condition.velocity, m.mass, m.inertia, m.thrust
    Ma, lc = m.aero_moment, m.gimbal - m.cg
    K = np.poly1d([c.rate_gain, c.attitude_gain])
    det = (np.poly1d([M, N / V]) * (np.poly1d([I, 0, Ma]) + T * lc * K)
           - (Ma / V) * (N + T + T * K))
    want = det.roots
    # The servo's lag 1/omega_a = 1e-4 s, the engine's own dynamics and the bending modes
    # at > 3000 rad/s shift the roots by O(|s| / 1e4) ~ 2e-4 relative: allow 2e-3.
    for s in want:
        assert np.min(np.abs(slow - s)) <= 2e-3 * max(abs(s), 1.0)
    # And the textbook quadratic s^2 + mu_c K_R s + mu_c K_theta - mu_alpha = 0 (no drift)
    # is the same pair to O(N / (M V)) = 0.014 1/s plus the drift's (T / M V) share.
    quad = np.roots([1.0, m.mu_c * c.rate_gain, m.mu_c * c.attitude_gain - m.mu_alpha])
    tol = (N + T) / (M * V)
    for s in quad:
        assert np.min(np.abs(slow - s)) <= tol


def independent_rhs(m):
    """The coupled equations written again from the model's documented parameters (module
    docstring of loads.flight), in second-order form, with the low-pass compensation and
    the servo as explicit ODEs: returns f(t, x, alpha_g)."""
    N = m.n_modes
    e, c, act = m.engine, m.control, m.control.actuator
    V, T, Tc = m.condition.velocity, m.thrust, m.thrust * m.control.swivel_fraction
    nz = N + 3
    M = np.zeros((nz, nz))
    M[0, 0], M[1, 1] = m.mass, m.inertia
    M[2:2 + N, 2:2 + N] = np.eye(N)
    cn = e.mass * e.offset * m.phi_e + e.inertia * m.psi_e
    col = np.concatenate([[e.mass * e.offset, e.inertia + e.mass * e.offset
                           * (m.engine_x - m.cg)], cn, [e.gimbal_inertia]])
    M[:, -1] = col
    M[-1, :] = col
    num, den = (np.asarray(v, float) for v in c.compensation)
    wf2 = den[-1] / den[0]
    two_zw = den[1] / den[0]
    gain = num[-1] / den[0]
    kc = act.compressibility
    ax = T / m.mass

    def f(t, x, alpha_g):
        z, zd = x[:nz], x[nz:2 * nz]
        da, w, xf, xfd = x[2 * nz:]
        th, q, d = z[1], z[2:2 + N], z[-1]
        v, thd, qd, dd = zd[0], zd[1], zd[2:2 + N], zd[-1]
        aT = alpha_g(t) - th - v / V + m.a_n @ q
        Fg = -Tc * d - T * (m.psi_g @ q)
        Q = np.zeros(nz)
        Q[0] = m.normal_force * aT + Fg - T * th
        # the swivel's CG shift off the thrust line, -m_e l a_x delta, and eq 23's
        # pendulum on the engine's angle theta + psi_el(x_g) + delta (module docstring)
        Q[1] = (m.aero_moment * aT + (m.gimbal - m.cg) * Fg + T * (m.phi_g @ q)
                - e.mass * e.offset * ax * d)
        Q[2:2 + N] = (m.aero_force * aT + m.phi_g * Fg - 2 * m.zeta * m.omega * qd
                      - m.omega**2 * q)
        Q[-1] = (act.stiffness * (da - d) - e.damping * dd - e.spring * d
                 - e.mass * e.offset * ax * (d + th + m.psi_g @ q))
        zdd = np.linalg.solve(M, Q)
        th_fb, th_fb_rate = th + m.psi_gyro @ q, thd + m.psi_gyro @ qd
        err = c.attitude_gain * th_fb + c.rate_gain * th_fb_rate
        xfdd = gain * err - wf2 * xf - two_zw * xfd   # G_c = gain / (s^2 + 2zw s + w^2)
        wd = (act.loop_gain * (xf - da) - w) / act.valve_delay
        dad = (w + kc * dd) / (1 + kc)
        return np.concatenate([zd, zdd, [dad, wd, xfd, xfdd]])

    return f, nz


def test_state_space_response_matches_direct_integration(fm):
    t = np.linspace(0.0, 1.5, 751)
    r = gust_response(fm, "triangular", amplitude=9.0, length=120.0, duration=1.5, dt=0.002)
    f, nz = independent_rhs(fm)

    def ag(tt):
        # the state-space solution holds the input linear between its samples: the same
        # input here (the gust's corner at t_g / 2 falls between samples)
        return np.interp(tt, r.t, r.alpha_g)

    # DOP853 at rtol 1e-10: its error is far below the 1e-6 compared.
    sol = solve_ivp(lambda tt, x: f(tt, x, ag), (0, 1.5), np.zeros(2 * nz + 4),
                    method="DOP853", t_eval=t, rtol=1e-10, atol=1e-14,
                    max_step=0.5 * 120.0 / 350.0 / 4)
    assert sol.success
    for name, got, k in (("theta", r.theta, 1), ("q1", r.q[0], 2), ("q5", r.q[4], 6),
                         ("delta", r.delta, nz - 1)):
        ref = sol.y[k]
        # both solutions are exact to ~1e-9 of the peak: 1e-6 is round-off with margin
        np.testing.assert_allclose(got, ref, atol=1e-6 * np.abs(ref).max(), err_msg=name)


@pytest.mark.parametrize(("liquid", "bound"), [("lumped", 1e-3), ("distributed", 5e-3)])
def test_mode_acceleration_converges_to_mode_displacement_with_many_modes(vehicle, liquid,
                                                                          bound):
    m = flight_model(replace(vehicle, liquid=liquid), n_modes=40)
    r = gust_response(m, *GUST, duration=1.0, dt=0.002)
    x = 19.5  # stage-1 intertank, between the concentrated engine loads and the CG
    ma, md = r.at(x), r.at(x, "moment_displacement")
    peak = np.abs(ma).max()
    # With 40 modes the two sums agree: what is left is the static response of the modes
    # above the 40th (above 300 Hz, far above the gust's band): within 1e-3 of the peak
    # with the liquid lumped (its point inertia stiffens the tank sections' high modes),
    # 2.5e-3 measured with the distributed liquid (it carries no rotary inertia of its
    # own in the deep tanks, so more of the static response sits above mode 40)
    assert np.abs(ma - md).max() <= bound * peak
    # Truncated to the first k modes of the same response, mode acceleration is much
    # closer to the 40-mode answer than mode displacement (seed sec. 3.6).
    md_modes, el = m.system.modes, m.system.elastic
    from loads.response.recovery import _element_end

    e, end = _element_end(r.element_x, x)
    m_n = md_modes.moment[e, end, el]
    w = m.omega[:, None]
    dyn = (r.qdd + 2 * m.zeta[:, None] * w * r.qd) / w**2
    for k in (6, 8):
        ma_k = r.moment_static[e, end] - m_n[:k] @ dyn[:k]
        md_k = m_n[:k] @ r.q[:k]
        assert np.abs(ma_k - ma).max() < 0.25 * np.abs(md_k - ma).max()


def test_rms_gust_alpha_matches_lyapunov_with_dryden_filter(fm):
    import control as ct

    spec = GustSpectrum("dryden", sigma=3.0, scale_length=533.4)
    rr = random_gust_loads(fm, spec, cutoff=np.inf)
    V = fm.condition.velocity
    # Dryden transverse as a shaping filter of unit one-sided white noise (per rad/s):
    # H = sigma sqrt(L/(pi V)) (1 + sqrt(3) (L/V) s) / (1 + (L/V) s)^2, then / V for alpha.
    tau = spec.scale_length / V
    k = spec.sigma * np.sqrt(spec.scale_length / (np.pi * V)) / V
    filt = ct.tf([k * np.sqrt(3) * tau, k], [tau**2, 2 * tau, 1.0])
    cl = fm.closed_loop()
    i = list(cl.output_labels).index("alpha_T")
    sys = ct.series(ct.ss(filt), ct.ss(cl.A, cl.B[:, :1], cl.C[i:i + 1], cl.D[i:i + 1, :1]))
    # One-sided unit PSD per rad/s = two-sided 1/2 per rad/s: covariance rate pi.
    X = solve_continuous_lyapunov(sys.A, -np.pi * sys.B @ sys.B.T)
    rms = float(np.sqrt((sys.C @ X @ sys.C.T).item()))
    # The quadrature resolves every resonance (loads.response.random_response); 1e-3 relative.
    np.testing.assert_allclose(rr.rms_alpha_T, rms, rtol=1e-3)


def test_default_design_is_stable_and_margins_are_reported(fm):
    tab = stability(fm)
    assert tab.stable and not tab.compensation_unstable
    assert tab.open_loop_unstable >= 1  # statically unstable airframe
    bands = {b.band: b for b in tab.margins}
    assert bands["bending"].stabilization == "gain" and bands["bending"].peak_gain_db < -6
    assert bands["rigid"].phase_margins_deg and min(bands["rigid"].phase_margins_deg) > 30
    # pole damping from the pole itself
    for p in tab.poles:
        np.testing.assert_allclose(p.damping, -p.s.real / abs(p.s), rtol=1e-12)
    assert json.dumps(tab.as_json())


def test_eq22_and_eq23_differ_only_in_the_engine_row(vehicle):
    a = flight_model(vehicle, n_modes=5)
    b = flight_model(vehicle, control=replace(CONTROL, swivel_equation="eq22"),
                     n_modes=5)
    np.testing.assert_array_equal(a.mass_matrix[:-1], b.mass_matrix[:-1])
    assert np.all(b.mass_matrix[-1, :-1] == 0) and np.any(a.mass_matrix[-1, :-1] != 0)
    # eq 23's mass matrix is symmetric (one kinetic energy)
    np.testing.assert_array_equal(a.mass_matrix, a.mass_matrix.T)


def test_rate_damping_describing_band():
    law = RateDamping(1.0, rate=0.02, recovery=0.1)
    lo, hi = law.negative_band()
    # equivalent damping of r = R sin(phi): (1 / (pi R)) int tau_d(R sin) sin dphi
    phi = np.linspace(0, 2 * np.pi, 4001)[:-1]
    for R, sign in ((0.99 * lo, 1), (0.5 * (lo + hi), -1), (1.01 * hi, 1)):
        beq = np.mean(law.torque(R * np.sin(phi)) * np.sin(phi)) * 2 / R
        assert np.sign(beq) == sign


def test_control_table_reads_back_and_refuses_unknown_keys(tmp_path):
    c = CONTROL
    assert (c.gyro_station, c.attitude_gain, c.rate_gain, c.engine_damping) == \
        (15.0, 1.5, 0.8, 1.8e5)
    np.testing.assert_allclose(c.compensation[1], (1 / 15**2, 2 * 0.5 / 15, 1.0), rtol=1e-15)
    a = c.actuator
    assert (a.loop_gain, a.valve_delay, a.stiffness, a.area_arm, a.fluid_volume,
            a.bulk_modulus) == (30.0, 0.005, 1.0e8, 0.005, 1.0e-3, 1.4e9)
    p = vehicle_copy(tmp_path, lambda t: t.replace("rate_gain = 0.8", "rate_gain = 0.8\nbogus = 1"))
    with pytest.raises(InputError, match="bogus"):
        load_vehicle(p)


def test_bad_input(vehicle):
    unstable = ((1.0,), (1.0, -2.0))  # pole at +2
    with pytest.raises(InputError, match="compensation"):
        replace(CONTROL, compensation=unstable)
    c = replace(CONTROL, compensation=((1.0,), (0.1, -1.0)),  # pole at +10, on purpose
                accept_unstable_compensation=True)
    tab = stability(flight_model(vehicle, control=c, n_modes=1))
    assert tab.compensation_unstable and not tab.stable
    assert "WARNING" in tab.text()  # the stability table's own text
    with pytest.raises(InputError, match="gyro_station"):
        flight_model(vehicle, control=replace(CONTROL, gyro_station=45.0), n_modes=1)
    bare = StickModel(stations=[0.0, 30.0], EI=1e10, KAG=1e10, rhoA=100.0, rhoI=1.0)
    bare = bare.add_mass(28.6, 100.0, 1.0)
    with pytest.raises(InputError, match="aerodynamic data"):
        build(bare, 1e6, 27.8, COND, replace(CONTROL, gyro_station=10.0), n_modes=1)
    with pytest.raises(InputError, match="gimbal"):
        build(bare.add_mass(10.0, 1.0), 1e6, 29.5, COND, replace(CONTROL, gyro_station=10.0))
    with pytest.raises(InputError, match="compensation"):
        replace(CONTROL, compensation=((1.0, 0.0, 0.0), (1.0, 1.0)))  # improper
    with pytest.raises(InputError, match="shape"):
        discrete_gust("square", 9.0, 60.0, 350.0, np.zeros(3))
    with pytest.raises(InputError, match="loop_gain"):
        replace(CONTROL.actuator, loop_gain=-1.0)
    with pytest.raises(InputError, match="bulk_modulus"):
        Actuator(loop_gain=30.0, stiffness=1e8, area_arm=0.005, fluid_volume=1e-3)


def test_cli_flight_json_and_files(tmp_path, capsys, fm):
    from loads.cli import main

    assert main(["flight", "--json", "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["stable"] is True
    for name in ("flight_poles.csv", "flight_gust_peaks.csv", "flight_gust.csv",
                 "flight_gust.png", "flight_loop.png"):
        assert (tmp_path / name).stat().st_size > 0
    # The rigid-body pole of the JSON table is the API's (10 modes in the CLI).
    api = stability(flight_model(default_vehicle(), n_modes=10))
    rigid = [p for p in data["poles"] if p["label"] == "rigid body" and p["imag"] > 0]
    ref = [p for p in api.poles if p.label == "rigid body" and p.s.imag > 0]
    np.testing.assert_allclose(rigid[0]["real"], ref[0].s.real, rtol=1e-9)


def test_negative_hydraulic_damping_gives_a_limit_cycle_near_first_bending(vehicle):
    # The validation case's example (soft servo, engine resonance near the first bending
    # mode), with 5 modes and 4 s to keep it fast.
    from loads.flight.response import limit_cycle

    act = replace(CONTROL.actuator, loop_gain=15.0, stiffness=8.0e6, fluid_volume=4.0e-3)
    m = flight_model(vehicle, control=replace(CONTROL, actuator=act, engine_damping=9e4),
                     n_modes=5)
    t = np.arange(0.0, 4.0, 0.002)
    ag = discrete_gust("1-cosine", 9.0, 60.0, m.condition.velocity, t)
    lin = gust_response(m, *GUST, duration=4.0, dt=0.002)
    law = RateDamping(9e4, rate=0.5 * np.abs(lin.delta_rate).max(), recovery=0.2)
    lc = limit_cycle(m, law, ag, t)
    # seed sec. 4.1: "near the first bending frequency"; 10 % band
    assert abs(lc.frequency_hz / lc.first_bending_hz - 1) < 0.1
    # sustained: from the second after the gust to the last second the engine-rate
    # amplitude holds with the nonlinear damper (a cycle) and decays with the linear one;
    # the cycle's amplitude lies beyond the damper's negative band (describing function)
    def amp(rate, tt, a, b):
        return np.abs(rate[(tt >= a) & (tt < b)]).max()

    assert amp(lc.delta_rate, lc.t, 3, 4) > 0.9 * amp(lc.delta_rate, lc.t, 0.5, 1.5)
    assert amp(lin.delta_rate, lin.t, 3, 4) < 0.5 * amp(lin.delta_rate, lin.t, 0.5, 1.5)
    assert lc.rate_amplitude > lc.describing_band[1]
    with pytest.raises(InputError, match="damping"):
        limit_cycle(m, RateDamping(1e4, rate=0.01, recovery=0.2), ag, t)


# --- open loop: fin-stabilized, uncontrolled, coasting (issue 13) --------------------

#: Between the default vehicle's stage-1 burnout (145 s) and stage-2 ignition (147 s).
COAST = replace(COND, time=146.0, name="coast")


def fin_stabilized(vehicle):
    """The default vehicle without autopilot and with fixed nozzles: no fins, so the
    slender-body lift sits on the nose only and it is statically unstable."""
    return replace(vehicle, control=None,
                   stages=tuple(replace(s, nozzle="fixed") for s in vehicle.stages))


def flared(vehicle, diameter=6.0):
    """:func:`fin_stabilized` with the last bay (27-30 m) flared to ``diameter``: the
    slender-body lift of the flare stands for fins and puts the centre of pressure aft of
    the CG. (A nose mass would need about 9 times the vehicle's mass to bring the CG at
    17.6 m forward of the nose's centre of pressure at 2.2 m.)"""
    v = fin_stabilized(vehicle)
    d = np.array(v.table.diameter)
    d[-1] = diameter
    return replace(v, table=replace(v.table, diameter=d))


def stiffened(model, factor=1e4):
    """The stick model with ``EI``, ``KAG`` and the joints ``factor`` times stiffer and
    the slosh springs ``factor**1.5`` stiffer: every elastic mode above 3000 rad/s."""
    return replace(model, EI=model.EI * factor, KAG=model.KAG * factor,
                   joints=tuple(replace(j, stiffness=j.stiffness * factor)
                                for j in model.joints),
                   slosh=tuple(replace(s, stiffness=s.stiffness * factor**1.5)
                               for s in model.slosh))


@pytest.mark.parametrize("make", [fin_stabilized, flared])
def test_open_loop_rigid_poles_match_the_hand_derived_short_period(vehicle, make):
    v = make(vehicle)
    cfg = v.configuration("flight", COND.time)
    T = v.phase(COND.time).thrust
    m = build(stiffened(cfg.model), T, cfg.thrust_station, COND, None, n_modes=4)
    assert m.loop == "open" and m.omega.min() > 3000
    want, mu, x_cp = hand_rigid_roots(cfg.model, T, COND)
    # the model's aero sums are the same closed forms: round-off
    np.testing.assert_allclose([m.mu_alpha, m.center_of_pressure], [mu, x_cp], rtol=1e-12)
    got = np.linalg.eigvals(m.A)
    # What is left of the coupling to the stiffened modes is of order (|s| / omega_1)^2
    # = 6e-8 times the coupling ratios (seen: 6e-7 relative); 1e-5 relative leaves
    # margin. The unstiffened slosh modes alone move the weathercock pair by 3e-2, and a
    # mis-signed thrust term moves the drift root by 100 %.
    for s in want:
        assert np.min(np.abs(got - s)) <= 1e-5 * abs(s), s


def test_static_stability_sign_and_margin(vehicle):
    # 4 slosh and 2 bending modes
    bare = flight_model(fin_stabilized(vehicle), n_modes=6)
    fins = flight_model(flared(vehicle), n_modes=6)
    assert bare.loop == fins.loop == "open" and "fixed nozzle" in bare.note
    # centre of pressure forward of the CG (nose lift only): mu_alpha > 0, unstable
    assert bare.center_of_pressure < bare.cg and bare.mu_alpha > 0
    assert bare.static_margin < 0
    # the flare moves it aft of the CG: statically stable, mu_alpha < 0
    assert fins.center_of_pressure > fins.cg and fins.mu_alpha < 0
    assert fins.static_margin > 0
    # calibers of the largest bay: 3 m without the flare, 6 m with it (exact)
    np.testing.assert_allclose([bare.static_margin, fins.static_margin],
                               [(bare.center_of_pressure - bare.cg) / 3.0,
                                (fins.center_of_pressure - fins.cg) / 6.0], rtol=1e-15)
    a, b = stability(bare), stability(fins)
    assert not a.stable and a.airframe is not None and not a.airframe.statically_stable
    assert a.airframe.weathercock_rad_s is None
    # the divergence is the cubic's positive root near sqrt(mu_alpha); the slosh
    # coupling moves it by about 0.2 % here: 1 % (the bare rigid body alone is exact)
    div = max(rigid_cubic(bare).real)
    np.testing.assert_allclose(a.airframe.divergence_rate, div, rtol=1e-2)
    assert b.stable and b.airframe is not None and b.airframe.statically_stable
    # the weathercock pair: w^2 ~ -mu_alpha (to O(((N + T)/(M V))^2 / |mu|) = 0.6 %)
    # and slosh coupling (4 % on the pole): 10 %
    assert abs(b.airframe.weathercock_rad_s / np.sqrt(-fins.mu_alpha) - 1) < 0.1
    assert 0 < b.airframe.weathercock_damping < 0.2
    # the drift root near T / (M V), not counted as an instability
    assert b.airframe.drift.real > 0
    np.testing.assert_allclose(b.airframe.drift.real, fins.drift_rate, rtol=0.05)
    # each bending mode keeps a positive damping with the aero coupling
    bend = [r for r in b.airframe.modes if r.kind == "bending"]
    assert bend and all(r.damping > 0 and not r.unstable for r in bend)
    assert "static margin" in b.text() and json.dumps(b.as_json())


def test_coasting_model_has_no_slosh_and_no_thrust_terms(vehicle):
    for v in (vehicle, flared(vehicle)):
        m = flight_model(v, COAST, n_modes=6)
        assert m.loop == "open" and m.thrust == 0.0 and m.axial_acceleration == 0.0
        assert "slosh" not in m.kind       # the liquid is frozen
        assert m.engine is None and m.B.shape[1] == 1
        # stiffness = modal + aerodynamic only: diag(0, 0, omega^2) - aero (x) e_z with
        # e_z = [0, -1, a_n] (alpha_T = -theta + a_n q): exactly, no thrust term left
        N = m.n_modes
        e_z = np.concatenate([[0.0, -1.0], m.a_n])
        K = np.zeros((N + 2, N + 2))
        K[2:, 2:] = np.diag(m.omega**2)
        np.testing.assert_array_equal(m.stiffness, K - np.outer(m.gust_input, e_z))
    assert "coasting" in flight_model(vehicle, COAST, n_modes=2).note
    # the flared vehicle coasts stably: its gust response runs (no engine: delta 0)
    r = flight_analysis(flared(vehicle), condition=None, time=COAST.time, n_modes=6)
    assert r.gust is not None and r.stability.stable
    assert np.all(r.gust.delta == 0) and np.abs(r.gust.moment).max() > 0


def test_closed_loop_is_the_open_loop_plant_plus_the_engine(vehicle, fm):
    # one assembly: the nozzle-locked airframe is the closed loop's leading block (on
    # the same mesh: the closed loop adds nodes at the engine CG and the gyro)
    locked = flight_model(replace(vehicle, control=None), n_modes=5,
                          stations=(fm.engine_x, CONTROL.gyro_station))
    assert locked.loop == "open" and "nozzle locked" in locked.note
    assert fm.loop == "closed"
    for a, b in ((fm.mass_matrix, locked.mass_matrix), (fm.stiffness, locked.stiffness),
                 (fm.damping, locked.damping)):
        np.testing.assert_array_equal(a[:-1, :-1], b)


def independent_open_rhs(m):
    """The open-loop equations written again from the model's documented parameters
    (module docstring of loads.flight.model, without the engine): f(t, x, alpha_g)."""
    N = m.n_modes
    V, T = m.condition.velocity, m.thrust

    def f(t, x, alpha_g):
        z, zd = x[:N + 2], x[N + 2:]
        th, q, v = z[1], z[2:], zd[0]
        aT = alpha_g(t) - th - v / V + m.a_n @ q
        Fg = -T * (m.psi_g @ q)
        zdd = np.concatenate([
            [(m.normal_force * aT + Fg - T * th) / m.mass,
             (m.aero_moment * aT + (m.gimbal - m.cg) * Fg + T * (m.phi_g @ q)) / m.inertia],
            m.aero_force * aT + m.phi_g * Fg - 2 * m.zeta * m.omega * zd[2:]
            - m.omega**2 * q])
        return np.concatenate([zd, zdd])

    return f, N + 2


def test_open_loop_gust_response_matches_direct_integration(vehicle):
    m = flight_model(flared(vehicle), n_modes=5)
    r = gust_response(m, "triangular", amplitude=9.0, length=120.0, duration=1.5, dt=0.002)
    assert np.all(r.delta_c == 0)
    f, nz = independent_open_rhs(m)

    def ag(tt):
        return np.interp(tt, r.t, r.alpha_g)

    # DOP853 at rtol 1e-10: its error is far below the 1e-6 compared
    sol = solve_ivp(lambda tt, x: f(tt, x, ag), (0, 1.5), np.zeros(2 * nz), method="DOP853",
                    t_eval=r.t, rtol=1e-10, atol=1e-14, max_step=0.5 * 120.0 / 350.0 / 4)
    assert sol.success
    for name, got, k in (("theta", r.theta, 1), ("q1", r.q[0], 2), ("q5", r.q[4], 6)):
        ref = sol.y[k]
        # both exact to ~1e-9 of the peak: 1e-6 is round-off with margin
        np.testing.assert_allclose(got, ref, atol=1e-6 * np.abs(ref).max(), err_msg=name)


def test_open_loop_turbulence_matches_an_independent_quadrature(vehicle):
    import control as ct

    m = flight_model(flared(vehicle), n_modes=5)
    spec = GustSpectrum("dryden", sigma=3.0, scale_length=533.4)
    rr = random_gust_loads(m, spec, cutoff=np.inf)
    assert rr.rms_delta == 0.0
    # the drift pole (Re s > 0) rules out a Lyapunov solution: a plain trapezoid over
    # 2e5 log-spaced points from 1e-4 to 1e4 rad/s instead. It resolves the lightest
    # resonance (half-power width 2 zeta w, 0.02 w for slosh) with 230 points per width;
    # the tails beyond the range hold < 1e-4 of the variance: 1e-3 relative.
    w = np.logspace(-4, 4, 200_001)
    sys = m.plant()
    i = list(sys.output_labels).index("alpha_T")
    H = np.asarray(ct.frequency_response(sys[i, 0], w).complex).ravel()
    psd = spec.angle_of_attack(m.condition.velocity)
    var = np.trapezoid(np.abs(H) ** 2 * psd(w), w) if hasattr(np, "trapezoid") else \
        np.trapz(np.abs(H) ** 2 * psd(w), w)
    np.testing.assert_allclose(rr.rms_alpha_T, np.sqrt(var), rtol=1e-3)


def test_unstable_open_loop_gets_its_table_and_no_gust(vehicle, tmp_path):
    from loads.report.flight import flight_output

    bare = fin_stabilized(vehicle)
    m = flight_model(bare, n_modes=4)
    with pytest.raises(ModelError, match="unstable"):
        gust_response(m, *GUST)
    res = flight_analysis(bare, n_modes=4)
    assert res.gust is None and res.random is None and "unstable" in res.skipped
    out = flight_output(res, tmp_path)
    assert out.data["loop"] == "open" and out.data["airframe"]["statically_stable"] is False
    assert out.summary[0].startswith("open loop: fixed nozzle")
    assert (tmp_path / "flight_airframe.csv").stat().st_size > 0
    assert not (tmp_path / "flight_loop.png").exists()
    ok = flight_output(flight_analysis(flared(vehicle), n_modes=4), tmp_path / "fins")
    assert ok.data["stable"] is True and ok.data["gust_peaks"]
    assert (tmp_path / "fins" / "flight_gust.png").stat().st_size > 0


def test_gust_grid_defaults_from_the_model_and_errors_name_the_flags(fm):
    from loads.flight.response import STEPS_PER_PERIOD, gust_grid

    t_g = 60.0 / COND.velocity
    t = gust_grid(fm, t_g)
    dt = min(2 * np.pi / fm.omega.max(), t_g) / STEPS_PER_PERIOD
    np.testing.assert_allclose(t[1] - t[0], dt, rtol=1e-12)
    p = np.asarray(fm.closed_loop().poles())
    slow = 2 * np.pi / p.imag[p.imag > 0].min()   # the attitude loop, 1.7 rad/s
    # the last sample is within half a step of t_g + one slowest period
    assert abs(t[-1] - (t_g + slow)) <= 0.5 * dt
    with pytest.raises(InputError, match="--gust-duration on flight"):
        gust_grid(fm, t_g, duration=0.01, dt=0.002)
    with pytest.raises(InputError, match="--flight-gust-dt on the report"):
        gust_grid(fm, t_g, duration=1.0, dt=-1.0)


def test_closed_loop_needs_thrust_and_the_limit_cycle_an_engine(vehicle):
    from loads.flight.response import limit_cycle

    cfg = vehicle.configuration("flight", COND.time)
    with pytest.raises(InputError, match="thrust"):
        build(cfg.model, 0.0, cfg.thrust_station, COND, CONTROL, n_modes=1)
    m = flight_model(flared(vehicle), n_modes=2)
    t = np.arange(0.0, 0.1, 0.002)
    with pytest.raises(InputError, match="open loop"):
        limit_cycle(m, RateDamping(1.0, rate=0.1), np.zeros_like(t), t)


def test_steady_crosswind_loads_are_the_limit_of_the_held_drift_response():
    """The quasi-steady crosswind trim (loads.flight.response.steady_wind_loads) against
    an independent route: the gust system with the drift velocity held at zero,
    integrated to rest after a step of the wind angle (expm of the whole step, 800 s:
    the slowest pole of the held system, a slosh mode at sigma = -0.049 1/s, has decayed
    by e^-39): the states agree to 1e-9 of their size, and the moment is
    self-equilibrated (zero at both free ends, to 1e-12 of its peak)."""
    from scipy.linalg import expm

    from loads.flight.model import flight_model
    from loads.flight.response import steady_wind_loads

    v = default_vehicle()
    cond = v.flight_conditions[0]
    model = flight_model(v, cond, None, 4)
    alpha_w = 20.0 / cond.velocity
    s = steady_wind_loads(model, alpha_w)
    sys = model.gust_system()
    A, B = np.asarray(sys.A), np.asarray(sys.B)[:, 0]
    states = [x.removeprefix("vehicle_") for x in sys.state_labels]
    iyd = states.index("y'")
    A_held = A.copy()
    A_held[iyd, :] = 0.0                       # y' stays at rest
    B_held = B.copy()
    B_held[iyd] = 0.0
    n = A.shape[0]
    aug = np.zeros((n + 1, n + 1))
    aug[:n, :n], aug[:n, n] = A_held, B_held * alpha_w
    x_end = expm(aug * 800.0)[:n, n]           # from rest, input held
    labels = list(sys.output_labels)
    y = np.asarray(sys.C) @ x_end + np.asarray(sys.D)[:, 0] * alpha_w
    assert y[labels.index("alpha_T")] == pytest.approx(s.alpha_T, rel=1e-9)
    assert x_end[states.index("delta")] == pytest.approx(s.delta, rel=1e-9)
    peak = np.abs(s.moment).max()
    assert abs(s.moment[0, 0]) <= 1e-12 * peak and abs(s.moment[-1, 1]) <= 1e-12 * peak
    # the autopilot holds attitude against an unstable airframe: the nose is pushed out
    # of the wind, so the angle of attack exceeds the wind's
    assert s.alpha_T > alpha_w

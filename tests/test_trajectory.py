"""The standard atmosphere and trajectories (issue 13, point 3).

The ascent is checked against closed forms (the rocket equation in free space), against
an independent integration written here (Cartesian velocity components instead of speed
and flight-path angle, its own phase sequence), across unit systems, and the atmosphere
against the printed tables of the 1976 standard.
"""

from __future__ import annotations

import doctest

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fem.errors import InputError
from loads.environment import atmosphere as atmosphere_module
from loads.environment import trajectory as trajectory_module
from loads.environment.atmosphere import atmosphere, atmosphere_spline
from loads.environment.trajectory import Drag, Launch, Phase, Trajectory, ascent
from loads.units import SI, unit_system

US_FT = unit_system("US-ft")

#: The default vehicle's stages (loads/vehicle/data/default_vehicle.toml): 109.1 t at
#: lift-off, stage 1 (1.44 MN, 145 s, 78 t) dropping 6815 kg at the stage-2 ignition
#: after a 2 s coast, stage 2 (0.36 MN, 165 s, 20 t); 3 m diameter.
PHASES = (Phase(0.0, 145.0, 1.44e6, 78e3, dropped_mass=6815.0, separation=147.0),
          Phase(147.0, 165.0, 3.6e5, 20e3))
M0 = 109111.0
AREA = np.pi * 1.5**2
#: A transonic drag rise (a generic ogive-cylinder, made up for the test).
MACH = np.array([0.0, 0.8, 1.05, 1.5, 3.0, 6.0])
CD = np.array([0.30, 0.32, 0.50, 0.42, 0.30, 0.25])
KICK = Launch(pitch_over_angle=2.0, pitch_over_time=30.0)


def _spread(a, b) -> float:
    """Largest difference relative to the largest magnitude of ``b``."""
    return float(np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b)))


def test_examples_run():
    # the docstring examples pin the default vehicle's max q and the sea-level densities
    for module in (atmosphere_module, trajectory_module):
        assert doctest.testmod(module).failed == 0


# --- (c) the atmosphere ----------------------------------------------------------------

# U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Table I (geometric altitude, SI):
# temperature K, pressure Pa, density kg/m^3, speed of sound m/s.
TABLE_I = [
    (0.0, 288.150, 1.01325e5, 1.2250, 340.294),
    (11000.0, 216.774, 2.2700e4, 3.6480e-1, 295.154),
    (20000.0, 216.650, 5.5293e3, 8.8910e-2, 295.069),
]


@pytest.mark.parametrize("h, T, p, rho, a", TABLE_I)
def test_atmosphere_matches_the_1976_table(h, T, p, rho, a):
    # the table prints five significant figures: half a unit of the fifth is <= 5e-5
    air = atmosphere(h)
    for got, want in ((air.temperature, T), (air.pressure, p), (air.density, rho),
                      (air.speed_of_sound, a)):
        assert float(got) == pytest.approx(want, rel=5e-5)


def test_atmosphere_in_us_feet():
    # the standard's English-unit sea-level values: 0.0023769 slug/ft^3, 2116.22 lbf/ft^2,
    # 1116.45 ft/s (five or six significant figures: 5e-5 as above)
    air = atmosphere(0.0, US_FT)
    assert float(air.density) == pytest.approx(0.0023769, rel=5e-5)
    assert float(air.pressure) == pytest.approx(2116.22, rel=5e-5)
    assert float(air.speed_of_sound) == pytest.approx(1116.45, rel=5e-5)
    assert float(air.temperature) == pytest.approx(288.15, rel=1e-12)  # K in every system
    # the same air at the same height, whatever the units (conversion only: 1e-12)
    h_m = np.array([-4000.0, 0.0, 15000.0, 60000.0, 90000.0])
    si, ft = atmosphere(h_m), atmosphere(h_m / 0.3048, US_FT)
    assert np.allclose(ft.density * US_FT.factor("density"), si.density, rtol=1e-12)
    assert np.allclose(ft.pressure * US_FT.factor("pressure"), si.pressure, rtol=1e-12)


def test_atmosphere_vectorized_and_continued_above_81_km():
    h = np.array([[0.0, 30e3], [81020.0, 300e3]])
    air = atmosphere(h)
    assert air.density.shape == h.shape
    assert np.all(np.isfinite(air.density)) and np.all(air.density > 0)
    # continuous where ambiance stops (its top value, the continuation 1 mm above: the
    # exponential loses 1e-3/6500 of it over 1 mm, so 1e-6 bounds it)
    top, above = atmosphere([81020.0, 81020.001]).density
    assert above == pytest.approx(top, rel=1e-6) and above < top
    # one scale height higher, e times thinner (the fit's own law: to rounding)
    scale = atmosphere_spline().scale
    assert 5000 < scale < 8000
    assert float(atmosphere(81020.0 + scale).density) == pytest.approx(top / np.e, rel=1e-12)


def test_atmosphere_spline_matches_ambiance():
    # the right-hand side's fit: within 1e-9 of ambiance (its error measured 2e-10),
    # also 1 mm either side of each layer boundary, where ambiance's values jump by 4e-6
    edges = atmosphere_spline().poly.x
    rng = np.random.default_rng(13)
    h = np.concatenate([rng.uniform(-5004.0, 81020.0, 5000),
                        (edges[1:-1][:, None] + [-1e-3, 1e-3]).ravel()])
    h = h[(h >= -5004.0) & (h <= 81020.0)]
    fit, exact = atmosphere_spline()(h), atmosphere(h)
    for name in ("density", "pressure", "temperature", "speed_of_sound"):
        assert np.allclose(getattr(fit, name), getattr(exact, name), rtol=1e-9, atol=0)
    spline = atmosphere_spline()
    lean = np.array([spline.density_and_speed_of_sound(x) for x in h[:50]])
    assert np.allclose(lean[:, 0], exact.density[:50], rtol=1e-9, atol=0)


# --- (a) the rocket equation ----------------------------------------------------------

def test_vacuum_vertical_ascent_follows_the_rocket_equation():
    # no air (C_D = 0), no gravity: dV = c ln(m0/m1) per burn, c = T / mdot, and the
    # height of a burn from rest h = c (t + (m/mdot) ln(m/m0)); DOP853 at rtol 1e-10
    # accumulates a few 1e-10 over the flight: 1e-8 relative
    path = ascent(PHASES, M0, Drag(AREA, 0.0), units=SI, gravity=0.0, dt=1.0)
    p1, p2 = PHASES
    c1, c2 = p1.thrust / p1.mass_flow, p2.thrust / p2.mass_flow
    m1 = M0 - p1.propellant_mass
    m2 = m1 - p1.dropped_mass
    v1 = c1 * np.log(M0 / m1)
    v2 = v1 + c2 * np.log(m2 / (m2 - p2.propellant_mass))
    h1 = c1 * (p1.burn_time + m1 / p1.mass_flow * np.log(m1 / M0))
    first = int(np.flatnonzero(path.time == p1.burnout)[0])  # the burnout's left side
    assert path.velocity[first] == pytest.approx(v1, rel=1e-8)
    assert path.altitude[first] == pytest.approx(h1, rel=1e-8)
    assert path.velocity[-1] == pytest.approx(v2, rel=1e-8)
    assert path.time[-1] == p2.burnout
    # the coast keeps the speed; the separation drops the mass (linear in time: exact)
    coast = (path.time > p1.burnout) & (path.time < p2.ignition)
    assert np.all(path.velocity[coast] == path.velocity[first])
    assert path.mass[-1] == pytest.approx(m2 - p2.propellant_mass, rel=1e-12)
    # the event pairs: the axial acceleration T/m just before the burnout, 0 after
    s = path.at(np.array([p1.burnout - 1e-9, p1.burnout]))
    assert s.axial_acceleration[0] == pytest.approx(p1.thrust / m1, rel=1e-8)
    assert s.axial_acceleration[1] == 0.0
    assert np.all(np.abs(np.degrees(path.flight_path_angle) - 90.0) < 1e-12)


# --- (b) against an independent integration ------------------------------------------

def _reference(drag: Drag, kick_deg: float, kick_time: float) -> list:
    """The default vehicle's ascent in Cartesian components ``(x, z, vx, vz, m)``: thrust
    up before the kick, along the velocity after; the kick turns the velocity vector.
    Its own sequence of intervals, each a solve_ivp at rtol 1e-13 (it steps over the
    kinks of C_D(M) and of the atmosphere's layers, which cost it accuracy: on scipy
    1.17 its rtol-1e-12 solution is 1.0e-8 rad off this one in flight-path angle by
    burnout, where the package's ascent at 1e-12, which stops at the kinks, is 1.4e-10
    off). Returns the ``(t0, t1, dense solution)`` of each interval."""
    air, g = atmosphere_spline(), SI.gravity
    p1, p2 = PHASES

    def rhs(t, y, thrust, mdot, vertical):
        x, z, vx, vz, m = y
        speed = np.hypot(vx, vz)
        ex, ez = (0.0, 1.0) if vertical else (vx / speed, vz / speed)
        rho, a = air.density_and_speed_of_sound(z)
        d = 0.5 * rho * speed**2 * drag.reference_area * np.interp(speed / a, MACH, CD)
        return [vx, vz, (thrust - d) * ex / m, (thrust - d) * ez / m - g, -mdot]

    intervals = [(0.0, kick_time, p1, True), (kick_time, p1.burnout, p1, False),
                 (p1.burnout, p2.ignition, None, False), (p2.ignition, p2.burnout, p2, False)]
    y = np.array([0.0, 0.0, 0.0, 0.0, M0])
    out = []
    for t0, t1, p, vertical in intervals:
        if t0 == kick_time:  # rotate the velocity by the kick
            speed = np.hypot(y[2], y[3])
            y[2:4] = speed * np.sin(np.radians(kick_deg)), speed * np.cos(np.radians(kick_deg))
        if t0 == p2.ignition:
            y[4] -= p1.dropped_mass
        args = (p.thrust, p.mass_flow, vertical) if p else (0.0, 0.0, vertical)
        sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=1e-13,
                        atol=1e-13 * np.array([1e6, 1e6, 3e3, 3e3, M0]), args=args,
                        dense_output=True)
        assert sol.status == 0
        out.append((t0, t1, sol.sol))
        y = sol.y[:, -1].copy()
    return out


def test_ascent_matches_an_independent_cartesian_integration():
    drag = Drag(AREA, CD, MACH)
    path = ascent(PHASES, M0, drag, KICK, dt=0.5, rtol=1e-12)
    checked = 0
    for t0, t1, sol in _reference(drag, 2.0, 30.0):
        inside = (path.time > t0) & (path.time < t1)
        x, z, vx, vz, m = sol(path.time[inside])
        # the ascent at rtol 1e-12 against the reference at 1e-13: 1.4e-10 rad measured
        # in flight-path angle (the ascent's integration error); 1e-8 asked
        assert _spread(path.velocity[inside], np.hypot(vx, vz)) < 1e-8
        assert np.max(np.abs(path.flight_path_angle[inside] - np.arctan2(vz, vx))) < 1e-8
        assert _spread(path.altitude[inside], z) < 1e-8
        if t0 > 0:  # downrange is 0 in the vertical rise
            assert _spread(path.downrange[inside], x) < 1e-8
        assert np.allclose(path.mass[inside], m, rtol=1e-12)  # linear in time
        checked += inside.sum()
    assert checked > 600
    # and the flight is the one intended: 2 degrees off vertical at 30 s, climbing at burnout
    assert path.time[-1] == 312.0 and 20 < np.degrees(path.flight_path_angle[-1]) < 70


def test_same_ascent_in_si_and_us_feet():
    # a pitch-over at a height (a terminal event) and a C_D table. The absolute
    # tolerances scale with the problem, so both integrations ask the same accuracy,
    # but rounding can make a step pass in one system and fail in the other: they agree
    # to the integration error, not to rounding. At rtol 1e-12 that is 5e-12 of each
    # quantity's range (measured); 1e-9 asked. Event times (the kinks' crossings) are
    # found on the solutions: the same 1e-9 of the flight time.
    launch = Launch(pitch_over_angle=1.5, pitch_over_height=2000.0, launch_altitude=100.0)
    si = ascent(PHASES, M0, Drag(AREA, CD, MACH), launch, SI, dt=1.0, rtol=1e-12)
    u = US_FT
    phases = tuple(Phase(p.ignition, p.burn_time, u.from_si(p.thrust, "force"),
                         u.from_si(p.propellant_mass, "mass"),
                         u.from_si(p.dropped_mass, "mass"), p.separation) for p in PHASES)
    launch_ft = Launch(pitch_over_angle=1.5, pitch_over_height=u.from_si(2000.0, "length"),
                       launch_altitude=u.from_si(100.0, "length"))
    ft = ascent(phases, u.from_si(M0, "mass"), Drag(u.from_si(AREA, "area"), CD, MACH),
                launch_ft, u, dt=1.0, rtol=1e-12)
    assert ft.time.shape == si.time.shape
    assert _spread(ft.time, si.time) < 1e-9
    # ambiance's density jumps by up to 4e-6 at a layer boundary (its rounded base
    # pressures): at a sample on a boundary (a kink's event) rounding picks either side,
    # so density and drag are compared on the regular samples, the states on all
    grid = si.time == np.round(si.time)
    for name, kind in (("velocity", "velocity"), ("altitude", "length"),
                       ("downrange", "length"), ("density", "density"), ("mass", "mass"),
                       ("axial_acceleration", "acceleration"), ("mach", None),
                       ("flight_path_angle", None)):
        f = 1.0 if kind is None else u.factor(kind)
        on = grid if name in ("density", "axial_acceleration") else slice(None)
        assert _spread(getattr(ft, name)[on] * f, getattr(si, name)[on]) < 1e-9, name
    # the kick happened at 2000 m above the pad: the pair of samples there
    pair = np.flatnonzero(np.diff(si.time) == 0)[0]
    assert si.altitude[pair] == pytest.approx(2100.0, rel=1e-10)
    assert np.degrees(si.flight_path_angle[pair] - si.flight_path_angle[pair + 1]) \
        == pytest.approx(1.5, rel=1e-12)


def test_ascent_stops_at_impact_and_holds_the_launch_angle():
    # the 2 degree kick at 10 s (35 m/s) turns this vehicle into the ground: the ascent
    # stops there, back at the launch altitude (the event's root to 1e-6 m)
    path = ascent(PHASES, M0, Drag(AREA, 0.4), Launch(pitch_over_angle=2.0,
                                                      pitch_over_time=10.0))
    assert path.time[-1] < 145.0
    assert abs(path.altitude[-1]) < 1e-6 and path.flight_path_angle[-1] < 0
    # a launch line of 80 degrees without pitch-over is held throughout (exactly)
    line = ascent(PHASES, M0, Drag(AREA, 0.4), Launch(launch_angle=80.0), end_time=20.0)
    assert np.all(line.flight_path_angle == np.radians(80.0))
    assert line.altitude[-1] / line.downrange[-1] == pytest.approx(np.tan(np.radians(80.0)),
                                                                   rel=1e-12)


# --- (d) max q ----------------------------------------------------------------------

def test_max_q_between_samples_equals_the_dense_maximum():
    drag = Drag(AREA, CD, MACH)
    coarse = ascent(PHASES, M0, drag, KICK, dt=1.0, end_time=120.0)
    dense = ascent(PHASES, M0, drag, KICK, dt=0.002, end_time=120.0)
    i = int(np.argmax(dense.dynamic_pressure))
    t, q = coarse.max_q()
    # the best coarse sample misses the peak by 6e-6 of it (measured); the parabola's
    # error is of order dt^3 q''' / q ~ (1 s / 20 s)^3 / 6 = 2e-5 at worst (measured 6e-7);
    # the dense samples' own (dt = 2 ms) 1e-8: 1e-5 relative, the time within 0.05 s
    qd = dense.dynamic_pressure[i]
    assert q == pytest.approx(qd, rel=1e-5)
    assert abs(t - dense.time[i]) < 0.05
    assert abs(q - qd) < 0.2 * abs(np.max(coarse.dynamic_pressure) - qd)  # beats the samples
    # the default vehicle's max q: 20-35 kPa about a minute after lift-off
    assert 55.0 < t < 75.0 and 20e3 < q < 35e3


def test_max_q_of_a_table_and_at_a_kink():
    # q = rho V^2 / 2 with V = 300 + 100 sin(2 pi t / 80): the peak is at t = 20 s,
    # 80000 rho; samples every 3 s miss it by 1 s (1.5e-3 low); the parabola's error
    # is of order (w dt)^4 / 24 = 1.3e-4 with w dt = 2 pi 3/80 (measured 3e-5): 2e-4
    # relative, and the time within 0.02 s
    t = np.arange(0.0, 61.0, 3.0)
    v = 300 + 100 * np.sin(2 * np.pi * t / 80)
    path = Trajectory.from_table(SI, time=t, velocity=v, density=np.full(t.size, 0.5))
    tq, q = path.max_q()
    assert q == pytest.approx(0.5 * 0.5 * 400**2, rel=2e-4)
    assert abs(tq - 20.0) < 0.02
    assert q > np.max(path.dynamic_pressure)
    # a peak at an event's pair of samples (a kink of q) is the sample itself
    kinked = Trajectory(SI, time=[0.0, 1.0, 2.0, 2.0, 3.0], velocity=[10.0, 20.0, 30.0, 30.0, 5.0],
                        density=[1.0] * 5)
    assert kinked.max_q() == (2.0, 450.0)


def test_from_table_interpolation_and_conditions():
    path = Trajectory.from_table(SI, time=[0.0, 10.0, 20.0], velocity=[0.0, 100.0, 300.0],
                                 altitude=[0.0, 500.0, 2000.0])
    # density and Mach from the standard atmosphere at the table's altitudes
    assert np.allclose(path.density, atmosphere([0.0, 500.0, 2000.0]).density, rtol=1e-14)
    assert path.mach[2] == pytest.approx(300.0 / float(atmosphere(2000.0).speed_of_sound))
    c = path.condition(15.0, "max q")
    assert (c.time, c.name) == (15.0, "max q")
    assert c.velocity == pytest.approx(200.0, rel=1e-14)  # linear between samples
    assert c.density == pytest.approx(path.density[1:].mean(), rel=1e-14)
    # a pair of samples at one time is an event: right-continuous, linear either side
    jump = Trajectory(SI, time=[0.0, 1.0, 1.0, 2.0], velocity=[1.0] * 4, density=[1.0] * 4,
                      mass=[10.0, 9.0, 5.0, 4.0])
    assert jump.at(np.array([0.5, 1.0 - 1e-9, 1.0, 1.5, 2.0])).mass == pytest.approx(
        [9.5, 9.0, 5.0, 4.5, 4.0], rel=1e-8)


# --- (e) bad inputs -----------------------------------------------------------------

def _table(**kw):
    base = {"time": [0.0, 1.0, 2.0], "velocity": [0.0, 10.0, 20.0],
            "altitude": [0.0, 5.0, 20.0]}
    return lambda: Trajectory.from_table(SI, **(base | kw))


def _launch_from(h):
    return lambda: ascent(PHASES, M0, Drag(AREA, 0.4), Launch(launch_altitude=h))


BAD = [
    (lambda: Phase(0.0, -5.0, 1e6, 1e4), "burn_time = -5.0"),
    (lambda: Phase(0.0, 5.0, 1e6, 1e4, separation=4.0), "separation = 4.0"),
    (_table(time=[0.0, 2.0, 1.0]), "time[2] = 1.0"),
    (_table(time=[0.0, 1.0, 1.0]), "time[2] = 1.0"),
    (_table(velocity=[0.0, -1.0, 3.0]), "velocity[1] = -1.0"),
    (_table(altitude=None, density=[1.2, np.nan, 1.0]), "density[1] = nan"),
    (_table(altitude=None), "altitude"),
    (_table(mach=[0.0, 0.1]), "mach = (2,)"),
    (lambda: Drag(AREA, [0.3, 0.4, 0.5], [0.0, 1.2, 1.1]), "mach[2] = 1.1"),
    (lambda: Drag(AREA, [0.3, -0.4], [0.0, 1.0]), "cd[1] = -0.4"),
    (lambda: Drag(-1.0, 0.3), "reference_area = -1.0"),
    (lambda: atmosphere([0.0, -6000.0]), "altitude = -6000.0"),
    (lambda: atmosphere(-20000.0, US_FT), "altitude = -20000.0"),
    (_launch_from(-6000.0), "launch_altitude = -6000.0"),
    (lambda: Launch(pitch_over_angle=2.0), "pitch_over_time = None"),
    (lambda: Launch(pitch_over_angle=95.0, pitch_over_time=1.0), "pitch_over_angle = 95.0"),
    (lambda: ascent(PHASES, 1.5e5, Drag(AREA, 0.4)), "phases[0].thrust = 1440000.0"),
    (lambda: ascent(PHASES, 9e4, Drag(AREA, 0.4)), "liftoff_mass = 90000.0"),
    (lambda: ascent((PHASES[0], Phase(146.0, 10.0, 1e5, 1e3)), M0, Drag(AREA, 0.4)),
     "phases[1].ignition = 146.0"),
    (lambda: ascent((PHASES[1],), M0, Drag(AREA, 0.4)), "phases[0].ignition = 147.0"),
    (lambda: ascent(PHASES, M0, Drag(AREA, 0.4), dt=0.0), "dt = 0.0"),
    (lambda: _table()().at(3.0), "time = 3.0"),
]


@pytest.mark.parametrize("make, message", BAD, ids=[m for _, m in BAD])
def test_bad_inputs_raise_one_line_errors(make, message):
    # each is refused before any integration, on one line naming the field and value
    with pytest.raises(InputError) as err:
        make()
    text = str(err.value)
    assert text.startswith(message) and "\n" not in text

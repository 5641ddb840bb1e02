"""Design loads: line loads and margins against hand calculations, envelope bookkeeping
on hand-made events."""

import math

import numpy as np
import pytest

from fem.errors import InputError
from loads.design import (
    ULTIMATE_FACTOR,
    LoadEvent,
    envelope,
    line_loads,
    margin_of_safety,
)


def test_pressurized_cylinder_line_loads_and_margins_by_hand():
    """A 3 m diameter tank (R = 1.5 m) under P = 2.0 MN compression, M = 3.0 MN m and
    2.5 bar ullage pressure, worked by hand:
        P / (2 pi R)  = 2.0e6 / 9.42477796   = 212,206.59 N/m
        M / (pi R^2)  = 3.0e6 / 7.06858347   = 424,413.18 N/m
        p R / 2       = 2.5e5 * 1.5 / 2      = 187,500.00 N/m
        N_c = 212,206.59 + 424,413.18 - 187,500 = 449,119.77 N/m
        N_t = -212,206.59 + 424,413.18 + 187,500 = 399,706.59 N/m
    With a buckling allowable of 1.0 MN/m and FS 1.4: MS = 1.0e6 / (1.4 x 449,119.77) - 1
    = 0.5905; a tensile allowable of 0.5 MN/m: MS = 5e5 / (1.4 x 399,706.59) - 1 = -0.1065
    (negative: the bay fails in tension at ultimate)."""
    R, P, M, p = 1.5, 2.0e6, 3.0e6, 2.5e5
    ll = line_loads([10.0], [P], [M], R, p)
    axial, bending, relief = P / (2 * math.pi * R), M / (math.pi * R**2), p * R / 2
    assert axial == pytest.approx(212206.59, abs=0.01)
    assert bending == pytest.approx(424413.18, abs=0.01)
    # round-off: a few ulps of the largest term
    assert ll.compression[0] == pytest.approx(axial + bending - relief, rel=1e-15)
    assert ll.tension[0] == pytest.approx(-axial + bending + relief, rel=1e-15)
    assert ll.compression[0] == pytest.approx(449119.77, abs=0.01)
    assert ll.tension[0] == pytest.approx(399706.59, abs=0.01)
    ms_c = margin_of_safety(1.0e6, ll.compression, ULTIMATE_FACTOR)[0]
    ms_t = margin_of_safety(5.0e5, ll.tension)[0]
    assert ms_c == pytest.approx(1.0e6 / (1.4 * ll.compression[0]) - 1, rel=1e-15)
    assert ms_c == pytest.approx(0.5905, abs=1e-4)
    assert ms_t == pytest.approx(-0.1065, abs=1e-4)


def test_the_sign_of_the_moment_does_not_matter_and_pressure_only_relieves():
    x = np.array([0.0, 1.0, 2.0])
    a = line_loads(x, [1e5, 1e5, 1e5], [2e5, -2e5, 0.0], 0.5)
    assert a.compression[0] == a.compression[1] and a.tension[0] == a.tension[1]
    # no moment: pure axial, N_c = -N_t = P / (2 pi R)
    assert a.compression[2] == pytest.approx(1e5 / math.pi, rel=1e-15)
    assert a.tension[2] == pytest.approx(-1e5 / math.pi, rel=1e-15)
    b = line_loads(x, 1e5, [2e5, -2e5, 0.0], 0.5, pressure=4e5)   # scalars broadcast
    assert np.allclose(a.compression - b.compression, 4e5 * 0.5 / 2, rtol=1e-15)
    assert np.allclose(b.tension - a.tension, 4e5 * 0.5 / 2, rtol=1e-15)


def test_a_section_in_tension_has_no_buckling_margin_to_lose():
    ms = margin_of_safety([1e6, 1e6], [-1e3, 2e5], 1.4)
    assert ms[0] == np.inf and ms[1] == pytest.approx(1e6 / 2.8e5 - 1, rel=1e-15)


@pytest.mark.parametrize("call, field", [
    (lambda: line_loads([0.0, 1.0], [1.0, 2.0], [1.0, 2.0], [1.0, 0.0]), "radius[1]"),
    (lambda: line_loads([0.0, 1.0], [1.0, 2.0, 3.0], [1.0, 2.0], 1.0), "axial"),
    (lambda: line_loads([0.0], [float("nan")], [1.0], 1.0), "axial"),
    (lambda: margin_of_safety(1.0, 1.0, 0.9), "factor of safety"),
    (lambda: margin_of_safety([1.0, -1.0], [1.0, 1.0]), "allowable[1]"),
])
def test_bad_inputs_name_the_field(call, field):
    with pytest.raises(InputError) as err:
        call()
    assert err.value.field == field


def event(name, M, V, P, when=None):
    """A hand-made event: signed M, V (their magnitudes enter) and one axial load P
    (compression positive, so its tension is -P)."""
    x = np.array([0.0, 5.0, 10.0, 15.0])
    w = when or ("",) * 4
    P = np.array(P, float)
    return LoadEvent(name, x, np.abs(np.array(M, float)), np.abs(np.array(V, float)),
                     P, -P, w, w, w, w)


def test_envelope_names_the_governing_event_and_time_per_station():
    pad = event("pad winds", [0, 5, 9, 2], [1, -4, 3, 0], [10, 20, 30, 40],
                ("", "case 3", "case 3", "case 1"))
    liftoff = event("lift-off", [0, -7, 8, 1], [2, 3, -6, 0], [5, 25, -50, 35],
                    ("t = 0.10 s", "t = 0.25 s", "t = 0.25 s", "t = 0.40 s"))
    maxq = event("max q", [0, 6, -9, 3], [0, 1, 1, 5], [1, 2, 3, 60],
                 ("t = 61 s",) * 4)
    env = envelope([pad, liftoff, maxq])
    assert env.moment.values.tolist() == [0, 7, 9, 3]
    # ties (0 at the nose; 9 vs -9 at 10 m) go to the first event listed
    assert env.moment.event == ("pad winds", "lift-off", "pad winds", "max q")
    assert env.moment.when == ("", "t = 0.25 s", "case 3", "t = 61 s")
    assert env.shear.values.tolist() == [2, 4, 6, 5]
    assert env.shear.event == ("lift-off", "pad winds", "lift-off", "max q")
    assert env.compression.values.tolist() == [10, 25, 30, 60]
    assert env.compression.event == ("pad winds", "lift-off", "pad winds", "max q")
    assert env.tension.values.tolist() == [-1, -2, 50, -35]   # tension positive
    assert env.tension.event[2] == "lift-off" and env.tension.when[2] == "t = 0.25 s"
    assert env.governing_events("moment") == [(0.0, 0.0, "pad winds"),
                                              (5.0, 5.0, "lift-off"),
                                              (10.0, 10.0, "pad winds"),
                                              (15.0, 15.0, "max q")]
    assert env.governing_events("compression")[-1] == (15.0, 15.0, "max q")


def test_an_event_without_shear_takes_no_part_in_the_shear_envelope():
    """The shock bounds give moments only: the shear envelope is that of the others,
    and with no event carrying shear there is none (not a curve of zeros)."""
    x = np.array([0.0, 1.0])
    shock = LoadEvent("shock", x, np.array([5.0, 9.0]), None, np.zeros(2), np.zeros(2))
    pad = LoadEvent("pad", x, np.array([1.0, 1.0]), np.array([2.0, 3.0]), np.ones(2),
                    -np.ones(2))
    env = envelope([shock, pad])
    assert env.moment.event == ("shock", "shock")
    assert env.shear is not None and env.shear.event == ("pad", "pad")
    assert envelope([shock]).shear is None and envelope([shock]).governing_events("shear") == []


def test_envelope_refuses_events_on_other_stations_or_with_one_name():
    a = event("a", [0, 1, 2, 3], [0] * 4, [0] * 4)
    b = LoadEvent("b", np.array([0.0, 5.0, 10.0]), np.zeros(3), np.zeros(3), np.zeros(3),
                  np.zeros(3))
    with pytest.raises(InputError, match="differ from event 'a'"):
        envelope([a, b])
    with pytest.raises(InputError, match="must be unique"):
        envelope([a, a])
    with pytest.raises(InputError, match="one value per station"):
        LoadEvent("c", np.array([0.0, 1.0]), np.zeros(3), np.zeros(2), np.zeros(2),
                  np.zeros(2))
    with pytest.raises(InputError, match="increasing"):
        LoadEvent("d", np.array([1.0, 0.0]), np.zeros(2), np.zeros(2), np.zeros(2),
                  np.zeros(2))
    with pytest.raises(InputError, match="magnitudes"):
        LoadEvent("e", np.array([0.0, 1.0]), np.array([1.0, -1.0]), None, np.zeros(2),
                  np.zeros(2))

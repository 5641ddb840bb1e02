"""Design loads of whole vehicles: the events of the vehicle file, the axial laws against
closed forms, the mapping onto the design stations, the margins of a pressurized bay by
hand, units, and the bad inputs of the file."""

import math

import numpy as np
import pytest

from fem.errors import InputError
from loads.design import design_loads
from loads.design.loads import Sections, bay_pressures, design_stations, on_stations
from loads.design.spec import KINDS, DesignSpec, EventSpec
from loads.vehicle import default_vehicle, load_vehicle
from tests.conftest import vehicle_copy, vehicle_in_units


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


@pytest.fixture(scope="module")
def cheap(vehicle):
    """The pad, lift-off axial and burnout events: ground winds and static axial laws
    only (a few seconds)."""
    return design_loads(vehicle, events=("pad winds", "stage 1 burnout", "stage 2 burnout"))


def test_the_default_file_states_the_kinds_defaults(vehicle):
    """The default vehicle writes its events out; each is its kind's defaults."""
    for ev in vehicle.design.events:
        k = KINDS[ev.kind]
        assert (ev.lateral, ev.axial, ev.combine) == (k.lateral, k.axial, k.combine), ev.name
    assert (vehicle.design.yield_factor, vehicle.design.ultimate_factor) == (1.1, 1.4)


def test_weight_on_the_pad_and_thrust_at_burnout_match_closed_forms(vehicle, cheap):
    """On the pad the compression just forward of the hold-down ring is the weight g m;
    at burnout the section just forward of the gimbal carries T m_fwd / m, and the nose
    nothing. The masses are the configurations' own (beams.properties)."""
    x = cheap.stations
    pad = next(e for e in cheap.events if e.name == "pad winds")
    cfg = vehicle.configuration("launcher")
    i_base = int(np.flatnonzero(np.isclose(x, vehicle.launcher.base))[0])
    # round-off of a cumulative sum of ~100 masses
    assert pad.compression[i_base] == pytest.approx(vehicle.gravity * cfg.mass, rel=1e-12)
    assert pad.compression[0] == pytest.approx(0.0, abs=1e-9 * cfg.mass)
    bo = next(e for e in cheap.events if e.name == "stage 1 burnout")
    s1 = vehicle.stages[0]
    t = s1.burnout - 1e-3 * s1.burn_time
    fl = vehicle.configuration("flight", t)
    assert fl.axial_acceleration == pytest.approx(s1.thrust / fl.mass, rel=1e-12)
    # tension aft of the gimbal: the mass hanging behind it, T m_aft / m
    assert bo.compression[-1] == pytest.approx(0.0, abs=1e-9 * s1.thrust)
    assert np.max(bo.compression) <= s1.thrust * (1 + 1e-12)
    assert bo.moment.max() == 0.0 and bo.shear is not None and bo.shear.max() == 0.0
    # the stage-2 stack at its burnout holds nothing aft of its own aft station
    bo2 = next(e for e in cheap.events if e.name == "stage 2 burnout")
    aft = vehicle.stages[1].aft_station
    assert not bo2.present[x > aft + 1e-9].any() and bo2.present[x <= aft].all()
    assert "stage 2 burnout" not in cheap.envelope.tension.event[int(np.argmax(x > aft))]


def test_drag_at_the_nose_adds_to_every_section_forward_of_the_gimbal(vehicle):
    """P = m_fwd (T - D)/m + D - T H(x - x_g): at the nose tip P = D exactly, and the
    difference with the drag-free law is D (1 - m_fwd/m) forward of the gimbal."""
    cond = vehicle.flight_conditions[0]
    base = EventSpec("q", "max-q", lateral=(), axial="flight", combine="peak",
                     condition=cond.name)
    D = 5.0e4
    with_d = EventSpec("qd", "max-q", lateral=(), axial="flight", combine="peak",
                       condition=cond.name, drag=D)
    v = _with_events(vehicle, (base, with_d))
    d = design_loads(v)
    a, b = d.events
    cfg = v.configuration("flight", cond.time)
    assert b.compression[0] == pytest.approx(D, rel=1e-12)
    fwd = d.stations < cfg.thrust_station - 1e-9
    m_fwd = a.compression[fwd] / cfg.axial_acceleration   # no drag: P = a m_fwd there
    np.testing.assert_allclose(b.compression[fwd] - a.compression[fwd],
                               D * (1 - m_fwd / cfg.mass), rtol=1e-9, atol=1e-9 * D)


def _with_events(vehicle, events):
    from dataclasses import replace

    return replace(vehicle, design=DesignSpec(events=tuple(events)))


def test_stations_keep_every_node_and_a_node_takes_its_worse_side():
    """Two meshes' element ends all become stations; at a node the larger of its two
    sections counts, between nodes the element's linear interpolation, off the mesh 0."""
    ex = np.array([[0.0, 1.0], [1.0, 3.0]])
    s = Sections(ex, np.array([[0.0, 2.0], [5.0, 1.0]]),
                 np.array([["a", "b"], ["c", "d"]], dtype=object))
    x = design_stations([ex, np.array([[0.0, 2.0], [2.0, 4.0]])], np.array([0.0, 4.0]))
    assert x.tolist() == [0.0, 1.0, 2.0, 3.0, 4.0]
    v, when = on_stations(s, x)
    assert v.tolist() == [0.0, 5.0, 3.0, 1.0, 0.0]
    assert when == ["a", "c", "c", "d", ""]


def test_pressurized_bay_margins_by_hand(vehicle, cheap):
    """Stage-1 LOX tank wall (bay 11: 19.5-27 m, R = 1.5 m, 2.6 bar on the pad), pad
    winds: N_c = P/(2 pi R) + M/(pi R^2) - p R/2 at each station of the bay, the
    largest over the bay; MS = 2.91e5 / (1.4 N_c) - 1; tension likewise with +p R/2
    against 2.175e6 (ultimate, 1.4) and 1.75e6 (yield, 1.1)."""
    pad = next(e for e in cheap.events if e.name == "pad winds")
    x = cheap.stations
    R, p = 1.5, 2.6e5
    sel = (x >= 19.5 - 1e-9) & (x <= 27.0 + 1e-9)
    Nc = pad.compression[sel] / (2 * math.pi * R) + pad.moment[sel] / (math.pi * R**2) \
        - p * R / 2
    Nt = pad.tension[sel] / (2 * math.pi * R) + pad.moment[sel] / (math.pi * R**2) \
        + p * R / 2
    (m,) = [m for m in cheap.margins if m.event == "pad winds" and m.bay == 10]
    assert m.pressure == p
    assert m.compression == pytest.approx(Nc.max(), rel=1e-14)
    assert m.tension == pytest.approx(Nt.max(), rel=1e-14)
    c_ms = 2.91e5 / (1.4 * Nc.max()) - 1 if Nc.max() > 0 else math.inf
    assert m.ms_compression == pytest.approx(c_ms, rel=1e-14)
    assert m.ms_tension == pytest.approx(2.175e6 / (1.4 * Nt.max()) - 1, rel=1e-14)
    assert m.ms_tension_yield == pytest.approx(1.75e6 / (1.1 * Nt.max()) - 1, rel=1e-14)
    # a stiffened bay without a buckling allowable has no compression margin
    (ring,) = [m for m in cheap.margins if m.event == "pad winds" and m.bay == 7]
    assert ring.ms_compression is None and ring.ms_tension is not None


def test_the_pressure_schedule_and_which_bays_it_relieves(vehicle):
    """2.6 bar at lift-off falling linearly to 2.2 bar at 145 s (held after); it
    relieves only bays wholly in the tank wall and adds tension to those overlapping."""
    lox = vehicle.tanks[3]
    assert lox.pressure_at(0.0) == 2.6e5 and lox.pressure_at(145.0) == 2.2e5
    assert lox.pressure_at(72.5) == pytest.approx(2.4e5, rel=1e-15)
    assert lox.pressure_at(300.0) == 2.2e5
    relief, adds = bay_pressures(vehicle, 0.0)
    assert relief.tolist() == [0, 0, 0, 1.8e5, 0, 2.0e5, 0, 0, 2.2e5, 0, 2.6e5, 0]
    assert (adds == relief).all()   # the tanks here are whole bays


def test_us_units_give_the_same_design_loads(tmp_path, cheap):
    """The default vehicle rewritten in US-in (allowables, pressures and factors with
    it): the same events, line loads and margins after conversion."""
    from loads.units import unit_system
    from loads.vehicle import default_vehicle_path

    us = load_vehicle(vehicle_in_units(default_vehicle_path(), tmp_path, "US-in"))
    d = design_loads(us, events=("pad winds", "stage 1 burnout", "stage 2 burnout"))
    u = unit_system("US-in")
    np.testing.assert_allclose(u.to_si(d.stations, "length"), cheap.stations, rtol=1e-12)
    for a, b in zip(d.events, cheap.events):
        # round-off of the conversion factors through the solves
        np.testing.assert_allclose(u.to_si(a.moment, "moment"), b.moment, rtol=1e-8,
                                   atol=1e-8 * b.moment.max())
        np.testing.assert_allclose(u.to_si(a.compression, "force"), b.compression,
                                   rtol=1e-8, atol=1e-8 * np.abs(b.compression).max())
    for a, b in zip(d.margins, cheap.margins):
        assert (a.bay, a.event) == (b.bay, b.event)
        assert u.to_si(a.compression, "line_load") == pytest.approx(b.compression, rel=1e-8,
                                                                    abs=1e-3)
        for ms in ("ms_compression", "ms_tension", "ms_tension_yield"):
            va, vb = getattr(a, ms), getattr(b, ms)
            assert (va is None) == (vb is None)
            if va is not None and math.isfinite(vb):
                assert va == pytest.approx(vb, rel=1e-8)


@pytest.mark.parametrize("edit, field", [
    (lambda t: t.replace('kind = "pad"', 'kind = "pads"'), "kind"),
    (lambda t: t.replace('lateral = ["ground-wind"]\naxial = "weight"',
                         'lateral = ["ground-wind", "shock"]\naxial = "weight"\n'
                         'combine = "time"', 1), "combine"),
    (lambda t: t.replace('lateral = ["release"]', 'lateral = ["releese"]'), "lateral"),
    (lambda t: t.replace('lateral = ["release"]', 'lateral = "release"'), "lateral"),
    (lambda t: t.replace("ultimate_factor = 1.4", "ultimate_factor = 1.05"),
     "ultimate_factor"),
    (lambda t: t.replace("pressure_values = [2.6e5, 2.2e5]", "pressure_values = [2.6e5]"),
     "pressure_values"),
    (lambda t: t.replace('[[design.event]]\nname = "lift-off"',
                         '[[design.event]]\nname = "pad winds"'), "event name"),
])
def test_bad_design_tables_name_the_key(tmp_path, edit, field):
    path = vehicle_copy(tmp_path, edit)
    with pytest.raises(InputError) as err:
        load_vehicle(path)
    assert field in err.value.field


def test_a_non_positive_allowable_names_the_line(tmp_path):
    path = vehicle_copy(tmp_path, csv_edit=lambda t: t.replace(",8.339e+04,", ",-8.339e+04,",
                                                               1))
    with pytest.raises(InputError, match=r"default_stations.csv line \d+ "
                                         "allowable_compression"):
        load_vehicle(path)


def test_unknown_events_and_events_that_do_not_apply(vehicle):
    with pytest.raises(InputError, match="is not an event of the vehicle"):
        design_loads(vehicle, events=("max-q",))
    v = _with_events(vehicle, (EventSpec("a", "max-q", condition="nowhere"),
                               EventSpec("b", "burnout", condition="stage 1")))
    d = design_loads(v)
    assert [e.name for e in d.events] == ["b"]
    assert d.skipped == (("a", "no [[flight_condition]] named 'nowhere'"),)


def test_campaign_envelopes_of_design_loads_over_a_vehicle_parameter(tmp_path):
    """A grid of design-loads cases over the bending stiffness: the campaign envelope of
    each design output is the largest of the cases, each case equal to design_loads of
    its variant vehicle, and the moment changes with the stiffness (the outputs see it)."""
    from loads.campaign import load_campaign, run_campaign
    from loads.campaign.envelopes import envelopes
    from loads.campaign.variants import variant

    file = tmp_path / "c.toml"
    file.write_text('[campaign]\nname = "design"\nvehicle = "default"\n\n[[grid]]\n'
                    'analysis = "design-loads"\nname = "k{stiffness_scale}"\n'
                    'events = "pad winds, stage 1 burnout"\n'
                    "stiffness_scale = [0.8, 1.25]\n")
    res = run_campaign(load_campaign(file), tmp_path / "store", progress=False)
    assert res.failed == () and len(res.records) == 2
    env = envelopes(res)
    v = default_vehicle()
    x = np.asarray(v.table.stations)
    runs = []
    for k in (0.8, 1.25):
        d = design_loads(variant(v, {"stiffness_scale": k}),
                         events=("pad winds", "stage 1 burnout"))
        at = [int(np.argmin(np.abs(d.stations - s))) for s in x]
        runs.append(d.envelope.moment.values[at])
    # the store round-trips floats through JSON: exact
    np.testing.assert_array_equal(env["design_moment"].maximum, np.maximum(*runs))
    assert np.max(np.abs(runs[0] - runs[1])) > 1e-3 * np.max(runs[0])
    assert {"design_compression", "design_shear", "design_line_load_compression"} <= set(env)


def test_a_crosswind_adds_its_trimmed_loads_to_the_gusts(vehicle):
    """A max-q event with ``wind_speed``: per section its moment is the gust's peak plus
    the magnitude of the crosswind's quasi-steady moment at alpha_w = V_w / V (the gust
    taken from the side that adds). On the design stations this holds exactly where the
    moment is continuous; at a node where it jumps (point masses, the gimbal), the worse
    side of the sum lies between the larger part and the sum of the parts' worse sides."""
    from loads.analyses.flight import flight_analysis
    from loads.flight.response import steady_wind_loads
    from loads.options import FlightOptions

    cond = vehicle.flight_conditions[0]
    kw = dict(kind="max-q", lateral=("flight",), axial="flight", combine="time",
              condition=cond.name)
    v = _with_events(vehicle, (EventSpec("gust", **kw),
                               EventSpec("gust+wind", wind_speed=25.0, **kw)))
    d = design_loads(v)
    gust, both = d.events
    model = flight_analysis(v, v.options(FlightOptions)).model
    w = steady_wind_loads(model, 25.0 / cond.velocity)
    extra, _ = on_stations(Sections.static(w.element_x, np.abs(w.moment)), d.stations)
    tol = 1e-9 * both.moment.max()
    summed = both.moment - gust.moment
    exact = np.abs(summed - extra) <= tol
    assert exact.mean() > 0.9
    assert np.all(both.moment <= gust.moment + extra + tol)
    assert np.all(both.moment >= np.maximum(gust.moment, extra) - tol)
    assert extra.max() > 0.1 * gust.moment.max()

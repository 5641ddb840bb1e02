"""The design loads of a vehicle: every load event it declares (:mod:`loads.design.spec`)
computed from the analyses that feed it, enveloped along the vehicle, with the line loads
of its shell bays and their margins of safety.

Stations. Each analysis works on its own mesh (the launcher's, a flight time's: slosh
masses move the nodes). The design stations are the union of every event's element
ends, so that no event's own nodes are lost; an event's value at a station that is not
one of its nodes is interpolated linearly between the ends of the element holding it
(exact for the axial load, which is linear along an element; for a peak over time the
interpolated envelope lies above the envelope of interpolated histories, so it does not
under-estimate). At a node an event takes the worse of its two sections (the moment and
shear jump at point masses, supports and joints; the axial load at masses and the thrust).

Line loads and margins are per bay of the station table, at every design station within
the bay (ends included), with the bay's radius (half the outer diameter), its
allowables, and the ullage pressure of a tank whose wall the bay is (the pressure
relieves the compression only where the bay lies wholly in the tank; it adds to the
tension wherever the bay overlaps one).

Units: the vehicle's.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from beams.assembly import assemble_model
from beams.axial import axial_state
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from loads.analyses.flight import flight_analysis, flight_condition
from loads.analyses.ground_wind import ground_wind_loads
from loads.analyses.release import launch_in_wind
from loads.analyses.shock import shock_analysis
from loads.analyses.thrust import release_study
from loads.design.envelope import DesignEnvelope, LoadEvent, envelope
from loads.design.line_loads import LineLoads, line_loads, margin_of_safety
from loads.design.spec import BURNOUT_LEFT, KINDS, Allowables, DesignSpec, EventSpec
from loads.flight.response import steady_wind_loads
from loads.options import (
    FlightOptions,
    GroundWindOptions,
    ReleaseOptions,
    ShockOptions,
    ThrustOptions,
)
from loads.units import UnitSystem
from loads.vehicle import Vehicle
from loads.vehicle.configuration import Configuration

# --- per-mesh contributions -------------------------------------------------------------


@dataclass(frozen=True)
class Sections:
    """Values at the element ends of one mesh: ``element_x`` (n_el, 2), ``value``
    (n_el, 2) and the text saying when each occurs (``when`` (n_el, 2) of str)."""

    element_x: np.ndarray
    value: np.ndarray
    when: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @classmethod
    def static(cls, element_x: np.ndarray, value: np.ndarray, when: str = "") -> Sections:
        return cls(np.asarray(element_x, float), np.asarray(value, float),
                   np.full(np.shape(value), when, dtype=object))


@dataclass(frozen=True)
class Lateral:
    """The lateral loads one analysis gives an event: moment and shear magnitudes (shear
    None: not computed), and what they are."""

    source: str
    moment: Sections
    shear: Sections | None
    note: str

    __repr__ = summary_repr  # one line, not the arrays


@dataclass(frozen=True)
class Axial:
    """Largest compression and largest tension (both positive the way they load)."""

    compression: Sections
    tension: Sections
    note: str

    __repr__ = summary_repr  # one line, not the arrays


# --- the results ------------------------------------------------------------------------


@dataclass(frozen=True)
class BayMargin:
    """The least margin of one bay in one event (``None`` where no allowable is given).

    ``compression``, ``tension`` : the largest limit line loads in the bay (force per
    length) and ``at_*`` their stations; ``ms_*`` the margins (compression at ultimate
    against the buckling allowable; tension at ultimate and at yield)."""

    bay: int
    x_fwd: float
    x_aft: float
    event: str
    compression: float
    at_compression: float
    tension: float
    at_tension: float
    pressure: float
    ms_compression: float | None
    ms_tension: float | None
    ms_tension_yield: float | None

    @property
    def least(self) -> float | None:
        vals = [m for m in (self.ms_compression, self.ms_tension, self.ms_tension_yield)
                if m is not None]
        return min(vals) if vals else None


@dataclass(frozen=True)
class DesignLoads:
    """Design loads of a vehicle.

    Attributes
    ----------
    vehicle, units, spec : as run.
    events : the events computed, on the common ``stations``.
    skipped : ``(event name, why)`` of the declared events that do not apply.
    envelope : the envelope over ``events``.
    line_loads : per event name, its line loads at the stations (the bay of each
        station: :attr:`station_bay`; at a bay boundary, the forward bay's radius).
    margins : one :class:`BayMargin` per bay and event.
    bay_stations, allowables : the station table's bays and their allowables.
    """

    vehicle: str
    units: UnitSystem
    spec: DesignSpec
    stations: np.ndarray
    events: tuple[LoadEvent, ...]
    skipped: tuple[tuple[str, str], ...]
    envelope: DesignEnvelope
    line_loads: dict[str, LineLoads]
    margins: tuple[BayMargin, ...]
    bay_stations: np.ndarray
    allowables: Allowables | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def governing_margins(self) -> list[BayMargin]:
        """Per bay, the event of its least margin (or of its largest compression line
        load where no allowable is given)."""
        out = []
        for b in range(len(self.bay_stations) - 1):
            rows = [m for m in self.margins if m.bay == b]
            if not rows:
                continue
            with_ms = [m for m in rows if m.least is not None]
            out.append(min(with_ms, key=lambda m: m.least or 0.0) if with_ms
                       else max(rows, key=lambda m: m.compression))
        return out

    @property
    def negative(self) -> list[BayMargin]:
        """Bay-events with a negative margin."""
        return [m for m in self.margins if m.least is not None and m.least < 0]


# --- the computation --------------------------------------------------------------------


def design_loads(vehicle: Vehicle, done: Mapping[str, Any] | None = None,
                 events: tuple[str, ...] = ()) -> DesignLoads:
    """The design loads of ``vehicle``: its declared events (or the defaults of every
    kind that applies), each computed from its analyses with the vehicle's options.
    ``done`` maps analysis names to results already computed with the vehicle's own
    options (the report passes its sections'); ``events`` selects events by name."""
    spec = vehicle.design
    specs = spec.events or default_events(vehicle)
    if events:
        names = [e.name for e in specs]
        for n in events:
            if n not in names:
                raise InputError("event", n, "is not an event of the vehicle: "
                                 + ", ".join(names))
        specs = tuple(e for e in specs if e.name in events)
    cache = _Analyses(vehicle, dict(done or {}))
    parts: list[tuple[EventSpec, list[Lateral], Axial]] = []
    skipped = []
    for ev in specs:
        why = event_applies(vehicle, ev)
        if why is None:
            try:
                lat = [cache.lateral(s, ev) for s in ev.lateral or ()]
                parts.append((ev, lat, cache.axial(ev)))
                continue
            except _NotApplicable as na:
                why = str(na)
        skipped.append((ev.name, why))
    if not parts:
        raise ModelError("no design-load event applies: " + "; ".join(
            f"{n}: {w}" for n, w in skipped))
    meshes = [lat.moment.element_x for _, lats, _ in parts for lat in lats]
    meshes += [ax.compression.element_x for _, _, ax in parts]
    x = design_stations(meshes, vehicle.table.stations)
    built = tuple(_event(ev, lats, ax, x) for ev, lats, ax in parts)
    lls, margins = _margins(vehicle, built, parts, x)
    return DesignLoads(vehicle.name, vehicle.units, spec, x, built, tuple(skipped),
                       envelope(built), lls, margins, np.asarray(vehicle.table.stations),
                       vehicle.allowables)


def default_events(vehicle: Vehicle) -> tuple[EventSpec, ...]:
    """One event of every kind that applies to ``vehicle`` (see :data:`KINDS`): pad winds,
    lift-off, thrust build-up, maximum dynamic pressure at each flight condition,
    burnout of each stage, ground shock."""
    out = [EventSpec("pad winds", "pad"), EventSpec("lift-off", "liftoff"),
           EventSpec("thrust build-up", "thrust-buildup")]
    for c in vehicle.flight_conditions:
        out.append(EventSpec(f"flight, {c.name or f't = {c.time:g} s'}", "max-q",
                             condition=c.name or None))
    for s in vehicle.stages:
        out.append(EventSpec(f"stage {s.number} burnout", "burnout",
                             condition=f"stage {s.number}"))
    out.append(EventSpec("ground shock", "shock"))
    return tuple(e for e in out if event_applies(vehicle, e) is None)


def event_applies(vehicle: Vehicle, ev: EventSpec) -> str | None:
    """None, or the one line saying why ``ev`` cannot be computed for ``vehicle``."""
    ground = [s for s in ev.lateral or () if s in ("ground-wind", "release", "shock")]
    if (ground or ev.axial in ("weight", "thrust")) and vehicle.launcher is None:
        return "the vehicle has no [launcher] table (ground loads)"
    if ev.axial == "thrust" and (vehicle.longitudinal is None
                                 or vehicle.launcher is None
                                 or vehicle.launcher.axial <= 0):
        return ("no thrust build-up analysis: it needs [longitudinal] and a launcher "
                "axial stiffness")
    if "flight" in (ev.lateral or ()) or ev.axial == "flight":
        if not vehicle.flight_conditions:
            return "the vehicle has no [[flight_condition]] and no [trajectory]"
        if ev.condition is not None and ev.axial != "burnout" and ev.condition not in [
                c.name for c in vehicle.flight_conditions]:
            return f"no [[flight_condition]] named '{ev.condition}'"
    if ev.axial == "burnout" and ev.condition is not None:
        if ev.condition not in [f"stage {s.number}" for s in vehicle.stages]:
            return f"burnout condition '{ev.condition}' names no stage (\"stage N\")"
    return None


class _NotApplicable(Exception):
    """An analysis ran but gives no loads (an unstable flight model)."""


class _Analyses:
    """Each analysis run once per design-loads call (or taken from ``done``)."""

    def __init__(self, vehicle: Vehicle, done: dict[Any, Any]) -> None:
        self.vehicle = vehicle
        self.done = done

    def result(self, name: str, run: Callable[[], Any], key: Any = None) -> Any:
        k = name if key is None else (name, key)
        if k not in self.done:
            self.done[k] = run()
        return self.done[k]

    # lateral sources

    def lateral(self, source: str, ev: EventSpec) -> Lateral:
        return {"ground-wind": self._ground_wind, "release": self._release,
                "flight": self._flight, "shock": self._shock}[source](ev)

    def _ground_wind(self, ev: EventSpec) -> Lateral:
        v = self.vehicle
        r = self.result("ground-wind", lambda: ground_wind_loads(
            v, v.options(GroundWindOptions)))
        k = r.peak_description
        return Lateral("ground-wind", Sections.static(r.element_x, r.resultant, k),
                       Sections.static(r.element_x, r.resultant_shear, k),
                       f"ground winds: steady drag + {k} oscillatory drag and lift")

    def _release(self, ev: EventSpec) -> Lateral:
        v = self.vehicle
        st = self.result("release", lambda: launch_in_wind(v, v.options(ReleaseOptions)))
        runs = [(f"{name}, zeta {z:g}", r.loads) for (name, z), r in st.responses.items()]
        m, v_ = transient_peaks(runs, time_consistent=ev.combine == "time")
        return Lateral("release", m, v_, f"release: {len(runs)} starts and dampings, "
                       "mode acceleration")

    def _flight(self, ev: EventSpec) -> Lateral:
        v = self.vehicle
        base = v.options(FlightOptions)
        opts = replace(base, condition=ev.condition)
        # the vehicle's own flight analysis when the event's condition is its condition
        same = flight_condition(v, opts) == flight_condition(v, base)
        r = self.result("flight", lambda: flight_analysis(v, opts),
                        None if same else ev.condition)
        if r.gust is None:
            raise _NotApplicable(f"flight analysis: {r.skipped}")
        runs = [(f"gust {r.gust_amplitude:.3g} {v.units.label('velocity')}", r.gust)]
        m, v_ = transient_peaks(runs, time_consistent=ev.combine == "time")
        note = (f"flight: discrete {r.options.gust} gust, {r.model.condition.label()}, "
                "mode acceleration")
        if ev.wind_speed:
            # the crosswind's trimmed loads, with the gust from the side that adds
            alpha_w = ev.wind_speed / r.model.condition.velocity
            w = steady_wind_loads(r.model, alpha_w)
            m = replace(m, value=m.value + np.abs(w.moment))
            if v_ is not None:
                v_ = replace(v_, value=v_.value + np.abs(w.shear))
            note += (f", plus a {ev.wind_speed:.4g} {v.units.label('velocity')} "
                     f"crosswind (alpha_w {np.degrees(alpha_w):.3g} deg, trimmed at "
                     f"alpha_T {np.degrees(w.alpha_T):.3g} deg)")
        return Lateral("flight", m, v_, note)

    def _shock(self, ev: EventSpec) -> Lateral:
        v = self.vehicle
        r = self.result("shock", lambda: shock_analysis(v, v.options(ShockOptions)))
        ex = r.exact
        when = np.vectorize(lambda t: f"t = {t:.4g} s", otypes=[object])(ex.time_of_moment)
        return Lateral("shock", Sections(r.modes.element_x, ex.moment, when), None,
                       f"ground shock: {r.options.shape} {r.options.peak_g:g} g, exact "
                       "modal peaks (no shear)")

    # axial laws

    def axial(self, ev: EventSpec) -> Axial:
        v = self.vehicle
        law = ev.axial
        if law == "none":
            cfg = v.configuration("flight", 0.0)
            z = _axial_of(cfg, 0.0, 0.0)
            return Axial(Sections.static(z[0], z[1]), Sections.static(z[0], z[1]), "none")
        if law == "weight":
            cfg = v.configuration("launcher")
            return _static_axial(cfg, 0.0, "on the pad", "weight (1 g) on the launcher")
        if law == "liftoff":
            cfg = v.configuration("flight", 0.0)
            return _static_axial(cfg, 0.0, "t = 0 s", "lift-off: thrust / mass "
                                 f"{cfg.axial_acceleration:.4g} "
                                 f"{v.units.label('acceleration')}")
        if law == "thrust":
            return self._thrust()
        if law == "flight":
            cond = v.flight_condition(ev.condition)
            cfg = v.configuration("flight", cond.time)
            return _static_axial(cfg, ev.drag, f"t = {cond.time:g} s",
                                 f"flight at t = {cond.time:g} s: a_x "
                                 f"{cfg.axial_acceleration:.4g}"
                                 + (f", drag {ev.drag:.4g}" if ev.drag else ""))
        # burnout: the last instant the stage still burns
        stages = [s for s in v.stages if ev.condition in (None, f"stage {s.number}")]
        best: Axial | None = None
        for s in stages:
            t = s.burnout - BURNOUT_LEFT * s.burn_time
            cfg = v.configuration("flight", t)
            a = _static_axial(cfg, ev.drag, f"t = {t:.6g} s",
                              f"burnout of stage {s.number}: a_x "
                              f"{cfg.axial_acceleration:.4g}")
            best = a if best is None else _worse_axial(best, a)
        assert best is not None  # event_applies
        return best

    def _thrust(self) -> Axial:
        v = self.vehicle
        st = self.result("thrust", lambda: release_study(v, v.options(ThrustOptions)))
        return thrust_axial(st, v)


def _axial_of(cfg: Configuration, drag: float, sign: float = 1.0
              ) -> tuple[np.ndarray, np.ndarray]:
    """``(element_x, P)`` of ``cfg``'s axial condition, with ``drag`` at the nose: the
    state of ``a' = (T - D) / m`` plus ``D`` forward of the thrust station (see the
    module docstring of :mod:`loads.design.spec`)."""
    model = cfg.model
    # the thrust station is a node of the modes' mesh, not always of the model's own
    asm = assemble_model(model, (float(cfg.thrust_station),))
    a = cfg.axial_acceleration - drag / cfg.mass
    st = axial_state(asm, asm.rhoA, a, cfg.thrust_station, follower=False)
    ex = np.stack([asm.mesh.x[:-1], asm.mesh.x[1:]], axis=1)
    P = np.array(st.compression)
    if drag:
        r_node = asm.mesh.node_at(cfg.thrust_station)
        P[:r_node] += drag
    return ex, sign * P


def _static_axial(cfg: Configuration, drag: float, when: str, note: str) -> Axial:
    ex, P = _axial_of(cfg, drag)
    return Axial(Sections.static(ex, P, when), Sections.static(ex, -P, when), note)


def _worse_axial(a: Axial, b: Axial) -> Axial:
    """The worse of two axial laws, kept whole (the larger compression at the root of
    the vehicle: a burnout event of several stages takes the stage of the largest
    compression anywhere)."""
    return a if np.max(a.compression.value) >= np.max(b.compression.value) else b


def thrust_axial(study: Any, vehicle: Vehicle) -> Axial:
    """The thrust build-up's largest spring compression and tension over its cases, on the
    shell: at a station the structural spring spanning it (the liquid's springs to its
    tank bottom are not shell)."""
    chain = study.model.chain
    liquid = {i for i, n in enumerate(chain.names) if n in {t.name for t in vehicle.tanks}}
    st = np.asarray(chain.station, float)
    rows = [(j, s) for j, s in enumerate(chain.springs)
            if s.fwd not in liquid and s.aft not in liquid]
    ex = np.array([[st[s.fwd], st[s.aft]] for _, s in rows])
    order = np.argsort(ex[:, 0])
    comp = np.stack([c.max_compression for c in study.cases])   # (cases, springs)
    tens = np.stack([c.max_tension for c in study.cases])
    idx = np.array([j for j, _ in rows])[order]
    kc, kt = np.argmax(comp[:, idx], axis=0), np.argmax(tens[:, idx], axis=0)
    cols = np.arange(idx.size)
    names = [c.name for c in study.cases]
    c_val, t_val = comp[:, idx][kc, cols], tens[:, idx][kt, cols]
    c_when = np.array([[f"case {names[k]}"] * 2 for k in kc], dtype=object)
    t_when = np.array([[f"case {names[k]}"] * 2 for k in kt], dtype=object)
    ex = ex[order]
    return Axial(Sections(ex, np.repeat(c_val[:, None], 2, 1), c_when),
                 Sections(ex, np.repeat(t_val[:, None], 2, 1), t_when),
                 f"thrust build-up: largest post-release spring loads of cases "
                 f"{', '.join(names)}")


def transient_peaks(runs: list[tuple[str, Any]], time_consistent: bool
                    ) -> tuple[Sections, Sections | None]:
    """The largest ``|M|`` (and ``|V|``) over the transients ``runs`` (label, history with
    ``element_x`` and ``moment_extremes()``, and ``shear_extremes()`` and
    ``section_loads_at(times)`` where it has shears), with the run and time of each: the
    true peaks between samples (:mod:`fem.peaks`). ``time_consistent``: the shear at the
    instant of the peak moment, not its own peak."""
    ex = runs[0][1].element_x
    best_m = np.full(ex.shape, -1.0)
    best_v = np.full(ex.shape, -1.0)
    when_m = np.full(ex.shape, "", dtype=object)
    when_v = np.full(ex.shape, "", dtype=object)
    has_shear = all(hasattr(h, "shear_extremes") for _, h in runs)
    for label, h in runs:
        if h.element_x.shape != ex.shape or not np.allclose(h.element_x, ex):
            raise ModelError(f"transient '{label}' is on another mesh")
        m = h.moment_extremes()
        pk, tk = m.peak, m.time_of_peak
        better = pk > best_m
        best_m[better] = pk[better]
        when_m[better] = [f"t = {t:.4g} s, {label}" for t in tk[better]]
        if not has_shear:
            continue
        if time_consistent:
            _, v_at = h.section_loads_at(tk)
            best_v[better] = np.abs(v_at)[better]
            when_v[better] = when_m[better]
        else:
            v = h.shear_extremes()
            bv = v.peak > best_v
            best_v[bv] = v.peak[bv]
            when_v[bv] = [f"t = {t:.4g} s, {label}" for t in v.time_of_peak[bv]]
    m_sec = Sections(ex, best_m, when_m)
    return m_sec, (Sections(ex, best_v, when_v) if has_shear else None)


# --- onto the design stations -----------------------------------------------------------


def design_stations(meshes: list[np.ndarray], bays: np.ndarray) -> np.ndarray:
    """Every element end of ``meshes`` and every bay station, nose to tail, those closer
    than 1e-9 of the length merged."""
    pts = np.sort(np.concatenate([np.ravel(m) for m in meshes] + [np.asarray(bays)]))
    tol = 1e-9 * float(np.ptp(pts))
    keep = np.concatenate([[True], np.diff(pts) > tol])
    return pts[keep]


def held(s: Sections, x: np.ndarray) -> np.ndarray:
    """Which stations ``x`` lie on ``s``'s mesh."""
    tol = 1e-9 * float(np.ptp(x))
    return (x >= s.element_x.min() - tol) & (x <= s.element_x.max() + tol)


def on_stations(s: Sections, x: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """``s``'s values at stations ``x``: linear within the element holding a station, the
    larger of the two sections at a node (with the "when" of the larger end). Stations
    off the mesh (a flight stack shorter than the launcher's) get 0 and "" (nothing
    flies there)."""
    ex = s.element_x
    tol = 1e-9 * float(np.ptp(x))
    x0, x1 = ex[:, 0], ex[:, 1]
    inside = (x[:, None] >= x0[None, :] - tol) & (x[:, None] <= x1[None, :] + tol)
    frac = np.clip((x[:, None] - x0) / np.where(x1 > x0, x1 - x0, 1.0), 0.0, 1.0)
    val = s.value[:, 0] + (s.value[:, 1] - s.value[:, 0]) * frac       # (n_x, n_el)
    val = np.where(inside, val, -np.inf)
    e = np.argmax(val, axis=1)
    rows = np.arange(x.size)
    out = val[rows, e]
    off = ~inside.any(axis=1)
    out[off] = 0.0
    # between nodes: the "when" of the end with the larger value (it sets the peak)
    f = frac[rows, e]
    end = np.where(f <= 1e-9, 0, np.where(f >= 1 - 1e-9, 1,
                                          (s.value[e, 1] > s.value[e, 0]).astype(int)))
    when = ["" if off[i] else s.when[e[i], end[i]] for i in rows]
    return out, when


def _event(ev: EventSpec, lats: list[Lateral], ax: Axial, x: np.ndarray) -> LoadEvent:
    def combine(parts: list[tuple[np.ndarray, list[str]]]) -> tuple[np.ndarray, tuple]:
        if not parts:
            return np.zeros(x.size), ("",) * x.size
        vals = np.stack([p[0] for p in parts])
        total = np.sqrt(np.sum(vals**2, axis=0)) if ev.combine == "rss" else vals.sum(0)
        # the "when" of the largest contributor
        k = np.argmax(vals, axis=0)
        return total, tuple(parts[k[i]][1][i] for i in range(x.size))

    m, m_when = combine([on_stations(lat.moment, x) for lat in lats])
    sheared = [lat for lat in lats if lat.shear is not None]
    shear: np.ndarray | None
    if lats and len(sheared) == len(lats):
        shear, v_when = combine([on_stations(lat.shear, x) for lat in sheared
                                 if lat.shear is not None])
    elif not lats:
        shear, v_when = np.zeros(x.size), ("",) * x.size
    else:
        shear, v_when = None, ()
    c, c_when = on_stations(ax.compression, x)
    t, t_when = on_stations(ax.tension, x)
    kind = KINDS[ev.kind]
    parts = [lat.note for lat in lats] + [ax.note]
    how = {"peak": "peaks added", "rss": "root-sum-square", "time": "time-consistent"}
    desc = (f"{ev.kind} ({kind.doc}); " + "; ".join(parts)
            + (f"; lateral {how[str(ev.combine)]}" if len(lats) > 1 or ev.combine == "time"
               else ""))
    return LoadEvent(ev.name, x, np.maximum(m, 0.0), None if shear is None else
                     np.maximum(shear, 0.0), c, t, m_when, v_when, tuple(c_when),
                     tuple(t_when), desc, held(ax.compression, x))


# --- line loads and margins -------------------------------------------------------------

#: Line loads below this fraction of an event's largest are round-off of a zero (the free
#: nose end): they have no margin to lose, not a margin of 1e16.
ZERO_LOAD = 1e-9


def event_time(vehicle: Vehicle, ev: EventSpec) -> float:
    """Flight time of the event (0 on the pad), for the ullage pressure."""
    if ev.axial == "flight" or "flight" in (ev.lateral or ()):
        return vehicle.flight_condition(ev.condition).time
    if ev.axial == "burnout":
        s = next(s for s in vehicle.stages if ev.condition in (None, f"stage {s.number}"))
        return s.burnout - BURNOUT_LEFT * s.burn_time
    return 0.0


def bay_pressures(vehicle: Vehicle, time: float) -> tuple[np.ndarray, np.ndarray]:
    """Per bay, the ullage pressure that relieves compression (bays wholly inside a tank)
    and the one that adds tension (bays overlapping a tank: the largest)."""
    xs = np.asarray(vehicle.table.stations, float)
    relief = np.zeros(xs.size - 1)
    adds = np.zeros(xs.size - 1)
    tol = 1e-9 * float(np.ptp(xs))
    for tank in vehicle.tanks:
        p = tank.pressure_at(time)
        inside = (xs[:-1] >= tank.top - tol) & (xs[1:] <= tank.bottom + tol)
        overlap = (xs[1:] > tank.top + tol) & (xs[:-1] < tank.bottom - tol)
        relief[inside] = np.where(relief[inside] == 0, p, np.minimum(relief[inside], p))
        adds[overlap] = np.maximum(adds[overlap], p)
    return relief, adds


def _margins(vehicle: Vehicle, events: tuple[LoadEvent, ...],
             parts: list[tuple[EventSpec, list[Lateral], Axial]], x: np.ndarray
             ) -> tuple[dict[str, LineLoads], tuple[BayMargin, ...]]:
    spec, table = vehicle.design, vehicle.table
    bays = np.asarray(table.stations, float)
    radius = np.asarray(table.diameter, float) / 2
    allow = vehicle.allowables
    tol = 1e-9 * float(np.ptp(bays))
    bay_of = np.clip(np.searchsorted(bays, x - tol, side="right") - 1, 0, radius.size - 1)
    out_ll: dict[str, LineLoads] = {}
    rows: list[BayMargin] = []
    for e, (ev, _, _) in zip(events, parts):
        relief, adds = bay_pressures(vehicle, event_time(vehicle, ev))
        comp = line_loads(x, e.compression, e.moment, radius[bay_of], relief[bay_of])
        tens = line_loads(x, -e.tension, e.moment, radius[bay_of], adds[bay_of])
        out_ll[e.name] = LineLoads(x, comp.compression, tens.tension)
        scale = float(max(np.abs(comp.compression).max(), np.abs(tens.tension).max()))
        for b in range(radius.size):
            sel = np.flatnonzero((x >= bays[b] - tol) & (x <= bays[b + 1] + tol)
                                 & e.present)
            if sel.size < 2:  # the bay does not fly in this event
                continue
            lc = line_loads(x[sel], e.compression[sel], e.moment[sel], radius[b], relief[b])
            lt = line_loads(x[sel], -e.tension[sel], e.moment[sel], radius[b], adds[b])
            ic, it = int(np.argmax(lc.compression)), int(np.argmax(lt.tension))
            nc, nt = float(lc.compression[ic]), float(lt.tension[it])


            rows.append(BayMargin(
                b, float(bays[b]), float(bays[b + 1]), e.name, nc, float(x[sel][ic]), nt,
                float(x[sel][it]), float(relief[b]),
                _ms(allow.compression[b] if allow else None, nc, spec.ultimate_factor, scale),
                _ms(allow.tension[b] if allow else None, nt, spec.ultimate_factor, scale),
                _ms(allow.tension_yield[b] if allow else None, nt, spec.yield_factor, scale)))
    return out_ll, tuple(rows)


def _ms(allowable: float | None, n: float, factor: float, scale: float) -> float | None:
    """The margin, None without an allowable; a line load at round-off of the event's
    largest (``scale``) is no load that way (infinite margin)."""
    if allowable is None:
        return None
    n = n if n > ZERO_LOAD * scale else 0.0
    return float(margin_of_safety(allowable, [n], factor)[0])

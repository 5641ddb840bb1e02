"""What the design loads are made of: the load events a vehicle declares (``[[design.event]]``
of the vehicle file), the factors of safety (``[design]``) and the line-load allowables of
its bays (optional columns of the station table).

An event names its *kind* (what happens to the vehicle then), the analyses whose lateral
loads it takes (``lateral``), the axial load that acts at the same time (``axial``) and
how the lateral loads combine (``combine``). Each kind has the defaults a loads engineer
expects (:data:`KINDS`); a vehicle file declaring no event gets one event of every kind
that applies to it (:func:`default_events`).

Axial loads (compression positive):

* ``"weight"``: standing on the launcher, ``P = g m_fwd(x)`` (the launcher reaction below);
* ``"liftoff"``: thrust on, supports gone: ``P = a_x m_fwd(x) - T H(x - x_g)`` with the
  lift-off ``a_x = T / m`` (the sensed acceleration: thrust over mass; gravity loads
  no section of a vehicle accelerating along it, only the thrust does);
* ``"thrust"``: the thrust build-up transient's peak spring compression and tension;
* ``"flight"``: the same law as lift-off at the flight condition's time, plus the drag
  ``D`` taken at the nose: ``P = m_fwd (T - D) / m + D - T H(x - x_g)``;
* ``"burnout"``: the flight law at the end of each burn (0.1 % of the burn left: the
  largest ``a_x`` of the stage, where the tanks are all but empty);
* ``"none"``.

Combination of the lateral loads of several analyses: ``"peak"`` adds their peaks (they
are taken to coincide: conservative), ``"rss"`` takes the root-sum-square (independent
random loads), ``"time"`` keeps one transient's moment, shear and axial load of the same
instant (the instant of the largest moment at each station; one lateral analysis only).
The axial load adds its own peak to the lateral loads of every combination. A flight
event's ``wind_speed`` adds the quasi-steady loads of the crosswind a wind shear builds
up (the vehicle trimmed at ``alpha_w = V_w / V``) to the gust's peaks, in the direction
that adds (a gust from either side).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem import checks
from fem.errors import InputError

#: Analyses that give lateral loads (M, V) to an event.
LATERAL_SOURCES = ("ground-wind", "release", "flight", "shock")
#: Axial-load laws (see the module docstring).
AXIAL_SOURCES = ("weight", "liftoff", "thrust", "flight", "burnout", "none")
COMBINATIONS = ("peak", "rss", "time")
#: Fraction of a burn left at the burnout event: the last instant the model still burns.
BURNOUT_LEFT = 1e-3


@dataclass(frozen=True)
class Kind:
    """Defaults of one event kind: its lateral analyses, axial law, combination and what
    it stands for."""

    lateral: tuple[str, ...]
    axial: str
    combine: str
    doc: str


KINDS: dict[str, Kind] = {
    "pad": Kind(("ground-wind",), "weight", "peak",
                "on the launcher in the ground wind: its peak moments with the weight"),
    "liftoff": Kind(("release",), "liftoff", "time",
                    "release in the wind: the release transient with the lift-off axial "
                    "load"),
    "thrust-buildup": Kind(("ground-wind",), "thrust", "peak",
                           "thrust build-up and release: the longitudinal transient's "
                           "axial peaks with the ground-wind moments still acting"),
    "max-q": Kind(("flight",), "flight", "time",
                  "maximum dynamic pressure: the discrete gust transient with the "
                  "axial load at its flight condition"),
    "burnout": Kind((), "burnout", "peak",
                    "end of each burn: the largest axial acceleration (no lateral load)"),
    "shock": Kind(("shock",), "weight", "peak",
                  "ground shock on the launcher: the exact peak moments with the weight"),
}


@dataclass(frozen=True)
class EventSpec:
    """One declared load event (see the module docstring).

    ``condition`` names the ``[[flight_condition]]`` of a ``flight`` axial load or
    lateral analysis (default: the first); ``drag`` the axial drag force in flight
    (default 0: neglected, as the vehicle's thrust/mass acceleration does);
    ``wind_speed`` the crosswind built up by wind shear at the condition (0: none),
    whose quasi-steady trimmed loads add to the gust's peaks
    (:func:`loads.flight.response.steady_wind_loads`)."""

    name: str
    kind: str
    lateral: tuple[str, ...] | None = None
    axial: str | None = None
    combine: str | None = None
    condition: str | None = None
    drag: float = 0.0
    wind_speed: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError("name", self.name, "must be non-empty text")
        k = KINDS[checks.choice("kind", self.kind, tuple(KINDS))]
        lateral = k.lateral if self.lateral is None else tuple(self.lateral)
        for s in lateral:
            checks.choice("lateral", s, LATERAL_SOURCES)
        if len(set(lateral)) != len(lateral):
            raise InputError("lateral", list(lateral), "names an analysis twice")
        axial = checks.choice("axial", k.axial if self.axial is None else self.axial,
                              AXIAL_SOURCES)
        combine = checks.choice("combine", k.combine if self.combine is None
                                else self.combine, COMBINATIONS)
        if combine == "time" and len(lateral) != 1:
            raise InputError("combine", "time", f"needs one lateral analysis, not "
                             f"{len(lateral)} ({', '.join(lateral) or 'none'}): the loads "
                             "of one instant come from one transient")
        if combine == "time" and lateral[0] not in ("release", "flight"):
            raise InputError("combine", "time", f"needs a transient ('release' or "
                             f"'flight'), not '{lateral[0]}'")
        if self.condition is not None and not isinstance(self.condition, str):
            raise InputError("condition", self.condition, "must be text")
        checks.non_negative("drag", self.drag)
        checks.non_negative("wind_speed", self.wind_speed)
        if self.wind_speed and "flight" not in lateral:
            raise InputError("wind_speed", self.wind_speed, "needs the 'flight' lateral "
                             "analysis (the crosswind acts in flight)")
        object.__setattr__(self, "lateral", lateral)
        object.__setattr__(self, "axial", axial)
        object.__setattr__(self, "combine", combine)

    @property
    def in_flight(self) -> bool:
        return self.axial in ("flight", "burnout") or "flight" in (self.lateral or ())


@dataclass(frozen=True)
class Allowables:
    """Line-load allowables per bay (force per length; None where the station table
    leaves the cell empty): buckling ``compression`` and ``tension`` at ultimate,
    ``tension_yield`` at yield."""

    compression: tuple[float | None, ...]
    tension: tuple[float | None, ...]
    tension_yield: tuple[float | None, ...]

    def __post_init__(self) -> None:
        n = len(self.compression)
        for name in ("compression", "tension", "tension_yield"):
            vals = tuple(getattr(self, name))
            if len(vals) != n:
                raise InputError(f"allowable {name}", len(vals), f"needs one per bay ({n})")
            for i, v in enumerate(vals):
                if v is not None and not (np.isfinite(v) and v > 0):
                    raise InputError(f"bay {i + 1} allowable_{name}", v, "must be > 0")
            object.__setattr__(self, name, vals)

    @property
    def given(self) -> bool:
        return any(v is not None for name in ("compression", "tension", "tension_yield")
                   for v in getattr(self, name))


@dataclass(frozen=True)
class DesignSpec:
    """``[design]``: factors of safety and the declared events (empty: the defaults of
    :func:`default_events`)."""

    yield_factor: float = 1.1
    ultimate_factor: float = 1.4
    events: tuple[EventSpec, ...] = ()

    def __post_init__(self) -> None:
        for name in ("yield_factor", "ultimate_factor"):
            f = checks.finite(name, getattr(self, name))
            if f < 1.0:
                raise InputError(name, f, "must be >= 1")
        if self.ultimate_factor < self.yield_factor:
            raise InputError("ultimate_factor", self.ultimate_factor,
                             f"must be at least the yield_factor {self.yield_factor:g}")
        events = tuple(self.events)
        names = [e.name for e in events]
        dup = next((n for n in names if names.count(n) > 1), None)
        if dup is not None:
            raise InputError("event name", dup, "is given twice")
        object.__setattr__(self, "events", events)

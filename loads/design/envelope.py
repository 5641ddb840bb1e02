"""Design-load diagrams: section loads of named load events, enveloped along the vehicle
with the event, and the time or case within it, that governs each station.

A :class:`LoadEvent` holds, at common stations, the design values of one event (pad
winds, lift-off, maximum dynamic pressure, ...): the bending moment ``M`` and shear ``V``
(magnitudes) and the largest axial compression and tension, each with the time (or case)
it comes from. :func:`envelope` keeps, per station and quantity, the largest over the
events and names its event and time. An event whose analyses give no shear (the shock
bounds) has ``shear`` None and takes no part in the shear envelope.

Units: the vehicle's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError

QUANTITIES = ("moment", "shear", "compression", "tension")


@dataclass(frozen=True)
class LoadEvent:
    """The design section loads of one event at ``stations``.

    ``moment``, ``shear`` : (n,) magnitudes (``shear`` None: not computed);
    ``compression``, ``tension`` : (n,) the largest axial compression and the largest
    axial tension, each positive the way it loads (a negative compression: the section
    is in tension throughout the event);
    ``*_when`` : (n,) the time (s) or case each value comes from, as text
    (``"t = 1.234 s"``, ``"case 17"``; "" for a static event);
    ``description`` : what the event is made of (analyses, combination, axial law);
    ``present`` : (n,) bool, the stations the event's vehicle holds (a flight event of
    an upper stage holds none aft of it: its zeros there govern no envelope); default
    all."""

    name: str
    stations: np.ndarray
    moment: np.ndarray
    shear: np.ndarray | None
    compression: np.ndarray
    tension: np.ndarray
    moment_when: tuple[str, ...] = ()
    shear_when: tuple[str, ...] = ()
    compression_when: tuple[str, ...] = ()
    tension_when: tuple[str, ...] = ()
    description: str = ""
    present: np.ndarray | None = None

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError("event name", self.name, "must be non-empty text")
        x = np.atleast_1d(checks.finite_array(f"event '{self.name}' stations",
                                              self.stations))
        if x.ndim != 1 or np.any(np.diff(x) < 0):
            raise InputError(f"event '{self.name}' stations", x.tolist()[:6],
                             "must be increasing (nose to tail)")
        object.__setattr__(self, "stations", x)
        held = np.ones(x.size, bool) if self.present is None else np.asarray(self.present)
        if held.shape != x.shape or held.dtype != bool:
            raise InputError(f"event '{self.name}' present", held.shape,
                             f"needs one bool per station ({x.size})")
        object.__setattr__(self, "present", held)
        for q in QUANTITIES:
            if q == "shear" and self.shear is None:
                object.__setattr__(self, "shear_when", ("",) * x.size)
                continue
            v = np.atleast_1d(checks.finite_array(f"event '{self.name}' {q}",
                                                  getattr(self, q)))
            if v.shape != x.shape:
                raise InputError(f"event '{self.name}' {q}", v.shape,
                                 f"needs one value per station ({x.size})")
            if q in ("moment", "shear") and np.any(v < 0):
                raise InputError(f"event '{self.name}' {q}", float(v.min()),
                                 "must be magnitudes (>= 0)")
            object.__setattr__(self, q, v)
            when = getattr(self, f"{q}_when") or ("",) * x.size
            if len(when) != x.size or not all(isinstance(w, str) for w in when):
                raise InputError(f"event '{self.name}' {q}_when", len(when),
                                 f"needs one text per station ({x.size})")
            object.__setattr__(self, f"{q}_when", tuple(when))
        read_only(self)  # its arrays as read-only views


@dataclass(frozen=True)
class Governing:
    """One envelope curve: ``values`` (n,) with the ``event`` and ``when`` of each."""

    values: np.ndarray
    event: tuple[str, ...]
    when: tuple[str, ...]

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class DesignEnvelope:
    """The envelope of the events at ``stations``: ``moment`` and ``shear`` (largest
    magnitude), ``compression`` (largest axial compression) and ``tension`` (largest
    axial tension, positive), each :class:`Governing` (``shear`` None when no event
    has one)."""

    stations: np.ndarray
    events: tuple[str, ...]
    moment: Governing
    shear: Governing | None
    compression: Governing
    tension: Governing

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def governing_events(self, quantity: str = "moment") -> list[tuple[float, float, str]]:
        """Runs of stations governed by one event: ``(x_from, x_to, event)`` nose to
        tail, for the report's "which event governs which part of the vehicle"."""
        g = getattr(self, checks.choice("quantity", quantity, QUANTITIES))
        if g is None:
            return []
        runs: list[tuple[float, float, str]] = []
        for x, ev in zip(self.stations, g.event):
            if runs and runs[-1][2] == ev:
                runs[-1] = (runs[-1][0], float(x), ev)
            else:
                runs.append((float(x), float(x), ev))
        return runs


def envelope(events: Sequence[LoadEvent]) -> DesignEnvelope:
    """Envelope of ``events`` (all on the same stations); ties go to the first event."""
    events = tuple(events)
    if not events or not all(isinstance(e, LoadEvent) for e in events):
        raise InputError("events", len(events), "needs one LoadEvent or more")
    names = [e.name for e in events]
    if len(set(names)) != len(names):
        raise InputError("event names", names, "must be unique")
    x = events[0].stations
    for e in events[1:]:
        if e.stations.shape != x.shape or not np.allclose(e.stations, x, rtol=0,
                                                           atol=1e-9 * np.ptp(x)):
            raise InputError(f"event '{e.name}' stations", e.stations.size,
                             f"differ from event '{events[0].name}''s: envelope events "
                             "on the same stations")
    sheared = tuple(e for e in events if e.shear is not None)
    return DesignEnvelope(
        stations=x, events=tuple(names),
        moment=_governing(events, "moment"),
        shear=_governing(sheared, "shear") if sheared else None,
        compression=_governing(events, "compression"),
        tension=_governing(events, "tension"))


def _governing(events: tuple[LoadEvent, ...], quantity: str) -> Governing:
    vals = np.stack([getattr(e, quantity) for e in events])   # (events, n)
    held = np.stack([np.asarray(e.present) for e in events])
    # the first maximum over the events holding the station: ties go to the earlier one
    k = np.argmax(np.where(held, vals, -np.inf), axis=0)
    cols = np.arange(vals.shape[1])
    whens = [getattr(e, f"{quantity}_when") for e in events]
    return Governing(vals[k, cols], tuple(events[i].name for i in k),
                     tuple(whens[i][j] for j, i in enumerate(k)))

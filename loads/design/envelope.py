"""Design-load diagrams: section loads of named load events, enveloped along the vehicle
with the event, and the time or case within it, that governs each station.

A :class:`LoadEvent` holds, at common stations, the design values of one event (pad
winds, lift-off, maximum dynamic pressure, ...) of the bending moment ``M``, shear ``V``
and axial load ``P`` (compression positive), each with the time (or case) it comes
from. :func:`envelope` keeps, per station and quantity, the largest magnitude of ``M``
and ``V``, the largest compression and the largest tension of ``P``, and names their
event and time.

Units: the vehicle's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fem import checks
from fem.errors import InputError

QUANTITIES = ("moment", "shear", "axial")


@dataclass(frozen=True)
class LoadEvent:
    """The design section loads of one event at ``stations``.

    ``moment``, ``shear``, ``axial`` : (n,) values (axial compression positive);
    ``moment_when``, ``shear_when``, ``axial_when`` : (n,) the time (s) or case label
    each value comes from, as text (``"t = 1.234 s"``, ``"case 17"``; "" for a static
    event)."""

    name: str
    stations: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    axial: np.ndarray
    moment_when: tuple[str, ...] = ()
    shear_when: tuple[str, ...] = ()
    axial_when: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError("event name", self.name, "must be non-empty text")
        x = np.atleast_1d(checks.finite_array(f"event '{self.name}' stations",
                                              self.stations))
        if x.ndim != 1 or np.any(np.diff(x) < 0):
            raise InputError(f"event '{self.name}' stations", x.tolist()[:6],
                             "must be increasing (nose to tail)")
        object.__setattr__(self, "stations", x)
        for q in QUANTITIES:
            v = np.atleast_1d(checks.finite_array(f"event '{self.name}' {q}",
                                                  getattr(self, q)))
            if v.shape != x.shape:
                raise InputError(f"event '{self.name}' {q}", v.shape,
                                 f"needs one value per station ({x.size})")
            object.__setattr__(self, q, v)
            when = getattr(self, f"{q}_when") or ("",) * x.size
            if len(when) != x.size or not all(isinstance(w, str) for w in when):
                raise InputError(f"event '{self.name}' {q}_when", len(when),
                                 f"needs one text per station ({x.size})")
            object.__setattr__(self, f"{q}_when", tuple(when))


@dataclass(frozen=True)
class Governing:
    """One envelope curve: ``values`` (n,) with the ``event`` and ``when`` of each."""

    values: np.ndarray
    event: tuple[str, ...]
    when: tuple[str, ...]


@dataclass(frozen=True)
class DesignEnvelope:
    """The envelope of the events at ``stations``: ``moment`` and ``shear`` (largest
    magnitude, sign-free), ``compression`` (largest axial compression) and
    ``tension`` (largest axial tension, positive), each :class:`Governing`."""

    stations: np.ndarray
    events: tuple[str, ...]
    moment: Governing
    shear: Governing
    compression: Governing
    tension: Governing

    def governing_events(self, quantity: str = "moment") -> list[tuple[float, float, str]]:
        """Runs of stations governed by one event: ``(x_from, x_to, event)`` nose to
        tail, for the report's "which event governs which part of the vehicle"."""
        g = getattr(self, checks.choice("quantity", quantity,
                                        ("moment", "shear", "compression", "tension")))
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
    return DesignEnvelope(
        stations=x, events=tuple(names),
        moment=_governing(events, "moment", np.abs),
        shear=_governing(events, "shear", np.abs),
        compression=_governing(events, "axial", lambda v: v),
        tension=_governing(events, "axial", lambda v: -v))


def _governing(events: tuple[LoadEvent, ...], quantity: str, measure) -> Governing:
    vals = np.stack([measure(getattr(e, quantity)) for e in events])   # (events, n)
    k = np.argmax(vals, axis=0)    # the first maximum: ties go to the earlier event
    cols = np.arange(vals.shape[1])
    whens = [getattr(e, f"{quantity}_when") for e in events]
    return Governing(vals[k, cols], tuple(events[i].name for i in k),
                     tuple(whens[i][j] for j, i in enumerate(k)))

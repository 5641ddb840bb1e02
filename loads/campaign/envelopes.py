"""Envelopes of station-wise outputs over the successful cases of a campaign."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from loads.campaign.runner import CampaignResult
from loads.campaign.spec import Case
from loads.campaign.statistics import OutputStatistics, output_statistics
from loads.campaign.store import Record
from loads.frames import to_frame


@dataclass(frozen=True)
class EnvelopeRow:
    """One station of an envelope: the largest and smallest value and their cases."""

    station: float
    maximum: float
    max_case: str
    minimum: float
    min_case: str


@dataclass(frozen=True)
class Envelope:
    """Max and min of one station-wise output over the successful cases.

    Attributes
    ----------
    output : the output's name; kind : its quantity kind; unit : its unit label in the
        campaign vehicle's units ("" when enveloped from bare entries).
    stations : (n,) stations.
    maximum, minimum : (n,) values; max_case, min_case : (n,) governing cases' names.
    cases : names of the cases enveloped (the successful ones that have this output).
    """

    output: str
    kind: str
    stations: np.ndarray
    maximum: np.ndarray
    minimum: np.ndarray
    max_case: tuple[str, ...]
    min_case: tuple[str, ...]
    cases: tuple[str, ...] = ()
    unit: str = ""

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def to_frame(self) -> Any:
        """:meth:`rows` as a pandas DataFrame (``attrs["units"]`` labels the values)."""
        return to_frame(self.rows(), {"maximum": self.unit, "minimum": self.unit})

    def rows(self) -> list[EnvelopeRow]:
        return [EnvelopeRow(float(x), float(a), ca, float(b), cb)
                for x, a, ca, b, cb in zip(self.stations, self.maximum, self.max_case,
                                           self.minimum, self.min_case)]


def envelopes(result: CampaignResult | Iterable[tuple[Case, Record]]) -> dict[str, Envelope]:
    """Envelope of every station-wise output over the ``ok`` records that have it: of a
    :class:`CampaignResult` (values labelled in its vehicle's units), or of ``(case,
    record)`` pairs (:meth:`CampaignResult.entries`). Cases are named by the campaign; an
    output holding NaN or infinity is left out (:func:`~loads.campaign.runner.execute`
    records such a case as an error)."""
    units = result.campaign.vehicle.units if isinstance(result, CampaignResult) else None
    entries = result.entries() if isinstance(result, CampaignResult) else list(result)
    for e in entries:
        if not (isinstance(e, tuple) and len(e) == 2 and isinstance(e[1], Record)):
            raise InputError("envelopes", type(e).__name__, "takes a CampaignResult or its "
                             "entries() (case, record) pairs")
    by_output: dict[str, list[tuple[str, str, np.ndarray, np.ndarray]]] = {}
    for case, rec in entries:
        if not rec.ok:
            continue
        for o in rec.output.stations_outputs:
            if not np.all(np.isfinite(o.values)):  # no governing case among NaNs
                continue
            by_output.setdefault(o.name, []).append(
                (case.name, o.kind, np.asarray(o.stations, float),
                 np.asarray(o.values, float)))
    env = {}
    for name, items in by_output.items():
        x0 = items[0][2]
        for case_name, _, x, v in items:
            if x.shape != x0.shape or not np.allclose(x, x0) or v.shape != x.shape:
                raise ModelError(f"output '{name}' of case '{case_name}' is on other "
                                 "stations than the first case's: envelope cases of one "
                                 "vehicle")
        vals = np.stack([v for *_, v in items])
        names = [n for n, *_ in items]
        i_max, i_min = vals.argmax(axis=0), vals.argmin(axis=0)
        kind = items[0][1]
        env[name] = Envelope(name, kind, x0, vals.max(axis=0), vals.min(axis=0),
                             tuple(names[i] for i in i_max), tuple(names[i] for i in i_min),
                             tuple(names), units.label(kind) if units else "")
    return env


def monte_carlo_statistics(result: CampaignResult) -> dict[str, dict[str, OutputStatistics]]:
    """Statistics of every station-wise output of each Monte-Carlo set of the campaign,
    over its successful cases (:func:`loads.campaign.statistics.output_statistics`, at
    the campaign's ``[statistics]`` levels): ``{group: {output: statistics}}``. A set
    with fewer than two successful cases has none (its failures are in ``result``)."""
    camp = result.campaign
    records = dict(zip((c.name for c in camp.cases), result.records))
    out: dict[str, dict[str, OutputStatistics]] = {}
    for group, cases in camp.groups().items():
        ok = [(c, records[c.name]) for c in cases if records[c.name].ok]
        if len(ok) < 2:
            continue
        stats_of = {}
        for name, env in envelopes(ok).items():
            enveloped = set(env.cases)
            vals = np.stack([np.asarray(r.output.output(name).values, float)
                             for c, r in ok if c.name in enveloped])
            stats_of[name] = output_statistics(name, env.kind, env.stations, vals,
                                               env.cases, camp.statistics.levels,
                                               camp.vehicle.units.label(env.kind))
        out[group] = stats_of
    return out

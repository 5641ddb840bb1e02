"""Running a campaign: serially, in local processes or on a Dask cluster, each case
stored as it finishes (:mod:`loads.campaign.store`) so that an interrupted campaign
resumes. A case that raises is recorded with its error and the others go on.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from tqdm.auto import tqdm

from fem import checks
from fem.errors import InputError
from loads.campaign.cases import ANALYSES, CaseOutput
from loads.campaign.spec import Campaign, Case
from loads.campaign.store import (
    Record,
    case_key,
    check_store,
    package_version,
    read_record,
    write_record,
)
from loads.frames import to_frame
from loads.vehicle import Vehicle


def execute(case: Case, vehicle: Vehicle, key: str = "") -> Record:
    """Run one case and return its record (never raises for a failing analysis: the
    error is recorded, and so is an output holding NaN or infinity, by name). A
    module-level function, so process pools and Dask can ship it."""
    t0 = time.perf_counter()
    try:
        output = ANALYSES[case.analysis](vehicle, case.options(vehicle))
        status, error = "ok", ""
        bad = output.non_finite()
        if bad is not None:
            output, status = CaseOutput(), "error"
            error = f"ModelError: output '{bad}' is not finite (NaN or infinity)"
    except Exception as err:  # noqa: BLE001 - a failing case must not stop the campaign
        output, status, error = CaseOutput(), "error", f"{type(err).__name__}: {err}"
    return Record(key, case.name, case.analysis, case.parameters, vehicle.digest(), status,
                  error, output, time.perf_counter() - t0)


@dataclass(frozen=True)
class CampaignResult:
    """The record of every case, in campaign order, and what this run did.

    ``records[i]`` belongs to ``campaign.cases[i]`` (tables name cases from the campaign,
    not from the stored record); computed : names of the cases run now; reused : read
    back from the store; failed : names of the cases whose record is an error.
    """

    campaign: Campaign
    records: tuple[Record, ...]
    computed: tuple[str, ...]
    reused: tuple[str, ...]
    store: Path
    failed: tuple[str, ...] = ()

    def entries(self) -> list[tuple[Case, Record]]:
        return list(zip(self.campaign.cases, self.records))

    def ok(self) -> list[tuple[Case, Record]]:
        return [(c, r) for c, r in self.entries() if r.ok]

    def to_frame(self) -> Any:
        """One row per case: name, analysis, status, error, compute time, parameters and
        scalars, as a pandas DataFrame (``attrs["units"]``: each scalar's quantity kind
        in the vehicle's units)."""
        u = self.campaign.vehicle.units
        rows, units = [], {"elapsed_s": "s"}
        for c, r in self.entries():
            row = {"case": c.name, "analysis": c.analysis, "status": r.status,
                   "error": r.error, "elapsed_s": r.elapsed_s, **c.parameters}
            for s in r.output.scalars:
                row[s.name] = s.value
                if s.kind:
                    units[s.name] = u.label(s.kind)
            rows.append(row)
        return to_frame(rows, units)


def run_campaign(campaign: Campaign, store: str | Path, workers: int = 1,
                 scheduler: Any = None, progress: bool = True,
                 retry_failed: bool = False) -> CampaignResult:
    """Run every case not already in ``store``.

    Parameters
    ----------
    workers : local processes (1: serial, in this process)
    scheduler : address of a Dask distributed scheduler (``tcp://host:8786``), or a
        ``dask.distributed.Client``; overrides ``workers``
    progress : tqdm progress bar (on stderr)
    retry_failed : recompute cases whose stored record is an error

    The store is created and proven writable before any case runs (an
    :class:`~fem.errors.InputError` otherwise); a record that cannot be written is
    that case's error. Records read back carry the campaign's case name.
    """
    checks.integer("workers", workers, minimum=1)
    store = check_store(Path(store))
    version = package_version()
    vehicle = campaign.vehicle
    digest = vehicle.digest()
    keys = {c.name: case_key(c, vehicle, version) for c in campaign.cases}
    records: dict[str, Record] = {}
    todo = []
    for c in campaign.cases:
        rec = read_record(store, keys[c.name], c, digest)
        if rec is not None and not (retry_failed and not rec.ok):
            records[c.name] = replace(rec, name=c.name)  # the name is the campaign's
        else:
            todo.append(c)
    reused = tuple(records)
    computed: list[str] = []
    for case, rec in _executor(todo, vehicle, keys, workers, scheduler, progress,
                               campaign.name):
        records[case.name] = _stored(store, rec)
        computed.append(case.name)
    ordered = tuple(records[c.name] for c in campaign.cases)
    failed = tuple(c.name for c, r in zip(campaign.cases, ordered) if not r.ok)
    return CampaignResult(campaign, ordered, tuple(computed), reused, store, failed)


def _stored(store: Path, record: Record) -> Record:
    """``record`` written to ``store``; if it cannot be (e.g. a folder sits where its file
    goes), the case's record is that error, and the campaign goes on."""
    try:
        write_record(store, record)
    except OSError as err:
        return replace(record, status="error", output=CaseOutput(),
                       error=f"StoreError: cannot write {store / (record.key + '.json')}: "
                             f"{err.strerror or err}")
    return record


def _executor(cases: Sequence[Case], vehicle: Vehicle, keys: dict[str, str], workers: int,
              scheduler: Any, progress: bool, label: str) -> Iterable[tuple[Case, Record]]:
    """Yield ``(case, record)`` as cases finish."""
    bar = tqdm(total=len(cases), desc=label, unit="case", disable=not progress or not cases)
    try:
        if scheduler is not None:
            yield from _on_dask(cases, vehicle, keys, scheduler, bar)
        elif workers == 1:
            for c in cases:
                rec = execute(c, vehicle, keys[c.name])
                bar.update()
                yield c, rec
        else:
            with ProcessPoolExecutor(max_workers=workers) as pool:
                futures = {pool.submit(execute, c, vehicle, keys[c.name]): c for c in cases}
                for f in as_completed(futures):
                    bar.update()
                    yield futures[f], f.result()
    finally:
        bar.close()


def _on_dask(cases: Sequence[Case], vehicle: Vehicle, keys: dict[str, str], scheduler: Any,
             bar: Any) -> Iterable[tuple[Case, Record]]:
    try:
        from dask.distributed import Client  # noqa: PLC0415 - optional [distributed] extra
        from dask.distributed import as_completed as dask_completed  # noqa: PLC0415
    except ImportError:
        raise InputError("scheduler", str(scheduler),
                         "needs dask.distributed: pip install 'missile-dynamics[distributed]'"
                         ) from None
    own = not isinstance(scheduler, Client)
    client = Client(scheduler) if own else scheduler
    try:
        vehicle_f = client.scatter(vehicle, broadcast=True)
        # pure=False: a case is not re-used by Dask's own cache; the store does that.
        futures = {client.submit(execute, c, vehicle_f, keys[c.name], pure=False,
                                 key=f"case-{i}-{keys[c.name]}"): c
                   for i, c in enumerate(cases)}
        for f in dask_completed(futures):
            bar.update()
            yield futures[f], f.result()
    finally:
        if own:
            client.close()

"""Running a campaign: serially, in local processes or on a Dask cluster, each case
stored as it finishes (:mod:`loads.campaign.store`) so that an interrupted campaign
resumes. A case that raises is recorded with its error and the others go on.

Runs sharing a store split its cases: each case is claimed in the store before it is
computed (:func:`~loads.campaign.store.claim`); a case another live run holds is left to
it and its record waited for at the end.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
from collections.abc import Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from tqdm.auto import tqdm

from fem import checks
from fem.compare import summary_repr
from loads.campaign.cases import ANALYSES, CaseOutput
from loads.campaign.dask_backend import on_dask
from loads.campaign.spec import Campaign, Case
from loads.campaign.store import (
    Record,
    case_key,
    check_store,
    claim,
    clean_temporaries,
    package_version,
    read_claim,
    read_record,
    release,
    write_record,
)
from loads.frames import to_frame
from loads.vehicle import Vehicle


def execute(case: Case, vehicle: Vehicle, key: str = "") -> Record:
    """Run one case on ``vehicle`` (with the case's vehicle parameters applied) and
    return its record (never raises for a failing analysis: the error is recorded, and
    so is an output holding NaN or infinity, by name). A module-level function, so
    process pools and Dask can ship it. Cases run on one vehicle object share its
    configurations and modal solutions (:meth:`Vehicle.configuration`)."""
    t0 = time.perf_counter()
    try:
        own = case.vehicle(vehicle)
        output = ANALYSES[case.analysis](own, case.options(own))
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
    back from the store; failed : names of the cases whose record is an error;
    pending : names of the cases another run was still computing when this one stopped
    waiting (their record has status ``"pending"``; run again to read them).
    """

    campaign: Campaign
    records: tuple[Record, ...]
    computed: tuple[str, ...]
    reused: tuple[str, ...]
    store: Path
    failed: tuple[str, ...] = ()
    pending: tuple[str, ...] = ()

    __repr__ = summary_repr  # one line, not the arrays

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


#: Pause (s) between looks at the cases another run is computing.
POLL_S = 0.2

PENDING = "being computed by another run"


def run_campaign(campaign: Campaign, store: str | Path, workers: int = 1,
                 scheduler: Any = None, progress: bool = True,
                 retry_failed: bool = False, wait_s: float = 600.0,
                 worker_wait_s: float = 60.0) -> CampaignResult:
    """Run every case not already in ``store``.

    Parameters
    ----------
    workers : local processes (1: serial, in this process)
    scheduler : address of a Dask distributed scheduler (``tcp://host:8786``), or a
        ``dask.distributed.Client``; overrides ``workers``
    progress : tqdm progress bar (on stderr)
    retry_failed : recompute cases whose stored record is an error
    wait_s : how long (s) to wait, once this run's own cases are done, for the cases
        another run is computing; those still missing are reported as ``pending``
    worker_wait_s : on Dask, how long (s) the cluster may have no worker, and the
        scheduler may take to answer the first connection, before the run stops
        (:class:`~loads.campaign.dask_backend.ClusterLost`, naming the cases not done;
        the finished ones are stored)

    The store is created and proven writable before any case runs (an
    :class:`~fem.errors.InputError` otherwise), and the temporary files of killed runs
    are removed; a record that cannot be written is that case's error. Records read
    back carry the campaign's case name.
    """
    checks.integer("workers", workers, minimum=1)
    checks.non_negative("wait_s", wait_s)
    checks.positive("worker_wait_s", worker_wait_s)
    store = check_store(Path(store))
    clean_temporaries(store)
    version = package_version()
    vehicle = campaign.vehicle
    digest = vehicle.digest()
    keys = {c.name: case_key(c, vehicle, version) for c in campaign.cases}
    records: dict[str, Record] = {}
    todo = []
    for c in campaign.cases:
        rec = _usable(read_record(store, keys[c.name], c, digest), retry_failed)
        if rec is not None:
            records[c.name] = replace(rec, name=c.name)  # the name is the campaign's
        else:
            todo.append(c)
    computed: list[str] = []
    busy: list[Case] = []
    held: set[str] = set()
    deadline = None
    try:
        while todo:
            mine = _claimed(todo, store, keys, digest, retry_failed, records, busy, held)
            for case, rec in _executor(mine, len(todo), vehicle, keys, workers, scheduler,
                                       progress, campaign.name, worker_wait_s):
                records[case.name] = _stored(store, rec)
                release(store, rec.key)
                held.discard(rec.key)
                computed.append(case.name)
            deadline = time.monotonic() + wait_s if deadline is None else deadline
            # a case whose claim vanished or went stale without a record: ours to compute
            todo = _settled(busy, store, keys, digest, records, deadline)
            taken = {c.name for c in todo} | set(records)
            busy = [c for c in busy if c.name not in taken]
    finally:
        for key in held:
            release(store, key)
    for c in busy:
        records[c.name] = Record(keys[c.name], c.name, c.analysis, c.parameters, digest,
                                 "pending", PENDING, CaseOutput(), 0.0)
    ordered = tuple(records[c.name] for c in campaign.cases)
    reused = tuple(c.name for c in campaign.cases if c.name not in computed
                   and records[c.name].status != "pending")
    failed = tuple(c.name for c, r in zip(campaign.cases, ordered) if r.status == "error")
    pending = tuple(c.name for c in busy)
    return CampaignResult(campaign, ordered, tuple(computed), reused, store, failed, pending)


def _usable(rec: Record | None, retry_failed: bool) -> Record | None:
    """``rec`` unless it is absent, or an error to recompute."""
    return None if rec is None or (retry_failed and not rec.ok) else rec


def _claimed(cases: Sequence[Case], store: Path, keys: dict[str, str], digest: str,
             retry_failed: bool, records: dict[str, Record], busy: list[Case],
             held: set[str]) -> Iterator[Case]:
    """The cases this run claims, one at a time as the executor asks for them (so that
    two runs interleave). The store is read again first: a record that appeared since
    the run started is reused (in ``records``); a case another live run holds goes to
    ``busy``; the key of each claim taken is added to ``held``."""
    for c in cases:
        key = keys[c.name]
        rec = _usable(read_record(store, key, c, digest), retry_failed)
        if rec is None and claim(store, key):
            held.add(key)
            # read once more: a run may have written the record and released its claim
            # between the read above and the claim
            rec = _usable(read_record(store, key, c, digest), retry_failed)
            if rec is None:
                yield c
                continue
            release(store, key)
            held.discard(key)
        if rec is not None:
            records[c.name] = replace(rec, name=c.name)
        else:
            busy.append(c)


def _settled(busy: Sequence[Case], store: Path, keys: dict[str, str], digest: str,
             records: dict[str, Record], deadline: float) -> list[Case]:
    """Wait until every case of ``busy`` has a record (put in ``records``) or lost its
    claim, or until ``deadline`` (time.monotonic); return the cases whose claim is gone
    or stale without a record, for this run to compute."""
    while True:
        orphans = []
        for c in busy:
            if c.name in records:
                continue
            held = read_claim(store, keys[c.name])
            rec = read_record(store, keys[c.name], c, digest)
            if rec is not None and held is None:  # held: a retry may be rewriting it
                records[c.name] = replace(rec, name=c.name)
            elif held is None or held.stale():
                orphans.append(c)
        if orphans or all(c.name in records for c in busy) \
                or time.monotonic() >= deadline:
            return orphans
        time.sleep(POLL_S)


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


def _executor(cases: Iterable[Case], total: int, vehicle: Vehicle, keys: dict[str, str],
              workers: int, scheduler: Any, progress: bool, label: str,
              worker_wait_s: float) -> Iterable[tuple[Case, Record]]:
    """Yield ``(case, record)`` as cases finish; ``cases`` is read lazily (at most
    ``workers`` cases ahead of those finished), except on Dask, which gets them all."""
    bar = tqdm(total=total, desc=label, unit="case", disable=not progress or not total)
    try:
        if scheduler is not None:
            yield from on_dask(execute, list(cases), vehicle, keys, scheduler, bar,
                               worker_wait_s)
        elif workers == 1:
            for c in cases:
                rec = execute(c, vehicle, keys[c.name])
                bar.update()
                yield c, rec
        else:
            yield from _in_pool(iter(cases), vehicle, keys, workers, bar)
    finally:
        bar.close()


def _in_pool(cases: Iterator[Case], vehicle: Vehicle, keys: dict[str, str], workers: int,
             bar: Any) -> Iterable[tuple[Case, Record]]:
    with ProcessPoolExecutor(max_workers=workers, initializer=_start_worker,
                             initargs=(os.getpid(), vehicle)) as pool:
        running: dict[Any, Case] = {}
        while True:
            while len(running) < workers:
                c = next(cases, None)
                if c is None:
                    break
                running[pool.submit(_execute_held, c, keys[c.name])] = c
            if not running:
                return
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for f in done:
                bar.update()
                yield running.pop(f), f.result()


# The vehicle of a pool worker, sent once when the worker starts: every case the worker
# runs then uses the same object, so its configurations and modes are solved once per
# worker (shipping the vehicle with each case would give each a fresh copy).
_WORKER: dict[str, Vehicle] = {}


def _start_worker(parent: int, vehicle: Vehicle) -> None:
    """Pool worker initializer: hold the campaign's vehicle, die with the parent."""
    _WORKER["vehicle"] = vehicle
    _die_with_parent(parent)


def _execute_held(case: Case, key: str) -> Record:
    return execute(case, _WORKER["vehicle"], key)


def _die_with_parent(parent: int) -> None:
    """Pool worker initializer: the worker dies with the campaign process, also when that
    is SIGKILLed (the pool's shutdown then never runs, and a forked worker holds its task
    pipe open itself, so it would wait forever). On Linux the kernel kills the worker
    when its parent dies (prctl PR_SET_PDEATHSIG; the pool forks from the thread that
    calls run_campaign, which outlives the pool); elsewhere, or if prctl fails, a daemon
    thread exits the worker once its parent pid changes."""
    if sys.platform.startswith("linux") and _pdeathsig(signal.SIGKILL):
        if os.getppid() != parent:  # the parent died before prctl took effect
            os._exit(1)
        return
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True,
                     name="watch-parent").start()


def _pdeathsig(sig: int) -> bool:
    """prctl(PR_SET_PDEATHSIG, sig) through libc; whether it took effect."""
    PR_SET_PDEATHSIG = 1  # noqa: N806 - <sys/prctl.h>
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(parent: int, every_s: float = 0.5) -> None:
    while os.getppid() == parent:
        time.sleep(every_s)
    os._exit(1)

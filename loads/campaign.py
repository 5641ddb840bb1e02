"""Load-case campaigns: a matrix of cases, run serially, in local processes or on a Dask
cluster, stored case by case on disk, and enveloped.

A *case* is a pure function of its inputs: the analysis name, its parameters and the
vehicle files. Its result is stored in one JSON file named by a hash of exactly those
inputs and the package version, written atomically (temporary file, then ``os.replace``),
so an interrupted campaign resumes where it stopped: finished cases are read back, not
recomputed; a file that does not parse or whose checksum does not match its content is
recomputed. A case that raises is recorded with its error and the others go on.

Campaign files (TOML)::

    [campaign]
    name = "pad winds"
    vehicle = "default"            # or a vehicle TOML path, relative to this file

    [[grid]]                       # every combination of the list-valued parameters
    analysis = "release"
    name = "release {speed} m/s zeta {zeta}"
    speed = [15.0, 26.8224]
    zeta = [0.0, 0.02]

    [[case]]                       # one named case
    name = "modes on the pad"
    analysis = "modes"
    config = "launcher"

A ``[campaign]`` table may also sit in a vehicle TOML itself (``vehicle`` then
defaults to that file).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import tempfile
import time
import tomllib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fem.errors import InputError, ModelError
from loads.case_analyses import ANALYSES

#: Bump when the stored record layout changes (old records are then recomputed).
STORE_FORMAT = 1


@dataclass(frozen=True)
class Case:
    """One load case: ``analysis`` (a key of :data:`ANALYSES`) with ``params``, on the
    vehicle file ``vehicle`` (None: the embedded default vehicle)."""

    name: str
    analysis: str
    params: tuple[tuple[str, Any], ...] = ()
    vehicle: str | None = None

    @property
    def parameters(self) -> dict[str, Any]:
        return dict(self.params)


@dataclass(frozen=True)
class Campaign:
    name: str
    cases: tuple[Case, ...]

    def __post_init__(self) -> None:
        names = [c.name for c in self.cases]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise InputError("case names", sorted(dup), "must be unique in a campaign")
        for c in self.cases:
            if c.analysis not in ANALYSES:
                raise InputError(f"case '{c.name}' analysis", c.analysis,
                                 f"must be one of {sorted(ANALYSES)}")


def make_case(name: str, analysis: str, vehicle: str | Path | None = None,
              **params: Any) -> Case:
    """A :class:`Case` with parameters given as keywords (JSON-able values)."""
    for k, v in params.items():
        try:
            json.dumps(v)
        except TypeError:
            raise InputError(f"case '{name}' parameter {k}", v, "must be JSON-able") from None
    return Case(name, analysis, tuple(sorted(params.items())),
                None if vehicle is None else str(Path(vehicle).resolve()))


def grid(analysis: str, name: str, vehicle: str | Path | None = None,
         **params: Any) -> list[Case]:
    """Every combination of the list-valued ``params`` (others fixed); ``name`` is a
    format string of the parameters, e.g. ``"release {speed} m/s"``."""
    lists = {k: v for k, v in params.items() if isinstance(v, list)}
    fixed = {k: v for k, v in params.items() if not isinstance(v, list)}
    out = []
    for combo in itertools.product(*lists.values()):
        p = fixed | dict(zip(lists, combo))
        try:
            label = name.format(**p)
        except KeyError as err:
            raise InputError("grid name", name, f"names an unknown parameter {err}") from None
        out.append(make_case(label, analysis, vehicle, **p))
    return out


def load_campaign(path: str | Path) -> Campaign:
    """Read a campaign TOML (or the ``[campaign]`` table of a vehicle TOML)."""
    path = Path(path)
    if not path.is_file():
        raise InputError("campaign file", str(path), "does not exist")
    try:
        doc = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        raise InputError("campaign file", str(path), f"is not valid TOML: {err}") from None
    head = doc.get("campaign")
    if not isinstance(head, dict):
        raise InputError(f"{path.name} [campaign]", None, "table is missing")
    vehicle_field = head.get("vehicle", "self" if "vehicle" in doc else "default")
    if vehicle_field == "default":
        vehicle: Path | None = None
    elif vehicle_field == "self":
        vehicle = path
    else:
        vehicle = path.parent / str(vehicle_field)
        if not vehicle.is_file():
            raise InputError(f"{path.name} campaign.vehicle", vehicle_field, "does not exist")
    cases: list[Case] = []
    for g in doc.get("grid", []):
        g = dict(g)
        analysis = g.pop("analysis", None)
        name = g.pop("name", f"{analysis} " + " ".join(f"{k}={{{k}}}" for k in g))
        cases += grid(str(analysis), str(name), vehicle, **g)
    for i, c in enumerate(doc.get("case", [])):
        c = dict(c)
        analysis = c.pop("analysis", None)
        name = c.pop("name", f"case {i + 1}")
        cases.append(make_case(str(name), str(analysis), vehicle, **c))
    if not cases:
        raise InputError(f"{path.name} [[case]]/[[grid]]", None, "declares no case")
    return Campaign(str(head.get("name", path.stem)), tuple(cases))


def default_campaign_path() -> Path:
    from importlib import resources

    return Path(str(resources.files("loads") / "data" / "default_campaign.toml"))


# --- running one case ----------------------------------------------------------------


def package_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("missile-dynamics")
    except PackageNotFoundError:
        return "source"


def vehicle_digest(vehicle: str | None) -> str:
    """Hash of the vehicle TOML and the station CSV it names (their bytes)."""
    from loads.vehicle import default_vehicle_path

    path = default_vehicle_path() if vehicle is None else Path(vehicle)
    h = hashlib.sha256(path.read_bytes())
    doc = tomllib.loads(path.read_text())
    csv_name = doc.get("vehicle", {}).get("stations")
    if csv_name:
        csv_path = path.parent / csv_name
        if csv_path.is_file():
            h.update(csv_path.read_bytes())
    return h.hexdigest()


def case_key(case: Case, version: str | None = None) -> str:
    """Store key: hash of the analysis, parameters, vehicle content and package version
    (the case's name is a label and does not enter)."""
    blob = json.dumps({"analysis": case.analysis, "params": case.parameters,
                       "vehicle": vehicle_digest(case.vehicle),
                       "version": package_version() if version is None else version,
                       "format": STORE_FORMAT}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:24]


def execute(case: Case) -> dict[str, Any]:
    """Run one case and return its record (never raises for a failing analysis: the
    error is recorded). A module-level function, so process pools and Dask can ship it."""
    t0 = time.perf_counter()
    try:
        result = ANALYSES[case.analysis](case.vehicle, **case.parameters)
        status, error = "ok", ""
    except Exception as err:  # noqa: BLE001 - a failing case must not stop the campaign
        result, status, error = {}, "error", f"{type(err).__name__}: {err}"
    return {"name": case.name, "analysis": case.analysis, "params": case.parameters,
            "vehicle": case.vehicle, "status": status, "error": error, "result": result,
            "elapsed_s": time.perf_counter() - t0}


# --- the store -----------------------------------------------------------------------


def _checksum(record: dict[str, Any]) -> str:
    body = {k: v for k, v in record.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def write_record(store: Path, key: str, record: dict[str, Any]) -> Path:
    """Write one record atomically: a reader sees the old file or the whole new one."""
    store.mkdir(parents=True, exist_ok=True)
    rec = dict(record, key=key, format=STORE_FORMAT)
    rec["checksum"] = _checksum(rec)
    fd, tmp = tempfile.mkstemp(dir=store, prefix=f".{key}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(rec, fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, store / f"{key}.json")
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return store / f"{key}.json"


def read_record(store: Path, key: str) -> dict[str, Any] | None:
    """The stored record of ``key``, or None if absent, unreadable or corrupted."""
    path = store / f"{key}.json"
    try:
        rec = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(rec, dict) or rec.get("key") != key or rec.get("format") != STORE_FORMAT:
        return None
    if rec.get("checksum") != _checksum(rec) or rec.get("status") not in ("ok", "error"):
        return None
    return rec


# --- running a campaign --------------------------------------------------------------


@dataclass(frozen=True)
class CampaignResult:
    """Records of every case, in campaign order, and what this run did.

    computed : names of the cases run now; reused : read back from the store;
    failed : names of the cases whose record is an error
    """

    campaign: Campaign
    records: tuple[dict[str, Any], ...]
    computed: tuple[str, ...]
    reused: tuple[str, ...]
    store: Path
    failed: tuple[str, ...] = field(default=())

    def ok(self) -> list[dict[str, Any]]:
        return [r for r in self.records if r["status"] == "ok"]


def run_campaign(campaign: Campaign, store: str | Path, workers: int = 1,
                 scheduler: str | None = None, progress: bool = True,
                 retry_failed: bool = False) -> CampaignResult:
    """Run every case not already in ``store``.

    Parameters
    ----------
    workers : local processes (1: serial, in this process)
    scheduler : address of a Dask distributed scheduler (``tcp://host:8786``), or a
        ``dask.distributed.Client``; overrides ``workers``
    progress : tqdm progress bar (on stderr)
    retry_failed : recompute cases whose stored record is an error
    """
    if not isinstance(workers, (int, np.integer)) or workers < 1:
        raise InputError("workers", workers, "must be an integer >= 1")
    store = Path(store)
    version = package_version()
    keys = {c.name: case_key(c, version) for c in campaign.cases}
    records: dict[str, dict[str, Any]] = {}
    todo = []
    for c in campaign.cases:
        rec = read_record(store, keys[c.name])
        if rec is not None and not (retry_failed and rec["status"] == "error"):
            records[c.name] = rec
        else:
            todo.append(c)
    reused = tuple(records)
    computed: list[str] = []
    for case, rec in _executor(todo, workers, scheduler, progress, campaign.name):
        write_record(store, keys[case.name], rec)
        records[case.name] = read_record(store, keys[case.name]) or rec
        computed.append(case.name)
    ordered = tuple(records[c.name] for c in campaign.cases)
    failed = tuple(r["name"] for r in ordered if r["status"] == "error")
    return CampaignResult(campaign, ordered, tuple(computed), reused, store, failed)


def _executor(cases: Sequence[Case], workers: int, scheduler, progress: bool, label: str
              ) -> Iterable[tuple[Case, dict[str, Any]]]:
    """Yield ``(case, record)`` as cases finish."""
    from tqdm.auto import tqdm

    bar = tqdm(total=len(cases), desc=label, unit="case", disable=not progress or not cases)
    try:
        if scheduler is not None:
            yield from _on_dask(cases, scheduler, bar)
        elif workers == 1:
            for c in cases:
                rec = execute(c)
                bar.update()
                yield c, rec
        else:
            from concurrent.futures import ProcessPoolExecutor, as_completed

            with ProcessPoolExecutor(max_workers=workers) as pool:
                futures = {pool.submit(execute, c): c for c in cases}
                for f in as_completed(futures):
                    bar.update()
                    yield futures[f], f.result()
    finally:
        bar.close()


def _on_dask(cases: Sequence[Case], scheduler, bar) -> Iterable[tuple[Case, dict[str, Any]]]:
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise InputError("scheduler", str(scheduler),
                         "needs dask.distributed: pip install 'missile-dynamics[distributed]'"
                         ) from None
    own = not isinstance(scheduler, Client)
    client = Client(scheduler) if own else scheduler
    try:
        # pure=False: a case is not re-used by Dask's own cache; the store does that.
        futures = {client.submit(execute, c, pure=False, key=f"case-{i}-{c.name}"): c
                   for i, c in enumerate(cases)}
        for f in as_completed(futures):
            bar.update()
            yield futures[f], f.result()
    finally:
        if own:
            client.close()


# --- envelopes -----------------------------------------------------------------------


@dataclass(frozen=True)
class Envelope:
    """Max and min of one station-wise output over the successful cases.

    Attributes
    ----------
    output : the output's name (units in the name)
    stations : (n,) m
    maximum, minimum : (n,) values
    max_case, min_case : (n,) names of the governing cases
    cases : names of the cases enveloped (the successful ones that have this output)
    """

    output: str
    stations: np.ndarray
    maximum: np.ndarray
    minimum: np.ndarray
    max_case: tuple[str, ...]
    min_case: tuple[str, ...]
    cases: tuple[str, ...] = ()

    def rows(self) -> list[dict[str, Any]]:
        return [{"station_m": float(x), "max": float(a), "max_case": ca,
                 "min": float(b), "min_case": cb}
                for x, a, ca, b, cb in zip(self.stations, self.maximum, self.max_case,
                                           self.minimum, self.min_case)]


def envelopes(records: Iterable[dict[str, Any]]) -> dict[str, Envelope]:
    """Envelope of every station-wise output over the ``ok`` records that have it."""
    by_output: dict[str, list[tuple[str, np.ndarray, np.ndarray]]] = {}
    for r in records:
        if r["status"] != "ok":
            continue
        for out_name, out in r["result"].get("stations_outputs", {}).items():
            by_output.setdefault(out_name, []).append(
                (r["name"], np.asarray(out["stations"], float), np.asarray(out["values"], float)))
    env = {}
    for out_name, items in by_output.items():
        x0 = items[0][1]
        for name, x, v in items:
            if x.shape != x0.shape or not np.allclose(x, x0) or v.shape != x.shape:
                raise ModelError(f"output '{out_name}' of case '{name}' is on other stations "
                                 "than the first case's: envelope cases of one vehicle")
        vals = np.stack([v for _, _, v in items])
        names = [n for n, _, _ in items]
        i_max, i_min = vals.argmax(axis=0), vals.argmin(axis=0)
        env[out_name] = Envelope(out_name, x0, vals.max(axis=0), vals.min(axis=0),
                                 tuple(names[i] for i in i_max), tuple(names[i] for i in i_min),
                                 tuple(names))
    return env

"""The campaign store: one JSON record per case, named by a hash of exactly what the
case computes (analysis, parameters, vehicle content, package version), written
atomically (temporary file, then ``os.replace``) so that a reader sees the old file or
the whole new one and an interrupted campaign resumes where it stopped. A file that does
not parse, whose checksum does not match its content, or whose analysis, parameters or
vehicle digest are not the case's (with a warning naming the file), is treated as absent
and recomputed.

Several runs may share one store: a run claims a case (``<key>.claim``, created
exclusively, holding host, pid and start time) before computing it and removes the claim
once the record is written, so that no case is computed twice; a claim whose writer is
gone (:func:`stale`) is taken over, and so are the temporary files of killed runs
(:func:`clean_temporaries`).
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import socket
import tempfile
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fem.errors import InputError
from loads.campaign.cases import CaseOutput
from loads.campaign.spec import Case
from loads.vehicle import Vehicle
from loads.version import package_version

#: Bump when the stored record layout changes (old records are then recomputed).
STORE_FORMAT = 2

#: Age (s) after which a claim or temporary file is stale whoever wrote it. Same-host
#: writers are judged by their pid at once; this bound covers other hosts (whose pids
#: cannot be checked) and pid reuse, and is far longer than any case of this package.
CLAIM_EXPIRY_S = 6 * 3600.0


@dataclass(frozen=True)
class Record:
    """The stored result of one case.

    Attributes
    ----------
    key : store key (:func:`case_key`); name : the case's label (stored as computed;
        :func:`~loads.campaign.runner.run_campaign` returns the campaign's name).
    analysis, params : what was computed; vehicle : digest of the vehicle's inputs.
    status : ``"ok"`` or ``"error"``; error : the error's one line.
    output : the outputs (empty for an error); elapsed_s : compute time.
    """

    key: str
    name: str
    analysis: str
    params: dict[str, Any]
    vehicle: str
    status: str
    error: str
    output: CaseOutput
    elapsed_s: float

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def as_dict(self) -> dict[str, Any]:
        return {"key": self.key, "name": self.name, "analysis": self.analysis,
                "params": self.params, "vehicle": self.vehicle, "status": self.status,
                "error": self.error, "output": self.output.as_dict(),
                "elapsed_s": self.elapsed_s, "format": STORE_FORMAT}


def case_key(case: Case, vehicle: Vehicle, version: str | None = None) -> str:
    """Store key: hash of the analysis, parameters, vehicle content and package version
    (the case's name is a label and does not enter)."""
    body = {"analysis": case.analysis, "params": case.parameters,
            "vehicle": vehicle.digest(),
            "version": package_version() if version is None else version,
            "format": STORE_FORMAT}
    if case.regions:  # the stations a regional factor applies to are part of the case
        body["regions"] = {r.name: [r.start, r.end] for r in case.regions}
    blob = json.dumps(body, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:24]


def _checksum(body: dict[str, Any]) -> str:
    body = {k: v for k, v in body.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def write_record(store: Path, record: Record) -> Path:
    """Write one record atomically."""
    store.mkdir(parents=True, exist_ok=True)
    body = record.as_dict()
    body["checksum"] = _checksum(body)
    fd, tmp = tempfile.mkstemp(dir=store, prefix=f".{record.key}.{_writer()}.",
                               suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(body, fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, store / f"{record.key}.json")
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return store / f"{record.key}.json"


def check_store(store: Path) -> Path:
    """``store`` created if absent and proven writable (a probe file written and removed),
    before any case runs; a one-line :class:`InputError` otherwise."""
    store = Path(store)
    if store.exists() and not store.is_dir():
        raise InputError("campaign store", str(store), "is a file, not a folder")
    try:
        store.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=store, prefix=f".probe.{_writer()}.",
                                     suffix=".tmp")
        os.close(fd)
        os.unlink(probe)
    except OSError as err:
        raise InputError("campaign store", str(store),
                         f"is not a writable folder ({err.strerror or err})") from None
    return store


def _same_case(body: dict[str, Any], case: Case, vehicle: str | None) -> bool:
    """Whether a stored body is a record of ``case`` (analysis, parameters as JSON reads
    them back) on the vehicle of digest ``vehicle`` (None: not checked)."""
    params = json.loads(json.dumps(case.parameters))
    return (body.get("analysis") == case.analysis and body.get("params") == params
            and (vehicle is None or body.get("vehicle") == vehicle))


def read_record(store: Path, key: str, case: Case | None = None,
                vehicle: str | None = None) -> Record | None:
    """The stored record of ``key``, or None if absent, unreadable or corrupted. With
    ``case`` (and ``vehicle``, the vehicle's :meth:`~loads.vehicle.Vehicle.digest`), a
    record of another analysis, parameters or vehicle is not the case's: None, with a
    warning naming the file (it was copied or forged under this key)."""
    path = store / f"{key}.json"
    try:
        body = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(body, dict) or body.get("key") != key \
            or body.get("format") != STORE_FORMAT or body.get("checksum") != _checksum(body) \
            or body.get("status") not in ("ok", "error"):
        return None
    if case is not None and not _same_case(body, case, vehicle):
        warnings.warn(f"campaign store: {path} is not a record of case '{case.name}' "
                      f"({case.analysis} {case.parameters}); recomputing it", stacklevel=2)
        return None
    try:
        output = CaseOutput.from_dict(body["output"])
        return Record(key, str(body["name"]), body["analysis"], dict(body["params"]),
                      str(body["vehicle"]), body["status"], str(body["error"]), output,
                      float(body["elapsed_s"]))
    except (KeyError, TypeError, ValueError):
        return None


# --- claims and temporary files of concurrent runs ---------------------------------

def _host() -> str:
    return socket.gethostname().replace(".", "_") or "localhost"


def _writer() -> str:
    """``<pid>@<host>``: names a temporary file by its writer, so a later run can tell
    whether the writer is gone."""
    return f"{os.getpid()}@{_host()}"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, owned by another user
        return True
    return True


def _writer_gone(host: str, pid: int, age_s: float, expiry_s: float) -> bool:
    """Whether a claim or temporary file of ``pid`` on ``host``, ``age_s`` old, is stale:
    a dead pid on this host, or older than ``expiry_s`` on any host."""
    return (host == _host() and not _pid_alive(pid)) or age_s > expiry_s


@dataclass(frozen=True)
class Claim:
    """A run's claim on a case: host (dots as ``_``), pid, start (Unix time, s)."""

    host: str
    pid: int
    start: float

    def stale(self, expiry_s: float = CLAIM_EXPIRY_S) -> bool:
        return _writer_gone(self.host, self.pid, time.time() - self.start, expiry_s)

    def mine(self) -> bool:
        return self.host == _host() and self.pid == os.getpid()


def claim_path(store: Path, key: str) -> Path:
    return store / f"{key}.claim"


def read_claim(store: Path, key: str) -> Claim | None:
    """The claim on ``key``, or None if absent (see :func:`_parse_claim`)."""
    return _parse_claim(claim_path(store, key))


def _parse_claim(path: Path) -> Claim | None:
    """The claim in ``path``, or None if absent. A claim that does not parse (its writer
    was killed between creating and filling it, or is filling it now) reads as a claim of
    no host as old as the file, so that it expires."""
    try:
        text, mtime = path.read_text(), path.stat().st_mtime
    except OSError:
        return None
    try:
        body = json.loads(text)
        return Claim(str(body["host"]), int(body["pid"]), float(body["start"]))
    except (ValueError, KeyError, TypeError):
        return Claim("", 0, mtime)


def claim(store: Path, key: str, expiry_s: float = CLAIM_EXPIRY_S) -> bool:
    """Claim ``key`` for this process: True if claimed now, False if another live run
    holds it. A stale claim (:meth:`Claim.stale`) is taken over."""
    for _ in range(3):
        # O_CREAT | O_EXCL: the file system creates the file for exactly one of several
        # racing runs (also on NFS v3+), no lock daemon or fcntl lock to outlive its run.
        try:
            fd = os.open(claim_path(store, key), os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            held = read_claim(store, key)
            if held is not None and not held.stale(expiry_s):
                return False
            if held is not None:
                _take_over(store, key, held)
            continue
        with os.fdopen(fd, "w") as fh:
            json.dump({"host": _host(), "pid": os.getpid(), "start": time.time()}, fh)
        return True
    return False


def _take_over(store: Path, key: str, seen: Claim) -> None:
    """Remove the stale claim ``seen``. Renamed aside first, so that of two runs taking
    it over only one removes it; if what was renamed is no longer ``seen`` (a fresh claim
    made meanwhile), it is put back (``os.link`` fails if a claim exists again)."""
    path = claim_path(store, key)
    aside = store / f".{key}.claim.{_writer()}.tmp"
    try:
        os.rename(path, aside)
    except FileNotFoundError:
        return
    try:
        if _parse_claim(aside) != seen:
            try:
                os.link(aside, path)
            except FileExistsError:
                pass
    finally:
        aside.unlink(missing_ok=True)


def release(store: Path, key: str) -> None:
    """Remove this process's claim on ``key`` (a claim another run took over stays)."""
    held = read_claim(store, key)
    if held is not None and held.mine():
        claim_path(store, key).unlink(missing_ok=True)


_TMP_WRITER = re.compile(r"\.(\d+)@([^.]+)\.")


def clean_temporaries(store: Path, expiry_s: float = CLAIM_EXPIRY_S) -> list[Path]:
    """Remove the ``*.tmp`` files of writers that are gone: named with a dead pid of this
    host, or older than ``expiry_s`` (files named without a writer included). Returns
    the files removed."""
    removed = []
    now = time.time()
    for path in store.glob("*.tmp"):
        m = _TMP_WRITER.search(path.name)
        try:
            age = now - path.stat().st_mtime
        except OSError:
            continue
        pid, host = (int(m.group(1)), m.group(2)) if m else (0, "")
        if _writer_gone(host, pid, age, expiry_s):
            path.unlink(missing_ok=True)
            removed.append(path)
    return removed

"""The campaign store: one JSON record per case, named by a hash of exactly what the
case computes (analysis, parameters, vehicle content, package version), written
atomically (temporary file, then ``os.replace``) so that a reader sees the old file or
the whole new one and an interrupted campaign resumes where it stopped. A file that does
not parse, whose checksum does not match its content, or whose analysis, parameters or
vehicle digest are not the case's (with a warning naming the file), is treated as absent
and recomputed.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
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
    blob = json.dumps({"analysis": case.analysis, "params": case.parameters,
                       "vehicle": vehicle.digest(),
                       "version": package_version() if version is None else version,
                       "format": STORE_FORMAT}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:24]


def _checksum(body: dict[str, Any]) -> str:
    body = {k: v for k, v in body.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def write_record(store: Path, record: Record) -> Path:
    """Write one record atomically."""
    store.mkdir(parents=True, exist_ok=True)
    body = record.as_dict()
    body["checksum"] = _checksum(body)
    fd, tmp = tempfile.mkstemp(dir=store, prefix=f".{record.key}.", suffix=".tmp")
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
        fd, probe = tempfile.mkstemp(dir=store, prefix=".probe.", suffix=".tmp")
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

"""The Dask back-end of a campaign: every case submitted to a ``dask.distributed``
scheduler, records yielded as they finish.

Lost workers and a lost scheduler end the run cleanly (:class:`ClusterLost`): the cases
finished so far have been yielded (and stored by the runner), the others are named, and
a later run resumes them.

How each failure is told apart, while cases are outstanding:

* no worker: the scheduler is asked for its workers every :data:`POLL_S` while no
  record arrives; once it has had none for ``worker_wait_s``, the run stops. A worker
  that comes back sooner lets it go on. The vehicle is scattered to the workers, so when
  the last one dies it takes the vehicle with it and the scheduler cancels every case
  (scattered data cannot be recomputed): the vehicle is then scattered again to the
  next worker and the cases not done are submitted again, at most :data:`REGROUPS`
  times in a row without a case finishing.
* a case whose workers kept dying (distributed's ``KilledWorker``): not a failure of
  the case; the others go on and the run then stops naming it.
* no scheduler: the client drops out of its ``"running"`` status and cancels every
  future; a scheduler that does not answer at the start is reported before any case.

The client gathers each record on its event loop (``as_completed(with_results=True)``),
so a record being recomputed because its worker died never blocks these checks.
"""

from __future__ import annotations

import asyncio
import itertools
import logging
import time
from collections.abc import Callable, Generator, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

from fem.errors import InputError
from loads.campaign.spec import Case
from loads.campaign.store import Record
from loads.vehicle import Vehicle

#: Pause (s) between looks at the cluster while no record arrives: short next to
#: ``worker_wait_s`` (60 s by default) and to a case (0.1 s to minutes), long next to
#: the scheduler's answer (milliseconds), so that the looks cost the cluster nothing.
POLL_S = 0.5

#: Longest wait (s) for one answer of the scheduler (normally milliseconds): its list
#: of workers, the vehicle's scatter, our client's close. A list that does not come
#: counts as no worker, rather than hanging the run.
ANSWER_S = 10.0

#: Times in a row the cluster may lose every worker and get one back with no case
#: finishing in between; past that a case is likely killing its worker (distributed's
#: own limit for a task, ``allowed-failures``, is 3 as well).
REGROUPS = 3

#: Case names a :class:`ClusterLost` message lists before "and N more".
SHOWN = 3


class ClusterLost(RuntimeError):
    """The Dask cluster stopped serving the campaign; ``not_done`` names the cases it
    did not finish (the finished ones are stored)."""

    def __init__(self, message: str, not_done: tuple[str, ...]) -> None:
        self.not_done = not_done
        super().__init__(message)


class _Stop(Exception):
    """Why the cluster cannot go on: the head of the :class:`ClusterLost` message."""


def on_dask(run: Callable[..., Record], cases: Sequence[Case], vehicle: Vehicle,
            keys: dict[str, str], scheduler: Any, bar: Any, worker_wait_s: float = 60.0
            ) -> Iterator[tuple[Case, Record]]:
    """Yield ``(case, run(case, vehicle, key))`` as the cluster finishes each case.

    ``scheduler``: an address or a ``Client`` (not closed here); ``bar``: a tqdm bar;
    ``worker_wait_s``: how long (s) the cluster may have no worker, and how long a
    scheduler given by address has to answer, before :class:`ClusterLost`.
    """
    try:
        from dask.distributed import Client  # noqa: PLC0415 - optional [distributed] extra
    except ImportError:
        raise InputError("scheduler", str(scheduler),
                         "needs dask.distributed: pip install 'missile-dynamics[distributed]'"
                         ) from None
    own = not isinstance(scheduler, Client)
    done: list[str] = []
    try:
        client = _connect(scheduler, worker_wait_s) if own else scheduler
    except _Stop as stop:
        raise _lost(str(stop), cases, done) from None
    try:
        watch = _Watch(worker_wait_s, _address(client, scheduler))
        yield from _serve(client, run, cases, vehicle, keys, bar, watch, done)
    except _Stop as stop:
        raise _lost(str(stop), cases, done) from None
    finally:
        if own:
            _close(client)


def _connect(scheduler: Any, wait_s: float) -> Any:
    """A client of ``scheduler`` (an address, or anything ``Client`` takes); _Stop if it
    does not answer within ``wait_s`` (a scheduler still starting may take seconds)."""
    from dask.distributed import Client  # noqa: PLC0415 - optional [distributed] extra

    where = _address(None, scheduler)
    failed = f"could not connect to the Dask scheduler at {where} within {wait_s:g} s"
    try:
        if isinstance(scheduler, str):
            _probe(scheduler, wait_s)
        return Client(scheduler, timeout=wait_s, set_as_default=False)
    except ValueError as err:  # not an address: the user's input, not the cluster
        raise InputError("scheduler", where, f"is not a Dask scheduler address ({err})"
                         ) from None
    except OSError:  # refused, unknown host, timed out: distributed says "timed out"
        raise _Stop(failed) from None


def _probe(address: str, wait_s: float) -> None:
    """Connect to the scheduler at ``address`` and leave (OSError if none answers within
    ``wait_s``). Done before making a ``Client``: one that fails to connect lingers and,
    when garbage-collected, blocks for twice its timeout and prints a TimeoutError."""
    from distributed.comm import connect  # noqa: PLC0415 - optional [distributed] extra
    from distributed.security import Security  # noqa: PLC0415

    async def once() -> None:
        comm = await connect(address, timeout=wait_s,
                             **Security().get_connection_args("client"))  # as Client does
        await comm.close()

    # a loop of its own, in a thread: the caller's thread may run one (Jupyter)
    with ThreadPoolExecutor(1) as pool:
        pool.submit(asyncio.run, once()).result()


def _address(client: Any, scheduler: Any) -> str:
    """The scheduler's address, for messages."""
    if isinstance(scheduler, str):
        return scheduler
    rpc = getattr(client, "scheduler", None)
    return str(getattr(rpc, "address", None) or getattr(scheduler, "scheduler_address",
                                                        scheduler))


def _close(client: Any) -> None:
    """Close our client, within ANSWER_S (after a lost scheduler closing waits for it).
    A client that lost its scheduler is closed while it tries to reconnect, which
    distributed logs as an error with a traceback: the loss is reported once, by
    ClusterLost, so that logger is muted meanwhile."""
    log = logging.getLogger("distributed.client")
    level = log.level
    if client.status != "running":
        log.setLevel(logging.CRITICAL)
    try:
        client.close(timeout=ANSWER_S)
    except (OSError, RuntimeError):  # TimeoutError; the event loop already stopped
        pass
    finally:
        log.setLevel(level)


@dataclass
class _Watch:
    """The cluster's workers over time: ``since`` is when (time.monotonic) it was first
    seen with none (None while it has one)."""

    wait_s: float
    address: str
    since: float | None = None

    def look(self, client: Any) -> bool:
        """Whether the cluster has a worker now; _Stop if its scheduler is lost or it
        has had none for longer than ``wait_s``."""
        if client.status != "running":  # "connecting", "closed": the link is gone
            raise _Stop(f"lost the connection to the Dask scheduler at {self.address}")
        try:
            n = len(client.nthreads(callback_timeout=ANSWER_S))
        except OSError:  # TimeoutError, CommClosedError: no answer counts as no worker
            n = 0
        now = time.monotonic()
        if n:
            self.since = None
        elif self.since is None:
            self.since = now
        elif now - self.since > self.wait_s:
            raise _Stop(f"the Dask cluster at {self.address} has had no worker for "
                        f"{self.wait_s:g} s")
        return n > 0

    def served(self) -> None:
        """A record arrived: a worker was there."""
        self.since = None


def _serve(client: Any, run: Callable[..., Record], cases: Sequence[Case],
           vehicle: Vehicle, keys: dict[str, str], bar: Any, watch: _Watch,
           done: list[str]) -> Iterator[tuple[Case, Record]]:
    """Yield ``(case, record)`` until every case is done, the name of each appended to
    ``done``, in rounds: a round ends when all its cases are resolved or the scattered
    vehicle was lost with the last worker (then the next round submits the rest)."""
    todo = dict(enumerate(cases))  # the index keeps each case's key across rounds
    killed: list[str] = []
    fruitless = 0  # rounds in a row that lost the vehicle with no case finishing
    for attempt in itertools.count():
        # ends: a round that loses the vehicle either finishes a case (at most
        # len(cases) of those) or counts towards REGROUPS
        mark = len(done)
        vehicle_f = _scattered(client, vehicle, watch)
        # pure=False: a case is not re-used by Dask's own cache; the store does that.
        # A new key per round: the cancelled futures of the last one may linger.
        futures = {client.submit(run, c, vehicle_f, keys[c.name], pure=False,
                                 key=_key(i, keys[c.name], attempt)): i
                   for i, c in todo.items()}
        lost = yield from _round(client, futures, cases, bar, watch, todo, killed, done)
        if not lost or not todo:
            break
        fruitless = 0 if len(done) > mark else fruitless + 1
        if fruitless >= REGROUPS:
            raise _Stop(f"the Dask cluster at {watch.address} lost all its workers "
                        f"{fruitless} times in a row with no case finishing")
    if killed:
        order = {c.name: i for i, c in enumerate(cases)}
        raise _Stop("the Dask workers kept dying while running "
                    f"{_names(sorted(killed, key=order.__getitem__))} (distributed gave "
                    "up: KilledWorker)")


def _key(i: int, key: str, attempt: int) -> str:
    return f"case-{i}-{key}" if attempt == 0 else f"case-{i}-{key}-{attempt}"


def _scattered(client: Any, vehicle: Vehicle, watch: _Watch) -> Any:
    """The vehicle scattered once to every worker, when the cluster has one (broadcast:
    each worker holds it before its first case instead of fetching it then)."""
    failures = 0
    while True:
        if watch.look(client):
            try:
                return client.scatter(vehicle, broadcast=True, timeout=ANSWER_S)
            except OSError as err:  # TimeoutError: the worker left again; lost mid-send
                failures += 1
                if failures >= REGROUPS:
                    raise _Stop(f"could not send the vehicle to the Dask workers at "
                                f"{watch.address} ({_line(err)})") from None
        time.sleep(POLL_S)


def _round(client: Any, futures: dict[Any, int], cases: Sequence[Case], bar: Any,
           watch: _Watch, todo: dict[int, Case], killed: list[str],
           done: list[str]) -> Generator[tuple[Case, Record], None, bool]:
    """Yield the records of ``futures`` (future: case index) as they arrive, taking each
    case out of ``todo``; return whether the vehicle was lost (the round's remaining
    futures are then cancelled)."""
    from dask.distributed import (  # noqa: PLC0415 - optional [distributed] extra
        CancelledError,
        KilledWorker,
    )
    from dask.distributed import as_completed as dask_completed  # noqa: PLC0415

    pending = dask_completed(futures, loop=client.loop, with_results=True,
                             raise_errors=False)
    lost = False
    try:
        while not pending.is_empty() and not lost:
            batch = pending.next_batch(block=False)
            if not batch:
                watch.look(client)
                _until_ready(pending, POLL_S)
                continue
            for f, result in batch:
                i = futures[f]
                if isinstance(result, Record):
                    watch.served()
                    del todo[i]
                    done.append(cases[i].name)
                    bar.update()
                    yield cases[i], result
                elif isinstance(result, CancelledError):  # by the scheduler, or all
                    if client.status != "running":
                        raise _Stop("lost the connection to the Dask scheduler at "
                                    f"{watch.address}")
                    lost = True  # with the vehicle, lost with the last worker
                else:  # an error: (type, exception, traceback)
                    if not isinstance(result[1], KilledWorker):
                        raise result[1].with_traceback(result[2])  # a bug of ``run``
                    del todo[i]
                    killed.append(cases[i].name)
    finally:
        left = [f for f in futures if futures[f] in todo]
        if left and client.status == "running":  # else the scheduler has dropped them
            client.cancel(left)
    return lost


def _until_ready(pending: Any, seconds: float) -> None:
    """Sleep until ``pending`` has a record or ``seconds`` pass, in 0.05 s steps: a
    record is taken within 0.05 s at the cost of 20 looks a second at a local queue."""
    end = time.monotonic() + seconds
    while not pending.has_ready() and time.monotonic() < end:
        time.sleep(0.05)


def _lost(why: str, cases: Sequence[Case], done: list[str]) -> ClusterLost:
    """The ClusterLost of ``why``, naming the cases not done (one line)."""
    finished = set(done)
    not_done = tuple(c.name for c in cases if c.name not in finished)
    stored = (f"the {len(done)} finished {'is' if len(done) == 1 else 'are'} stored, "
              if done else "")
    return ClusterLost(_line(f"{why}: {len(not_done)} of {len(cases)} cases not done "
                             f"({_names(not_done)}; {stored}run again to resume)"),
                       not_done)


def _names(names: Sequence[str]) -> str:
    """The first SHOWN of ``names``, quoted (case names may hold commas)."""
    shown = ", ".join(f"'{n}'" for n in names[:SHOWN])
    return shown + (f" and {len(names) - SHOWN} more" if len(names) > SHOWN else "")


def _line(text: Any) -> str:
    """``text`` on one line (distributed's messages span several)."""
    return " ".join(str(text).split())

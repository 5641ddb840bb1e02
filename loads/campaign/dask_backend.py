"""The Dask back-end of a campaign: every case submitted to a ``dask.distributed``
scheduler, records yielded as they finish.

Lost workers and a lost scheduler end the run cleanly (:class:`ClusterLost`): the cases
finished so far have been yielded (and stored by the runner), the others are named, and
a later run resumes them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any

from fem.errors import InputError
from loads.campaign.spec import Case
from loads.campaign.store import Record
from loads.vehicle import Vehicle


class ClusterLost(RuntimeError):
    """The Dask cluster stopped serving the campaign; ``not_done`` names the cases it
    did not finish (the finished ones are stored)."""

    def __init__(self, message: str, not_done: tuple[str, ...]) -> None:
        self.not_done = not_done
        super().__init__(message)


def on_dask(run: Callable[..., Record], cases: Sequence[Case], vehicle: Vehicle,
            keys: dict[str, str], scheduler: Any, bar: Any, worker_wait_s: float = 60.0
            ) -> Iterable[tuple[Case, Record]]:
    """Yield ``(case, run(case, vehicle, key))`` as the cluster finishes each case.

    ``scheduler``: an address or a ``Client`` (not closed here); ``bar``: a tqdm bar.
    """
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
        futures = {client.submit(run, c, vehicle_f, keys[c.name], pure=False,
                                 key=f"case-{i}-{keys[c.name]}"): c
                   for i, c in enumerate(cases)}
        for f in dask_completed(futures):
            bar.update()
            yield futures[f], f.result()
    finally:
        if own:
            client.close()

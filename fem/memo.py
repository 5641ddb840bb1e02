"""A bounded memo of solutions kept on an immutable object (a stick model's modes and
matrices, a vehicle's configurations): computed once per key, the oldest dropped first.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable
from typing import Any

_MISS = object()  # a memo miss (None may be a result)


def memoized(memo: dict, key: Hashable, compute: Callable[[], Any], size: int,
             keep: Iterable[Hashable] = ()) -> Any:
    """``memo[key]``, computing it with ``compute()`` on a miss; at most ``size`` entries
    besides those of ``keep`` (never dropped), the oldest dropped first. The results
    are shared between callers: nothing may modify them."""
    found = memo.get(key, _MISS)
    if found is _MISS:
        found = compute()
        # list(): a snapshot, so another thread's insert cannot break the loop (a Dask
        # worker's threads share one vehicle); pop(k, None): nor its eviction
        kept = set(keep)
        old = [k for k in list(memo) if k not in kept]
        for k in old[:max(0, len(old) + 1 - size)]:
            memo.pop(k, None)
        memo[key] = found
    return found

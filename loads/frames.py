"""Result tables as pandas DataFrames (pandas is optional: ``pip install pandas`` or the
``[frames]`` extra).

Every table-like result has ``rows()`` (a list of small frozen dataclasses) and
``to_frame()``, which calls :func:`to_frame` here: one column per field, and the unit of
each physical column in ``frame.attrs["units"]``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, is_dataclass
from typing import Any, cast


def to_frame(rows: Sequence[Any], units: Mapping[str, str] | None = None) -> Any:
    """A ``pandas.DataFrame`` of ``rows`` (dataclasses or dicts), ``attrs["units"]`` the
    unit label of each column that has one."""
    try:
        import pandas as pd  # noqa: PLC0415 - optional dependency, imported on use
    except ImportError as err:  # pragma: no cover - depends on the environment
        raise ImportError("to_frame() needs pandas: pip install pandas "
                          "(or 'missile-dynamics[frames]')") from err
    records = [asdict(cast(Any, r)) if is_dataclass(r) else dict(r) for r in rows]
    frame = pd.DataFrame.from_records(records)
    frame.attrs["units"] = dict(units or {})
    return frame

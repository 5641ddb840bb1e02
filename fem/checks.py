"""Input checks shared by every package: each returns the checked value or raises
:class:`fem.errors.InputError` naming the field and the value, before any computation.

A number is a real int or float (numpy scalars included). Strings, booleans and None are
refused even where ``float()`` would accept them (``"2e9"``, ``True``): a value typed as
text in a script or a file is a mistake to report, not to guess.

Example
-------
>>> from fem.checks import positive
>>> positive("EI", 2e9)
2000000000.0
>>> positive("EI", "2e9")
Traceback (most recent call last):
...
fem.errors.InputError: EI = '2e9': must be a number, not str
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from fem.errors import InputError

__all__ = ["choice", "finite", "finite_array", "integer", "non_negative", "number",
           "positive", "ratio", "real_array"]


_REAL = (int, float, np.integer, np.floating)


def number(field: str, value: Any) -> float:
    """``value`` as a float if it is a real number (possibly infinite or NaN)."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, _REAL):
        raise InputError(field, value, f"must be a number, not {type(value).__name__}")
    return float(value)


def finite(field: str, value: Any) -> float:
    """A finite real number."""
    v = number(field, value)
    if not np.isfinite(v):
        raise InputError(field, value, "must be finite")
    return v


def positive(field: str, value: Any, allow_inf: bool = False) -> float:
    """A number > 0 (``allow_inf``: +inf accepted, e.g. a rigid shear stiffness)."""
    v = number(field, value) if allow_inf else finite(field, value)
    if np.isnan(v) or v <= 0:
        raise InputError(field, value, "must be > 0" if allow_inf else "must be finite and > 0")
    return v


def non_negative(field: str, value: Any) -> float:
    """A finite number >= 0."""
    v = finite(field, value)
    if v < 0:
        raise InputError(field, value, "must be finite and >= 0")
    return v


def ratio(field: str, value: Any, low: float = 0.0, high: float = 1.0,
          closed_high: bool = False) -> float:
    """A finite number in ``[low, high)`` (or ``[low, high]`` with ``closed_high``): a
    damping ratio, a fraction."""
    v = finite(field, value)
    if v < low or v > high or (v == high and not closed_high):
        raise InputError(field, value, f"must lie in [{low:g}, {high:g}"
                         + ("]" if closed_high else ")"))
    return v


def integer(field: str, value: Any, minimum: int | None = None) -> int:
    """An int (not a bool, not a float with an integral value) >= ``minimum``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InputError(field, value, f"must be an integer, not {type(value).__name__}")
    if minimum is not None and value < minimum:
        raise InputError(field, value, f"must be an integer >= {minimum}")
    return int(value)


def choice(field: str, value: Any, options: Iterable[Any]) -> Any:
    """One of ``options``."""
    opts = tuple(options)
    if value not in opts:
        raise InputError(field, value, f"must be one of {', '.join(map(repr, opts))}")
    return value


def real_array(field: str, value: Any) -> np.ndarray:
    """A float array of real numbers (not checked for finiteness). Text and booleans are
    refused even inside a list, like :func:`number`."""
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise InputError(field, value, "must be an array of real numbers") from None
    if raw.dtype.kind not in "iuf":
        raise InputError(field, value, "must be an array of real numbers, not "
                         f"{'text' if raw.dtype.kind in 'US' else raw.dtype.name}")
    return raw.astype(float)


def finite_array(field: str, value: Any, allow_inf: bool = False) -> np.ndarray:
    """A float array of real numbers, all finite (or +-inf with ``allow_inf``)."""
    array = real_array(field, value)
    bad = np.isnan(array) if allow_inf else ~np.isfinite(array)
    if np.any(bad):
        i = np.unravel_index(int(np.flatnonzero(bad)[0]), array.shape)
        at = f" (entry [{', '.join(map(str, i))}])" if array.ndim else ""
        raise InputError(field, array[i], "must be finite" + (" or inf" if allow_inf else "")
                         + at)
    return array

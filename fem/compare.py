"""Equality of results that hold arrays: field by field, arrays by value.

A dataclass's generated ``==`` compares its fields as a tuple, which raises on numpy
arrays ("truth value of an array ... is ambiguous"); :func:`same` compares arrays with
``numpy.array_equal`` (shape and every value; NaN equals NaN, so a result equals its
own copy) and recurses into dataclasses, tuples, lists and dicts.
"""

from __future__ import annotations

from dataclasses import fields, is_dataclass
from typing import Any

import numpy as np
from scipy import sparse


def same(a: Any, b: Any) -> bool:
    """Whether ``a`` and ``b`` hold equal values (see the module docstring)."""
    if a is b:
        return True
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)
                and a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == "f"
                                                          and b.dtype.kind == "f"))
    if sparse.issparse(a) or sparse.issparse(b):
        return (sparse.issparse(a) and sparse.issparse(b) and a.shape == b.shape
                and (a != b).nnz == 0)
    if is_dataclass(a) and not isinstance(a, type):
        return type(a) is type(b) and all(
            same(getattr(a, f.name), getattr(b, f.name)) for f in fields(a) if f.compare)
    if isinstance(a, (tuple, list)):
        return (type(a) is type(b) and len(a) == len(b)
                and all(same(x, y) for x, y in zip(a, b)))
    if isinstance(a, dict):
        return (isinstance(b, dict) and a.keys() == b.keys()
                and all(same(a[k], b[k]) for k in a))
    return bool(a == b)


def read_only(obj: Any) -> None:
    """Make every numpy array held by the dataclass ``obj`` read-only: each array field,
    and each array of a tuple field, is replaced by a read-only view of it. Results that
    solvers share between callers (see :meth:`beams.StickModel.memoized`) must not be
    changed by one of them; a view leaves the flags of the caller's own arrays (an input
    a result keeps) alone. Usable as a dataclass's ``__post_init__``."""
    for f in fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, np.ndarray):
            object.__setattr__(obj, f.name, frozen(v))
        elif isinstance(v, tuple) and any(isinstance(a, np.ndarray) for a in v):
            object.__setattr__(obj, f.name, tuple(frozen(a) if isinstance(a, np.ndarray)
                                                  else a for a in v))


def frozen(a: np.ndarray) -> np.ndarray:
    """``a`` read-only: itself if it is already, else a read-only view of it (the flags of
    ``a``, which may be the caller's array, stay as they are)."""
    if not a.flags.writeable:
        return a
    view = a.view()
    view.flags.writeable = False
    return view


def dataclass_eq(self: Any, other: Any) -> bool:
    """``__eq__`` for a dataclass of arrays: :func:`same`, or NotImplemented for another
    type (so that ``==`` with an unrelated object is False, not an error)."""
    if type(other) is not type(self):
        return NotImplemented
    return same(self, other)


# A result's repr is read in a console or a log: one line of what it is, not its data
# (a generated repr of a release study is 0.5 MB of numbers).
_REPR_WIDTH = 60     # characters of a string or a nested result shown in full


def summary_repr(self: Any) -> str:
    """``__repr__`` for a dataclass of arrays: ``Name(field=value, ...)`` with every array
    as its dtype and shape, a long sequence or a large nested result as its length and
    class, numbers to 6 digits (fields declared ``repr=False`` left out)."""
    shown = ", ".join(f"{f.name}={_brief(getattr(self, f.name))}"
                      for f in fields(self) if f.repr)
    return f"{type(self).__name__}({shown})"


def _brief(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return f"<{value.dtype} {value.shape}>"
    if sparse.issparse(value):
        return f"<sparse {value.shape}, {value.nnz} nonzeros>"
    if isinstance(value, (bool, int, type(None))) or isinstance(value, np.integer):
        return repr(value)
    if isinstance(value, (float, np.floating)):
        text = f"{float(value):.6g}"
        return text + ".0" if text.lstrip("-").isdigit() else text  # a float, not an int
    if isinstance(value, str):
        return repr(value if len(value) <= _REPR_WIDTH else value[:_REPR_WIDTH - 3] + "...")
    if isinstance(value, (tuple, list)):
        parts = [_brief(v) for v in value]
        text = ", ".join(parts)
        if len(parts) <= 4 and len(text) <= _REPR_WIDTH:
            return f"({text}{',' if len(parts) == 1 else ''})" if isinstance(value, tuple) \
                else f"[{text}]"
        kinds = sorted({type(v).__name__ for v in value})
        return f"<{len(value)} x {'/'.join(kinds)}>"
    if isinstance(value, dict):
        return f"<dict of {len(value)}>"
    text = repr(value)
    return text if len(text) <= _REPR_WIDTH else f"<{type(value).__name__}>"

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
    """Make every numpy array held by the dataclass ``obj`` read-only (in place; its
    fields, and the arrays of its tuple fields). Results that solvers share between
    callers (see :meth:`beams.StickModel.memoized`) must not be changed by one of them."""
    for f in fields(obj):
        v = getattr(obj, f.name)
        for a in (v if isinstance(v, tuple) else (v,)):
            if isinstance(a, np.ndarray):
                a.setflags(write=False)


def dataclass_eq(self: Any, other: Any) -> bool:
    """``__eq__`` for a dataclass of arrays: :func:`same`, or NotImplemented for another
    type (so that ``==`` with an unrelated object is False, not an error)."""
    if type(other) is not type(self):
        return NotImplemented
    return same(self, other)

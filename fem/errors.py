"""Error types shared by every package: bad input is reported before any computation."""

from __future__ import annotations

from typing import Any

import numpy as np


class _Missing:
    def __repr__(self) -> str:
        return "missing"


#: The value of an :class:`InputError` about something absent (``"x: is required"``).
MISSING: Any = _Missing()


class InputError(ValueError):
    """A parameter failed validation.

    The message names the field, shows the offending value and says what was expected,
    so that a user can fix the input without reading the source (with ``value``
    :data:`MISSING`, the message is ``"field: expected"``).
    """

    def __init__(self, field: str, value: Any, expected: str) -> None:
        self.field = field
        self.value = value
        self.expected = expected
        shown = "" if value is MISSING else f" = {_short(value)}"
        super().__init__(f"{field}{shown}: {expected}")


class ModelError(ValueError):
    """The model is valid input but physically or numerically unusable (a mechanism,
    an axial load past buckling, a flutter instability)."""


def _short(value: Any, limit: int = 80) -> str:
    if isinstance(value, np.generic) or (isinstance(value, np.ndarray) and value.ndim == 0):
        # a numpy scalar reads as the number it is, whatever print options a library set
        # (pyyeti sets numpy's legacy 1.13 repr, which prints 1.4 as 1.3999999999999999)
        value = value.item()
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."

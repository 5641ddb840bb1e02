"""Result tables as pandas DataFrames (pandas is optional: ``pip install pandas`` or the
``[frames]`` extra).

Every table-like result has ``rows()`` or ``table()`` and ``to_frame()``, which calls
:func:`to_frame` (one place for it, :mod:`fem.export`): one column per field, and the unit
of each physical column in ``frame.attrs["units"]``.
"""

from fem.export import to_frame

__all__ = ["to_frame"]

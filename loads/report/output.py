"""What a report section produces: tables (rendered as text for the command line and as
HTML for the report), figures with their alt text, data files, and the JSON of its main
table. Every analysis's presenter (``loads.report.<analysis>``) returns an
:class:`Output`; the CLI prints :meth:`Output.text` or the JSON, the HTML report renders
the same tables and figures.
"""

from __future__ import annotations

import html
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class Column:
    """A table column: heading, unit label (``""`` for none), number format."""

    name: str
    unit: str = ""
    fmt: str = ""

    @property
    def heading(self) -> str:
        return f"{self.name} ({self.unit})" if self.unit else self.name


@dataclass(frozen=True)
class Table:
    """A captioned table; cells are numbers (formatted by their column) or text."""

    caption: str
    columns: tuple[Column, ...]
    rows: tuple[tuple[Any, ...], ...]
    note: str = ""
    #: Numbers below this fraction of their column's largest magnitude are round-off of
    #: a zero (the moment at a free end) and print as 0.
    round_off: float = 1e-9

    def cell(self, j: int, value: Any) -> str:
        if isinstance(value, str):
            return value
        if value is None:
            return "-"
        if isinstance(value, float) and not math.isfinite(value):
            return str(value)
        fmt = self.columns[j].fmt
        if isinstance(value, float) and fmt:
            if abs(value) < self.round_off * self._scale(j):
                value = 0.0
            text = format(value, fmt)
            return format(0.0, fmt) if float(text) == 0.0 else text  # never "-0.0"
        return format(value, fmt) if fmt else str(value)

    def _scale(self, j: int) -> float:
        vals = [abs(r[j]) for r in self.rows if isinstance(r[j], float) and math.isfinite(r[j])]
        return max(vals, default=0.0)

    def body(self) -> list[list[str]]:
        """The formatted cells."""
        return [[self.cell(j, v) for j, v in enumerate(r)] for r in self.rows]

    def text(self) -> str:
        """Fixed-width text with a heading line (units in parentheses)."""
        heads = [c.heading for c in self.columns]
        body = self.body()
        widths = [max([len(h)] + [len(b[j]) for b in body]) for j, h in enumerate(heads)]
        first_text = [all(isinstance(r[j], str) for r in self.rows) for j in range(len(heads))]

        def line(cells: Sequence[str]) -> str:
            return "  ".join(c.ljust(w) if t else c.rjust(w)
                             for c, w, t in zip(cells, widths, first_text)).rstrip()

        out = [self.caption, line(heads)] + [line(b) for b in body]
        if self.note:
            out.append(f"  {self.note}")
        return "\n".join(out)

    def html(self) -> str:
        e = html.escape
        head = "".join(f"<th>{e(c.heading)}</th>" for c in self.columns)
        rows = "".join("<tr>" + "".join(
            f"<td{'' if isinstance(v, str) else ' class=num'}>{e(c)}</td>"
            for v, c in zip(r, b)) + "</tr>" for r, b in zip(self.rows, self.body()))
        note = f"<p class='note'>{e(self.note)}</p>" if self.note else ""
        return (f"<table><caption>{e(self.caption)}</caption><thead><tr>{head}</tr></thead>"
                f"<tbody>{rows}</tbody></table>{note}")


@dataclass(frozen=True)
class Figure:
    """A PNG written by a section, and the alt text that says what it shows."""

    path: Path
    alt: str


@dataclass(frozen=True)
class Output:
    """One analysis's presentation.

    Attributes
    ----------
    title : the section title.
    summary : lines printed before the tables (configuration, inputs, key results).
    tables : the tables, in order.
    notes : lines printed after them (conventions, what the numbers mean).
    figures : PNG files with alt text.
    files : every file written (CSV, PNG, VTU, ...).
    data : the JSON of ``--json`` (JSON-able; units named in a ``units`` entry).
    """

    title: str
    summary: tuple[str, ...]
    tables: tuple[Table, ...]
    notes: tuple[str, ...] = ()
    figures: tuple[Figure, ...] = ()
    files: tuple[Path, ...] = ()
    data: dict[str, Any] = field(default_factory=dict)

    def text(self) -> str:
        parts = [self.title, *("  " + s for s in self.summary)]
        for t in self.tables:
            parts += ["", t.text()]
        if self.notes:
            parts.append("")
            parts += ["  " + n for n in self.notes]
        if self.files:
            parts += ["", "  files: " + ", ".join(str(f) for f in self.files)]
        return "\n".join(parts)

    def as_json(self) -> dict[str, Any]:
        return {**self.data, "files": [str(f) for f in self.files]}

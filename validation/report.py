"""Building blocks of the validation report: checks, sections, markdown."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class Check:
    """One comparison: ``value`` against ``reference`` with an allowed relative error
    (or absolute error when ``absolute`` is True). ``why`` states where the tolerance
    comes from."""

    name: str
    value: float
    reference: float
    tolerance: float
    why: str = ""
    kind: str = "rel"  # "rel", "abs", or "min" (value must be >= reference - tolerance)

    @property
    def error(self) -> float:
        if self.kind == "abs":
            return abs(self.value - self.reference)
        if self.kind == "min":
            return max(self.reference - self.value, 0.0)
        return abs(self.value / self.reference - 1.0) if self.reference != 0 else abs(self.value)

    @property
    def passed(self) -> bool:
        return bool(np.isfinite(self.value) and self.error <= self.tolerance)


@dataclass(frozen=True)
class Section:
    """A validation case: prose, tables, figures and the checks that decide it.

    ``figures`` are the files written by :func:`save`; the ``None`` it returns when the
    case was run without a figure folder are dropped."""

    title: str
    text: str
    checks: tuple[Check, ...] = ()
    tables: tuple[str, ...] = ()
    figures: tuple[Path | None, ...] = ()
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        object.__setattr__(self, "figures",
                           tuple(Path(f) for f in self.figures if f is not None))

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def markdown(self, root: Path) -> str:
        status = "PASS" if self.passed else "FAIL"
        out = [f"## {self.title} — {status}", "", self.text.strip(), ""]
        for t in self.tables:
            out += [t, ""]
        if self.checks:
            out += [checks_table(self.checks), ""]
        for f in self.figures:
            out += [f"![{f.stem}]({Path(os.path.relpath(f, root)).as_posix()})", ""]
        out += [n + "\n" for n in self.notes]
        return "\n".join(out)


def checks_table(checks: Sequence[Check]) -> str:
    rows = [["check", "computed", "reference", "error", "tolerance", "", "tolerance basis"]]
    for c in checks:
        ref = f">= {c.reference:.8g}" if c.kind == "min" else f"{c.reference:.8g}"
        rows.append([c.name, f"{c.value:.8g}", ref, f"{c.error:.2e} {c.kind}",
                     f"{c.tolerance:.0e}", "ok" if c.passed else "**FAIL**", c.why])
    return markdown_table(rows)


def markdown_table(rows: Sequence[Sequence[object]]) -> str:
    head, *body = [[str(c) for c in r] for r in rows]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in body]
    return "\n".join(lines)


def save(fig: Figure, name: str, folder: Path | None, dpi: int = 110) -> Path | None:
    """Write ``fig`` as ``folder/name.png`` (the folder is made) and return the path; with
    ``folder`` None write nothing and return None (a :class:`Section` drops it)."""
    if folder is None:
        return None
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.png"
    fig.savefig(path, dpi=dpi)
    return path

"""Figures of the report sections: matplotlib's object API only (no pyplot, so no
backend is chosen or switched for the caller), constrained layout so that titles and
labels never overlap, axes labelled in the vehicle's units."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from fem.errors import MISSING, InputError
from loads.report.output import Figure as SavedFigure
from loads.units import UnitSystem

DPI = 120


def blank(width: float, height: float) -> Figure:
    """An empty figure (inches), constrained layout."""
    return Figure(figsize=(width, height), layout="constrained")


def units_of(units: UnitSystem | None) -> UnitSystem:
    """A result's unit system, or an error: a presenter labels everything in it, and a
    result computed on a bare model (no vehicle) does not know it."""
    if units is None:
        raise InputError("units", MISSING, "the result carries no unit system (it was "
                         "computed on a bare model): give it with dataclasses.replace(result, "
                         "units=...)")
    return units


def new_figure(width: float, height: float, nrows: int = 1, ncols: int = 1,
               **subplots) -> tuple[Figure, np.ndarray]:
    """A figure with an ``(nrows, ncols)`` array of axes, constrained layout."""
    fig = blank(width, height)
    axes = fig.subplots(nrows, ncols, squeeze=False, **subplots)
    return fig, axes


def save(fig: Figure, path: Path, alt: str) -> SavedFigure:
    """Write ``fig`` as PNG at ``path`` (folders made); returns it with its alt text."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return SavedFigure(path, alt)


def station_axis(ax: Axes, units: UnitSystem) -> None:
    """x axis: station from the nose, in the vehicle's length unit."""
    ax.set_xlabel(f"station x from the nose ({units.length})")


def scale_of(units: UnitSystem, kind: str, *values: ArrayLike) -> tuple[float, str]:
    """``(divisor, label)`` that prints ``values`` of ``kind`` with a fitting prefix."""
    peak = max((float(np.nanmax(np.abs(v))) for v in values if np.size(v)), default=0.0)
    return units.scaled(kind, peak)


def finish(ax: Axes, legend: bool = True) -> None:
    """Grid, and a legend when any line is labelled."""
    ax.grid(alpha=0.3)
    handles, _ = ax.get_legend_handles_labels()
    if legend and handles:
        ax.legend(fontsize=7)

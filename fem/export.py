"""Export of mode shapes and results with meshio (VTU opens in ParaView), tables as CSV
and as pandas DataFrames."""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from dataclasses import asdict, is_dataclass
from pathlib import Path
from typing import Any, cast

import meshio
import numpy as np

from fem.errors import InputError


def write_vtu(
    path: str | Path,
    points: np.ndarray,
    lines: np.ndarray,
    point_data: dict[str, np.ndarray],
    vertices: np.ndarray | None = None,
) -> Path:
    """Write a line mesh with point data to a VTU file.

    Parameters
    ----------
    path : str or Path
        Output file; the ``.vtu`` suffix is enforced.
    points : ndarray, shape (n_points, 3)
        Point coordinates.
    lines : ndarray of int, shape (n_lines, 2)
        Two-point line cells (beam elements).
    point_data : dict of str to ndarray
        Arrays of shape (n_points,) or (n_points, 3). Vector fields can be shown
        deformed in ParaView with the *Warp By Vector* filter.
    vertices : ndarray of int, optional
        Points shown as vertex cells (lumped masses), e.g. slosh masses.
    """
    path = Path(path)
    if path.suffix != ".vtu":
        raise InputError("path", str(path), "must end in .vtu")
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3:
        raise InputError("points", points.shape, "must be (n_points, 3)")
    for name, arr in point_data.items():
        if len(arr) != len(points):
            raise InputError(f"point_data[{name!r}]", np.shape(arr),
                             f"needs one row per point ({len(points)})")
    cells = [("line", np.asarray(lines, dtype=np.int64))]
    if vertices is not None and len(vertices):
        cells.append(("vertex", np.asarray(vertices, dtype=np.int64).reshape(-1, 1)))
    mesh = meshio.Mesh(points, cells, point_data={k: np.asarray(v, float)
                                                  for k, v in point_data.items()})
    path.parent.mkdir(parents=True, exist_ok=True)
    meshio.write(path, mesh, file_format="vtu")
    return path


def write_table_csv(path: str | Path, rows: list[dict]) -> Path:
    """Write rows of equal keys (one dict per row, the first row's keys as the header)
    to a CSV file, creating its folder."""
    if not rows:
        raise InputError("rows", rows, "must hold at least one row")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return path


def to_frame(rows: Sequence[Any], units: Mapping[str, str] | None = None) -> Any:
    """A ``pandas.DataFrame`` of ``rows`` (dataclasses or dicts; one column per field),
    ``attrs["units"]`` the unit label of each column that has one. pandas is optional
    (``pip install pandas`` or the ``[frames]`` extra), imported here."""
    try:
        import pandas as pd  # noqa: PLC0415 - optional dependency, imported on use
    except ImportError as err:  # pragma: no cover - depends on the environment
        raise ImportError("to_frame() needs pandas: pip install pandas "
                          "(or 'missile-dynamics[frames]')") from err
    records = [asdict(cast(Any, r)) if is_dataclass(r) else dict(r) for r in rows]
    frame = pd.DataFrame.from_records(records)
    frame.attrs["units"] = dict(units or {})
    return frame

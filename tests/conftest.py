"""Shared pytest configuration."""

import os

# The suite's matrices are small: multi-threaded BLAS only adds contention on a shared
# 2-core machine (measured: 6 s vs 43 s for the reference tests under load). Set before
# numpy is first imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")


def vehicle_copy(folder, edit=lambda text: text, csv_edit=lambda text: text, name="v.toml"):
    """Copy the default vehicle's TOML and station CSV into ``folder`` with ``edit`` and
    ``csv_edit`` applied to their texts; returns the TOML's path."""
    from pathlib import Path

    from loads.vehicle import default_vehicle_path

    src = default_vehicle_path()
    folder = Path(folder)
    (folder / "default_stations.csv").write_text(csv_edit(
        (src.parent / "default_stations.csv").read_text()))
    path = folder / name
    path.write_text(edit(src.read_text()))
    return path

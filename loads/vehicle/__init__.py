"""The vehicle: one immutable description read once (strictly, in the file's units) and
handed to every analysis.

* :mod:`loads.vehicle.model` - :class:`Vehicle` and its parts;
* :mod:`loads.vehicle.reader` - :func:`load_vehicle` (TOML + station CSV);
* :mod:`loads.vehicle.schema` - the file format, declared once;
* :mod:`loads.vehicle.configuration` - the stick model on the launcher or in flight;
* :mod:`loads.vehicle.longitudinal` - the longitudinal spring-mass analog;
* :mod:`loads.vehicle.control` - autopilot and actuator data;
* ``data/`` - the embedded default vehicle.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from loads.vehicle.configuration import Configuration, configuration
from loads.vehicle.control import Actuator, ControlSystem
from loads.vehicle.examples import EXAMPLES, example_path
from loads.vehicle.model import (
    Fin,
    JointItem,
    Launcher,
    Longitudinal,
    Motor,
    Phase,
    PointItem,
    Stage,
    StationTable,
    Support,
    Tank,
    TrajectoryInput,
    Vehicle,
    launcher_of,
)
from loads.vehicle.reader import load_vehicle, read_station_table

__all__ = [
    "Actuator",
    "Configuration",
    "ControlSystem",
    "Fin",
    "JointItem",
    "Launcher",
    "Longitudinal",
    "Motor",
    "Phase",
    "PointItem",
    "Stage",
    "StationTable",
    "Support",
    "Tank",
    "TrajectoryInput",
    "Vehicle",
    "configuration",
    "default_vehicle",
    "default_vehicle_path",
    "launcher_of",
    "load_vehicle",
    "read_station_table",
    "vehicle_from",
]


def default_vehicle_path() -> Path:
    """The embedded default vehicle's TOML file (``loads/vehicle/data``)."""
    return Path(str(resources.files("loads.vehicle") / "data" / "default_vehicle.toml"))


def default_vehicle() -> Vehicle:
    """The embedded default vehicle (a generic two-stage liquid missile, SI)."""
    return load_vehicle(default_vehicle_path())


def vehicle_from(path: str | Path | None) -> Vehicle:
    """The vehicle in ``path``, the example vehicle of that name when no such file
    exists (:mod:`loads.vehicle.examples`), or the embedded default when ``path`` is
    None (what every command does with its ``--vehicle`` option)."""
    if path is None:
        return default_vehicle()
    if not Path(path).exists() and str(path) in EXAMPLES:
        return load_vehicle(example_path(str(path)))
    return load_vehicle(path)

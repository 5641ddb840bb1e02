"""The vehicle: one immutable description read once (strictly, in the file's units) and
handed to every analysis.

* :mod:`loads.vehicle.model` - :class:`Vehicle` and its parts;
* :mod:`loads.vehicle.reader` - :func:`load_vehicle` (TOML + station CSV);
* :mod:`loads.vehicle.builder` - variants built in code (``with_mass``, ``with_fill``,
  ...), checked as a file is, and :func:`to_files` (the vehicle back to TOML + CSV);
* :mod:`loads.vehicle.schema` - the file format, declared once;
* :mod:`loads.vehicle.configuration` - the stick model on the launcher or in flight;
* :mod:`loads.vehicle.longitudinal` - the longitudinal spring-mass analog;
* :mod:`loads.vehicle.control` - autopilot and actuator data;
* ``data/`` - the embedded default vehicle.
"""

from __future__ import annotations

from importlib import import_module, resources
from pathlib import Path

from loads.vehicle import builder
from loads.vehicle.builder import (
    joint_stiffness,
    moved_mass,
    scaled_stiffness,
    to_files,
    with_fill,
    with_joint,
    with_mass,
    without_mass,
)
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

# typing.get_type_hints resolves a signature's names in its module's globals: the
# configuration module names the Vehicle for type checkers only (the model imports it).
# (the package's name "configuration" is the function, hence import_module)
vars(import_module("loads.vehicle.configuration")).setdefault("Vehicle", Vehicle)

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
    "builder",
    "configuration",
    "default_vehicle",
    "default_vehicle_path",
    "joint_stiffness",
    "launcher_of",
    "load_vehicle",
    "moved_mass",
    "read_station_table",
    "scaled_stiffness",
    "to_files",
    "vehicle_from",
    "with_fill",
    "with_joint",
    "with_mass",
    "without_mass",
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

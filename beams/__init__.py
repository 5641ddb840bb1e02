"""Lateral stick model of a missile: Timoshenko beam elements, point masses, slosh
spring-masses, line masses (:mod:`beams.liquid` spreads a tank's liquid), joints and
supports; modes, static response and mass properties; modes compared and tracked
between configurations (:mod:`beams.correlation`); the model's matrices and their
export (:mod:`beams.matrices`); values anywhere along the beam and sensor tables
(:mod:`beams.sampling`).

Units: consistent units (SI in examples). Coordinates and sign conventions are set once
in :mod:`beams.conventions`: station ``x`` from the nose tip, positive aft; ``u``
lateral deflection; ``psi`` section rotation.
"""

from beams.attachments import Clamp, GroundSpring, Joint, LineMass, PointMass, SloshMass
from beams.correlation import ModeCorrelation, ModeTracks, track_modes
from beams.matrices import ModelMatrices, matrices_of, model_matrices
from beams.model import StickModel
from beams.modes import Modes
from beams.properties import MassProperties
from beams.sampling import SensorTable, StationValues, sensor_table
from beams.static import StaticResponse


# typing.get_type_hints resolves a signature's names in its module's globals. These
# modules name classes of the modules that import them for type checkers only (an import
# cycle otherwise), so they get the classes here, once every module is defined.
def _resolve_annotations() -> None:
    from beams import (  # noqa: PLC0415
        assembly,
        axial,
        correlation,
        liquid,
        loading,
        matrices,
        model,
        modes,
        nastran,
        properties,
        sampling,
        static,
    )
    from beams.slosh import SloshAnalog  # noqa: PLC0415

    names = {"StickModel": StickModel, "Modes": Modes, "StaticResponse": StaticResponse,
             "MassProperties": MassProperties, "Assembled": assembly.Assembled,
             "SloshAnalog": SloshAnalog}
    for m in (assembly, axial, correlation, liquid, loading, matrices, model, modes,
              nastran, properties, sampling, static):
        for name, cls in names.items():
            vars(m).setdefault(name, cls)


_resolve_annotations()

__all__ = [
    "Clamp",
    "GroundSpring",
    "Joint",
    "LineMass",
    "MassProperties",
    "ModeCorrelation",
    "ModeTracks",
    "Modes",
    "PointMass",
    "SensorTable",
    "SloshMass",
    "StaticResponse",
    "StationValues",
    "StickModel",
    "sensor_table",
    "track_modes",
    "ModelMatrices",
    "matrices_of",
    "model_matrices",
]

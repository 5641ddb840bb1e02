"""Generic finite-element core: DOF map, sparse assembly, supports, eigen and static solves;
archives of results (:mod:`fem.archive`: ``save_archive``, ``load_archive``).

This package knows nothing about missiles. It takes element tables (global DOF numbers
plus local matrices) and returns sparse matrices, modes and static solutions.

Units: consistent units throughout (like NASTRAN); nothing here converts units.
"""

from fem.archive import ArchiveInfo, archive_info
from fem.archive import load as load_archive
from fem.archive import save as save_archive
from fem.assembly import ElementTable, assemble
from fem.dofs import DofMap
from fem.eigen import EigenSolution, eigensolve
from fem.errors import InputError, ModelError
from fem.modal import effective_mass, modal_damping, participation
from fem.static import StaticOperator, StaticSolution, static_operator, static_solve
from fem.supports import Supports, surviving_rigid_modes
from fem.transient import (
    CoarseStepWarning,
    CoupledModalTransient,
    DirectResponse,
    ModalResponse,
    ModalTransient,
    modal_force,
    newmark,
    solve_modal,
    uniform_step,
)

__all__ = [
    "ArchiveInfo",
    "archive_info",
    "load_archive",
    "save_archive",
    "CoarseStepWarning",
    "CoupledModalTransient",
    "DirectResponse",
    "ModalResponse",
    "ModalTransient",
    "modal_force",
    "newmark",
    "solve_modal",
    "uniform_step",
    "DofMap",
    "EigenSolution",
    "ElementTable",
    "InputError",
    "ModelError",
    "StaticOperator",
    "StaticSolution",
    "Supports",
    "assemble",
    "effective_mass",
    "modal_damping",
    "eigensolve",
    "participation",
    "static_operator",
    "static_solve",
    "surviving_rigid_modes",
]

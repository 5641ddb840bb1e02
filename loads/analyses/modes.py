"""Bending-sloshing modes of one configuration of a vehicle: on its launcher at lift-off
or free-free in flight at a time (seed 001 sec. 2, Figs. 3-4).

Example
-------
>>> from loads.vehicle import default_vehicle
>>> r = modes_analysis(default_vehicle(), config="launcher")
>>> r.modes.n_rigid, r.rows()[0].kind
(0, 'slosh')
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from beams.modes import Modes
from fem.compare import summary_repr
from loads.frames import to_frame
from loads.options import ModesOptions, merged
from loads.units import UnitSystem
from loads.vehicle import Configuration, Vehicle


@dataclass(frozen=True)
class ModeRow:
    """One mode: frequency (Hz; round-off for a rigid-body mode), kind, generalized mass
    at unit nose deflection (mass; None where the nose does not move), effective mass
    (mass) and its share of the total, share of strain energy in slosh springs, and the
    tank of a slosh mode (whose spring holds most of that energy; None otherwise)."""

    mode: int
    frequency_hz: float
    kind: str
    generalized_mass_tip: float | None
    effective_mass: float
    effective_mass_fraction: float
    slosh_energy_fraction: float
    tank: str | None = None


@dataclass(frozen=True)
class ModesResult:
    """The modes of one configuration.

    Attributes
    ----------
    vehicle : its name; units : its unit system; options : as run.
    configuration : the stick model and axial condition solved.
    modes : the modes (mass-normalized; rigid-body modes first).
    """

    vehicle: str
    units: UnitSystem
    options: ModesOptions
    configuration: Configuration
    modes: Modes

    __repr__ = summary_repr  # one line, not the arrays

    def rows(self) -> list[ModeRow]:
        mass = self.configuration.mass
        out = []
        for r in self.modes.table():
            out.append(ModeRow(
                mode=r["mode"], frequency_hz=r["frequency_hz"],
                kind=r["kind"], generalized_mass_tip=r["generalized_mass_tip"],
                effective_mass=r["effective_mass"],
                effective_mass_fraction=r["effective_mass"] / mass,
                slosh_energy_fraction=r["slosh_energy_fraction"], tank=r["tank"]))
        return out

    def to_frame(self) -> Any:
        m = self.units.label("mass")
        return to_frame(self.rows(), {"frequency_hz": "Hz", "generalized_mass_tip": m,
                                      "effective_mass": m})


def modes_analysis(vehicle: Vehicle, options: ModesOptions | None = None,
                   **overrides: Any) -> ModesResult:
    """The modes of ``vehicle`` in the configuration ``options`` name (defaults: the
    vehicle's ``[analysis.modes]``, then :class:`~loads.options.ModesOptions`), with
    keyword ``overrides`` of single options."""
    opts = merged(options or vehicle.options(ModesOptions), overrides)
    cfg = vehicle.configuration(opts.config, opts.time)
    return ModesResult(vehicle.name, vehicle.units, opts, cfg, cfg.modes(opts.n_modes))

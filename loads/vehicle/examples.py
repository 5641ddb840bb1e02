"""The gallery of example vehicles shipped beside the default one (``data/examples/``).

Each example is a documented TOML file and its station CSV (every number with the
assumption or the source it comes from), of a different class and unit system:

* ``nike_tomahawk`` - seed 000's two-stage solid sounding rocket (US-ft), fin-stabilized,
  two bodies joined by the measured payload-motor flexibility, on a rail;
* ``single_stage_liquid`` - a Redstone-class missile (SI), two tanks, gimballed engine
  with an autopilot, on a hold-down launcher;
* ``three_stage`` - a solid booster under two storable-liquid stages (US-in), coasts
  between stages, a given trajectory table, a launch stand with a tower arm;
* ``tactical`` - a small rail-launched tactical missile (SI) with a gimballed solid
  motor, an autopilot and a computed trajectory.

Units: each file's own (``[vehicle] units``).

Example
-------
>>> from loads.vehicle.examples import EXAMPLES, example_vehicle
>>> sorted(EXAMPLES)
['nike_tomahawk', 'single_stage_liquid', 'three_stage', 'tactical']
>>> example_vehicle("tactical").units.name
'SI'
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from fem.errors import InputError
from loads.vehicle.model import Vehicle
from loads.vehicle.reader import load_vehicle

#: Example names -> one-line descriptions (the files are ``data/examples/<name>.toml``).
EXAMPLES: dict[str, str] = {
    "nike_tomahawk": "Nike-Tomahawk sounding rocket of seed 000 (US-ft): two solid stages, "
                     "fin-stabilized, payload-motor joint flexibility, rail launcher",
    "single_stage_liquid": "single-stage liquid missile of the Redstone class (SI): two "
                           "tanks, gimballed engine with autopilot, hold-down launcher",
    "three_stage": "three-stage vehicle (US-in): solid first stage, two liquid upper "
                   "stages, coast phases, trajectory table, launch stand with tower arm",
    "tactical": "small tactical missile (SI): gimballed solid motor with autopilot, tail "
                "fins, rail launcher, computed trajectory",
}

__all__ = ["EXAMPLES", "example_path", "example_vehicle"]


def example_path(name: str) -> Path:
    """The TOML file of the example ``name`` (one of :data:`EXAMPLES`)."""
    if name not in EXAMPLES:
        raise InputError("example", name, "is not an example vehicle; the examples are: "
                         + ", ".join(EXAMPLES))
    return Path(str(resources.files("loads.vehicle") / "data" / "examples" / f"{name}.toml"))


def example_vehicle(name: str) -> Vehicle:
    """The example vehicle ``name``, read from its files."""
    return load_vehicle(example_path(name))

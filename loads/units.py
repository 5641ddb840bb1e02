"""Unit systems of vehicle files: labels, conversion factors and physical constants.

The core packages (fem, beams, spring_mass) compute in whatever consistent units they are
given, like NASTRAN. A vehicle file declares its system with ``[vehicle] units``:

========  ======  ==============  ====  =====  ==========================
name      length  mass            time  force  moment
========  ======  ==============  ====  =====  ==========================
SI        m       kg              s     N      N m
US-ft     ft      slug            s     lbf    lbf ft
US-in     in      lbf s^2/in      s     lbf    lbf in
========  ======  ==============  ====  =====  ==========================

Each is consistent (force = mass x length / s^2), so the equations need no factor. What
an analysis needs beyond the file (standard gravity, sea-level air, the anemometer
height, the seed's reference wind) comes from :class:`UnitSystem` in that system, and
every output is labelled with :meth:`UnitSystem.label`.

A quantity's *kind* (``"moment"``, ``"stiffness"``, ...) is its dimension as powers of
length and mass (time is always the second): the whole conversion is the factor table of
the two base units, so no units library is needed (pint would replace these few lines
with a dependency and a registry). Definitions: 1 ft = 0.3048 m, 1 in = 0.0254 m
exactly; 1 lbf = 0.45359237 kg x 9.80665 m/s^2 exactly; 1 slug = 1 lbf s^2/ft.

Example
-------
>>> from loads.units import unit_system
>>> us = unit_system("US-ft")
>>> round(us.gravity, 4), us.label("moment"), us.tag("moment")
(32.174, 'lbf ft', 'lbf_ft')
>>> round(us.to_si(1.0, "force"), 6)
4.448222
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from fem.errors import InputError

UnitName = Literal["SI", "US-ft", "US-in"]
UNIT_SYSTEMS: tuple[UnitName, ...] = ("SI", "US-ft", "US-in")

_LBF_N = 0.45359237 * 9.80665  # pound-force in newtons (exact by definition)
_FT_M = 0.3048
_IN_M = 0.0254

#: Kinds of quantity as powers of (length, mass, time). Time is the second in every
#: system, so only the first two enter the conversion; the third documents the kind.
KINDS: dict[str, tuple[int, int, int]] = {
    "length": (1, 0, 0),
    "mass": (0, 1, 0),
    "time": (0, 0, 1),
    "frequency": (0, 0, -1),
    "velocity": (1, 0, -1),
    "acceleration": (1, 0, -2),
    "force": (1, 1, -2),
    "moment": (2, 1, -2),
    "stiffness": (0, 1, -2),              # force / length
    "rotational_stiffness": (2, 1, -2),   # moment / rad
    "rotational_damping": (2, 1, -1),     # moment s / rad
    "inertia": (2, 1, 0),                 # mass length^2
    "mass_per_length": (-1, 1, 0),
    "rotary_inertia_per_length": (1, 1, 0),
    "flexural_rigidity": (3, 1, -2),      # force length^2
    "line_load": (0, 1, -2),              # force / length
    "pressure": (-1, 1, -2),
    "density": (-3, 1, 0),
    "kinematic_viscosity": (2, 0, -1),
    "area": (2, 0, 0),
    "volume": (3, 0, 0),
    "displacement_per_rad": (3, 0, 0),    # the actuator's area x arm (length^3 / rad)
    "psd_velocity": (2, 0, -1),           # (length/s)^2 per rad/s
}


@dataclass(frozen=True)
class UnitSystem:
    """A consistent unit system (time in seconds).

    Attributes
    ----------
    name : ``"SI"``, ``"US-ft"`` or ``"US-in"``.
    length, mass, force : labels of the base units and of force.
    length_in_m, mass_in_kg : the base units in SI.
    """

    name: UnitName
    length: str
    mass: str
    force: str
    length_in_m: float
    mass_in_kg: float

    # --- conversion -------------------------------------------------------------

    def factor(self, kind: str) -> float:
        """SI value of one unit of ``kind`` in this system."""
        try:
            a, b, _ = KINDS[kind]
        except KeyError:
            raise InputError("quantity kind", kind, f"must be one of {sorted(KINDS)}") from None
        return self.length_in_m**a * self.mass_in_kg**b

    def to_si(self, value, kind: str):
        """``value`` in this system -> SI."""
        return np.asarray(value, float) * self.factor(kind) if np.ndim(value) else \
            float(value) * self.factor(kind)

    def from_si(self, value, kind: str):
        """SI ``value`` -> this system."""
        return np.asarray(value, float) / self.factor(kind) if np.ndim(value) else \
            float(value) / self.factor(kind)

    # --- labels -----------------------------------------------------------------

    def label(self, kind: str) -> str:
        """Readable unit of ``kind``: ``"kN m"``-style without prefixes, e.g.
        ``"lbf ft"`` for a moment in US-ft."""
        L, M, F = self.length, self.mass, self.force
        labels = {
            "length": L, "mass": M, "time": "s", "frequency": "Hz",
            "velocity": f"{L}/s", "acceleration": f"{L}/s^2", "force": F,
            "moment": f"{F} {L}", "stiffness": f"{F}/{L}",
            "rotational_stiffness": f"{F} {L}/rad",
            "rotational_damping": f"{F} {L} s/rad", "inertia": f"{M} {L}^2",
            "mass_per_length": f"{M}/{L}", "rotary_inertia_per_length": f"{M} {L}",
            "flexural_rigidity": f"{F} {L}^2", "line_load": f"{F}/{L}",
            "pressure": f"{F}/{L}^2", "density": f"{M}/{L}^3",
            "kinematic_viscosity": f"{L}^2/s", "area": f"{L}^2", "volume": f"{L}^3",
            "displacement_per_rad": f"{L}^3/rad", "psd_velocity": f"({L}/s)^2 s/rad",
        }
        if self.name == "US-in":  # its mass unit is lbf s^2/in: combine the powers of in
            labels |= {"inertia": "lbf s^2 in", "mass_per_length": "lbf s^2/in^2",
                       "rotary_inertia_per_length": "lbf s^2", "density": "lbf s^2/in^4"}
        if kind not in labels:
            raise InputError("quantity kind", kind, f"must be one of {sorted(labels)}")
        return labels[kind]

    def tag(self, kind: str) -> str:
        """The label as an identifier for CSV headers and JSON keys (``"lbf_ft"``)."""
        out = self.label(kind)
        for a, b in (("^", ""), ("/", "_per_"), (" ", "_"), ("(", ""), (")", "")):
            out = out.replace(a, b)
        return out

    def scaled(self, kind: str, magnitude: float) -> tuple[float, str]:
        """``(divisor, label)`` to print values of ``kind`` whose largest magnitude is
        ``magnitude`` with a readable prefix: N, kN or MN in SI; lbf, kip (1000 lbf) or
        10^6 lbf in US units (forces, moments and line loads; other kinds unscaled)."""
        label = self.label(kind)
        if kind not in ("force", "moment", "line_load"):
            return 1.0, label
        rest = label[len(self.force):]
        steps = (((1e6, "MN"), (1e3, "kN")) if self.name == "SI"
                 else ((1e6, "10^6 lbf"), (1e3, "kip")))
        m = abs(float(magnitude)) if np.isfinite(magnitude) else 0.0
        for div, prefix in steps:
            if m >= div:
                return div, prefix + rest
        return 1.0, label

    # --- physical constants in this system ---------------------------------------

    @property
    def gravity(self) -> float:
        """Standard gravity g0 = 9.80665 m/s^2 (CGPM 1901)."""
        return self.from_si(9.80665, "acceleration")

    @property
    def sea_level_density(self) -> float:
        """ISA sea-level air density 1.225 kg/m^3 (ICAO Doc 7488)."""
        return self.from_si(1.225, "density")

    @property
    def air_kinematic_viscosity(self) -> float:
        """Kinematic viscosity of sea-level air, 1.46e-5 m^2/s (ISA, 15 C)."""
        return self.from_si(1.46e-5, "kinematic_viscosity")

    @property
    def anemometer_height(self) -> float:
        """10 m, the standard height of a reported ground wind (WMO)."""
        return self.from_si(10.0, "length")

    @property
    def seed_wind_speed(self) -> float:
        """60 mph (26.8224 m/s), the ground wind of seed 001 Fig. 17."""
        return self.from_si(26.8224, "velocity")

    @property
    def turbulence_sigma(self) -> float:
        """3 m/s rms transverse turbulence (about MIL-F-8785C moderate turbulence at
        altitude; recalled)."""
        return self.from_si(3.0, "velocity")

    @property
    def turbulence_scale(self) -> float:
        """1750 ft, the MIL-F-8785C Dryden scale length above 2000 ft."""
        return self.from_si(1750 * _FT_M, "length")

    @property
    def design_gust_speed(self) -> float:
        """30 ft/s (9.144 m/s), the order of design discrete gusts at altitude
        (recalled); the default amplitude of a discrete gust."""
        return self.from_si(30 * _FT_M, "velocity")


_SYSTEMS = {
    "SI": UnitSystem("SI", "m", "kg", "N", 1.0, 1.0),
    "US-ft": UnitSystem("US-ft", "ft", "slug", "lbf", _FT_M, _LBF_N / _FT_M),
    "US-in": UnitSystem("US-in", "in", "lbf s^2/in", "lbf", _IN_M, _LBF_N / _IN_M),
}

#: The SI system, the default of vehicle files and of Python-built vehicles.
SI = _SYSTEMS["SI"]


def unit_system(name: str) -> UnitSystem:
    """The :class:`UnitSystem` called ``name`` (``"SI"``, ``"US-ft"``, ``"US-in"``)."""
    try:
        return _SYSTEMS[name]
    except (KeyError, TypeError):
        raise InputError("units", name, f"must be one of {', '.join(UNIT_SYSTEMS)}") from None

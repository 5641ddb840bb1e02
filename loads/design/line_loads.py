r"""Equivalent axial line loads of a thin cylindrical shell bay, and margins of safety.

A shell of radius ``R`` under axial compression ``P`` (compression positive), bending
moment ``M`` and internal (ullage) pressure ``p`` above the outside pressure carries per
unit of circumference, at the most loaded generator,

.. math::

    N_c = \frac{P}{2 \pi R} + \frac{|M|}{\pi R^2} - \frac{p R}{2}  \quad (\text{compression}),
    \qquad
    N_t = -\frac{P}{2 \pi R} + \frac{|M|}{\pi R^2} + \frac{p R}{2}  \quad (\text{tension}),

the membrane stress resultants of beam theory: ``P / (2 pi R)`` is the axial load spread
round the circumference, ``M / (pi R^2)`` the peak of ``M y / I`` times the wall thickness
for the thin-wall ``I = pi R^3 t``, and ``p R / 2`` the axial tension the pressure puts
in a closed tank's wall (its domes' end load ``p pi R^2`` over ``2 pi R``). The
compression line load is what sizes a shell against buckling; a negative value means the
pressure holds the whole section in tension. (Bruhn, *Analysis and Design of Flight
Vehicle Structures*, 1973, sec. C8; NASA SP-8007 for the buckling allowables they are
compared with.)

A margin of safety is ``MS = allowable / (FS x applied) - 1``: negative means the bay
fails at the factored load. Factors of safety default to the usual ones for metallic
launch-vehicle structure: 1.1 on yield and 1.4 on ultimate (NASA-STD-5001B, tested
flight structure).

Units: those of the inputs (force, length, force/length^2); line loads force/length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError

#: Factors of safety of NASA-STD-5001B for metallic flight structure verified by test.
YIELD_FACTOR = 1.1
ULTIMATE_FACTOR = 1.4


@dataclass(frozen=True)
class LineLoads:
    """Line loads along a vehicle (see the module docstring).

    Attributes
    ----------
    stations : (n,) stations.
    compression : (n,) ``N_c``, the largest compressive line load round the section
        (positive in compression; negative: the section is all in tension).
    tension : (n,) ``N_t``, the largest tensile line load (positive in tension).
    """

    stations: np.ndarray
    compression: np.ndarray
    tension: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def line_loads(stations, axial, moment, radius, pressure=0.0) -> LineLoads:
    """Line loads of shell bays from the section loads at ``stations``.

    Parameters
    ----------
    stations : (n,) stations.
    axial : (n,) axial load ``P``, compression positive.
    moment : (n,) bending moment (its sign does not matter: the worst generator).
    radius : (n,) or scalar shell radius, > 0.
    pressure : (n,) or scalar internal pressure above the outside (0 outside tanks;
        negative: a vented shell with a higher outside pressure).
    """
    x = np.atleast_1d(checks.finite_array("stations", stations))
    n = x.size
    P = _along("axial", axial, n)
    M = _along("moment", moment, n)
    R = _along("radius", radius, n)
    p = _along("pressure", pressure, n)
    bad = np.flatnonzero(R <= 0)
    if bad.size:
        raise InputError(f"radius[{bad[0]}]", float(R[bad[0]]), "must be > 0")
    axial_part = P / (2 * np.pi * R)
    bending = np.abs(M) / (np.pi * R**2)
    relief = p * R / 2
    return LineLoads(x, axial_part + bending - relief, -axial_part + bending + relief)


def _along(name: str, values, n: int) -> np.ndarray:
    a = np.atleast_1d(checks.finite_array(name, values))
    if a.size == 1:
        return np.full(n, float(a[0]))
    if a.shape != (n,):
        raise InputError(name, a.shape, f"needs one value per station ({n}) or one value")
    return a


def margin_of_safety(allowable, applied, factor: float = ULTIMATE_FACTOR) -> np.ndarray:
    """``allowable / (factor x applied) - 1`` per station; ``+inf`` where the applied load
    does not load that way (``applied <= 0``: a compression line load that is a tension
    has no buckling margin to lose)."""
    f = checks.positive("factor of safety", factor)
    if f < 1.0:
        raise InputError("factor of safety", f, "must be >= 1")
    a = np.atleast_1d(checks.finite_array("allowable", allowable))
    n = np.atleast_1d(checks.finite_array("applied", applied))
    a = np.broadcast_to(a, n.shape) if a.size == 1 else a
    if a.shape != n.shape:
        raise InputError("allowable", a.shape, f"needs one value per station {n.shape}")
    bad = np.flatnonzero(a <= 0)
    if bad.size:
        raise InputError(f"allowable[{bad[0]}]", float(a[bad[0]]), "must be > 0")
    with np.errstate(divide="ignore"):
        return np.where(n > 0, a / (f * np.where(n > 0, n, 1.0)) - 1.0, np.inf)

r"""The non-sloshing liquid of a tank on the stick model: distributed or lumped.

Units: consistent (SI in the examples). Stations ``x`` from the nose, positive aft; the
liquid fills a tank from its ``bottom`` station (aft) toward its ``top``; heights
``z = bottom - x`` are measured forward from the bottom, as in :mod:`beams.slosh`.

The slosh analog (:func:`beams.slosh.cylindrical_tank_slosh`) leaves, besides the slosh
masses, a fixed mass ``m0`` at height ``z0`` with pitch inertia ``I0`` about it. Seed
001 section 2.2 treats the liquid as concentrated along the centre line with its rotary
inertia set so that each tank's liquid has the inertia of the tank capped at the free
surface. One point mass per tank puts most of a full vehicle's mass at a few nodes; this
module spreads ``m0`` along the tank instead, as line masses (:class:`LineMass`) whose
mass, CG and pitch inertia are exactly ``m0``, ``z0`` and ``I0``.

Why the rule below
------------------
A distribution ``mu(z) >= 0`` with rotary inertia per length ``r(z) >= 0`` matches when

.. math::  \int mu = m_0, \quad \int mu\, z = m_0 z_0, \quad
           \int mu\, (z - z_0)^2 + \int r = I_0 .

(a) ``I0`` may be smaller than the inertia ``m0 h^2/12`` of a uniform spread over the
wetted height ``h`` (``0.37 m0 h^2/12`` at ``h/R = 2``, ``0.7`` at ``h/R = 5``): the
spread must then be narrower, because ``r < 0`` would make the mass matrix indefinite.
(b) ``z0`` differs from ``h/2`` (the slosh mass sits above the liquid CG in deep tanks,
below it in shallow ones) and exceeds ``h`` for ``h/R < 0.7``: the support must then
reach above the free surface.

The rule: two uniform blocks meeting at the CG, ``[0, z0]`` holding ``p = 1 - z0/z_t``
of ``m0`` and ``[z0, z_t]`` holding ``q = z0/z_t``. Their CG is ``z0`` for any top
``z_t > z0`` and their translational inertia about it is

.. math::  m_0 V, \qquad V = p z_0^2/3 + q (z_t - z_0)^2/3 = z_0 (z_t - z_0) / 3 .

* Top: ``z_t = max(h, 2 z0)``, capped at the tank top ``H``. With the CG in the lower
  half of the column the blocks cover the wetted column exactly (uniform when
  ``z0 = h/2``, denser at the bottom when ``z0 < h/2``). With the CG in the upper half
  they become one uniform block ``[0, 2 z0]`` reaching above the free surface, the
  least it must: a distribution confined to ``[0, h]`` whose CG approaches the free
  surface collapses onto it, and the model would jump as the fill (the flight time)
  crosses ``z0 = h``. The rule is continuous in the fill level.
* Spread: if ``m0 V > I0`` both blocks shrink toward the CG by
  ``s = sqrt(I0 / (m0 V))`` (which keeps the CG and scales the inertia by ``s^2``) and
  carry no rotary inertia; otherwise ``s = 1`` and the remainder ``I0 - m0 V >= 0``
  is rotary inertia per length proportional to the mass per length (one radius of
  gyration for the whole liquid).
* Fallback: a CG at or aft of the bottom, or at or forward of the tank top, leaves no
  room for blocks inside the tank, and ``I0 = 0`` admits no spread: the liquid is then
  the lumped :class:`PointMass` (``FixedLiquid.reason`` says why). The slosh analog of
  a flat-bottomed cylinder gets there only in a squat tank: ``0 < z0``, ``I0 > 0``, and
  ``z0 > h`` only while ``z0 < 0.7 R``, so ``z0 >= H`` needs a tank shorter than about
  ``0.7 R``.

Example
-------
>>> from beams.liquid import distributed_liquid
>>> liq = distributed_liquid(1000.0, cg=18.0, inertia=4000.0, bottom=20.0,
...                          surface=14.0, top=12.0)
>>> [(m.x0, m.x1, round(m.mass, 6)) for m in liq.lines]
[(14.0, 18.0, 333.333333), (18.0, 20.0, 666.666667)]
>>> round(liq.lines[0].rotary_per_length / liq.lines[0].mass_per_length, 6)  # k^2, m^2
1.333333
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

from beams.attachments import LineMass, PointMass
from fem import checks
from fem.errors import InputError

if TYPE_CHECKING:
    from beams.model import StickModel
    from beams.slosh import SloshAnalog

Liquid = Literal["distributed", "lumped"]
LIQUID_FORMS: tuple[str, ...] = ("distributed", "lumped")


@dataclass(frozen=True)
class FixedLiquid:
    """The fixed (non-sloshing) liquid of one tank as stick-model items.

    Attributes
    ----------
    lines : line masses (empty when lumped), stations ascending.
    point : the lumped point mass (None when distributed).
    reason : how the form was chosen (``"distributed"``, ``"lumped: asked"``, or
        ``"lumped: ..."`` naming why no distribution fits).
    """

    lines: tuple[LineMass, ...]
    point: PointMass | None
    reason: str

    @property
    def form(self) -> Liquid:
        return "lumped" if self.point is not None else "distributed"

    def add_to(self, model: StickModel) -> StickModel:
        """``model`` with these items added."""
        for m in self.lines:
            model = model.add_line_mass(m.x0, m.x1, m.mass_per_length,
                                        m.rotary_per_length, m.name)
        if self.point is not None:
            p = self.point
            model = model.add_mass(p.x, p.mass, p.inertia, p.name)
        return model


def lumped_liquid(mass: float, cg: float, inertia: float, name: str = "") -> PointMass:
    """The fixed liquid as one point mass ``mass`` at station ``cg`` with pitch
    ``inertia`` about it (the form used before line masses)."""
    return PointMass(cg, mass, inertia, name)


def distributed_liquid(mass: float, cg: float, inertia: float, bottom: float,
                       surface: float, top: float, name: str = "") -> FixedLiquid:
    """The fixed liquid spread as line masses by the rule of the module docstring.

    Parameters
    ----------
    mass : fixed mass ``m0`` (kg), > 0.
    cg : its station (m).
    inertia : its pitch inertia about ``cg`` (kg m^2), >= 0.
    bottom, surface, top : stations of the tank bottom (liquid bottom), of the free
        surface and of the tank top: ``top <= surface < bottom``.
    name : names the line masses (``"<name> 1"``, ``"<name> 2"``) or the point mass.

    Returns
    -------
    FixedLiquid
        Line masses whose total mass, CG and pitch inertia about the CG (translational
        part plus rotary inertia per length) are ``mass``, ``cg`` and ``inertia``; or the
        lumped point mass when no distribution inside the tank fits.
    """
    m0 = checks.positive("mass", mass)
    x_cg = checks.finite("cg", cg)
    i0 = checks.non_negative("inertia", inertia)
    x_b, x_s, x_t = _column(bottom, surface, top)
    z0, h, tank = x_b - x_cg, x_b - x_s, x_b - x_t
    if z0 <= 0 or z0 >= tank or i0 == 0:
        why = ("the CG is at or aft of the tank bottom" if z0 <= 0 else
               "the CG is at or forward of the tank top" if z0 >= tank else
               "the inertia is zero")
        return FixedLiquid((), lumped_liquid(m0, x_cg, i0, name), f"lumped: {why}")
    pieces = _blocks(m0, z0, i0, min(max(h, 2.0 * z0), tank))
    lines = tuple(
        LineMass(x_b - z_hi, x_b - z_lo, mu, rot, f"{name} {k + 1}".strip())
        for k, (z_lo, z_hi, mu, rot) in enumerate(reversed(pieces))
    )
    return FixedLiquid(lines, None, "distributed")


def tank_liquid(analog: SloshAnalog, bottom: float, top: float,
                liquid: Liquid = "distributed", name: str = "") -> FixedLiquid:
    """The fixed liquid of a slosh ``analog`` in the tank from ``bottom`` to ``top``:
    ``liquid = "distributed"`` (:func:`distributed_liquid`) or ``"lumped"``
    (:func:`lumped_liquid`, the point mass at ``bottom - fixed_height``)."""
    checks.choice("liquid", liquid, LIQUID_FORMS)
    x_b = checks.finite("bottom", bottom)
    cg = x_b - analog.fixed_height
    if liquid == "lumped":
        point = lumped_liquid(analog.fixed_mass, cg, analog.fixed_inertia, name)
        return FixedLiquid((), point, "lumped: asked")
    return distributed_liquid(analog.fixed_mass, cg, analog.fixed_inertia, x_b,
                              x_b - analog.fill_height, top, name)


def _column(bottom: float, surface: float, top: float) -> tuple[float, float, float]:
    x_b = checks.finite("bottom", bottom)
    x_s = checks.finite("surface", surface)
    x_t = checks.finite("top", top)
    if not x_s < x_b:
        raise InputError("surface", surface, f"must lie forward of the bottom "
                                             f"(< {x_b:g}): the liquid fills from it")
    if not x_t <= x_s:
        raise InputError("top", top, f"must lie at or forward of the free surface "
                                     f"(<= {x_s:g})")
    return x_b, x_s, x_t


def _blocks(m0: float, z0: float, i0: float, z_top: float
            ) -> list[tuple[float, float, float, float]]:
    """``(z_lo, z_hi, mass per length, rotary per length)`` of the two blocks meeting at
    ``z0`` (heights), for ``0 < z0 < z_top`` and ``i0 > 0``; one block when they have
    the same density (``z_top = 2 z0``)."""
    p = 1.0 - z0 / z_top                 # mass fraction of the lower block [0, z0]
    spread = z0 * (z_top - z0) / 3.0     # V: second moment about z0 per unit mass
    s = min(1.0, math.sqrt(i0 / (m0 * spread)))
    # Radius of gyration squared of the remainder I0 - m0 V (zero when shrunk; max()
    # removes a round-off negative when I0 = m0 V).
    k2 = 0.0 if s < 1.0 else max(0.0, i0 - m0 * spread) / m0
    lo, hi = z0 - s * z0, z0 + s * (z_top - z0)
    if z_top == 2.0 * z0:
        mu = m0 / (hi - lo)
        return [(lo, hi, mu, mu * k2)]
    mu_lo, mu_hi = m0 * p / (z0 - lo), m0 * (1.0 - p) / (hi - z0)
    return [(lo, z0, mu_lo, mu_lo * k2),
            (z0, hi, mu_hi, mu_hi * k2)]

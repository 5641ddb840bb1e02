"""Discrete gusts met in flight: 1-cosine and triangular gust angles of attack.

A gust of lateral velocity ``V_w(t)`` is the angle of attack ``alpha_g = V_w / V_0`` applied
at once along the vehicle (as seed 001's eq 15; no nose-to-tail lag). 1-cosine:
``V_w = (V_m / 2)(1 - cos(2 pi t / t_g))``; triangular: linear up to ``V_m`` at ``t_g / 2``
and back to zero at ``t_g``; ``t_g = L_g / V_0`` for gust length ``L_g`` (twice the
gradient distance).

Units: consistent (velocity and length in the vehicle's units, time in s).
"""

from __future__ import annotations

import typing

import numpy as np

from fem import checks
from loads.options import GustShape

GUST_SHAPES: tuple[str, ...] = typing.get_args(GustShape)


def discrete_gust(shape: str, amplitude: float, length: float, velocity: float,
                  t: np.ndarray) -> np.ndarray:
    """Gust angle of attack ``alpha_g(t) = V_w(t) / V_0`` (rad) at times ``t`` (s)."""
    checks.choice("shape", shape, GUST_SHAPES)
    for name, v in (("amplitude", amplitude), ("length", length), ("velocity", velocity)):
        checks.positive(name, v)
    tg = length / velocity
    s = np.clip(np.asarray(t, float) / tg, 0.0, 1.0)
    if shape == "1-cosine":
        vw = 0.5 * amplitude * (1.0 - np.cos(2 * np.pi * s))
    else:
        vw = amplitude * (1.0 - np.abs(2.0 * s - 1.0))
    return vw / velocity

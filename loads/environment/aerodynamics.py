r"""Slender-body aerodynamics of the vehicle's outer mould line.

The section normal force per unit angle of attack is the slender-body (Munk 1924)
running load

.. math::  n_\alpha(x) = 2 q \frac{dS}{dx}, \qquad S = \frac{\pi d^2}{4},

positive on the nose cone and flares, zero on cylinders, negative on boat-tails; it sums
to ``2 q S_max`` (``C_N_alpha = 2`` per radian on the largest section). The station
table has one diameter per bay (a staircase), so the outer mould line is taken as the
piecewise-linear curve through ``d = 0`` at the nose tip and each bay's diameter at its
mid-station: the nose and flares get a distributed ``dS/dx`` (an estimate; replace it by
wind-tunnel or CFD running loads when they exist).

Units: consistent (the model's).
"""

from __future__ import annotations

import numpy as np

from beams.model import StickModel


def _profile_breaks(model: StickModel) -> np.ndarray:
    st = np.asarray(model.stations, float)
    return np.concatenate([[st[0]], 0.5 * (st[:-1] + st[1:])])


def outer_diameter(model: StickModel, x: np.ndarray) -> np.ndarray:
    """Piecewise-linear outer diameter at stations ``x``: 0 at the nose tip, each bay's
    diameter at its mid-station, constant beyond the last mid-station."""
    xs = _profile_breaks(model)
    ds = np.concatenate([[0.0], np.asarray(model.diameter, float)])
    return np.interp(np.asarray(x, float), xs, ds)


def normal_force_slope(model: StickModel, x: np.ndarray, dynamic_pressure: float
                       ) -> np.ndarray:
    """Slender-body running normal force per unit angle of attack ``2 q dS/dx``
    (force/length/rad) at stations ``x`` (piecewise constant between the profile's
    breaks)."""
    xs = _profile_breaks(model)
    S = np.pi * outer_diameter(model, xs) ** 2 / 4
    slope = np.diff(S) / np.diff(xs)
    seg = np.clip(np.searchsorted(xs, np.asarray(x, float), side="right") - 1, 0, None)
    out = np.where(seg < slope.size, slope[np.minimum(seg, slope.size - 1)], 0.0)
    return 2.0 * dynamic_pressure * out

"""Vehicle parameters of a campaign case: structural tolerances and thrust data that a
case (a grid point or a Monte-Carlo draw) changes on the campaign's vehicle.

A case parameter is either an option of its analysis (:mod:`loads.options`) or one of
these:

* ``stiffness_scale`` / ``stiffness_scale.<region>``: factor on EI, KAG and EA of the
  station-table bays (of every bay, or of those whose midpoint lies in the region);
* ``mass_scale`` / ``mass_scale.<region>``: factor on the structural mass of those bays
  (rhoA and rhoI; point masses, liquids and motors keep theirs);
* ``joint_scale``: factor on the stiffness of every joint;
* ``rise_time``: the thrust rise time of the longitudinal analog (``[longitudinal]``);
* ``travel.<support>``: the travel (length) after which that launcher support lets go
  in a sequential release, which sets when it releases (``t = sqrt(2 d / a)``).

Regions are named station ranges of the campaign file (``[regions]``, ``name = [x_fwd,
x_aft]`` in the vehicle's length unit). A variant is a new, fully validated
:class:`~loads.vehicle.Vehicle` (so its own modes are solved: a stiffness dispersion
cannot reuse the nominal modal solution, a wind or damping dispersion does).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from fem import checks
from fem.errors import InputError
from loads.options import did_you_mean
from loads.vehicle import Vehicle

#: The vehicle parameters (a ``.<region>`` suffix allowed on the two ``*_scale`` of bays).
VEHICLE_PARAMETERS = ("stiffness_scale", "mass_scale", "joint_scale", "rise_time",
                      "travel")
REGIONAL = ("stiffness_scale", "mass_scale")
PER_SUPPORT = ("travel",)


@dataclass(frozen=True)
class Region:
    """Bays of the station table whose midpoint lies in ``[start, end]``."""

    name: str
    start: float
    end: float

    def bays(self, vehicle: Vehicle) -> np.ndarray:
        """Boolean mask of the bays in the region (an error if it holds none)."""
        x = vehicle.table.stations
        mid = 0.5 * (x[1:] + x[:-1])
        inside = (mid >= self.start) & (mid <= self.end)
        if not inside.any():
            raise InputError(f"[regions] {self.name}", [self.start, self.end],
                             f"holds no bay midpoint of the vehicle '{vehicle.name}' "
                             f"(stations {x[0]:g} to {x[-1]:g})")
        return inside


def regions_from(table: Any, where: str = "[regions]") -> tuple[Region, ...]:
    """``[regions]`` of a campaign file: ``name = [x_fwd, x_aft]``."""
    if table is None:
        return ()
    if not isinstance(table, Mapping):
        raise InputError(where, table, "must be a table of name = [x_fwd, x_aft]")
    out = []
    for name, span in table.items():
        if not (isinstance(span, list) and len(span) == 2):
            raise InputError(f"{where} {name}", span, "must be [x_fwd, x_aft]")
        a = checks.finite(f"{where} {name} x_fwd", span[0])
        b = checks.finite(f"{where} {name} x_aft", span[1])
        if not b > a:
            raise InputError(f"{where} {name}", span, "x_aft must lie aft of x_fwd")
        out.append(Region(str(name), a, b))
    return tuple(out)


def is_vehicle_parameter(name: str) -> bool:
    base, _, suffix = name.partition(".")
    if base in PER_SUPPORT:
        return bool(suffix)
    return base in VEHICLE_PARAMETERS and (not suffix or base in REGIONAL)


def check_parameter(name: str, value: Any, regions: tuple[Region, ...], where: str,
                    vehicle: Vehicle | None = None) -> float:
    """A vehicle parameter's value, checked (a region or support named must exist on
    ``vehicle`` when given)."""
    base, _, suffix = name.partition(".")
    if base in PER_SUPPORT:
        names = [s.name for s in vehicle.launcher.supports] if (
            vehicle is not None and vehicle.launcher is not None) else None
        if vehicle is not None and not names:
            raise InputError(f"{where} {name}", value, "the vehicle has no [launcher]")
        if names is not None and suffix not in names:
            raise InputError(f"{where} {name}", value, "names no launcher support of the "
                             "vehicle" + did_you_mean(suffix, names))
        if vehicle is not None and vehicle.launcher is not None \
                and vehicle.launcher.release != "sequential":
            raise InputError(f"{where} {name}", value, "a support's travel sets its release "
                             "only on a sequential launcher (this one releases "
                             f"{vehicle.launcher.release}ly: the travel would change nothing)")
        return checks.non_negative(f"{where} {name}", value)
    if base == "rise_time" and vehicle is not None and vehicle.longitudinal is None:
        raise InputError(f"{where} {name}", value,
                         f"the vehicle '{vehicle.name}' has no [longitudinal] table")
    if suffix and suffix not in {r.name for r in regions}:
        raise InputError(f"{where} {name}", value, "names no region of the campaign's "
                         "[regions]" + did_you_mean(suffix, [r.name for r in regions]))
    return checks.positive(f"{where} {name}", value)


def variant(vehicle: Vehicle, params: Mapping[str, Any], regions: tuple[Region, ...] = (),
            where: str = "case") -> Vehicle:
    """``vehicle`` with the vehicle parameters among ``params`` applied (the vehicle
    itself when there are none). Factors of overlapping regions multiply."""
    own = {k: v for k, v in params.items() if is_vehicle_parameter(k)}
    if not own:
        return vehicle
    by_name = {r.name: r for r in regions}
    table = vehicle.table
    n = table.n_bays
    stiff, mass = np.ones(n), np.ones(n)
    out = vehicle
    for name, value in sorted(own.items()):
        f = check_parameter(name, value, regions, where, vehicle)
        base, _, region = name.partition(".")
        if base in REGIONAL:
            bays = by_name[region].bays(vehicle) if region else np.ones(n, bool)
        if base == "stiffness_scale":
            stiff[bays] *= f
        elif base == "mass_scale":
            mass[bays] *= f
        elif base == "travel":
            assert out.launcher is not None  # check_parameter
            sups = tuple(replace(sp, travel=f) if sp.name == region else sp
                         for sp in out.launcher.supports)
            _rail_order(sups, name, value, where)
            out = replace(out, launcher=replace(out.launcher, supports=sups))
        elif base == "joint_scale":
            out = replace(out, joints=tuple(replace(j, stiffness=j.stiffness * f)
                                            for j in out.joints))
        else:  # rise_time
            assert out.longitudinal is not None  # check_parameter
            out = replace(out, longitudinal=replace(out.longitudinal, rise_time=f))
    if np.any(stiff != 1.0) or np.any(mass != 1.0):
        out = replace(out, table=replace(table, EI=table.EI * stiff, KAG=table.KAG * stiff,
                                         EA=table.EA * stiff, rhoA=table.rhoA * mass,
                                         rhoI=table.rhoI * mass))
    return out


def _rail_order(supports: tuple, name: str, value: Any, where: str) -> None:
    """On a rail the forward shoe leaves first: travel must not decrease aft (the
    supports are ordered nose first)."""
    for fwd, aft in zip(supports, supports[1:]):
        if aft.travel < fwd.travel:
            raise InputError(f"{where} {name}", value, f"the support '{aft.name}' (x = "
                             f"{aft.x:g}) would let go before '{fwd.name}' forward of it "
                             f"(travel {aft.travel:g} < {fwd.travel:g}): a rail releases "
                             "its forward shoe first")

"""The lateral stick model of a vehicle: station table plus attachments."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from beams.attachments import Clamp, GroundSpring, Joint, LineMass, PointMass, SloshMass
from beams.mesh import MERGE_TOL, station_key
from fem.checks import finite, integer, number, positive, real_array
from fem.compare import dataclass_eq, read_only
from fem.errors import InputError
from fem.memo import memoized

if TYPE_CHECKING:
    from beams.modes import Modes
    from beams.properties import MassProperties
    from beams.static import StaticResponse


def _bay_array(name: str, values, n_bays: int, *, allow_zero: bool = False,
               allow_inf: bool = False) -> np.ndarray:
    arr = np.atleast_1d(real_array(name, values))
    if arr.size == 1 and n_bays > 1:
        arr = np.full(n_bays, arr.item())
    if arr.shape != (n_bays,):
        raise InputError(name, arr.shape, f"needs one value per bay ({n_bays} bays)")
    bad_nan = np.isnan(arr) | (np.isinf(arr) if not allow_inf else np.isneginf(arr))
    if np.any(bad_nan):
        i = int(np.flatnonzero(bad_nan)[0])
        raise InputError(f"{name}[{i}]", arr[i], "must be finite"
                         + (" (or +inf)" if allow_inf else ""))
    bad = arr < 0 if allow_zero else arr <= 0
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"{name}[{i}]", arr[i], "must be >= 0" if allow_zero else "must be > 0")
    return arr


@dataclass(frozen=True)
class StickModel:
    """Lateral Timoshenko stick model of a vehicle.

    Parameters
    ----------
    stations : array, shape (n_bays + 1,)
        Bay boundaries (m from the nose tip, positive aft), strictly increasing.
    EI : array, shape (n_bays,)
        Flexural rigidity of each bay (N m^2), > 0.
    KAG : array, shape (n_bays,)
        Shear rigidity, shear coefficient included (N), > 0; ``numpy.inf`` switches
        shear deformation off (Euler-Bernoulli/Rayleigh limit).
    rhoA : array, shape (n_bays,)
        Mass per length (kg/m), > 0 (use a small value for a near-massless bay).
    rhoI : array, shape (n_bays,)
        Rotary inertia per length (kg m), >= 0.
    EA : array, shape (n_bays,), optional
        Axial rigidity (N), for the longitudinal model.
    diameter : array, shape (n_bays,), optional
        Outer diameter (m), for aerodynamic loads.
    elements_per_bay : int
        Equal elements per bay (attachment stations add nodes on top of these).

    Attachments are added with the ``add_*``/``clamp``/``pin`` methods, each returning a
    new model. A line mass (:meth:`add_line_mass`) adds to ``rhoA`` and ``rhoI`` of every
    element it covers, for every use of them (mass matrix, mass properties, axial load,
    inertia relief, NASTRAN deck): the per-element values are built once, in
    :func:`beams.assembly.element_mass_per_length`. A scalar property is broadcast to
    every bay. At a joint station the lateral deflection is shared, and every
    rotational item placed there (a point mass's pitch inertia, a rotational spring, the
    slosh coupling, a point couple, a follower thrust) acts on the section just
    *forward* of the joint; a clamp holds both sections.
    """

    stations: np.ndarray
    EI: np.ndarray
    KAG: np.ndarray
    rhoA: np.ndarray
    rhoI: np.ndarray
    EA: np.ndarray | None = None
    diameter: np.ndarray | None = None
    elements_per_bay: int = 1
    masses: tuple[PointMass, ...] = ()
    slosh: tuple[SloshMass, ...] = ()
    springs: tuple[GroundSpring, ...] = ()
    joints: tuple[Joint, ...] = ()
    clamps: tuple[Clamp, ...] = ()
    line_masses: tuple[LineMass, ...] = ()  # last: positional construction unchanged
    name: str = field(default="", compare=False)
    # Solutions of this (immutable) model already computed: meshes and matrices, modes,
    # mass properties. A campaign of wind or damping cases asks for the same ones in
    # every case; they are kept per instance (a derived model starts empty) and never
    # pickled (a worker process builds its own).
    _memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        x = np.atleast_1d(real_array("stations", self.stations))
        if x.ndim != 1 or x.size < 2:
            raise InputError("stations", x, "needs at least two stations")
        if not np.all(np.isfinite(x)):
            i = int(np.flatnonzero(~np.isfinite(x))[0])
            raise InputError(f"stations[{i}]", x[i], "must be finite")
        steps = np.diff(x)
        if np.any(steps <= 0):
            i = int(np.flatnonzero(steps <= 0)[0])
            what = "duplicate" if steps[i] == 0 else "unsorted"
            raise InputError(f"stations[{i + 1}]", x[i + 1],
                             f"{what}: stations must be strictly increasing (previous {x[i]})")
        n = x.size - 1
        object.__setattr__(self, "stations", x)
        object.__setattr__(self, "EI", _bay_array("EI", self.EI, n))
        object.__setattr__(self, "KAG", _bay_array("KAG", self.KAG, n, allow_inf=True))
        object.__setattr__(self, "rhoA", _bay_array("rhoA", self.rhoA, n))
        object.__setattr__(self, "rhoI", _bay_array("rhoI", self.rhoI, n, allow_zero=True))
        if self.EA is not None:
            object.__setattr__(self, "EA", _bay_array("EA", self.EA, n))
        if self.diameter is not None:
            object.__setattr__(self, "diameter", _bay_array("diameter", self.diameter, n))
        if not isinstance(self.elements_per_bay, (int, np.integer)) or self.elements_per_bay < 1:
            raise InputError("elements_per_bay", self.elements_per_bay, "must be an integer >= 1")
        for a in self.attachments():
            self._check_on_beam(a)
        for line in self.line_masses:
            self._check_line(line)
        joint_x = [j.x for j in self.joints]
        if len(set(joint_x)) != len(joint_x):
            raise InputError("joints", joint_x, "two joints at one station")
        for j in self.joints:
            if j.x <= x[0] or j.x >= x[-1]:
                raise InputError("joint x", j.x, f"must be inside the beam ({x[0]}, {x[-1]})")
        read_only(self)  # its arrays as read-only views

    def __getstate__(self) -> dict:
        return self.__dict__ | {"_memo": {}}

    # ==: by value, arrays included (the generated one raises on arrays)
    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        """A summary, not the arrays: span, bays, elements and attachments."""
        x = self.stations
        parts = [f"{len(self.masses)} masses", f"{len(self.slosh)} slosh",
                 f"{len(self.springs)} springs", f"{len(self.joints)} joints",
                 f"{len(self.clamps)} clamps", f"{len(self.line_masses)} line masses"]
        label = f"{self.name!r}, " if self.name else ""
        return (f"StickModel({label}x {x[0]:g} to {x[-1]:g}, {x.size - 1} bays x "
                f"{self.elements_per_bay} elements; "
                + ", ".join(p for p in parts if not p.startswith("0 ")) + ")")

    def memoized(self, key: tuple, compute):
        """``compute()``, computed once per ``key`` for this model (a few dozen kept, the
        oldest dropped first). The results are shared: nothing may modify them."""
        return memoized(self._memo, key, compute, MEMO_SIZE)

    # --- construction ------------------------------------------------------------

    @classmethod
    def uniform(
        cls, length: float, n_elements: int, EI: float, KAG: float, rhoA: float,
        rhoI: float = 0.0, **kwargs,
    ) -> StickModel:
        """A uniform beam from station 0 to ``length``: one bay of ``n_elements`` equal
        elements (attachments anywhere add nodes; the subdivision adapts around them)."""
        positive("length", length)
        integer("n_elements", n_elements, minimum=1)
        for name, v in (("EI", EI), ("KAG", KAG), ("rhoA", rhoA), ("rhoI", rhoI)):
            number(name, v)  # a scalar each (the bay checks follow in the constructor)
        kwargs.setdefault("elements_per_bay", int(n_elements))
        return cls(stations=np.array([0.0, float(length)]), EI=np.array([EI]),
                   KAG=np.array([KAG]), rhoA=np.array([rhoA]), rhoI=np.array([rhoI]), **kwargs)

    def clamp(self, x: float) -> StickModel:
        """Hold deflection and rotation at zero at station ``x``."""
        return replace(self, clamps=self.clamps + (Clamp(x),))

    def pin(self, x: float) -> StickModel:
        """Hold the deflection (not the rotation) at zero at station ``x``."""
        return replace(self, clamps=self.clamps + (Clamp(x, rotation=False),))

    def add_mass(self, x: float, mass: float, inertia: float = 0.0, name: str = "") -> StickModel:
        """Point mass (kg) with pitch inertia about its own center (kg m^2) at ``x``."""
        return replace(self, masses=self.masses + (PointMass(x, mass, inertia, name),))

    def add_line_mass(self, x0: float, x1: float, mass_per_length: float,
                      rotary_per_length: float = 0.0, name: str = "") -> StickModel:
        """Mass per length (kg/m) and rotary inertia per length (kg m), uniform over the
        stations ``[x0, x1]``, added to the bays' ``rhoA`` and ``rhoI`` there."""
        line = LineMass(x0, x1, mass_per_length, rotary_per_length, name)
        return replace(self, line_masses=self.line_masses + (line,))

    def add_slosh(self, x: float, mass: float, stiffness: float, name: str = "") -> StickModel:
        """Slosh spring-mass (kg, N/m) attached at ``x``."""
        return replace(self, slosh=self.slosh + (SloshMass(x, mass, stiffness, name),))

    def add_spring(self, x: float, lateral: float = 0.0, rotational: float = 0.0) -> StickModel:
        """Springs to ground at ``x``: lateral (N/m) and/or rotational (N m/rad)."""
        return replace(self, springs=self.springs + (GroundSpring(x, lateral, rotational),))

    def add_joint(self, x: float, stiffness: float) -> StickModel:
        """Rotational spring joint (N m/rad) between the sections at ``x``."""
        return replace(self, joints=self.joints + (Joint(x, stiffness),))

    def refined(self, elements_per_bay: int) -> StickModel:
        """The same model with ``elements_per_bay`` elements in every bay."""
        return replace(self, elements_per_bay=elements_per_bay)

    def without_shear(self) -> StickModel:
        """Shear deformation off (``KAG = inf``)."""
        return replace(self, KAG=np.full_like(self.KAG, np.inf))

    def without_rotary_inertia(self) -> StickModel:
        """Rotary inertia off (``rhoI = 0``, and the line masses' rotary inertia per
        length with it; point masses keep theirs)."""
        lines = tuple(replace(m, rotary_per_length=0.0) for m in self.line_masses)
        return replace(self, rhoI=np.zeros_like(self.rhoI), line_masses=lines)

    def free(self) -> StickModel:
        """The same vehicle with every support (clamps, springs to ground) removed (the
        same instance on every call, so that its solutions are kept too)."""
        if not (self.clamps or self.springs):
            return self
        return self.memoized(("free",), lambda: replace(self, clamps=(), springs=()))

    def attachments(self) -> tuple:
        """The items at one station each (line masses, which span two, are apart)."""
        return self.masses + self.slosh + self.springs + self.joints + self.clamps

    def node_stations(self) -> tuple[float, ...]:
        """Stations where the mesh needs a node: attachments and line-mass ends."""
        ends = [x for m in self.line_masses for x in (m.x0, m.x1)]
        return tuple(float(a.x) for a in self.attachments()) + tuple(ends)

    def _check_on_beam(self, a) -> None:
        check_station(self, f"{type(a).__name__} x", a.x)

    def _check_line(self, line: LineMass) -> None:
        label = line.name or "line mass"
        check_station(self, f"LineMass x0 ({label})", line.x0)
        check_station(self, f"LineMass x1 ({label})", line.x1)
        # Ends closer than the mesh's merge tolerance would share one node: the line
        # would cover no element and its mass would be lost.
        if line.length <= MERGE_TOL * self.length:
            raise InputError(f"LineMass x1 ({label})", line.x1,
                             f"must lie more than {MERGE_TOL:g} of the beam length "
                             f"aft of x0 = {line.x0}")

    # --- analyses ----------------------------------------------------------------

    @property
    def length(self) -> float:
        return float(self.stations[-1] - self.stations[0])

    def modes(
        self, n: int = 10, axial_acceleration: float = 0.0,
        thrust_station: float | None = None, stations=(), kinds=None,
    ) -> Modes:
        """The rigid-body modes (first, not counted) and the lowest ``n`` elastic modes
        (of ``kinds``: ``("bending",)`` skips the slosh modes). See
        :func:`beams.modes.solve_modes`."""
        from beams.modes import (  # noqa: PLC0415 - it imports this module
            check_mode_count,
            elastic_kinds,
            solve_modes,
        )

        check_mode_count(n)  # before the memo: 6.0 == 6 as a key
        wanted = elastic_kinds(kinds)
        key = ("modes", n, axial_acceleration, thrust_station, station_key(stations), wanted)
        return self.memoized(key, lambda: solve_modes(self, n, axial_acceleration,
                                                      thrust_station, stations, wanted))

    @property
    def n_rigid(self) -> int:
        """Rigid-body modes its supports leave (two free-free, none clamped): the modes
        :meth:`modes` adds before the ``n`` elastic ones."""
        from beams.assembly import assemble_model  # noqa: PLC0415 - it imports this module
        from fem.supports import surviving_rigid_modes  # noqa: PLC0415 - with it

        asm = assemble_model(self, ())
        return int(surviving_rigid_modes(asm.rigid_body, asm.supports).shape[1])

    def mass_properties(self) -> MassProperties:
        """Total mass, CG station and pitch inertia about the CG."""
        from beams.properties import mass_properties  # noqa: PLC0415 - it imports this module

        return self.memoized(("mass_properties",), lambda: mass_properties(self))

    def static(self, forces=(), moments=(), distributed=None, axial_acceleration: float = 0.0,
               thrust_station: float | None = None, stations=()) -> StaticResponse:
        """Static response to lateral loads. See :func:`beams.static.solve_static`."""
        from beams.static import solve_static  # noqa: PLC0415 - it imports this module

        return solve_static(self, forces, moments, distributed, axial_acceleration,
                            thrust_station, stations)


#: Solutions kept per model (:meth:`StickModel.memoized`): a campaign case asks for a
#: handful (modes on one or two meshes, their matrices); the bound caps the memory of a
#: script that sweeps mode counts or meshes on one model.
MEMO_SIZE = 32


def check_station(model: StickModel, field_name: str, x: float) -> float:
    """Validate that ``x`` lies on the beam; return it as float."""
    v = finite(field_name, x)
    if not (model.stations[0] <= v <= model.stations[-1]):
        raise InputError(field_name, x, f"must lie on the beam, within "
                                        f"[{model.stations[0]}, {model.stations[-1]}]")
    return v

r"""Values anywhere: deflection, rotation, slope, moment and shear of modes and static
responses at any station, from the element that holds it; sensor tables.

Fields inside an element
    Deflection ``u``, section rotation ``psi`` and axis slope ``du/dx`` at a station come
    from the nodal DOFs of the element holding it through the element's own shape
    functions (:func:`beams.element.shape_functions`: the interdependent Timoshenko
    interpolation, cubic ``u`` and quadratic ``psi`` with the element's shear parameter
    ``Phi = 12 EI / (KAG L^2)``, the Hermite cubic when shear is off), not a straight
    line between nodes, which puts a kink at every node and misses the curvature (on a
    16-element free-free beam a straight line puts the rotation between nodes off by
    0.5-2.1 % of its largest value in the first two bending modes, the element's
    interpolation by 0.02-0.08 %). ``psi`` is the rotation of the cross-section, what a
    gyro bolted to it senses; ``du/dx`` differs from it by the shear strain.
Section loads inside an element
    From equilibrium of the part of the element forward of the station, not from
    differentiated shapes (as the element-end values are; DESIGN.md, modal internal
    loads). The recovered end loads of an element are its end forces
    ``f = (k + k_G) d + m a - f_q`` (elastic and geometric stiffness, consistent mass,
    consistent distributed load). Inside, the elastic stiffness alone would give
    constant shear and linear moment (``M = EI psi'``, ``V = KAG gamma`` of the
    element's fields), which misses the inertia, axial-load and distributed loading
    between the ends and does not meet the end values. Here the piece ``[x_1, x]`` is
    balanced, in the virtual work of its two rigid motions (translation; rotation about
    ``x``), against the node's end force at ``x_1`` and the loading of the element's
    own fields over the piece:

    .. math::  V(x) = V_1 + \int_{x_1}^{x} (\rho A \ddot u - q)\, ds, \qquad
               M(x) = M_1 - V_1 (x - x_1) + \int_{x_1}^{x} \big[(\rho A \ddot u - q)
               (s - x) + \rho I \ddot\psi - P u'\big]\, ds,

    signs as in :mod:`beams.conventions` (``dM/dx = -V`` plus the rotary-inertia couple
    and the moment of the axial load on the deflected axis). At ``x = x_2`` this *is*
    the element's aft-end value: both rigid motions are interpolated exactly, so the
    element's end forces balance the same integrals over the whole element. The
    integrals are those of the element matrices on the sub-element ``[x_1, x]``
    (:func:`beams.element.mass`, :func:`~beams.element.geometric_stiffness`,
    :func:`~beams.element.consistent_load`, exact 4-point Gauss): the element's fields
    restricted to ``[x_1, x]`` are the sub-element's own (the constant shear strain
    ``gamma = -EI u''' / KAG`` does not depend on the length), with ``Phi`` scaled by
    ``(L / l)^2``.

    The nodal accelerations ``a`` come from the element's own balance,
    ``m a = f + f_q - (k + k_G) d``: for an elastic mode that is ``-omega^2`` times the
    shape (checked by the tests), for the rigid pair under a follower thrust the
    coupled acceleration (rotation driving translation) that the modes do not store.
    For a static response ``a`` is the stored inertia-relief field and the linear load
    per length inside each element is solved from the same balance (2 unknowns, 4
    equations): a misfit means the model or the axial condition passed is not the one
    the response was solved with, and is refused.

Measured convergence (tests/test_values_anywhere.py; fitted log-log slopes over 4-32
elements, 40 stations off every node, bending modes 1-2)
    Uniform free-free Euler-Bernoulli beam against the closed form: deflection 3.9,
    rotation 2.9 (the slope of a cubic), moment 3.8-3.9 and shear 3.7-3.9: the nodal
    values' own rate (3.4-3.9), except the rotation, one order lower inside an element.
    Straight lines converge at 2. A Timoshenko beam (``Phi = 0.3`` at 8 elements, rotary
    inertia) against 512 elements: 2.3-2.8, within 4 times the nodal values' error on
    every mesh; the interdependent element itself converges at ``O(L^2)`` there
    (frequency error ratios 7.5, 5.5, 4.4, 4.1 per halving): ``Phi ~ 1/L^2`` grows as the
    elements shrink, and the element tends to one with a linear rotation. The default
    vehicle in flight against a mesh refined 8 times: inside elements no further off
    than at the nodes. Static responses: moment and shear exact for loads linear per
    element; deflection and rotation exact at the nodes and, with no load inside the
    element and no axial load, inside too (the shape functions are the unloaded
    element's exact solution); under a distributed load the rotation converges at 3,
    the deflection at 4 without shear deformation and at 2 with it (the element's shear
    strain is constant, the true one varies with the shear).

Stations
    A station within the mesh's merge tolerance (:data:`beams.mesh.MERGE_TOL` of the
    length) of a node is that node, and ``side`` picks the section just ``"aft"`` of it
    (the element starting there) or just ``"fwd"`` (the element ending there): rotation
    jumps at a joint, shear at a point mass, a spring or a point force. Stations off the
    beam are refused (:class:`~fem.errors.InputError` naming ``stations[i]``).

Why a model argument
    :class:`~beams.modes.Modes` and :class:`~beams.static.StaticResponse` carry the
    nodal DOFs and the element-end loads but no section properties, so ``Phi``, ``rhoA``,
    ``rhoI`` and the compression ``P`` come from the model they were solved on, as
    :meth:`Modes.cross_orthogonality` takes it. It is checked against them (mesh, DOFs
    and, for modes, generalized masses; :func:`beams.correlation.check_model`), so a
    wrong model is an error, not wrong numbers. Interpolating without it (``Phi = 0``)
    would be the element's own only with shear off.

Units: consistent units (those of the model); rotations in rad.

Example
-------
A free-free beam, 8 elements; a gyro at 3.3 m and an accelerometer at 0.7 m, between
nodes:

>>> from beams import StickModel, sensor_table
>>> model = StickModel.uniform(10.0, 8, EI=2.0e9, KAG=5.0e9, rhoA=100.0, rhoI=1.0)
>>> modes = model.modes(2)               # 2 elastic modes and the rigid pair
>>> v = modes.at([3.3, 0.7], model)
>>> v.moment.shape                       # (stations, modes)
(2, 4)
>>> table = sensor_table(modes, model, [3.3, 0.7], ["gyro", "acc_fwd"])
>>> table
SensorTable(2 sensors: gyro at 3.3, acc_fwd at 0.7; 4 modes, mass-normalized)
>>> round(float(table.rotation[0, 2] / modes.at([3.3], model).rotation[0, 2]), 12)
1.0
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, get_args

import numpy as np

from beams import element
from beams.assembly import Assembled, assemble_model
from beams.axial import axial_condition
from beams.conventions import MOMENT_CONVENTION, SHEAR_CONVENTION
from beams.correlation import check_model
from beams.mesh import MERGE_TOL
from beams.model import StickModel
from fem import surviving_rigid_modes
from fem.checks import finite
from fem.compare import dataclass_eq, read_only
from fem.errors import InputError
from fem.export import to_frame, write_table_csv

if TYPE_CHECKING:
    from beams.modes import Modes
    from beams.static import StaticResponse

__all__ = ["DEFAULT_QUANTITIES", "QUANTITIES", "SensorRow", "SensorTable", "StationValues",
           "locate", "modes_at", "section_loads_inside", "sensor_table", "shape_rows",
           "static_at"]

Quantity = Literal["deflection", "rotation", "slope", "moment", "shear"]
QUANTITIES: tuple[str, ...] = get_args(Quantity)
#: What :meth:`Modes.at` and :meth:`StaticResponse.at` compute unless told.
DEFAULT_QUANTITIES: tuple[str, ...] = ("deflection", "rotation", "moment", "shear")

#: Misfit, relative to the largest modal acceleration, above which a model is refused
#: for modes (:func:`_check_elastic_accelerations`).
_BALANCE_TOLERANCE = 1e-6

#: Misfit, relative to the size of the element forces' terms, above which the linear
#: load per length of a static response is refused. Measured: round-off 1e-17 and below
#: (the default vehicle on the launcher and in flight, beams of 8-512 elements); an
#: axial acceleration 1 % off 4e-11 to 2e-10 on the default vehicle; a forgotten axial
#: load of 1 % of the buckling load 3e-6 on 8 elements, 2e-11 on 512.
_LOAD_FIT_TOLERANCE = 1e-12


@dataclass(frozen=True)
class StationValues:
    """Fields and section loads at stations, from the elements holding them.

    Attributes
    ----------
    station : (k,) the stations asked for.
    element : (k,) index of the element used; xi : (k,) the position in it, 0 at its
        forward end, 1 at its aft end.
    deflection, rotation, slope : ``u``, the section rotation ``psi`` (what a gyro
        senses) and the axis slope ``du/dx``; moment, shear : section loads (sign
        convention in :data:`moment_convention` / :data:`shear_convention`). Each
        (k, n_modes) for modes, (k,) for a static response; None where not asked for.
    quantities : the names computed.
    """

    station: np.ndarray
    element: np.ndarray
    xi: np.ndarray
    deflection: np.ndarray | None
    rotation: np.ndarray | None
    slope: np.ndarray | None
    moment: np.ndarray | None
    shear: np.ndarray | None
    quantities: tuple[str, ...]

    moment_convention = MOMENT_CONVENTION
    shear_convention = SHEAR_CONVENTION

    def __post_init__(self) -> None:
        read_only(self)

    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        some = next(getattr(self, q) for q in self.quantities)
        per = f" x {some.shape[1]} modes" if some.ndim == 2 else ""
        return (f"StationValues({self.station.size} stations{per}: "
                f"{', '.join(self.quantities)})")


@dataclass(frozen=True)
class SensorRow:
    """One mode at one sensor: the modal deflection (an accelerometer's) and section
    rotation (a gyro's) per unit modal coordinate."""

    mode: int
    frequency_hz: float
    kind: str
    sensor: str
    station: float
    deflection: float
    rotation: float


@dataclass(frozen=True)
class SensorTable:
    """Modal deflection and section rotation at named sensor stations.

    An accelerometer senses the lateral deflection ``u`` (its second derivative), a rate
    gyro the rotation ``psi`` of the cross-section it is mounted on (its derivative):
    with shear deformation that is not the axis slope ``du/dx``.

    Attributes
    ----------
    names : (n_sensors,) sensor names; station : (n_sensors,) their stations.
    frequency : (n_modes,) Hz; kind : the modes' kinds.
    deflection, rotation : (n_sensors, n_modes) per unit modal coordinate, in the
        modes' normalization (``normalization``).
    """

    names: tuple[str, ...]
    station: np.ndarray
    frequency: np.ndarray
    kind: tuple[str, ...]
    deflection: np.ndarray
    rotation: np.ndarray
    normalization: str

    def __post_init__(self) -> None:
        read_only(self)

    __eq__ = dataclass_eq
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __repr__(self) -> str:
        shown = ", ".join(f"{n} at {x:.4g}" for n, x in zip(self.names[:6], self.station))
        more = ", ..." if len(self.names) > 6 else ""
        return (f"SensorTable({len(self.names)} sensors: {shown}{more}; "
                f"{self.frequency.size} modes, {self.normalization}-normalized)")

    def rows(self) -> list[SensorRow]:
        """One row per mode and sensor, mode by mode."""
        return [SensorRow(mode=i + 1, frequency_hz=float(self.frequency[i]),
                          kind=self.kind[i], sensor=name, station=float(self.station[s]),
                          deflection=float(self.deflection[s, i]),
                          rotation=float(self.rotation[s, i]))
                for i in range(self.frequency.size) for s, name in enumerate(self.names)]

    def table(self) -> list[dict[str, Any]]:
        """:meth:`rows` as dicts (CSV, JSON)."""
        return [asdict(r) for r in self.rows()]

    def to_frame(self) -> Any:
        """:meth:`rows` as a ``pandas.DataFrame`` (pandas optional: :func:`fem.export.to_frame`)."""
        return to_frame(self.rows())

    def to_csv(self, path: str | Path) -> Path:
        """Write :meth:`table` to CSV."""
        return write_table_csv(path, self.table())


# --- public functions -------------------------------------------------------------------

def modes_at(modes: Modes, model: StickModel, stations,
             what: Sequence[str] | str = DEFAULT_QUANTITIES, side: str = "aft"
             ) -> StationValues:
    """Mode shapes and modal section loads at ``stations`` (module docstring: how).

    Parameters
    ----------
    modes : the modes; model : the :class:`StickModel` they were solved on (checked).
    stations : station or sequence of stations on the beam (need not be nodes).
    what : names among ``"deflection", "rotation", "slope", "moment", "shear"``.
    side : at a node, the section just ``"aft"`` or just ``"fwd"`` of it.

    Returns
    -------
    StationValues
        Arrays of shape (n_stations, n_modes).
    """
    what = _quantities(what)
    check_model(modes, model)
    asm = assemble_model(model, tuple(modes.x.tolist()))  # check_model's: memoized
    x, e, xi = locate(modes.x, stations, side)
    k_el, compression = _stiffness(model, asm, modes.axial_acceleration,
                                   modes.thrust_station, modes.n_rigid)
    d = modes.vectors[asm.mesh.element_dofs]                            # (n_el, 4, n)
    f = _end_forces(modes.moment, modes.shear)
    # inertia from the element's own balance, m a = f - (k + k_G) d (no applied load)
    a = np.linalg.solve(asm.m_element, f - k_el @ d)
    _check_elastic_accelerations(modes, d, a)
    q = np.zeros((e.size, 2, d.shape[2]))
    return _values(x, e, xi, what, asm, d[e], a[e], q, compression[e], modes.moment[e, 0],
                   modes.shear[e, 0])


def static_at(response: StaticResponse, model: StickModel, stations,
              what: Sequence[str] | str = DEFAULT_QUANTITIES, side: str = "aft",
              axial_acceleration: float = 0.0, thrust_station: float | None = None
              ) -> StationValues:
    """A static response's deflection and section loads at ``stations``.

    Parameters
    ----------
    response : the static response; model : the :class:`StickModel` it was solved on.
    stations, what, side : as in :func:`modes_at`.
    axial_acceleration, thrust_station : the axial condition it was solved with (a
        :class:`StaticResponse` does not record it): checked, with the model, against
        the response's element forces.

    Returns
    -------
    StationValues
        Arrays of shape (n_stations,).
    """
    what = _quantities(what)
    asm = _static_model(response, model)
    x, e, xi = locate(response.x, stations, side)
    a = finite("axial_acceleration", axial_acceleration)
    if a != 0.0 and thrust_station is not None:
        _check_node(asm, "thrust_station", thrust_station)
    rigid = surviving_rigid_modes(asm.rigid_body, asm.supports)
    k_el, compression = _stiffness(model, asm, a, thrust_station, rigid.shape[1])
    mesh = asm.mesh
    n_el = mesh.length.size
    d_all = response.vector[mesh.element_dofs][:, :, None]              # (n_el, 4, 1)
    lateral, pitch = response.lateral_acceleration, response.pitch_acceleration
    nodes = np.arange(n_el)
    a_all = np.stack([lateral[nodes], np.full(n_el, pitch), lateral[nodes + 1],
                      np.full(n_el, pitch)], axis=1)[:, :, None]
    f_all = _end_forces(response.moment[:, :, None], response.shear[:, :, None])
    elastic = k_el @ d_all
    inertia = asm.m_element @ a_all
    scale = np.abs(k_el) @ np.abs(d_all) + np.abs(asm.m_element) @ np.abs(a_all) + np.abs(f_all)
    # f = (k + k_G) d + m a - f_q: the applied load's share of the balance
    q_all = _fit_linear_load(asm, elastic + inertia - f_all, scale)
    return _values(x, e, xi, what, asm, d_all[e], a_all[e], q_all[e], compression[e],
                   response.moment[e, 0][:, None], response.shear[e, 0][:, None], squeeze=True)


def sensor_table(modes: Modes, model: StickModel, stations, names: Sequence[str] = ()
                 ) -> SensorTable:
    """Modal deflection (accelerometers) and section rotation (gyros) at sensors.

    Parameters
    ----------
    modes, model : as in :func:`modes_at`.
    stations : (n_sensors,) sensor stations (need not be nodes; at a node, the section
        just aft of it).
    names : one distinct name per sensor (default ``"x=<station>"``).
    """
    v = modes_at(modes, model, stations, ("deflection", "rotation"))
    x = v.station
    labels = tuple(names) if len(names) else tuple(f"x={s:g}" for s in x)
    if len(labels) != x.size:
        raise InputError("names", names, f"needs one name per station ({x.size})")
    if len(set(labels)) != len(labels):
        raise InputError("names", names, "must be distinct")
    assert v.deflection is not None and v.rotation is not None  # asked for (for mypy)
    return SensorTable(names=labels, station=x, frequency=modes.frequency,
                       kind=modes.kind, deflection=v.deflection, rotation=v.rotation,
                       normalization=modes.normalization)


def locate(x: np.ndarray, stations, side: str = "aft"
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The stations (checked, as floats), the element holding each and its local
    coordinate ``xi`` in [0, 1] there, on the mesh with nodes ``x``. A station within
    :data:`~beams.mesh.MERGE_TOL` of the length of a node is that node (``xi`` exactly 0
    or 1), on the element just ``side`` of it."""
    if side not in ("aft", "fwd"):
        raise InputError("side", side, "must be 'aft' or 'fwd'")
    raw = np.atleast_1d(np.asarray(stations, dtype=object)).ravel()
    if raw.size == 0:
        raise InputError("stations", stations, "needs at least one station")
    s = np.array([finite(f"stations[{i}]", v) for i, v in enumerate(raw)])
    tol = MERGE_TOL * (x[-1] - x[0])
    off = (s < x[0] - tol) | (s > x[-1] + tol)
    if np.any(off):
        i = int(np.flatnonzero(off)[0])
        raise InputError(f"stations[{i}]", raw[i],
                         f"must lie on the beam, within [{x[0]:g}, {x[-1]:g}]")
    n_el = x.size - 1
    e = np.clip(np.searchsorted(x, s, side="right") - 1, 0, n_el - 1)
    xi = np.clip((s - x[e]) / (x[e + 1] - x[e]), 0.0, 1.0)
    node = np.argmin(np.abs(x[None, :] - s[:, None]), axis=1)
    at_node = np.abs(x[node] - s) <= tol
    if side == "aft":
        e_node = np.minimum(node, n_el - 1)
        xi_node = np.where(node < n_el, 0.0, 1.0)
    else:
        e_node = np.maximum(node - 1, 0)
        xi_node = np.where(node > 0, 1.0, 0.0)
    return s, np.where(at_node, e_node, e), np.where(at_node, xi_node, xi)


# --- the element ---------------------------------------------------------------------

def shape_rows(phi: np.ndarray, L: np.ndarray, xi: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows ``Nu, Npsi, Nu_x`` (each (k, 4)) of :func:`beams.element.shape_functions`
    of element ``j`` (``phi[j]``, ``L[j]``) at its own point ``xi[j]``.

    The shape functions are polynomials of degree 3 at most in ``xi`` (``u`` cubic,
    ``psi`` and ``du/dx`` quadratic), so their values at four points fix them: they are
    evaluated there, for all elements at once, and carried to each ``xi[j]`` by the
    cubic Lagrange basis (exact; at ``xi`` = 0 or 1 the nodal rows themselves).
    """
    nodes = np.linspace(0.0, 1.0, 4)
    rows = element.shape_functions(phi, L, nodes)                      # 3 x (k, 4, 4)
    w = np.ones((xi.size, 4))
    for a in range(4):
        for b in range(4):
            if a != b:
                w[:, a] *= (xi - nodes[b]) / (nodes[a] - nodes[b])
    Nu, Npsi, Nu_x = (np.einsum("ka,kad->kd", w, r) for r in rows)
    return Nu, Npsi, Nu_x


def section_loads_inside(
    phi: np.ndarray, L: np.ndarray, rhoA: np.ndarray, rhoI: np.ndarray, xi: np.ndarray,
    d: np.ndarray, a: np.ndarray, q: np.ndarray, compression: np.ndarray,
    moment_1: np.ndarray, shear_1: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Moment and shear at ``xi`` of each element from the balance of ``[x_1, x]``.

    Parameters (one row per station; ``n`` columns for modes)
    ----------
    phi, L, rhoA, rhoI, xi : (k,) the element's shear parameter, length, mass and rotary
        inertia per length, and the station's local coordinate.
    d, a : (k, 4, n) nodal DOFs and accelerations of the element.
    q : (k, 2, n) applied load per length at the element's ends (linear between).
    compression : (k, 2) axial compression ``P`` at the element's ends.
    moment_1, shear_1 : (k, n) the section loads at its forward end.

    The piece's loading is that of the sub-element ``[x_1, x]`` (module docstring),
    ``g = m_s a_s + k_G,s d_s - f_q,s``; its rigid translation gives ``V = V_1 + t.g``,
    its rotation about ``x`` gives ``M = M_1 - l V_1 + r.g`` (``t = [1, 0, 1, 0]``,
    ``r = [-l, 1, 0, 1]``). The elastic stiffness does no work on a rigid motion.
    """
    inside = xi > 0.0
    length = np.where(inside, xi * L, L)                 # any length where xi = 0: unused
    phi_s = phi / np.where(inside, xi, 1.0) ** 2          # 12 EI / (KAG l^2)
    Nu, Npsi, _ = shape_rows(phi, L, xi)
    d_s = _sub_dofs(d, Nu, Npsi)
    a_s = _sub_dofs(a, Nu, Npsi)
    P_x = compression[:, 0] + xi * (compression[:, 1] - compression[:, 0])
    q_x = q[:, 0] + xi[:, None] * (q[:, 1] - q[:, 0])
    ones, zeros = np.ones_like(L), np.zeros_like(L)
    load_1 = element.consistent_load(ones, zeros, length, phi_s)[:, :, None]
    load_2 = element.consistent_load(zeros, ones, length, phi_s)[:, :, None]
    g = (element.mass(rhoA, rhoI, length, phi_s) @ a_s
         + element.geometric_stiffness(compression[:, 0], P_x, length, phi_s) @ d_s
         - (load_1 * q[:, None, 0] + load_2 * q_x[:, None, :]))
    g = np.where(inside[:, None, None], g, 0.0)
    l_col = np.where(inside, length, 0.0)[:, None]
    shear = shear_1 + g[:, 0] + g[:, 2]
    moment = moment_1 - l_col * shear_1 - l_col * g[:, 0] + g[:, 1] + g[:, 3]
    return moment, shear


# --- helpers ----------------------------------------------------------------------------

def _values(station: np.ndarray, e: np.ndarray, xi: np.ndarray, what: tuple[str, ...],
            asm: Assembled, d: np.ndarray, a: np.ndarray, q: np.ndarray,
            compression: np.ndarray, moment_1: np.ndarray, shear_1: np.ndarray,
            squeeze: bool = False) -> StationValues:
    """Fields from the shape functions, section loads from the balance of the piece
    (rows per station: ``d, a`` (k, 4, n), ``q`` (k, 2, n), ``compression`` (k, 2),
    ``moment_1, shear_1`` (k, n)); ``squeeze`` drops the single column of a static
    response."""
    L, phi = asm.mesh.length[e], asm.phi[e]
    out: dict[str, np.ndarray | None] = dict.fromkeys(QUANTITIES)
    Nu, Npsi, Nu_x = shape_rows(phi, L, xi)
    fields = {"deflection": Nu, "rotation": Npsi, "slope": Nu_x}
    for name, rows in fields.items():
        if name in what:
            out[name] = np.einsum("kd,kdn->kn", rows, d)
    if "moment" in what or "shear" in what:
        moment, shear = section_loads_inside(phi, L, asm.rhoA[e], asm.rhoI[e], xi, d, a, q,
                                             compression, moment_1, shear_1)
        out["moment"] = moment if "moment" in what else None
        out["shear"] = shear if "shear" in what else None
    if squeeze:
        out = {k: None if v is None else v[:, 0] for k, v in out.items()}
    return StationValues(station=station, element=e, xi=xi, quantities=what, **out)


def _sub_dofs(d: np.ndarray, Nu: np.ndarray, Npsi: np.ndarray) -> np.ndarray:
    """DOFs ``[u_1, psi_1, u(x), psi(x)]`` of the sub-element ``[x_1, x]``."""
    return np.concatenate([d[:, :2], np.einsum("kd,kdn->kn", Nu, d)[:, None],
                           np.einsum("kd,kdn->kn", Npsi, d)[:, None]], axis=1)


def _end_forces(moment: np.ndarray, shear: np.ndarray) -> np.ndarray:
    """The element end forces ``[F1, C1, F2, C2]`` (k, 4, ...) back from the end loads
    (the inverse of :func:`beams.conventions.section_loads`)."""
    return np.stack([-shear[:, 0], -moment[:, 0], shear[:, 1], moment[:, 1]], axis=1)


def _stiffness(model: StickModel, asm: Assembled, a: float, thrust_station: float | None,
               n_rigid: int) -> tuple[np.ndarray, np.ndarray]:
    """Element stiffness (elastic plus geometric) and compression at element ends, as
    the solve had them."""
    if a == 0.0:
        return asm.k_element, np.zeros((asm.mesh.length.size, 2))
    axial = axial_condition(model, asm, a, thrust_station, n_rigid)
    return asm.k_element + axial.k_element, axial.compression


def _check_node(asm: Assembled, field: str, station: float) -> None:
    try:
        asm.mesh.node_at(finite(field, station))
    except KeyError:
        raise InputError(field, station, "is not a node of the response's mesh: not the "
                                         "station it was solved with") from None


def _static_model(response: StaticResponse, model: StickModel) -> Assembled:
    """The model assembled on the response's mesh; refused unless it meshes alike."""
    if not isinstance(model, StickModel):
        raise InputError("model", type(model).__name__, "must be a StickModel")
    asm = assemble_model(model, tuple(response.x.tolist()))
    if (asm.mesh.x.shape != response.x.shape or asm.n_dof != response.vector.size
            or not np.allclose(asm.mesh.x, response.x, rtol=0.0,
                               atol=MERGE_TOL * model.length)):
        raise InputError("model", model, f"meshes to {asm.mesh.x.size} nodes and "
                                         f"{asm.n_dof} DOFs, the response has "
                                         f"{response.x.size} and {response.vector.size}: "
                                         "not its model")
    return asm


def _fit_linear_load(asm: Assembled, f_q: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """End values (n_el, 2, 1) of the linear load per length whose consistent loads are
    ``f_q`` (n_el, 4, 1), least squares on forces and couples per length (``C / L``)."""
    L, phi = asm.mesh.length, asm.phi
    ones, zeros = np.ones_like(L), np.zeros_like(L)
    unit = np.array([1.0, 0.0, 1.0, 0.0])[None, :] + np.array([0.0, 1, 0, 1])[None, :] / L[:, None]
    B = np.stack([element.consistent_load(ones, zeros, L, phi),
                  element.consistent_load(zeros, ones, L, phi)], axis=2) * unit[:, :, None]
    rhs = f_q[:, :, 0] * unit
    # The right side carries a trailing axis: numpy >= 2 reads a 2-D ``b`` as matrices.
    q = np.linalg.solve(np.einsum("eia,eib->eab", B, B),
                        np.einsum("eia,ei->ea", B, rhs)[:, :, None])[:, :, 0]
    misfit = np.abs(np.einsum("eia,ea->ei", B, q) - rhs).max()
    size = float((scale[:, :, 0] * unit).max())
    if misfit > _LOAD_FIT_TOLERANCE * size:
        raise InputError("model / axial_acceleration", f"misfit {misfit / size:.2g}",
                         "the response's element forces are not balanced by this model "
                         "and axial condition with a linear load per element: pass the "
                         "model and axial_acceleration / thrust_station it was solved with")
    return q[:, :, None]


def _check_elastic_accelerations(modes: Modes, d: np.ndarray, a: np.ndarray) -> None:
    """Refuse a model whose element matrices do not give the modes' element forces: the
    accelerations they balance must be ``-omega^2`` times each elastic mode's shape
    (round-off is below 1e-10 of it even on 2000 elements; 10 % more EI gives 50 and
    more)."""
    r = modes.n_rigid
    expected = -modes.eigenvalue[r:] * d[:, :, r:]
    size = np.abs(expected).max(axis=(0, 1))
    misfit = np.abs(a[:, :, r:] - expected).max(axis=(0, 1))
    bad = np.flatnonzero(misfit > _BALANCE_TOLERANCE * size)
    if bad.size:
        i = int(bad[0])
        raise InputError("model", f"misfit {misfit[i] / size[i]:.2g} in mode {r + i + 1}",
                         "its element stiffness and mass do not balance the modes' element "
                         "forces: pass the model (and so the axial condition) they were "
                         "solved on")


def _quantities(what: Sequence[str] | str) -> tuple[str, ...]:
    names = (what,) if isinstance(what, str) else tuple(what)
    if not names:
        raise InputError("what", what, f"needs at least one of {QUANTITIES}")
    for w in names:
        if w not in QUANTITIES:
            raise InputError("what", w, f"must be one of {QUANTITIES}")
    return names

r"""Response of a supported vehicle to lateral ground shock: shock-spectrum bounds from
the modes (seed 001 sec. 5.4) and the exact modal time history to judge them.

Equations
---------
A vehicle on its launcher (springs to ground, no rigid-body mode) whose ground moves
laterally by ``z(t)``: with the displacement relative to the ground
``u = x - r z`` (``r`` the rigid lateral translation of every DOF, slosh masses
included), the ground springs see ``u`` and the beam and axial stiffnesses do not see
``r z`` (``K_beam r = 0``, ``K_axial r = 0``: no strain, no slope), so

.. math::  M u'' + C u' + K u = -M r z''.

With mass-normalized modes ``u = sum_n phi_n q_n`` and modal damping ``zeta_n``
(seed eq. 65; its distribution factor ``gamma_n = int rho phi_n / int rho phi_n^2`` is,
for mass-normalized modes, the participation factor ``Gamma_n = phi_n^T M r``):

.. math::  q_n'' + 2 \zeta_n w_n q_n' + w_n^2 q_n = -\Gamma_n z''(t),

so ``q_n = Gamma_n Q_n`` with ``Q_n`` the relative displacement of the shock-spectrum
oscillator at ``f_n`` (seed eq. 66), and ``|q_n| <= |Gamma_n| SD(f_n)``, ``SD`` the
relative-displacement spectrum (:func:`loads.response.shock_spectra.srs`).

Peaks and their combinations
----------------------------
A response ``R(x, t) = sum_n r_n(x) q_n(t)`` (deflection: ``r_n = phi_n(x)``; bending
moment: ``r_n = m_n(x)``, the modal moment of :class:`beams.modes.Modes`) has modal
peaks ``R_n = Gamma_n SD(f_n) r_n(x)`` and

- ``abs``: ``sum |R_n|``, seed eq. 66's upper bound (never below the exact peak);
- ``srss``: ``sqrt(sum R_n^2)``;
- ``nrl``: ``max |R_n| + sqrt(sum R_n^2 - max R_n^2)`` (US Naval Research Laboratory);
- ``cqc``: ``sqrt(sum_ij R_i rho_ij R_j)``, with the equal-damping correlation
  ``rho_ij = 8 zeta^2 (1 + r) r^{3/2} / ((1 - r^2)^2 + 4 zeta^2 r (1 + r)^2)``,
  ``r = w_j / w_i`` (Der Kiureghian 1981; REFERENCES.md).

Only ``abs`` is a bound; the others estimate the peak and may fall below it.

Modal moments
-------------
``m_n`` are recovered from element forces ``(k_e - w_n^2 m_e) phi_n``, and the moment
history is the mode-displacement sum ``M(x, t) = sum m_n(x) q_n(t)``. Is that the moment
of the base-excited structure? Its element end forces are ``k_e u + m_e (u'' + r z'')``
(absolute acceleration in the inertia). With ``q_n'' = -Gamma_n z'' - 2 zeta_n w_n q_n'
- w_n^2 q_n`` they equal ``sum m_n q_n + m_e (r - sum Gamma_n phi_n) z''
- m_e sum 2 zeta_n w_n phi_n q_n'``: the first remainder is the element's share of the
rigid inertia the kept modes miss (zero for a complete set), the second the element's
own inertia under the modal damping forces; both are loads on one element, whose
moments vanish like its length squared. The tests confirm it against a direct Newmark
integration of the full model: the two agree to ~3e-5 along the vehicle (12 modes,
default pulse), whereas the stiffness-only recovery ``k_e u`` differs by ~5e-4 where the
moment is large and fails near the free nose.

Damping: ``zeta = 0.02`` for every mode by default (:data:`DEFAULT_ZETA`), a typical
value for a launch vehicle on its stand (structural damping of welded/bolted
structure, 1-3 % of critical; the seed's eq. 65 leaves ``zeta_n`` free).

Units: the vehicle's (consistent); ground acceleration in its length/s^2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from beams.assembly import assemble_model
from beams.model import StickModel
from beams.modes import Modes
from fem import participation, solve_modal
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from loads.environment.ground_shock import GroundRecord
from loads.options import ShockOptions
from loads.response import shock_spectra as shock

DEFAULT_ZETA = ShockOptions().zeta  # the one default: loads.options
METHODS = ("abs", "srss", "nrl", "cqc")


@dataclass(frozen=True)
class Combination:
    """One response combined from modal peaks by each method (same shape each).

    Attributes
    ----------
    abs, srss, nrl, cqc : ndarray
        See the module docstring; all >= 0, in the response's units.
    """

    abs: np.ndarray
    srss: np.ndarray
    nrl: np.ndarray
    cqc: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def method(self, name: str) -> np.ndarray:
        if name not in METHODS:
            raise InputError("method", name, f"must be one of {METHODS}")
        return getattr(self, name)


@dataclass(frozen=True)
class ShockBounds:
    """Shock-spectrum estimates of the peak response of a supported vehicle.

    Attributes
    ----------
    frequency : (n,) modal frequencies (Hz); zeta : (n,) modal damping ratios.
    gamma : (n,) participation factors ``Gamma_n = phi_n^T M r`` (mass^0.5 for
        mass-normalized modes), sign as the modes.
    displacement_spectrum : (n,) ``SD(f_n)``, relative-displacement spectrum (length).
    x : (n_nodes,) node stations; element_x : (n_elements, 2) element-end stations.
    modal_deflection : (n_nodes, n) signed modal peaks ``Gamma_n SD_n phi_n(x)``.
    modal_moment : (n_elements, 2, n) signed modal peaks ``Gamma_n SD_n m_n(x)`` (the
        convention of :data:`beams.conventions.MOMENT_CONVENTION`).
    deflection, moment : :class:`Combination` of the two, per node / element end.
    """

    frequency: np.ndarray
    zeta: np.ndarray
    gamma: np.ndarray
    displacement_spectrum: np.ndarray
    x: np.ndarray
    element_x: np.ndarray
    modal_deflection: np.ndarray
    modal_moment: np.ndarray
    deflection: Combination
    moment: Combination

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class ExactPeaks:
    """Peak magnitudes of the modal time history (same modes, same input).

    Attributes
    ----------
    deflection : (n_nodes,) max over time of ``|u(x, t)|`` relative to the ground.
    moment : (n_elements, 2) max over time of ``|M(x, t)|`` at each element end.
    time_of_moment : (n_elements, 2) when it occurs (s).
    sample_rate : Hz of the (linearly interpolated) record the peaks were sampled at.
    """

    deflection: np.ndarray
    moment: np.ndarray
    time_of_moment: np.ndarray
    sample_rate: float

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def base_participation(model: StickModel, modes: Modes,
                       stations: tuple[float, ...] = ()) -> np.ndarray:
    """Participation factors ``Gamma_n = phi_n^T M r`` for a lateral ground translation.

    Parameters
    ----------
    model : the supported stick model the modes were solved for.
    modes : its mass-normalized modes (no rigid-body mode: the vehicle must be held).
    stations : the extra mesh stations the modes were solved with (for
        :meth:`loads.vehicle.Configuration.modes`: ``(thrust_station,)``).

    Raises
    ------
    ModelError
        The model is free (a ground shock needs a support), or the mass matrix is not on
        the modes' mesh.
    """
    if modes.n_rigid:
        raise ModelError(f"the model has {modes.n_rigid} rigid-body mode(s): a ground "
                         "shock needs a vehicle held by its launcher")
    if modes.normalization != "mass":
        raise InputError("modes.normalization", modes.normalization, "must be 'mass'")
    asm = assemble_model(model, tuple(stations))
    if asm.mesh.x.shape != modes.x.shape or not np.allclose(asm.mesh.x, modes.x,
                                                            rtol=0, atol=1e-9):
        raise ModelError("the assembled mesh differs from the modes' mesh: pass the "
                         "stations the modes were solved with")
    r = asm.rigid_body[:, [0]]
    return participation(modes.vectors, asm.mass, r, left_vectors=modes.left_vectors)[:, 0]


def combine(peaks: np.ndarray, omega: np.ndarray, zeta: np.ndarray) -> Combination:
    """Combine signed modal peaks ``peaks[..., n]`` by ABS, SRSS, NRL and CQC."""
    R = np.asarray(peaks, float)
    mag = np.abs(R)
    square = np.sum(R**2, axis=-1)
    largest = mag.max(axis=-1)
    rho = cqc_correlation(omega, zeta)
    cqc = np.einsum("...i,ij,...j->...", R, rho, R)
    return Combination(
        abs=mag.sum(axis=-1),
        srss=np.sqrt(square),
        nrl=largest + np.sqrt(np.maximum(square - largest**2, 0.0)),
        cqc=np.sqrt(np.maximum(cqc, 0.0)),  # rho is positive definite: >= 0 up to round-off
    )


def cqc_correlation(omega: np.ndarray, zeta: np.ndarray) -> np.ndarray:
    """CQC correlation ``rho_ij`` (Der Kiureghian's general-damping form, which is the
    equal-damping formula of the module docstring when ``zeta_i = zeta_j``)."""
    w = np.asarray(omega, float)
    z = np.broadcast_to(np.asarray(zeta, float), w.shape)
    zi, zj = z[:, None], z[None, :]
    r = w[None, :] / w[:, None]
    num = 8 * np.sqrt(zi * zj) * (zi + r * zj) * r**1.5
    den = (1 - r**2) ** 2 + 4 * zi * zj * r * (1 + r**2) + 4 * (zi**2 + zj**2) * r**2
    return num / den


def shock_bounds(modes: Modes, gamma: np.ndarray, record: Any, sample_rate: float,
                 zeta: float = DEFAULT_ZETA) -> ShockBounds:
    """Shock-spectrum peak estimates for the ground acceleration ``record`` (m/s^2 at
    ``sample_rate`` Hz, linear between samples; the vehicle at rest at the start)."""
    z = _zeta(zeta)
    g = np.asarray(gamma, float)
    if g.shape != (modes.n,):
        raise InputError("gamma", g.shape, f"must have shape ({modes.n},)")
    sd = shock.srs(record, sample_rate, modes.frequency, zeta=z,
                   kind="relative_displacement").maximax
    scale = g * sd
    zetas = np.full(modes.n, z)
    mod_u = modes.deflection * scale
    mod_m = modes.moment * scale
    return ShockBounds(
        frequency=modes.frequency, zeta=zetas, gamma=g, displacement_spectrum=sd,
        x=modes.x, element_x=modes.element_x, modal_deflection=mod_u, modal_moment=mod_m,
        deflection=combine(mod_u, modes.omega, zetas),
        moment=combine(mod_m, modes.omega, zetas),
    )


def exact_peaks(modes: Modes, gamma: np.ndarray, record: Any, sample_rate: float,
                zeta: float = DEFAULT_ZETA, points_per_period: int = 100,
                ring_down: float = 0.0) -> ExactPeaks:
    """Peaks of the exact modal time history ``sum r_n q_n(t)``.

    The record is resampled linearly (the same piecewise-linear input the spectra
    assume) to ``points_per_period`` samples per period of the highest mode, so that
    sampling misses a crest by at most ``1 - cos(pi / points_per_period)`` (5e-4 at
    100), and ``ring_down`` s of zero input are appended for the free vibration after
    the record. :func:`fem.solve_modal` is exact for the piecewise-linear input.
    """
    a = np.asarray(record, float)
    z = _zeta(zeta)
    if a.ndim != 1 or a.size < 2 or not np.all(np.isfinite(a)):
        raise InputError("record", a.shape, "must be a finite 1-D record of >= 2 samples")
    if not (isinstance(points_per_period, (int, np.integer)) and points_per_period >= 8):
        raise InputError("points_per_period", points_per_period, "must be an integer >= 8")
    if not (np.isfinite(ring_down) and ring_down >= 0):
        raise InputError("ring_down", ring_down, "must be >= 0 s")
    rate = float(sample_rate)
    fine_rate = history_rate(modes, rate, points_per_period)
    t_end = (a.size - 1) / rate
    n_fine = int(round((t_end + ring_down) * fine_rate)) + 1
    t = np.arange(n_fine) / fine_rate
    a_fine = np.interp(t, np.arange(a.size) / rate, a, right=0.0)
    g = np.asarray(gamma, float)
    res = solve_modal(modes.omega, np.full(modes.n, z), -g[:, None] * a_fine[None, :],
                      1.0 / fine_rate)
    q = res.q
    defl = _peak_abs(modes.deflection, q)[0]
    mom, when = _peak_abs(modes.moment.reshape(-1, modes.n), q)
    shape = modes.moment.shape[:2]
    return ExactPeaks(deflection=defl, moment=mom.reshape(shape),
                      time_of_moment=t[when].reshape(shape), sample_rate=fine_rate)


def history_rate(modes: Modes, sample_rate: float, points_per_period: int = 100) -> float:
    """Rate of the exact history (:func:`exact_peaks`): the record's, times the smallest
    integer that gives ``points_per_period`` samples per period of the highest mode."""
    up = max(1, int(np.ceil(points_per_period * modes.frequency.max() / sample_rate)))
    return float(sample_rate) * up


def first_ring_down(modes: Modes) -> float:
    """Ring-down after the record that :func:`conservatism` tries first (s): 3 periods
    of the lowest mode (doubled there until the free vibration cannot beat the peak)."""
    return 3.0 / float(modes.frequency.min())


def _peak_abs(shapes: np.ndarray, q: np.ndarray, chunk: int = 8192):
    """Max over time of ``|shapes @ q|`` and its sample, in time chunks (bounded memory)."""
    best = np.full(shapes.shape[0], -1.0)
    when = np.zeros(shapes.shape[0], dtype=int)
    for start in range(0, q.shape[1], chunk):
        r = np.abs(shapes @ q[:, start:start + chunk])
        j = np.argmax(r, axis=1)
        v = r[np.arange(r.shape[0]), j]
        better = v > best
        best[better], when[better] = v[better], start + j[better]
    return best, when


def z_ring(zeta: float) -> float:
    """``zeta / sqrt(1 - zeta^2)``: a crest of a free vibration lies within half a damped
    period of the envelope's start, so it is at least ``e^{-pi z_ring}`` of it."""
    return zeta / np.sqrt(1.0 - zeta**2)


def _zeta(zeta: Any) -> float:
    z = float(zeta)
    if not np.isfinite(z) or not 0.0 < z < 1.0:
        raise InputError("zeta", zeta, "must be in (0, 1)")
    return z


# --- conservatism ---------------------------------------------------------------------


@dataclass(frozen=True)
class Conservatism:
    """Ratio estimate / exact peak for one record, every method.

    Attributes
    ----------
    record : the record's name; family : its family.
    moment_station : station of the largest exact moment.
    moment_ratio : ratio of each method at that station, by method in :data:`METHODS`.
    moment_ratio_range : (min, max) over element ends with at least a quarter of the
        largest exact moment (smaller ones are near moment nodes, where ratios blow up).
    nose_ratio : deflection ratio at the nose, by method.
    exact_moment, exact_nose : the exact peaks (moment, length).
    """

    record: str
    family: str
    moment_station: float
    moment_ratio: tuple[float, ...]
    moment_ratio_range: tuple[tuple[float, float], ...]
    nose_ratio: tuple[float, ...]
    exact_moment: float
    exact_nose: float

    def row(self) -> dict[str, Any]:
        out: dict[str, Any] = {"record": self.record, "family": self.family,
                               "moment_station": self.moment_station,
                               "exact_moment": self.exact_moment,
                               "exact_nose": self.exact_nose}
        for m, r, (lo, hi), rn in zip(METHODS, self.moment_ratio, self.moment_ratio_range,
                                      self.nose_ratio):
            out[f"moment_{m}"] = r
            out[f"moment_{m}_min"] = lo
            out[f"moment_{m}_max"] = hi
            out[f"nose_{m}"] = rn
        return out


def conservatism(modes: Modes, gamma: np.ndarray, rec: GroundRecord,
                 zeta: float = DEFAULT_ZETA) -> tuple[Conservatism, ShockBounds, ExactPeaks]:
    """Bounds and exact peaks for one record, and their ratios."""
    bounds = shock_bounds(modes, gamma, rec.acceleration, rec.sample_rate, zeta)
    # Ring down for 3 periods of the lowest mode, longer if needed: after the record
    # mode n's amplitude is at most its residual peak (<= SD_n) over e^{-zeta pi} (the
    # envelope a crest sits under), decaying like e^{-zeta w_n t}; the free vibration
    # can no longer beat the peak found once that sum is below it everywhere.
    ring = first_ring_down(modes)
    peaks = np.abs(bounds.modal_moment) * np.exp(np.pi * z_ring(zeta))
    while True:
        exact = exact_peaks(modes, gamma, rec.acceleration, rec.sample_rate, zeta,
                            ring_down=ring)
        tail = np.sum(peaks * np.exp(-zeta * modes.omega * ring), axis=-1)
        if np.all(tail < exact.moment + 1e-12 * exact.moment.max()) or ring > 1e3:
            break
        ring *= 2.0
    return ratios_to_exact(modes, rec, bounds, exact), bounds, exact


def ratios_to_exact(modes: Modes, rec: GroundRecord, bounds: ShockBounds,
                    exact: ExactPeaks) -> Conservatism:
    """The ratios estimate / exact peak of every method: at the section of the largest
    exact moment, their range over the sections carrying at least a quarter of it
    (smaller ones lie near moment nodes, where ratios blow up), and at the nose."""
    em = exact.moment
    i = np.unravel_index(np.argmax(em), em.shape)
    keep = em >= 0.25 * em[i]
    ratios, ranges, nose = [], [], []
    for m in METHODS:
        est = bounds.moment.method(m)
        ratios.append(float(est[i] / em[i]))
        rr = est[keep] / em[keep]
        ranges.append((float(rr.min()), float(rr.max())))
        nose.append(float(bounds.deflection.method(m)[0] / exact.deflection[0]))
    return Conservatism(rec.name, rec.family, float(modes.element_x[i]), tuple(ratios),
                        tuple(ranges), tuple(nose), float(em[i]), float(exact.deflection[0]))

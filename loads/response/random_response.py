r"""Random response of a modal model to a stationary random distributed load.

Theory (seed 001 eqs. 32-44, rewritten for mass-normalized modes)
-----------------------------------------------------------------
The load is ``f(x, t) = F(x) T(t)`` (eq. 34: a fixed shape times one random history, i.e.
*fully correlated* along the vehicle), or, more generally, a field with cross-spectral
density ``S_ff(x1, x2, omega) = F(x1) F(x2) rho(x1 - x2) P(omega)``, where ``P`` is the
one-sided PSD (rad/s) of the coefficient ``T`` and ``rho`` a spatial correlation
coefficient (1 for the seed's assumption). Each mode obeys ``q_n'' + 2 zeta_n w_n q_n' +
w_n^2 q_n = Q_n(t)`` with ``Q_n = y_n^T f`` (``y_n`` the left vector, the mode itself for a
symmetric model), so ``q_n(omega) = H_n(omega) Q_n(omega)`` with

.. math::  H_n(\omega) = \frac{1}{w_n^2 - \omega^2 + 2 i \zeta_n w_n \omega},

and the generalized forces have the constant cross-spectral matrix
``S_QQ(omega) = G P(omega)``, ``G_nm = int int F phi_n rho F phi_m dx1 dx2``
(``G = W W^T`` with ``W_n = int F phi_n dx`` when fully correlated). A response
``r = sum_n R_n q_n`` (deflection, or the modal bending moment / shear recovered from
element forces, seed eq. 44) then has the mean square

.. math::  \overline{r^2} = \sum_n \sum_m R_n R_m C_{nm}, \qquad
           C_{nm} = G_{nm} \int_0^\infty \mathrm{Re}\left[H_n \bar H_m\right] P \, d\omega,

which is seed eq. 40 (``cos(theta_n - theta_m) |H_n| |H_m| = Re(H_n conj(H_m))``) with the
cross-mode terms. Three methods:

``"full"``
    the double sum, integrated numerically on a resonance-clustered grid;
``"diagonal"``
    eq. 41: only ``n = m``, each ``int |H_n|^2 P d omega`` integrated numerically;
``"miles"``
    eq. 42: ``P`` frozen at ``w_n`` in each diagonal term,
    ``C_nn = G_nn pi P(w_n) / (4 zeta_n w_n^3)``, exact for white noise because
    ``int_0^inf |H_n|^2 d omega = pi / (4 zeta_n w_n^3)`` (any ``zeta_n > 0``).

The second spectral moments ``m_2 = int omega^2 S_r d omega`` are integrated alongside
(for Miles: ``w_n^2`` times each term) and give the mean zero-upcrossing rate
``nu = sqrt(m_2 / m_0) / (2 pi)`` used by the Rice/Davenport peak factors.

Frequency grid
--------------
The integrand of ``C_nm`` peaks at ``w_n`` and ``w_m`` with half-power half-width
``zeta w``. :func:`frequency_grid` puts breakpoints at ``w_n +- k zeta_n w_n`` for
``k = 0, 1/2, 1, 2, 4, ...`` (so the peak is covered by intervals half its half-power
width and the Lorentzian tails by octaves), at the input spectrum's features
(``center +- (0, 1/2, 1, 3/2, 2, 3, 4, 6) x half-width``), and on a background of
quarter-octaves, and integrates each interval with 8-point Gauss-Legendre (exact for
degree 15; the integrand is analytic with poles at distance ``~ zeta w`` from the real
axis, so intervals no wider than that distance converge geometrically). Above
``10 x`` the highest mode and the last feature the tail ``[w_u, inf)`` is mapped by
``omega = w_u / s`` onto ``s in (0, 1]`` and integrated with the same rule, exact for the
``omega^-4`` decay of ``|H|^2`` times a constant PSD.

Units: consistent (the model's); ``omega`` rad/s; mass-normalized modes (modal coordinate
in sqrt(mass) length), so ``G`` is in force^2 / mass per unit input PSD.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from beams import element
from beams.assembly import assemble_model
from beams.model import StickModel
from beams.modes import Modes
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError, ModelError
from loads.environment.spectra import InputPSD

METHODS = ("full", "diagonal", "miles")
#: Gauss-Legendre order per grid interval (see the module docstring).
GAUSS_ORDER = 8
#: Euler's constant in Davenport's expected-peak factor.
EULER_GAMMA = 0.5772156649015329


# --- frequency grid -----------------------------------------------------------------

def frequency_grid(omega_n: np.ndarray, zeta_n: np.ndarray,
                   features: tuple[tuple[float, float], ...] = (),
                   order: int = GAUSS_ORDER) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature nodes and weights on ``[0, inf)`` resolving every resonance and feature.

    Parameters
    ----------
    omega_n, zeta_n : (n,) natural frequencies (rad/s, > 0) and damping ratios (> 0).
    features : ``(center, half_width)`` pairs (rad/s) of the input spectrum.
    order : Gauss-Legendre points per interval.

    Returns
    -------
    omega, weight : (n_points,) nodes (rad/s) and weights: ``int_0^inf g d omega ~
        sum weight * g(omega)``.
    """
    w, z = _modal_arrays(omega_n, zeta_n)
    breaks = [np.array([0.0])]
    for wn, zn in zip(w, z):
        levels = 2.0 ** np.arange(-1, int(np.ceil(np.log2(1.0 / zn))) + 1)
        off = np.concatenate([[0.0], levels]) * zn * wn
        breaks.append(wn + np.concatenate([-off, off]))
    top = 10.0 * w.max()
    for c, h in features:
        if not (np.isfinite(c) and np.isfinite(h) and h > 0 and c >= 0):
            raise InputError("features", (c, h), "need finite center >= 0, half_width > 0")
        if c == 0.0:  # a low-pass corner: octaves around it
            breaks.append(h * 2.0 ** np.arange(-4, 9))
            top = max(top, 256.0 * h)
        else:
            k = np.array([0, 0.5, 1, 1.5, 2, 3, 4, 6])
            breaks.append(c + h * np.concatenate([-k, k]))
            top = max(top, 1.5 * (c + 6 * h))
    low = min(w.min() * (1 - min(0.5, z.min())) / 4, top / 1e6)
    breaks.append(low * 2.0 ** (np.arange(int(np.ceil(4 * np.log2(top / low))) + 1) / 4))
    b = np.concatenate(breaks)
    b = np.unique(np.clip(b[np.isfinite(b)], 0.0, top))
    b = b[np.concatenate([[True], np.diff(b) > 1e-12 * top])]
    if b[-1] < top:
        b = np.append(b, top)
    xg, wg = _gauss_legendre(order)
    mid, half = 0.5 * (b[1:] + b[:-1]), 0.5 * np.diff(b)
    nodes = (mid[:, None] + half[:, None] * xg).ravel()
    weights = (half[:, None] * wg).ravel()
    # tail [top, inf): omega = top / s, d omega = top / s^2 ds, s in (0, 1]
    s = 0.5 * (xg + 1.0)
    nodes = np.concatenate([nodes, top / s])
    weights = np.concatenate([weights, 0.5 * wg * top / s**2])
    return nodes, weights


# --- generalized forces -------------------------------------------------------------

@dataclass(frozen=True)
class ModalLoad:
    """Generalized-force cross-spectral matrix of a random distributed load, per unit
    input PSD: ``S_QQ(omega) = matrix * P(omega)``.

    Attributes
    ----------
    matrix : (n, n) ``G_nm`` (N^2/kg per unit coefficient^2 for mass-normalized modes).
    modal_force : (n,) ``W_n = y_n^T f`` of the fully correlated load (``G = W W^T`` then).
    correlation_length : ``lambda`` (m) of ``rho = exp(-|x1 - x2| / lambda)``; ``inf``
        for the fully correlated load of seed eq. 34.
    """

    matrix: np.ndarray
    modal_force: np.ndarray
    correlation_length: float

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def modal_load(modes: Modes, model: StickModel, stations: np.ndarray,
               per_length: np.ndarray, correlation_length: float | None = None,
               thrust_station: float | None = None) -> ModalLoad:
    """Project a random lateral load shape ``F(x)`` (N/m per unit coefficient) on modes.

    Parameters
    ----------
    modes : the modes (rigid-body modes included or not; all columns are projected).
    model : the ``StickModel`` they were solved for.
    stations, per_length : ``F(x)`` at increasing stations, linear between, zero outside.
    correlation_length : ``lambda`` (m) of the exponential coherence
        ``rho = exp(-|x1 - x2| / lambda)``; ``None``: fully correlated (seed eq. 34).
        Must exceed the longest element, which the Gauss points must resolve.
    thrust_station : the station the modes were solved with (it is a mesh node).

    The load is integrated with the elements' shape functions at their 4 Gauss points
    (exact for the linear load times the cubic shapes), so the fully correlated ``W``
    equals ``Y^T`` times the consistent load vector of ``beams.static``.
    """
    xs, fs = np.asarray(stations, float), np.asarray(per_length, float)
    if xs.ndim != 1 or xs.shape != fs.shape or xs.size < 2 or np.any(np.diff(xs) <= 0):
        raise InputError("stations", xs.shape, "need increasing stations matching per_length")
    if not np.all(np.isfinite(fs)):
        raise InputError("per_length", "non-finite", "load values must be finite")
    xq, _, Bq = quadrature_projection(modes, model, thrust_station)
    L = np.diff(modes.x)
    fq = np.interp(xq, xs, fs, left=0.0, right=0.0)
    Wq = Bq * fq
    W = Wq.sum(axis=1)
    if correlation_length is None:
        return ModalLoad(np.outer(W, W), W, float("inf"))
    lam = float(correlation_length)
    if not (np.isfinite(lam) and lam > L.max()):
        raise InputError("correlation_length", correlation_length,
                         f"must exceed the longest element ({L.max():.3g}, model length "
                         "units)")
    rho = np.exp(-np.abs(xq[:, None] - xq[None, :]) / lam)
    G = Wq @ rho @ Wq.T
    return ModalLoad(0.5 * (G + G.T), W, lam)


def quadrature_projection(modes: Modes, model: StickModel,
                          thrust_station: float | None = None
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss points of the modes' mesh and the modal force of a load sampled there.

    Returns ``(xq, wq, B)``: the stations (n_points,) of the 4 Gauss points of every
    element, their quadrature weights (m), and ``B`` (n_modes, n_points) with
    ``B[n, p] = w_p y_n(x_p)`` (weight times the left vector's deflection shape,
    Hermite-interpolated), so that ``W_n = B @ f(xq)`` is ``int f y_n dx`` (exact for
    loads linear on each element).
    """
    _mass_normalized(modes)
    asm = assemble_model(model, () if thrust_station is None else (thrust_station,))
    mesh = asm.mesh
    if mesh.x.shape != modes.x.shape or not np.allclose(mesh.x, modes.x, rtol=0,
                                                         atol=1e-9 * np.ptp(mesh.x)):
        raise ModelError("the modes were not solved on this model's mesh (pass the "
                         "thrust_station the modes were solved with)")
    L = mesh.length
    Nu, _, _ = element.shape_functions(asm.phi, L, element.GAUSS_XI)  # (e, q, 4)
    xq = mesh.x[:-1, None] + L[:, None] * element.GAUSS_XI[None, :]
    wq = element.GAUSS_W[None, :] * L[:, None]
    Y = modes.left_vectors[mesh.element_dofs]  # (e, 4, n)
    B = np.einsum("eq,eqi,ein->neq", wq, Nu, Y).reshape(modes.n, -1)
    return xq.ravel(), wq.ravel(), B


# --- modal covariance -----------------------------------------------------------------

@dataclass(frozen=True)
class ModalCovariance:
    """Mean-square modal response ``C`` and its second spectral moment ``C2``.

    Attributes
    ----------
    method : ``"full"``, ``"diagonal"`` or ``"miles"``.
    omega, zeta : (n,) the modes' rad/s and damping ratios.
    c0 : (n, n) ``E[q_n q_m]`` (diagonal for the approximations).
    c2 : (n, n) ``E[q_n' q_m']`` (same units per s^2).
    n_points : number of frequency points integrated (0 for Miles).
    """

    method: str
    omega: np.ndarray
    zeta: np.ndarray
    c0: np.ndarray
    c2: np.ndarray
    n_points: int

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def mean_square(self, recovery: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(m0, m2)`` of responses ``r = recovery @ q``; ``recovery`` (..., n)."""
        R = np.asarray(recovery, float)
        m0 = np.sum((R @ self.c0) * R, axis=-1)
        m2 = np.sum((R @ self.c2) * R, axis=-1)
        return np.maximum(m0, 0.0), np.maximum(m2, 0.0)


def transfer(omega: np.ndarray, omega_n: np.ndarray, zeta_n: np.ndarray) -> np.ndarray:
    """``H_n(omega) = 1 / (w_n^2 - omega^2 + 2 i zeta_n w_n omega)``, shape (n_f, n)."""
    w = np.asarray(omega, float)[:, None]
    return 1.0 / (omega_n**2 - w**2 + 2j * zeta_n * omega_n * w)


def modal_covariance(omega_n: np.ndarray, zeta_n: np.ndarray, load: np.ndarray,
                     psd: InputPSD, method: str = "full",
                     grid: tuple[np.ndarray, np.ndarray] | None = None) -> ModalCovariance:
    """Modal covariance for a generalized-force cross-spectrum ``load * P(omega)``.

    Parameters
    ----------
    omega_n, zeta_n : (n,) rad/s (> 0) and damping ratios (> 0; an undamped mode has an
        infinite response to a continuous spectrum).
    load : (n, n) ``G`` (e.g. :attr:`ModalLoad.matrix`), symmetric.
    psd : the one-sided input PSD (rad/s).
    method : ``"full"`` (eq. 40), ``"diagonal"`` (eq. 41) or ``"miles"`` (eq. 42).
    grid : optional ``(omega, weight)`` quadrature; default :func:`frequency_grid`.
    """
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {METHODS}")
    w, z = _modal_arrays(omega_n, zeta_n)
    G = np.asarray(load, float)
    if G.shape != (w.size, w.size) or not np.all(np.isfinite(G)):
        raise InputError("load", G.shape, f"must be a finite ({w.size}, {w.size}) matrix")
    if method == "miles":
        p = _psd_values(psd, w)
        d0 = np.diag(G) * np.pi * p / (4 * z * w**3)
        return ModalCovariance(method, w, z, np.diag(d0), np.diag(d0 * w**2), 0)
    nodes, weights = frequency_grid(w, z, psd.features) if grid is None else grid
    pw = _psd_values(psd, nodes) * weights  # >= 0: P >= 0, Gauss weights > 0
    # H = (a - i b) / (a^2 + b^2), a = w_n^2 - omega^2, b = 2 zeta w_n omega, in real
    # arithmetic; Re(H_n conj(H_m)) = Hr_n Hr_m + Hi_n Hi_m, so the weighted sums are
    # two real matrix products (BLAS) instead of one complex one
    a = w**2 - nodes[:, None] ** 2
    b = 2 * z * w * nodes[:, None]
    mag = a * a + b * b
    if method == "diagonal":
        d0 = np.diag(G) * (pw @ (1.0 / mag))
        d2 = np.diag(G) * ((pw * nodes**2) @ (1.0 / mag))
        return ModalCovariance(method, w, z, np.diag(d0), np.diag(d2), nodes.size)
    root = np.sqrt(pw)[:, None] / mag
    hr, hi = a * root, b * root  # sqrt(P dw) H, real and (minus) imaginary parts
    A0 = hr.T @ hr + hi.T @ hi
    hr2, hi2 = hr * nodes[:, None], hi * nodes[:, None]
    A2 = hr2.T @ hr2 + hi2.T @ hi2
    return ModalCovariance(method, w, z, G * A0, G * A2, nodes.size)


def response_psd(omega: np.ndarray, omega_n: np.ndarray, zeta_n: np.ndarray,
                 load: np.ndarray, psd: InputPSD, recovery: np.ndarray) -> np.ndarray:
    """One-sided response PSD (rad/s) ``P(omega) Re(h^H G h)``, ``h_n = R_n H_n``.

    ``recovery`` (n_out, n); returns (n_f, n_out).
    """
    w, z = _modal_arrays(omega_n, zeta_n)
    H = transfer(np.asarray(omega, float), w, z)  # (f, n)
    R = np.atleast_2d(np.asarray(recovery, float))
    h = H[:, None, :] * R[None, :, :]  # (f, o, n)
    s = np.einsum("fon,nm,fom->fo", h, np.asarray(load, float), h.conj()).real
    return np.maximum(s, 0.0) * _psd_values(psd, np.asarray(omega, float))[:, None]


# --- beam response --------------------------------------------------------------------

@dataclass(frozen=True)
class RandomResponse:
    """Mean-square response along the vehicle (one plane).

    Attributes
    ----------
    method : how the modal covariance was integrated.
    x : (n_nodes,) node stations (m); element_x : (n_elements, 2) element-end stations.
    deflection, moment, shear : mean squares (m^2, (N m)^2, N^2) at nodes and element
        ends; moment and shear follow ``beams.conventions`` (zero-mean, so sign-free).
    deflection_m2, moment_m2, shear_m2 : second spectral moments (per s^2).
    covariance : the modal covariance used.
    """

    method: str
    x: np.ndarray
    element_x: np.ndarray
    deflection: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    deflection_m2: np.ndarray
    moment_m2: np.ndarray
    shear_m2: np.ndarray
    covariance: ModalCovariance

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def rms_moment(self) -> np.ndarray:
        return np.sqrt(self.moment)

    @property
    def rms_deflection(self) -> np.ndarray:
        return np.sqrt(self.deflection)

    @property
    def rms_shear(self) -> np.ndarray:
        return np.sqrt(self.shear)

    def moment_rate(self) -> np.ndarray:
        """Mean zero-upcrossing rate ``nu = sqrt(m2 / m0) / 2 pi`` (Hz) of the moment."""
        return upcrossing_rate(self.moment, self.moment_m2)


def random_response(modes: Modes, load: ModalLoad, psd: InputPSD,
                    zeta: float | np.ndarray, method: str = "full") -> RandomResponse:
    """Mean-square deflection, moment and shear of ``modes`` under a random load.

    Rigid-body modes are left out: a free vehicle's rigid-body response to a stationary
    random force grows without bound unless control holds it (see :mod:`loads.gust`).
    ``zeta`` is a scalar or one ratio per elastic mode. Section loads are recovered by
    mode displacement from the modal element forces (seed eq. 44).
    """
    _mass_normalized(modes)
    keep = np.arange(modes.n_rigid, modes.n)
    if keep.size == 0:
        raise InputError("modes", modes.n, "no elastic mode to respond")
    z = np.broadcast_to(np.asarray(zeta, float), keep.shape) if np.ndim(zeta) == 0 \
        else np.asarray(zeta, float)
    if z.shape != keep.shape:
        raise InputError("zeta", np.shape(zeta), f"needs one ratio per elastic mode ({keep.size})")
    G = load.matrix[np.ix_(keep, keep)]
    cov = modal_covariance(modes.omega[keep], z, G, psd, method)
    d0, d2 = cov.mean_square(modes.deflection[:, keep])
    m0, m2 = cov.mean_square(modes.moment[..., keep])
    v0, v2 = cov.mean_square(modes.shear[..., keep])
    return RandomResponse(method, modes.x, modes.element_x, d0, m0, v0, d2, m2, v2, cov)


# --- sample histories -----------------------------------------------------------------

def sample_history(psd: InputPSD, n_samples: int, dt: float,
                   rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A periodic Gaussian sample of the process with one-sided PSD ``psd``.

    ``x(t) = sum_k sqrt(P(w_k) dw) (A_k cos w_k t + B_k sin w_k t)``, ``A_k, B_k ~ N(0, 1)``,
    at the FFT frequencies ``w_k = k dw``, ``dw = 2 pi / (n dt)`` (mean and Nyquist terms
    left out), so ``E[x^2] = sum_k P(w_k) dw`` and the record repeats with period
    ``n dt``. Returns ``(x, omega_k)``; ``x`` has ``n_samples`` values at ``t = j dt``.
    """
    if not (isinstance(n_samples, (int, np.integer)) and n_samples >= 4):
        raise InputError("n_samples", n_samples, "must be an integer >= 4")
    if not (np.isfinite(dt) and dt > 0):
        raise InputError("dt", dt, "must be finite and > 0")
    n = int(n_samples)
    dw = 2 * np.pi / (n * dt)
    w = dw * np.arange(n // 2 + 1)
    p = _psd_values(psd, w)
    p[0] = 0.0
    if n % 2 == 0:
        p[-1] = 0.0  # the Nyquist term has no sine part
    amp = np.sqrt(p * dw)
    c = (rng.standard_normal(w.size) - 1j * rng.standard_normal(w.size)) * amp * (n / 2)
    return np.fft.irfft(c, n), w


# --- peaks ----------------------------------------------------------------------------

def upcrossing_rate(m0: np.ndarray, m2: np.ndarray) -> np.ndarray:
    """Rice's mean zero-upcrossing rate ``sqrt(m2 / m0) / (2 pi)`` (Hz); 0 where m0 = 0."""
    m0, m2 = np.asarray(m0, float), np.asarray(m2, float)
    ratio = np.divide(m2, m0, out=np.zeros_like(m0), where=m0 > 0)
    return np.sqrt(ratio) / (2 * np.pi)


def peak_factor(rate: np.ndarray | float, exposure_time: float,
                kind: str = "davenport") -> np.ndarray:
    """Expected largest peak of a zero-mean Gaussian process over ``exposure_time``, in
    units of its rms: Rice/Rayleigh ``sqrt(2 ln nu T)`` or Davenport (1964)
    ``sqrt(2 ln nu T) + 0.5772 / sqrt(2 ln nu T)`` (REFERENCES.md, checked: 3.72, 3.87 at
    ``nu T = 1e3``). Valid for ``nu T`` well above 1; refused below ``e``."""
    if kind not in ("davenport", "rice"):
        raise InputError("kind", kind, "must be 'davenport' or 'rice'")
    if not (np.isfinite(exposure_time) and exposure_time > 0):
        raise InputError("exposure_time", exposure_time, "must be finite and > 0")
    nt = np.asarray(rate, float) * exposure_time
    if np.any(~np.isfinite(nt)) or np.any(nt < math.e):
        raise InputError("rate * exposure_time", float(np.min(nt)),
                         "must be >= e (fewer than ~3 cycles: the asymptotic peak factor "
                         "does not apply)")
    a = np.sqrt(2.0 * np.log(nt))
    return a + EULER_GAMMA / a if kind == "davenport" else a


# --- helpers ----------------------------------------------------------------------------

def _modal_arrays(omega_n: np.ndarray, zeta_n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    w = np.atleast_1d(np.asarray(omega_n, float))
    z = np.broadcast_to(np.asarray(zeta_n, float), w.shape) if np.ndim(zeta_n) == 0 \
        else np.atleast_1d(np.asarray(zeta_n, float))
    if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise InputError("omega_n", omega_n, "must be finite and > 0 (elastic modes only)")
    if z.shape != w.shape:
        raise InputError("zeta", np.shape(zeta_n), f"must match omega_n {w.shape}")
    if not np.all(np.isfinite(z)) or np.any(z <= 0):
        raise InputError("zeta", zeta_n,
                         "must be finite and > 0: an undamped mode has an infinite mean "
                         "square under a continuous spectrum (Miles: pi P / 4 zeta w^3)")
    return w, np.array(z, float)


def _mass_normalized(modes: Modes) -> None:
    # every formula here takes M_n = 1 (H_n = 1 / (w^2 - omega^2 + ...), Q_n = y_n^T f)
    if modes.normalization != "mass":
        raise InputError("modes.normalization", modes.normalization,
                         "random response needs mass-normalized modes: use "
                         "modes.normalized('mass')")


def _psd_values(psd: InputPSD, omega: np.ndarray) -> np.ndarray:
    p = np.asarray(psd(omega), float)
    if p.shape != np.shape(omega) or not np.all(np.isfinite(p)):
        raise InputError("psd", psd.label, "must return finite values of omega's shape")
    if np.any(p < 0):
        raise InputError("psd", float(p.min()), "a PSD must be >= 0 at every frequency")
    return p


def lagged_covariance(omega_n: np.ndarray, zeta_n: np.ndarray, point_forces: np.ndarray,
                      stations: np.ndarray, velocity: float, psd: InputPSD,
                      penetration: bool = True) -> ModalCovariance:
    """Full double-sum modal covariance for a gust met with a nose-to-tail lag.

    Parameters
    ----------
    omega_n, zeta_n : (n,) elastic modes (rad/s) and damping ratios.
    point_forces : (n, n_points) modal force per unit nose angle of attack of each
        quadrature point (``w_p n_alpha(x_p) y_n(x_p)``).
    stations : (n_points,) their stations (m from the nose).
    velocity : flight speed (m/s): the gust reaches ``x`` after ``x / V``.
    psd : angle-of-attack PSD (rad^2 per rad/s).
    penetration : keep the lag (else every station sees the gust at once).
    """
    nodes, weights = frequency_grid(omega_n, zeta_n, psd.features)
    p = np.asarray(psd(nodes), float)
    if np.any(p < 0) or not np.all(np.isfinite(p)):
        raise InputError("psd", psd.label, "must be finite and >= 0")
    pw = p * weights
    H = transfer(nodes, omega_n, zeta_n)  # (f, n)
    if penetration:
        lag = np.exp(-1j * np.outer(nodes, np.asarray(stations, float) / velocity))
        W = lag @ point_forces.T  # (f, n)
    else:
        W = np.broadcast_to(point_forces.sum(axis=1), H.shape)
    A = H * W
    c0 = ((A.T * pw) @ A.conj()).real
    c2 = ((A.T * (pw * nodes**2)) @ A.conj()).real
    return ModalCovariance("full", np.asarray(omega_n, float), np.asarray(zeta_n, float),
                           0.5 * (c0 + c0.T), 0.5 * (c2 + c2.T), nodes.size)


@functools.cache
def _gauss_legendre(order: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights (read-only: shared between calls, which would
    otherwise recompute them at every response)."""
    x, w = np.polynomial.legendre.leggauss(order)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w

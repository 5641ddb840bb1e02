r"""Input spectra of random loads: vortex-shedding coefficients and atmospheric gusts.

Conventions (the same everywhere in this module and in :mod:`loads.response.random_response`)
----------------------------------------------------------------------------------
Every power spectral density is **one-sided in circular frequency**: ``P(omega)`` for
``omega >= 0`` in rad/s, with ``int_0^inf P(omega) d omega`` = the mean square (seed 001
eq. 29). A PSD quoted per Hz converts as ``P(omega) = G(f) / (2 pi)``.

Vortex shedding (seed 001 eqs. 29-31)
    The section lift is ``L(x, t) = q(x) d(x) C_L(t)`` (eq. 28). The normalized spectrum
    ``F(S)`` of the coefficient is given in the Strouhal number ``S = f d / U =
    omega d / (2 pi U)`` with ``int_0^inf F dS = 1``; then

    .. math::  P(\omega) = \overline{C^2} \, \frac{d}{2 \pi U} \, F\!\left(
               \frac{\omega d}{2 \pi U}\right)

    (eq. 30 with the mean square the OCR lost), whose integral over ``omega`` is
    ``overline{C^2}``. The default shape is the Gaussian band of Vickery & Basu (1983),
    ``F(S) = exp(-((1 - S/S_0)/B)^2) / (sqrt(pi) B S_0)``, divided by its area on
    ``S >= 0``, ``(1 + erf(1/B)) / 2`` (1 - 8e-13 at ``B = 0.2``), so the area is exactly 1.

Gusts (REFERENCES.md "Atmospheric turbulence", MIL-F-8785C forms)
    Given in spatial frequency ``Omega`` (rad/m), one-sided, ``int_0^inf Phi dOmega =
    sigma^2``. A vehicle flying at ``V`` sees the temporal frequency ``omega = V Omega``
    and ``P(omega) = Phi(omega / V) / V`` (same mean square).

Defaults and their sources
    Reynolds number of a 3 m vehicle at 26.8 m/s: ``Re = U d / nu = 5.4e6``
    (``nu = 1.5e-5 m^2/s``), above Roshko's (1961) transition at 3.5e6, where he measured
    definite shedding at ``S_0 = 0.27`` and ``C_D = 0.7``. The rms lift coefficient 0.1 is
    Fung's (1960) supercritical value (REFERENCES.md, recalled); the band ``B = 0.2`` is the
    middle of the 0.1-0.3 range of the Vickery-Basu form. The drag coefficient fluctuates
    at twice the shedding frequency (one drag pulse per vortex, two vortices per lift
    cycle): ``S_0`` doubled; its rms 0.03 is 0.3 of the lift's, the ratio of seed Fig. 17's
    3-sigma drag to lift moments at the base (19.5 / 63.5; the seed uses one F(S) for
    both). Every one of these is an input.

Units: consistent (the vehicle's); coefficients are dimensionless.
"""

from __future__ import annotations

import typing
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import trapezoid  # numpy < 2 has no np.trapezoid
from scipy.special import erf

from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError
from loads.options import Turbulence

#: Strouhal number of shedding above Re = 3.5e6 (Roshko 1961, J. Fluid Mech. 10, 345).
ROSHKO_STROUHAL = 0.27
#: rms lift coefficient at supercritical Re (Fung 1960; REFERENCES.md, recalled).
FUNG_RMS_LIFT = 0.1
#: Gaussian band width B of the Vickery-Basu form (middle of 0.1-0.3).
DEFAULT_BANDWIDTH = 0.2
#: rms drag-fluctuation coefficient: 0.3 of the lift's (seed Fig. 17 base ratio 19.5/63.5).
DEFAULT_RMS_DRAG = 0.03
#: von Karman's constant in the MIL-F-8785C spectra (REFERENCES.md).
KARMAN_A = 1.339


@dataclass(frozen=True)
class InputPSD:
    """A one-sided force-coefficient (or gust) PSD in rad/s, ready for integration.

    Attributes
    ----------
    function : ``P(omega)``, vectorized, one-sided, >= 0 (units^2 per rad/s).
    features : ``(center, half_width)`` pairs (rad/s) where ``P`` has structure (a peak,
        a corner) that a frequency grid must resolve; ``center = 0`` for a low-pass shape.
    mean_square : ``int_0^inf P d omega`` when known in closed form (else ``nan``).
    label : for reports.
    """

    function: Callable[[np.ndarray], np.ndarray]
    features: tuple[tuple[float, float], ...]
    mean_square: float
    label: str

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        return self.function(np.asarray(omega, float))


def white_noise(level: float) -> InputPSD:
    """A constant one-sided PSD ``P`` (per rad/s) at every frequency (infinite mean square)."""
    checks.positive("level", level)
    return InputPSD(_WhiteNoisePSD(float(level)), (), float("inf"), f"white {level:g}")


# The PSD functions below are frozen dataclasses, not closures, so that a result holding
# an InputPSD (GroundWindLoads.lift_psd) compares by value and can be archived
# (fem.archive refuses code); each evaluates exactly as the closure it replaced did.


@dataclass(frozen=True)
class _WhiteNoisePSD:
    """``P(omega) = level`` at every ``omega`` (:func:`white_noise`)."""

    level: float

    def __call__(self, w: np.ndarray) -> np.ndarray:
        return np.full(np.shape(w), self.level)


@dataclass(frozen=True)
class StrouhalSpectrum:
    """Coefficient PSD in Strouhal form, ``P(omega) = C_rms^2 d / (2 pi U) F(S)``.

    Parameters
    ----------
    rms : rms coefficient ``sqrt(overline{C^2})`` of the fluctuation, > 0.
    strouhal : ``S_0``, centre of the Gaussian band, > 0.
    bandwidth : ``B`` of the Gaussian band (relative half-width at 1/e), > 0.
    table_s, table_f : optional table of ``F(S)`` at increasing ``S >= 0`` (linear in
        between, zero outside); rescaled to unit area (trapezoidal rule, exact for the
        linear interpolant), and replacing the Gaussian.
    """

    rms: float = FUNG_RMS_LIFT
    strouhal: float = ROSHKO_STROUHAL
    bandwidth: float = DEFAULT_BANDWIDTH
    table_s: tuple[float, ...] = ()
    table_f: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        checks.positive("rms", self.rms)
        checks.positive("strouhal", self.strouhal)
        checks.positive("bandwidth", self.bandwidth)
        if self.table_s or self.table_f:
            s, f = np.asarray(self.table_s, float), np.asarray(self.table_f, float)
            if s.ndim != 1 or s.shape != f.shape or s.size < 2:
                raise InputError("table_s/table_f", (s.shape, f.shape),
                                 "need matching 1-D tables of length >= 2")
            if not (np.all(np.isfinite(s)) and s[0] >= 0 and np.all(np.diff(s) > 0)):
                raise InputError("table_s", self.table_s,
                                 "Strouhal numbers must be finite, >= 0 and increasing")
            if not (np.all(np.isfinite(f)) and np.all(f >= 0)):
                raise InputError("table_f", self.table_f, "spectrum values must be >= 0")
            if trapezoid(f, s) <= 0:
                raise InputError("table_f", self.table_f, "spectrum has zero area")

    @classmethod
    def lift(cls) -> StrouhalSpectrum:
        """Default lift spectrum (module docstring: Roshko's S_0, Fung's rms, B = 0.2)."""
        return cls()

    @classmethod
    def drag(cls) -> StrouhalSpectrum:
        """Default drag-fluctuation spectrum: band at twice the shedding Strouhal number."""
        return cls(rms=DEFAULT_RMS_DRAG, strouhal=2 * ROSHKO_STROUHAL)

    @property
    def tabulated(self) -> bool:
        return bool(self.table_s)

    def normalized(self, s: np.ndarray) -> np.ndarray:
        """``F(S)``, unit area on ``S >= 0`` (zero for ``S < 0``)."""
        s = np.asarray(s, float)
        if self.tabulated:
            ts, tf = np.asarray(self.table_s), np.asarray(self.table_f)
            return np.interp(s, ts, tf, left=0.0, right=0.0) / trapezoid(tf, ts)
        s0, b = self.strouhal, self.bandwidth
        area = 0.5 * (1.0 + erf(1.0 / b))  # Gaussian mass on S >= 0
        f = np.exp(-(((1.0 - s / s0) / b) ** 2)) / (np.sqrt(np.pi) * b * s0 * area)
        return np.where(s >= 0, f, 0.0)

    def psd(self, speed: float, diameter: float) -> InputPSD:
        """The coefficient PSD in rad/s at wind ``speed`` and ``diameter``."""
        checks.positive("speed", speed)
        checks.positive("diameter", diameter)
        scale = diameter / (2 * np.pi * speed)  # S = scale * omega
        return InputPSD(_SheddingPSD(self, float(scale)), self._features(scale),
                        self.rms**2,
                        f"Strouhal PSD rms {self.rms:g} at U d = {speed:g} x {diameter:g}")

    def _features(self, scale: float) -> tuple[tuple[float, float], ...]:
        if self.tabulated:
            ts = np.asarray(self.table_s)
            # every table break is a kink of the linear interpolant
            widths = np.diff(ts).min() * np.ones_like(ts)
            return tuple((float(s / scale), float(h / scale)) for s, h in zip(ts, widths))
        return ((self.strouhal / scale, self.bandwidth * self.strouhal / scale),)


@dataclass(frozen=True)
class _SheddingPSD:
    """``P(omega) = C_rms^2 scale F(scale omega)`` with ``scale = d / (2 pi U)``
    (:meth:`StrouhalSpectrum.psd`)."""

    spectrum: StrouhalSpectrum
    scale: float

    def __call__(self, w: np.ndarray) -> np.ndarray:
        return self.spectrum.rms**2 * self.scale * self.spectrum.normalized(self.scale * w)


def shedding_frequency(strouhal: float, speed: float, diameter: float) -> float:
    """``f_s = S U / d`` (Hz)."""
    checks.positive("strouhal", strouhal)
    checks.positive("speed", speed)
    checks.positive("diameter", diameter)
    return strouhal * speed / diameter


def reynolds_number(speed: float, diameter: float, kinematic_viscosity: float) -> float:
    """``Re = U d / nu`` (sea-level air: :attr:`loads.units.UnitSystem.air_kinematic_viscosity`)."""
    checks.positive("kinematic_viscosity", kinematic_viscosity)
    return speed * diameter / kinematic_viscosity


# --- gusts ----------------------------------------------------------------------------

GUST_KINDS: tuple[str, ...] = typing.get_args(Turbulence)
COMPONENTS = ("longitudinal", "transverse")


@dataclass(frozen=True)
class GustSpectrum:
    """Turbulence velocity PSD, MIL-F-8785C forms (one-sided, spatial, rad/m).

    Parameters
    ----------
    kind : ``"dryden"`` or ``"von_karman"``.
    sigma : rms gust velocity, > 0.
    scale_length : ``L`` of MIL-F-8785C (not the halved MIL-HDBK-1797 lengths). Above
        ~2000 ft: 1750 ft (533 m) Dryden, 2500 ft (762 m) von Karman.
    component : ``"transverse"`` (v or w: across the flight path; what loads a missile
        laterally) or ``"longitudinal"`` (u).

    Notes
    -----
    Dryden: ``Phi_u = sigma^2 (2 L / pi) / (1 + (L Omega)^2)``,
    ``Phi_w = sigma^2 (L / pi) (1 + 3 (L Omega)^2) / (1 + (L Omega)^2)^2``. von Karman
    (``a = 1.339``): ``Phi_u = sigma^2 (2 L / pi) / (1 + (a L Omega)^2)^(5/6)``,
    ``Phi_w = sigma^2 (L / pi) (1 + 8/3 (a L Omega)^2) / (1 + (a L Omega)^2)^(11/6)``.
    Each integrates to ``sigma^2`` over ``Omega >= 0``.
    """

    kind: str
    sigma: float
    scale_length: float
    component: str = "transverse"

    def __post_init__(self) -> None:
        if self.kind not in GUST_KINDS:
            raise InputError("kind", self.kind, f"must be one of {GUST_KINDS}")
        if self.component not in COMPONENTS:
            raise InputError("component", self.component, f"must be one of {COMPONENTS}")
        checks.positive("sigma", self.sigma)
        checks.positive("scale_length", self.scale_length)

    def spatial(self, Omega: np.ndarray) -> np.ndarray:
        """``Phi(Omega)`` (velocity^2 per rad/length) at spatial frequencies ``Omega``
        (rad/length)."""
        Om = np.abs(np.asarray(Omega, float))
        L, s2 = self.scale_length, self.sigma**2
        a = 1.0 if self.kind == "dryden" else KARMAN_A
        r2 = (a * L * Om) ** 2
        if self.component == "longitudinal":
            power = 1.0 if self.kind == "dryden" else 5.0 / 6.0
            return s2 * (2 * L / np.pi) / (1 + r2) ** power
        if self.kind == "dryden":
            return s2 * (L / np.pi) * (1 + 3 * r2) / (1 + r2) ** 2
        return s2 * (L / np.pi) * (1 + 8.0 / 3.0 * r2) / (1 + r2) ** (11.0 / 6.0)

    def temporal(self, velocity: float) -> InputPSD:
        """PSD in rad/s seen at flight speed ``velocity``: ``Phi(omega / V) / V``."""
        checks.positive("velocity", velocity)
        V = float(velocity)
        corner = V / self.scale_length  # rad/s where L Omega = 1
        return InputPSD(_TemporalGustPSD(self, V), ((0.0, corner),),
                        self.sigma**2, f"{self.kind} {self.component} sigma {self.sigma:g}, "
                        f"L {self.scale_length:g} at V {V:g}")

    def angle_of_attack(self, velocity: float) -> InputPSD:
        """PSD (rad^2 per rad/s) of the gust angle of attack ``alpha = V_w / V_0``."""
        vel = self.temporal(velocity)
        V2 = float(velocity) ** 2
        return InputPSD(_ScaledPSD(vel, V2), vel.features, vel.mean_square / V2,
                        "angle of attack of " + vel.label)


@dataclass(frozen=True)
class _TemporalGustPSD:
    """``P(omega) = Phi(omega / V) / V`` at flight speed ``velocity``
    (:meth:`GustSpectrum.temporal`)."""

    spectrum: GustSpectrum
    velocity: float

    def __call__(self, w: np.ndarray) -> np.ndarray:
        return self.spectrum.spatial(w / self.velocity) / self.velocity


@dataclass(frozen=True)
class _ScaledPSD:
    """``P(omega) = psd(omega) / divisor`` (:meth:`GustSpectrum.angle_of_attack`:
    ``divisor = V^2``)."""

    psd: InputPSD
    divisor: float

    def __call__(self, w: np.ndarray) -> np.ndarray:
        return self.psd(w) / self.divisor

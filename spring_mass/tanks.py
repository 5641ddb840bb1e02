r"""Longitudinal lumped models of a liquid-propellant tank (Wood 1961, appendix A-D).

Units: SI throughout (m, kg, N, Pa, N/m, m/s^2).

Each model replaces one tank by three nodes and three springs: the tank **base**
``x_0`` (the ring where the wall meets the lower bulkhead), the tank **top** ``x_1``
(the wall at the level of the free surface) and the **propellant** ``x_p`` (the centre
of gravity of the liquid, treated as a rigid body of mass ``M_p = rho pi R^2 h``)::

    k_top_base : x_1 -- x_0        k_top_prop : x_1 -- x_p        k_prop_base : x_p -- x_0

The springs are a statement about static flexibility. Hold the base, load the top with
a compressive wall force ``F`` (from the masses above) and the liquid with its apparent
weight ``W = M_p a`` (``a`` = axial acceleration, pushing the liquid toward the base);
with deflections positive toward the top (the appendix's convention: under compression
they are negative) the tank model states

.. math:: \begin{bmatrix} x_1 - x_0 \\ x_p - x_0 \end{bmatrix}
          = -\begin{bmatrix} c_{11} & c_{1p} \\ c_{1p} & c_{pp} \end{bmatrix}
             \begin{bmatrix} F \\ W \end{bmatrix}.

The two load cases give four deflections, but the flexibility of any linear elastic
structure is symmetric (Maxwell-Betti: the top's deflection under ``W`` equals the
liquid's deflection under an equal ``F``), so only three numbers are independent and
three springs reproduce them exactly. With the base fixed the springs' stiffness on
``(x_1, x_p)`` is ``[[k_tb + k_tp, -k_tp], [-k_tp, k_pb + k_tp]]``; inverting the
flexibility with ``D = c_11 c_pp - c_1p^2`` gives

.. math:: k_{tp} = c_{1p}/D,\quad k_{tb} = (c_{pp} - c_{1p})/D,\quad
          k_{pb} = (c_{11} - c_{1p})/D.

Membrane kinematics of the simple cylinder (model A)
----------------------------------------------------
Radius ``R``, wall thickness ``t``, liquid height ``h``, ``x`` measured up from the base.
Dropping the ullage pressure (a static load whose stresses are added separately), the
wall carries the axial stress ``sigma_x = -F/(2 pi R t)`` and the hoop stress
``sigma_y = rho a (h - x) R / t`` of the hydrostatic pressure. Hooke's law gives
``eps_x = (sigma_x - nu sigma_y)/E`` and ``eps_y = (sigma_y - nu sigma_x)/E``. With
``R/t`` large the bending of the wall near the base is neglected, so the wall takes the
shape of a truncated cone: ``u(x) = int_0^x eps_x`` and ``w(x) = R eps_y`` (outward):

.. math:: u(h) = -\frac{F}{K} - \frac{\nu M_p a}{K},\qquad
          w(x) = \frac{R^2}{E t}\Big[\rho a (h - x) + \frac{\nu F}{2\pi R^2}\Big],
          \qquad K = \frac{2\pi R t E}{h}.

The liquid keeps its volume, so the bulge ``w`` is filled from the top: to first order
the volume ``2 pi R w dx`` moves from the free surface (height ``h``) down to ``x``, and
the centre of gravity drops by

.. math:: x_p - x_0 = -\frac{2}{R h}\int_0^h (h - x)\, w(x)\, dx
          = -\frac{\nu F}{K} - \frac{4}{3}\frac{M_p a}{K}.

So ``c_11 = 1/K``, ``c_1p = nu/K`` (both cross terms agree: reciprocity holds) and
``c_pp = beta/K`` with ``beta = 4/3`` (:data:`FLUID_CG_COEFFICIENT`). The same ``4/3``
follows from Clapeyron's theorem, ``(1/2) W |x_p - x_0| = `` hoop strain energy
``pi R^3 rho^2 a^2 h^3 / (3 E t)``. Wood's appendix (eq. A.11, as OCR'd) integrates
``w`` only up to ``h/2`` and gets ``3/2``; that rule is exact for a uniform bulge (the
``F`` term, which both give as ``nu F/K``) but not for the triangular hydrostatic
bulge. Its springs ``K_5, K_6, K_7`` are exactly the formulas below with ``beta = 3/2``.

What is assumed throughout: thin membrane wall (``R/t`` large, no bending at the base),
rigid base unless a bulkhead spring is given, incompressible liquid moving as a rigid
body with its centre of gravity, massless wall (its mass is lumped by the chain model),
linear elasticity, static (ullage-pressure) terms dropped.

The role of the axial acceleration
----------------------------------
``a`` enters the deflections only through the liquid's own load ``M_p a``. In the
dynamic model that load is the inertia ``M_p \ddot x_p`` of the propellant mass itself,
so the springs do not depend on ``a``: the constructors accept ``axial_acceleration``
(issue 3's interface), validate it, and ignore it.
:meth:`TankSprings.static_deflection` gives the static deflections for a given ``a``.

Reference: J. D. Wood, *Survey on Missile Structural Dynamics*, Space Technology
Laboratories 7102-0041-NU-000 (BSD-TN-61-42), 1961, appendix "Models for the
longitudinal vibrations of liquid propellant missiles", sections A-D.

Examples
--------
>>> from spring_mass import tanks
>>> s = tanks.simple_cylinder(radius=1.5, thickness=0.004, height=8.0, E=7.0e10,
...                           nu=0.3, density=1140.0)
>>> round(s.k_top_base / 1e6, 3), round(s.k_prop_base / 1e6, 3), round(s.k_top_prop / 1e6, 3)
(274.152, 185.716, 79.593)
>>> round(s.propellant_mass, 1)
64465.5
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fem import checks
from fem.errors import InputError

#: ``beta`` in ``x_p - x_0 = -beta M_p a / K``: drop of the liquid's centre of gravity
#: under its own apparent weight, in units of ``M_p a / K`` (derived in the module
#: docstring; Wood 1961's OCR'd eq. A.11 has 3/2).
FLUID_CG_COEFFICIENT = 4.0 / 3.0

_MODELS = ("A", "B", "C", "D")


@dataclass(frozen=True)
class StaticDeflection:
    """Static deflections of a tank model relative to its base.

    Attributes
    ----------
    top : float
        ``x_1 - x_0`` [m], positive toward the tank top (negative under compression).
    propellant : float
        ``x_p - x_0`` [m], same sign convention.
    """

    top: float
    propellant: float


@dataclass(frozen=True)
class TankSprings:
    """Three springs and the propellant mass of a lumped tank model.

    Attributes
    ----------
    k_top_base : float
        Spring [N/m] between the tank top (wall at the free-surface level, node ``x_1``)
        and the tank base (``x_0``).
    k_prop_base : float
        Spring [N/m] between the propellant (its centre of gravity, ``x_p``) and the base.
    k_top_prop : float
        Spring [N/m] between the tank top and the propellant.
    propellant_mass : float
        ``M_p = rho pi R^2 h`` [kg], to be lumped at ``x_p``.
    model : str
        ``"A"`` simple cylinder, ``"B"`` flexible bulkhead, ``"C"`` semi-monocoque,
        ``"D"`` semi-monocoque with partially buckled skin.
    """

    k_top_base: float
    k_prop_base: float
    k_top_prop: float
    propellant_mass: float
    model: str

    def __post_init__(self) -> None:
        for name in ("k_top_base", "k_prop_base", "k_top_prop", "propellant_mass"):
            checks.positive(name, getattr(self, name))
        if self.model not in _MODELS:
            raise InputError("model", self.model, f"expected one of {_MODELS}")

    def static_deflection(
        self, top_force: float = 0.0, axial_acceleration: float = 0.0
    ) -> StaticDeflection:
        """Deflections of the top and the propellant with the base held.

        Solves the three-spring model under the compressive wall force ``F`` on the top
        (force ``-F`` toward the base) and the propellant's apparent weight
        ``M_p a`` (force ``-M_p a``); with ``k_a, k_b, k_c`` = top-base, propellant-base,
        top-propellant and ``D = k_a k_b + k_a k_c + k_b k_c``:
        ``x_1 - x_0 = -((k_b + k_c) F + k_c M_p a)/D``,
        ``x_p - x_0 = -(k_c F + (k_a + k_c) M_p a)/D``.

        Parameters
        ----------
        top_force : float
            ``F`` [N], compression in the wall at the top (> 0 compresses).
        axial_acceleration : float
            ``a`` [m/s^2], acceleration pushing the liquid toward the base (thrust
            acceleration in flight, ``g`` on the pad).

        Returns
        -------
        StaticDeflection
        """
        F = checks.finite("top_force", top_force)
        W = self.propellant_mass * checks.finite("axial_acceleration", axial_acceleration)
        ka, kb, kc = self.k_top_base, self.k_prop_base, self.k_top_prop
        det = ka * kb + ka * kc + kb * kc
        return StaticDeflection(
            top=-((kb + kc) * F + kc * W) / det,
            propellant=-(kc * F + (ka + kc) * W) / det,
        )


def simple_cylinder(
    *,
    radius: float,
    thickness: float,
    height: float,
    E: float,
    nu: float,
    density: float,
    axial_acceleration: float | None = None,
) -> TankSprings:
    r"""Model A: thin cylindrical wall on a rigid base (Wood 1961, appendix A).

    With ``K = 2 pi R t E / h`` the membrane kinematics of the module docstring give the
    flexibility ``c_11 = 1/K``, ``c_1p = nu/K``, ``c_pp = beta/K`` (``beta = 4/3``):

    * top force, no liquid load: ``x_1 - x_0 = -F/K``, ``x_p - x_0 = -nu F/K``
      (A.10 with ``a = 0``, A.15);
    * liquid load ``M_p a`` alone: ``x_1 - x_0 = -nu M_p a/K`` (A.10),
      ``x_p - x_0 = -(4/3) M_p a/K`` (A.11 corrected; the appendix has 3/2).

    Inverting it (``D = (beta - nu^2)/K^2``):

    .. math:: k_{tb} = \frac{\beta - \nu}{\beta - \nu^2} K = \frac{4 - 3\nu}{4 - 3\nu^2} K,
              \quad k_{pb} = \frac{3 - 3\nu}{4 - 3\nu^2} K,
              \quad k_{tp} = \frac{3\nu}{4 - 3\nu^2} K.

    The appendix's ``K_5 = (3 - 2 nu)/(3 - 2 nu^2) K``, ``K_6 = (2 - 2 nu)/(3 - 2 nu^2) K``,
    ``K_7 = 2 nu/(3 - 2 nu^2) K`` are the same formulas with ``beta = 3/2``.
    Assumed: ``R/t`` large (no wall bending at the base), rigid base, liquid a rigid
    body whose centre of gravity follows the wall bulge, ullage-pressure terms dropped.

    Parameters
    ----------
    radius : float
        ``R`` [m], > 0.
    thickness : float
        ``t`` [m], wall thickness, > 0.
    height : float
        ``h`` [m], liquid height above the base, > 0.
    E : float
        Young's modulus of the wall [Pa], > 0.
    nu : float
        Poisson's ratio of the wall, in (0, 0.5).
    density : float
        ``rho`` [kg/m^3] of the propellant, > 0.
    axial_acceleration : float, optional
        ``a`` [m/s^2]. Validated (finite) but it does not affect the springs: ``a``
        acts through the propellant's load ``M_p a``, which the dynamic model carries
        as the inertia of ``propellant_mass``. Use
        :meth:`TankSprings.static_deflection` for the static state under ``a``.

    Returns
    -------
    TankSprings
        ``model == "A"``.

    Raises
    ------
    InputError
        A parameter is out of range, or a result over/underflows double precision.
    """
    for name, value in (("radius", radius), ("thickness", thickness), ("height", height),
                        ("E", E), ("density", density)):
        checks.positive(name, value)
    _check_nu(nu)
    _check_optional_real("axial_acceleration", axial_acceleration)
    K = _membrane_stiffness(radius, thickness, height, E)
    k_tb, k_pb, k_tp = _cylinder_springs(K, float(nu), FLUID_CG_COEFFICIENT)
    return _result(k_tb, k_pb, k_tp, radius, height, density, "A")


def flexible_bulkhead(
    *,
    radius: float,
    thickness: float,
    height: float,
    E: float,
    nu: float,
    density: float,
    bulkhead_stiffness: float,
    axial_acceleration: float | None = None,
) -> TankSprings:
    r"""Model B: cylinder of model A on a flexible lower bulkhead (appendix B, Fig. 30).

    The bulkhead carries only the liquid: under its weight ``M_p a`` it deflects by
    ``M_p a / K_BH`` (``K_BH`` is defined by that deflection of the liquid's centre of
    gravity relative to the base ring), which lowers the liquid as a block; the wall
    force ``F`` goes through the wall to the base ring and does not load it. So the
    flexibility of model A gains ``1/K_BH`` in ``c_pp`` only (a series compliance on
    the liquid's own path), and ``c_11 = 1/K``, ``c_1p = nu/K`` are unchanged:

    * top force: ``x_1 - x_0 = -F/K``, ``x_p - x_0 = -nu F/K`` (A.19);
    * liquid load: ``x_1 - x_0 = -nu M_p a/K``,
      ``x_p - x_0 = -(4/3) M_p a/K - M_p a/K_BH``.

    The springs are model A's with ``beta`` replaced by ``beta_B = beta + K/K_BH``:

    .. math:: k_{tb} = \frac{\beta_B - \nu}{\beta_B - \nu^2} K,\quad
              k_{pb} = \frac{1 - \nu}{\beta_B - \nu^2} K,\quad
              k_{tp} = \frac{\nu}{\beta_B - \nu^2} K,

    which tend to model A like ``1/K_BH``. (The appendix instead puts ``K_BH`` in
    series with model A's propellant-to-base spring alone and refits the other two,
    ``Kbar_3 = K - nu Kbar_2`` (A.20), ``Kbar_1 = nu Kbar_2/(1 - nu)`` (A.21, whose OCR
    drops the ``nu``); that meets A.19 but gives the liquid only ``(1 - nu)/K_BH`` of
    bulkhead compliance, short of the series ``1/K_BH`` its text states.)

    Parameters
    ----------
    radius, thickness, height, E, nu, density
        As in :func:`simple_cylinder`.
    bulkhead_stiffness : float
        ``K_BH`` [N/m], > 0 and finite (a rigid bulkhead is model A).
    axial_acceleration : float, optional
        Validated, does not affect the springs (see :func:`simple_cylinder`).

    Returns
    -------
    TankSprings
        ``model == "B"``.

    Raises
    ------
    InputError
        A parameter is out of range, or a result over/underflows double precision.
    """
    for name, value in (("radius", radius), ("thickness", thickness), ("height", height),
                        ("E", E), ("density", density),
                        ("bulkhead_stiffness", bulkhead_stiffness)):
        checks.positive(name, value)
    _check_nu(nu)
    _check_optional_real("axial_acceleration", axial_acceleration)
    K = _membrane_stiffness(radius, thickness, height, E)
    beta_b = FLUID_CG_COEFFICIENT + K / float(bulkhead_stiffness)
    k_tb, k_pb, k_tp = _cylinder_springs(K, float(nu), beta_b)
    return _result(k_tb, k_pb, k_tp, radius, height, density, "B")


def semi_monocoque(
    *,
    radius: float,
    height: float,
    nu: float,
    density: float,
    skin_stiffness: float,
    stringer_stiffness: float,
    axial_acceleration: float | None = None,
) -> TankSprings:
    r"""Model C: skin-stringer cylinder, skin and stringers in parallel (appendix C).

    The skin behaves as the wall of model A with ``K_M = (AE)_skin / h`` (its hoop
    compliance ``R^2/(E t) = 2 pi R^3/(h K_M)`` follows from the same ``E t``); the
    stringers, ``K_s = (AE)_stringer / h``, have negligible radial motion, carry no
    liquid load and add a spring between top and base. Skin and stringers share the top
    and base (they work in parallel between those rings), so

    .. math:: k_{tb} = \frac{\beta - \nu}{\beta - \nu^2} K_M + K_s,\quad
              k_{pb} = \frac{1 - \nu}{\beta - \nu^2} K_M,\quad
              k_{tp} = \frac{\nu}{\beta - \nu^2} K_M,

    with deflections ``x_1 - x_0 = -F/(K_M + K_s)``,
    ``x_p - x_0 = -nu F/(K_M + K_s)`` under the top force and
    ``x_1 - x_0 = -nu M_p a/(K_M + K_s)``,
    ``x_p - x_0 = -(beta/K_M - nu^2 K_s/(K_M (K_M + K_s))) M_p a`` under the liquid
    load. This is :func:`buckled_skin` with an unbuckled skin. (Stringers bonded
    continuously to the skin, rather than joined at the rings, would change only the
    ``nu^2`` term of the last deflection, to ``beta nu^2 K_s/(K_M (K_M + K_s))``: at
    most ``nu^2 (beta - 1)/(beta - nu^2)``, 2.4 % at ``nu = 0.3``, of the liquid's
    compliance.)

    Parameters
    ----------
    radius : float
        ``R`` [m], > 0.
    height : float
        ``h`` [m], liquid height, > 0.
    nu : float
        Poisson's ratio of the skin, in (0, 0.5).
    density : float
        ``rho`` [kg/m^3] of the propellant, > 0.
    skin_stiffness : float
        ``K_M = (AE)_skin / h`` [N/m], > 0.
    stringer_stiffness : float
        ``K_s = (AE)_stringer / h`` [N/m], > 0.
    axial_acceleration : float, optional
        Validated, does not affect the springs (see :func:`simple_cylinder`).

    Returns
    -------
    TankSprings
        ``model == "C"``.

    Raises
    ------
    InputError
        A parameter is out of range, or a result over/underflows double precision.
    """
    for name, value in (("radius", radius), ("height", height), ("density", density),
                        ("skin_stiffness", skin_stiffness),
                        ("stringer_stiffness", stringer_stiffness)):
        checks.positive(name, value)
    _check_nu(nu)
    _check_optional_real("axial_acceleration", axial_acceleration)
    k_tb, k_pb, k_tp = _cylinder_springs(float(skin_stiffness), float(nu),
                                         FLUID_CG_COEFFICIENT)
    return _result(k_tb + float(stringer_stiffness), k_pb, k_tp, radius, height, density,
                   "C")


def buckled_skin(
    *,
    radius: float,
    height: float,
    nu: float,
    density: float,
    skin_stiffness: float,
    effective_skin_stiffness: float,
    stringer_stiffness: float,
    axial_acceleration: float | None = None,
) -> TankSprings:
    r"""Model D: skin-stringer cylinder with a partially buckled skin (appendix D).

    The buckled skin carries axial load with the effective stiffness
    ``K_MB = [(AE)_skin/h]_effective <= K_M``; its Poisson coupling and hoop response
    stay those of the unbuckled skin ``K_M`` (the appendix's eq. A.23 uses ``K_M`` for
    the Poisson bulge). As a two-port between the rings, the skin's flexibility under
    its axial force ``F_MB`` and the liquid load ``W = M_p a`` is then
    ``[[1/K_MB, nu/K_M], [nu/K_M, beta/K_M]]`` (symmetric, as energy requires), and the
    stringers ``K_s`` act in parallel. That reproduces the appendix's constraints

    * ``x_1 - x_0 = -F/(K_MB + K_s)`` (A.22),
    * ``x_p - x_0 = -nu F K_MB/(K_M (K_MB + K_s))`` (A.23),

    and adds the liquid-load case: ``x_1 - x_0 = -nu W K_MB/(K_M (K_MB + K_s))`` (by
    reciprocity with A.23) and
    ``x_p - x_0 = -(beta/K_M - nu^2 K_s K_MB/(K_M^2 (K_MB + K_s))) W``.
    Inverting the skin two-port (``Delta = beta K_M - nu^2 K_MB``) gives Figure 32's
    springs, and ``K_3^*`` and ``K_s`` (both between top and base) add up:

    .. math:: k_{tb} = K_3^* + K_s = \frac{(\beta - \nu) K_M K_{MB}}{\Delta} + K_s,\quad
              k_{pb} = \frac{K_M (K_M - \nu K_{MB})}{\Delta},\quad
              k_{tp} = K_1^* = \frac{\nu K_M K_{MB}}{\Delta}.

    With ``K_MB = K_M`` these are model C. A.22 and A.23 fix only two of the three
    springs; the appendix closes the set by keeping model A's propellant-to-base spring
    ``(2 - 2 nu)/(3 - 2 nu^2) K_M`` and gets ``K_3^* = (3 - 2 nu)/(3 - 2 nu^2) K_MB``
    (A.25) and ``K_1^* = (2 - 2 nu)/(3 - 2 nu^2) nu K_M K_MB/(K_M - nu K_MB)`` (A.26);
    as ``K_MB -> 0`` that choice leaves the liquid ``(beta - nu^2)/(beta (1 - nu))``
    times (1.34 at ``nu = 0.3``) more compliant than the pure hoop value ``beta/K_M`` of a
    skin that carries no axial load, to which the springs here tend.

    Parameters
    ----------
    radius, height, nu, density, stringer_stiffness
        As in :func:`semi_monocoque`.
    skin_stiffness : float
        ``K_M = (AE)_skin / h`` [N/m] of the unbuckled skin, > 0.
    effective_skin_stiffness : float
        ``K_MB`` [N/m], axial stiffness of the partially buckled skin,
        ``0 < K_MB <= K_M``.
    axial_acceleration : float, optional
        Validated, does not affect the springs (see :func:`simple_cylinder`).

    Returns
    -------
    TankSprings
        ``model == "D"``.

    Raises
    ------
    InputError
        A parameter is out of range, or a result over/underflows double precision.
    """
    for name, value in (("radius", radius), ("height", height), ("density", density),
                        ("skin_stiffness", skin_stiffness),
                        ("effective_skin_stiffness", effective_skin_stiffness),
                        ("stringer_stiffness", stringer_stiffness)):
        checks.positive(name, value)
    _check_nu(nu)
    _check_optional_real("axial_acceleration", axial_acceleration)
    km, kmb = float(skin_stiffness), float(effective_skin_stiffness)
    if kmb > km:
        raise InputError("effective_skin_stiffness", effective_skin_stiffness,
                         f"must not exceed skin_stiffness = {km!r} (buckling only softens)")
    n, beta = float(nu), FLUID_CG_COEFFICIENT
    delta = beta * km - n * n * kmb
    k_tb = (beta - n) * km / delta * kmb + float(stringer_stiffness)
    k_pb = km / delta * (km - n * kmb)
    k_tp = n * km / delta * kmb
    return _result(k_tb, k_pb, k_tp, radius, height, density, "D")


# --------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------


def _membrane_stiffness(radius: float, thickness: float, height: float, E: float) -> float:
    """``K = 2 pi R t E / h`` [N/m], the axial stiffness of the wall (A.9)."""
    return 2.0 * math.pi * float(radius) * float(thickness) * float(E) / float(height)


def _cylinder_springs(K: float, nu: float, beta: float) -> tuple[float, float, float]:
    """Springs of flexibility ``[[1, nu], [nu, beta]] / K``: (top-base, prop-base, top-prop)."""
    scale = K / (beta - nu * nu)
    return (beta - nu) * scale, (1.0 - nu) * scale, nu * scale


def _result(k_tb: float, k_pb: float, k_tp: float, radius: float, height: float,
            density: float, model: str) -> TankSprings:
    mass = float(density) * math.pi * float(radius) ** 2 * float(height)
    for name, value in (("k_top_base", k_tb), ("k_prop_base", k_pb), ("k_top_prop", k_tp),
                        ("propellant_mass", mass)):
        # Every factor was checked positive and finite and nu < 0.5 < 1 keeps the
        # numerators positive, so only over/underflow of double precision gets here.
        if not (math.isfinite(value) and value > 0.0):
            raise InputError(name, value, f"model {model} gave a non-finite or non-positive "
                             "value: the inputs' magnitudes over/underflow double precision "
                             "(rescale the units)")
    return TankSprings(k_top_base=k_tb, k_prop_base=k_pb, k_top_prop=k_tp,
                       propellant_mass=mass, model=model)


def _check_optional_real(field: str, value: object) -> None:
    if value is not None:
        checks.finite(field, value)


def _check_nu(value: object) -> None:
    if not 0.0 < checks.finite("nu", value) < 0.5:
        raise InputError("nu", value, "Poisson's ratio must lie strictly inside (0, 0.5)")

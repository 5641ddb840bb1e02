"""Spring-mass analog of lateral sloshing in an upright, flat-bottomed circular cylinder.

Units: consistent (SI in the examples; frequencies in Hz). Heights are measured upward from the
tank bottom along the tank axis; "lateral" is perpendicular to that axis.

The analog replaces the liquid of a tank of radius ``R`` filled to depth ``h`` under an
axial acceleration ``a`` (gravity on the pad, thrust/mass in flight) by a fixed mass
``m_0`` with pitch inertia ``I_0`` rigidly attached at ``H_0`` and, for each kept mode
``n``, a mass ``m_n`` on a lateral spring ``k_n = m_n omega_n^2`` at ``H_n``.  It is the
linear potential-flow analog of Abramson (ed.), NASA SP-106 (1966), ch. 6; Bauer,
NASA TR R-187 (1964); Dodge, "The New Dynamic Behavior of Liquids in Moving Containers",
SwRI (2000), ch. 3; NASA SP-8009 (1968).

Sign and load convention (read this before wiring the analog into a stick model)
--------------------------------------------------------------------------------
A slosh mass displaced ``u_n`` laterally relative to the tank exerts on the tank the
spring force ``k_n u_n`` at height ``H_n`` *and* the moment ``m_n a u_n`` of its own
apparent weight ``m_n a`` acting at the lateral offset ``u_n``.  That second term is not
optional: without it the quasi-static moment about the tank bottom is short by
``sum m_n L_n a_lat`` (= ``m_L R^2 / (4 h)`` times the lateral acceleration when all
modes are kept), which is the moment of the liquid's centre-of-gravity shift when its
free surface tilts.  A spring-mass carrying its weight moment is identical to a pendulum
of length ``L_n = a / omega_n^2`` hinged at ``hinge_height = H_n + L_n``; either form may
be used.  More generally the analog is equivalent to the liquid when every analog mass
is subjected to the same apparent-gravity field as the liquid (a lateral component, e.g.
from tilting the tank in a fixed gravity field, forces the slosh masses like a lateral
acceleration).  The analog is undamped: add ``c_n = 2 zeta omega_n m_n`` in parallel
with ``k_n``, e.g. with ``zeta`` from :func:`sloshing_damping_smooth_wall`.

For shallow tanks (``h/R`` below about 0.7 with one mode) the CG-preserving ``H_0`` lies
above the free surface; that is a property of the analog, not an error.

In the stick model of :mod:`beams.conventions` (station ``x`` from the nose, positive
aft, tank bottom at ``x_b`` aft of its liquid) the slosh masses go at ``x_b - H_n`` and
the fixed mass, a point mass with rotary inertia ``I_0``, at ``x_b - H_0`` (or spread
along the tank as line masses of the same mass, CG and inertia: :mod:`beams.liquid`); the
``a_x m psi zeta`` coupling of the stick model's slosh spring-mass is the weight moment
above.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import numpy.typing as npt
from scipy.special import jnp_zeros

from fem import checks
from fem.compare import read_only, summary_repr

FloatArray = npt.NDArray[np.float64]

#: Number of Bessel roots summed in the liquid pitch-inertia series (see
#: :func:`pitch_inertia_ratio` for the truncation error).
SERIES_TERMS = 2000

#: Smooth-wall logarithmic-decrement constant of Mikishev & Dorozhkin (1961).
_MD_DECREMENT = 4.98


@dataclass(frozen=True, eq=False)
class SloshAnalog:
    """Spring-mass analog of the liquid in one tank (all heights above the tank bottom).

    Array fields have one entry per kept slosh mode ``n = 1..n_modes`` and are read-only.
    Equality is identity (``eq=False``): the arrays make field-wise ``==`` ambiguous.

    Attributes
    ----------
    liquid_mass : float
        ``m_L = rho pi R^2 h`` [kg].
    slosh_mass : ndarray
        ``m_n`` [kg].
    stiffness : ndarray
        ``k_n = m_n omega_n^2`` [N/m].
    frequency : ndarray
        ``f_n = omega_n / (2 pi)`` [Hz].
    slosh_height : ndarray
        ``H_n`` [m], height of the spring and of ``m_n`` above the tank bottom.
    fixed_mass : float
        ``m_0 = m_L - sum m_n`` [kg].
    fixed_height : float
        ``H_0`` [m], chosen so that ``m_0 H_0 + sum m_n H_n = m_L h / 2``.
    fixed_inertia : float
        ``I_0`` [kg m^2], pitch inertia of ``m_0`` about its own location, chosen so that
        ``I_0 + m_0 (H_0 - h/2)^2 + sum m_n (H_n - h/2)^2 = liquid_inertia``.
    pendulum_length : ndarray
        ``L_n = a / omega_n^2`` [m]; also the lateral offset per radian of tank tilt at
        which the slosh mass hangs in static equilibrium.
    hinge_height : ndarray
        ``H_n + L_n = h - (R/xi_n)[tanh(xi_n h/2R) - csch(xi_n h/R)]`` [m], hinge of the
        equivalent pendulum.
    liquid_inertia : float
        ``I_F`` [kg m^2], effective pitch inertia of the liquid about its centre of
        gravity (``h/2``) that the analog with its slosh masses locked reproduces.
    fill_height : float
        ``h`` [m].
    axial_acceleration : float
        ``a`` [m/s^2] used to build the analog; ``k_n`` and ``f_n**2`` scale with it.
    """

    liquid_mass: float
    slosh_mass: FloatArray
    stiffness: FloatArray
    frequency: FloatArray
    slosh_height: FloatArray
    fixed_mass: float
    fixed_height: float
    fixed_inertia: float
    pendulum_length: FloatArray
    hinge_height: FloatArray
    liquid_inertia: float
    fill_height: float
    axial_acceleration: float

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays

    @property
    def n_modes(self) -> int:
        """Number of slosh masses kept."""
        return int(self.slosh_mass.size)

    @property
    def angular_frequency(self) -> FloatArray:
        """``omega_n`` [rad/s]."""
        return 2.0 * np.pi * self.frequency

    @property
    def cg_height(self) -> float:
        """Height of the liquid centre of gravity above the tank bottom, ``h/2`` [m]."""
        return 0.5 * self.fill_height


def bessel_roots(n_modes: int) -> FloatArray:
    """Roots ``xi_1 < xi_2 < ...`` of ``J1'(xi) = 0`` (1.8412, 5.3314, 8.5363, ...).

    Parameters
    ----------
    n_modes : int
        How many roots, >= 1.

    Returns
    -------
    ndarray
        Read-only array of the first ``n_modes`` roots, from ``scipy.special.jnp_zeros``.
    """
    checks.integer("n_modes", n_modes, minimum=1)
    return _roots(int(n_modes))


def _roots(count: int) -> FloatArray:
    return _root_table(max(count, SERIES_TERMS))[:count]


# The roots are mathematical constants and the pitch-inertia series needs 2000 of them
# (jnp_zeros takes tens of ms): memoizing this read-only table is the one cache here.
@lru_cache(maxsize=4)
def _root_table(count: int) -> FloatArray:
    xi = np.asarray(jnp_zeros(1, count), dtype=np.float64)
    xi.setflags(write=False)
    return xi


def frequency_parameter(h_over_r: float, xi: FloatArray) -> FloatArray:
    """``omega_n^2 R / a = xi_n tanh(xi_n h / R)`` (SP-106 ch. 2; Dodge 2000 ch. 3)."""
    checks.positive("h_over_r", h_over_r)
    return xi * np.tanh(xi * h_over_r)


def slosh_mass_fraction(h_over_r: float, xi: FloatArray) -> FloatArray:
    """``m_n / m_L = 2 tanh(xi_n h/R) / (xi_n (xi_n^2 - 1) h/R)`` (SP-106 ch. 6).

    Written as ``(2 / (xi^2 - 1)) tanh(x) / x`` with ``x = xi h/R``, finite for any depth;
    the fractions of all modes sum to 1 as ``h/R -> 0``.
    """
    checks.positive("h_over_r", h_over_r)
    x = xi * h_over_r
    return 2.0 / (xi**2 - 1.0) * _tanh_over(x)


def slosh_height_ratio(h_over_r: float, xi: FloatArray) -> FloatArray:
    """``H_n / h = 1 - tanh(y_n) / y_n`` with ``y_n = xi_n h / (2R)``.

    That is ``H_n = h - (2R/xi_n) tanh(xi_n h / 2R)``: the height of a slosh mass that
    carries its own weight moment (see the module docstring); Dodge (2000) ch. 3.
    """
    checks.positive("h_over_r", h_over_r)
    return _one_minus_tanh_over(0.5 * xi * h_over_r)


def pitch_inertia_ratio(h_over_r: float) -> float:
    """Effective liquid pitch inertia about its CG, ``I_F / (m_L R^2)``.

    ``I_F = m_L [ (3R^2 + h^2)/12 - R^2 sum_n 8 (1 - tanh(y_n)/y_n) / (xi_n^2 (xi_n^2-1)) ]``
    with ``y_n = xi_n h / (2R)`` (derivation in :func:`cylindrical_tank_slosh`).  Using
    ``sum_n 8 / (xi_n^2 (xi_n^2 - 1)) = 1`` (Parseval) it is evaluated as
    ``(3R^2 + h^2)/12 - R^2 + (16 R^3/h) sum_n tanh(y_n) / (xi_n^3 (xi_n^2 - 1))``, whose
    terms fall off like ``xi_n^-5`` (like ``xi_n^-4`` only while ``y_n < 1``); summing
    ``SERIES_TERMS`` roots leaves an error below 4e-12 ``m_L R^2`` (below 1e-14 for
    ``h/R >= 0.1``).  Limits: ``I_F -> m_L R^2 / 4`` (rigid disc) as ``h/R -> 0``;
    ``I_F = m_L [(3R^2 + h^2)/12 - R^2 + c R^3 / h]`` up to terms of order
    ``exp(-xi_1 h/R)`` as ``h/R -> oo``, ``c = sum 16 / (xi_n^3 (xi_n^2 - 1)) = 1.0769``.
    """
    checks.positive("h_over_r", h_over_r)
    xi = _roots(SERIES_TERMS)
    terms = np.tanh(0.5 * xi * h_over_r) / (xi**3 * (xi**2 - 1.0))
    series = 16.0 / h_over_r * float(np.sum(terms[::-1]))
    return (h_over_r**2 / 12.0 - 0.75) + series


def cylindrical_tank_slosh(
    radius: float,
    fill_height: float,
    density: float,
    axial_acceleration: float,
    n_modes: int = 1,
) -> SloshAnalog:
    """Spring-mass slosh analog of an upright, flat-bottomed circular cylindrical tank.

    Parameters
    ----------
    radius : float
        Tank radius ``R`` [m], > 0.
    fill_height : float
        Liquid depth ``h`` above the flat bottom [m], > 0.
    density : float
        Liquid density ``rho`` [kg/m^3], > 0.
    axial_acceleration : float
        Apparent gravity along the tank axis, pointing bottom-ward, ``a`` [m/s^2], > 0
        (9.80665 on the pad; the local thrust acceleration in flight).
    n_modes : int, optional
        Slosh masses kept (antisymmetric modes ``n = 1..n_modes``), default 1.  The
        modes not kept are locked to the tank: their masses, first moments and inertias
        are merged into ``m_0``, ``H_0`` and ``I_0``.

    Returns
    -------
    SloshAnalog

    Raises
    ------
    InputError
        If a length, density or acceleration is not a finite number > 0, or
        ``n_modes`` is not an integer >= 1.

    Notes
    -----
    *Potential flow.*  Linear, inviscid, irrotational liquid; free surface ``z = h`` with
    ``Phi_tt + a Phi_z = 0``.  The lateral (``cos theta``) modes are
    ``J1(xi_n r/R) cosh(xi_n z/R)`` with ``J1'(xi_n) = 0``, giving
    ``omega_n^2 = (a xi_n / R) tanh(xi_n h/R)`` (Abramson 1966 ch. 2).

    *Translation.*  For a lateral tank motion ``X(t)`` write
    ``Phi = X' r cos(theta) + sum C_n' J1 cosh cos(theta)`` and expand
    ``r = sum a_n J1(xi_n r/R)``, ``a_n = 2R / ((xi_n^2 - 1) J1(xi_n))``; then
    ``C_n'' + omega_n^2 C_n = -a_n X''``, the oscillator equation of a slosh mass with
    ``u_n = C_n / a_n``.  Integrating ``-rho Phi_t`` over the wall gives
    ``F = -m_L X'' - sum m_n u_n''`` and hence ``m_n`` (SP-106 ch. 6).  The moment about
    the bottom centre, wall *and bottom* pressure included (a stick-model beam carries
    the whole tank), is

        ``M = -m_L X'' (h/2 + R^2/(4h)) - sum m_n u_n'' (H_n + L_n)``.

    The ``R^2/(4h)`` term is the bottom pressure of the rigid-translation potential,
    i.e. the weight moment of the tilted free surface.  An analog whose slosh masses
    carry their weight moment ``m_n a u_n`` reproduces ``M`` exactly with the masses at
    ``H_n = h - (2R/xi_n) tanh(xi_n h/2R)`` and ``m_0`` at the CG-preserving ``H_0``
    (using ``sum m_n L_n = m_L R^2/(4h)``, which follows from Parseval's identity
    ``sum 1/(xi_n^2 (xi_n^2 - 1)) = 1/8``).  ``H_n + L_n`` equals
    ``h - (R/xi_n)[tanh(xi_n h/2R) - csch(xi_n h/R)]``, the hinge height of the
    equivalent pendulum; that "csch" height is *not* the height of a spring-mass whose
    fixed mass preserves the CG.

    *Pitch and I_0.*  Pitch the tank about a transverse axis.  The wall and bottom
    conditions ``d Phi/dn = v.n`` plus the free surface give the liquid moment as an
    inertia term, the slosh-mode terms and hydrostatic terms.  At high frequency the
    analog's slosh masses stay at rest in inertial space, so the analog's pitch inertia
    about the CG tends to ``I_0 + m_0 (H_0 - h/2)^2``; the liquid's tends to the
    impulsive inertia ``J_inf`` of the Stokes-Zhukovsky-type potential of the rotating
    container with ``Phi = 0`` on the free surface.  Matching (all modes kept) and adding
    the locked slosh masses gives the effective inertia matched by the SP-106 and
    Dodge (2000) analogs

        ``I_F = J_inf + sum_n m_n (H_n - h/2)^2
              = m_L [(3R^2 + h^2)/12 - R^2 sum_n 8 (1 - tanh(y_n)/y_n)/(xi_n^2 (xi_n^2-1))]``

    with ``y_n = xi_n h/(2R)``.  Then

        ``I_0 = I_F - m_0 (H_0 - h/2)^2 - sum_{n <= n_modes} m_n (H_n - h/2)^2``.

    Because ``I_0`` of the complete analog is ``J_inf`` about ``H_0`` (a kinetic energy)
    and locking modes only adds point-mass inertia, ``I_0 >= 0`` for every depth.  For
    ``h/R -> 0``, ``I_0 -> m_L R^2/4``, the rigid-disc value (the bottom carries the thin
    layer up and down); for ``h/R -> oo``, ``I_0 / I_rigid = 1 - 3 s R/h + O((R/h)^2)``
    with ``s = sum_{n <= n_modes} 2/(xi_n (xi_n^2 - 1))`` and
    ``I_rigid = m_L (3R^2 + h^2)/12``; the smallest ``I_0 / I_rigid`` (about 0.12)
    is near ``h/R = 1.4``.

    *Truncation.*  Keeping ``N`` modes and locking the rest is exact in mass, CG and
    ``I_F``.  It leaves a quasi-static moment defect ``sum_{n>N} m_n L_n`` times the
    lateral acceleration (0.31 % of ``m_L R^2/h`` for ``N = 1``; i.e. 1.2 % of the
    free-surface term) and treats the locked modes as rigid at high frequency.

    Examples
    --------
    A 1.5 m radius tank of LOX (1141 kg/m^3) filled to 3 m at 2 g:

    >>> tank = cylindrical_tank_slosh(1.5, 3.0, 1141.0, 2 * 9.80665)
    >>> round(float(tank.slosh_mass[0] / tank.liquid_mass), 4)
    0.227
    >>> round(float(tank.frequency[0]), 4)
    0.7804
    >>> round(tank.fixed_inertia / (tank.liquid_mass * 1.5**2), 4)
    0.0951
    """
    checks.positive("radius", radius)
    checks.positive("fill_height", fill_height)
    checks.positive("density", density)
    checks.positive("axial_acceleration", axial_acceleration)
    checks.integer("n_modes", n_modes, minimum=1)
    r, h, a = float(radius), float(fill_height), float(axial_acceleration)
    n = int(n_modes)

    h_over_r = h / r
    xi = _roots(n)
    liquid_mass = float(density) * math.pi * r**2 * h
    slosh_mass = liquid_mass * slosh_mass_fraction(h_over_r, xi)
    omega2 = a / r * frequency_parameter(h_over_r, xi)
    slosh_height = h * slosh_height_ratio(h_over_r, xi)
    pendulum_length = a / omega2

    fixed_mass = liquid_mass - float(np.sum(slosh_mass))
    cg = 0.5 * h
    fixed_height = (liquid_mass * cg - float(np.sum(slosh_mass * slosh_height))) / fixed_mass
    liquid_inertia = liquid_mass * r**2 * pitch_inertia_ratio(h_over_r)
    fixed_inertia = (
        liquid_inertia
        - fixed_mass * (fixed_height - cg) ** 2
        - float(np.sum(slosh_mass * (slosh_height - cg) ** 2))
    )
    return SloshAnalog(
        liquid_mass=liquid_mass,
        slosh_mass=_frozen(slosh_mass),
        stiffness=_frozen(slosh_mass * omega2),
        frequency=_frozen(np.sqrt(omega2) / (2.0 * np.pi)),
        slosh_height=_frozen(slosh_height),
        fixed_mass=fixed_mass,
        fixed_height=fixed_height,
        fixed_inertia=fixed_inertia,
        pendulum_length=_frozen(pendulum_length),
        hinge_height=_frozen(slosh_height + pendulum_length),
        liquid_inertia=liquid_inertia,
        fill_height=h,
        axial_acceleration=a,
    )


def sloshing_damping_smooth_wall(
    radius: float,
    fill_height: float,
    kinematic_viscosity: float,
    axial_acceleration: float,
) -> float:
    """First-mode viscous damping ratio of a smooth-walled, unbaffled cylinder.

    Mikishev & Dorozhkin (1961) correlation as given by Abramson (ed.), NASA SP-106
    (1966) ch. 4 and Dodge (2000) ch. 4:

        ``delta = 4.98 nu^(1/2) R^(-3/4) a^(-1/4) [1 + (0.318 / sinh(1.84 h/R))
        (1 + (1 - h/R) / cosh(1.84 h/R))]``,  ``zeta = delta / (2 pi)``,

    ``delta`` being the logarithmic decrement.  For deep tanks ``zeta -> 0.79 Ga^(-1/2)``
    with the Galileo number ``Ga = a^(1/2) R^(3/2) / nu``.  It is an empirical fit for
    a clean wall; baffles, roughness and large amplitudes raise the damping.

    Parameters
    ----------
    radius : float
        Tank radius ``R`` [m], > 0.
    fill_height : float
        Liquid depth ``h`` [m], > 0.
    kinematic_viscosity : float
        ``nu`` [m^2/s], > 0 (water at 20 C: 1.0e-6).
    axial_acceleration : float
        ``a`` [m/s^2], > 0.

    Returns
    -------
    float
        Damping ratio ``zeta`` (fraction of critical) of the first slosh mode.

    Raises
    ------
    InputError
        If an argument is not a finite number > 0.

    Examples
    --------
    >>> round(sloshing_damping_smooth_wall(0.5, 1.0, 1.0e-6, 9.80665), 7)
    0.0007647
    """
    checks.positive("radius", radius)
    checks.positive("fill_height", fill_height)
    checks.positive("kinematic_viscosity", kinematic_viscosity)
    checks.positive("axial_acceleration", axial_acceleration)
    r, h = float(radius), float(fill_height)
    nu, a = float(kinematic_viscosity), float(axial_acceleration)
    u = 1.84 * h / r
    e = math.exp(-u)  # overflow-free 1/sinh and 1/cosh for deep tanks
    inv_sinh = 2.0 * e / -math.expm1(-2.0 * u)
    inv_cosh = 2.0 * e / (1.0 + e * e)
    depth_factor = 1.0 + 0.318 * inv_sinh * (1.0 + (1.0 - h / r) * inv_cosh)
    decrement = _MD_DECREMENT * math.sqrt(nu) * r**-0.75 * a**-0.25 * depth_factor
    return float(decrement / (2.0 * math.pi))


def _tanh_over(x: FloatArray) -> FloatArray:
    """``tanh(x) / x`` for ``x > 0``."""
    return np.tanh(x) / x


def _one_minus_tanh_over(y: FloatArray) -> FloatArray:
    """``1 - tanh(y)/y`` for ``y > 0``, by its Taylor series below 1e-2 (no cancellation)."""
    y = np.asarray(y, dtype=np.float64)
    small = y < 1.0e-2
    safe = np.where(small, 1.0, y)
    y2 = np.where(small, y * y, 0.0)
    series = y2 / 3.0 - 2.0 * y2**2 / 15.0 + 17.0 * y2**3 / 315.0
    return np.where(small, series, 1.0 - np.tanh(safe) / safe)


def _frozen(values: FloatArray) -> FloatArray:
    out = np.array(values, dtype=np.float64)
    out.setflags(write=False)
    return out

"""Release study: the case matrix of seed 001 Fig. 22 on a vehicle's longitudinal model.

Cases (thrust builds up as a raised cosine over the vehicle's rise time):

* **A** release at a low thrust (below the weight: the missile waits on the launcher
  until the thrust exceeds its weight, then lifts off softly);
* **B** release at an intermediate thrust (above the weight: lift-off at release);
* **C** case B without damping;
* **D** release at full thrust after the build-up transients have died out; the seed
  notes this equals a step load ``T - W`` on the free-free missile, which is checked
  here against an independent modal solution of exactly that problem.

Loads are the maximum compressive (and tensile) axial loads in every spring after
release (post-launch), including the static weight preload and the dashpot forces: with
``method="peaks"`` (the default) the exact extrema between the output samples
(:class:`spring_mass.transient.SpringPeaks`), and so is the modal step reference of case D
(:func:`step_modal`, :mod:`fem.peaks`); ``method="sampled"`` reads the cases' maxima on
the samples (the method before issue 13).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.peaks import Extremes, FirstOrderHold, HeldHistory, OutputMap
from fem.transient import ModalTransient
from loads.frames import to_frame
from loads.options import ThrustOptions, merged
from loads.units import UnitSystem
from loads.vehicle import Vehicle
from loads.vehicle.longitudinal import LongitudinalModel, longitudinal_model
from spring_mass.chain import Chain
from spring_mass.damping import complex_damping
from spring_mass.modal import held_static_loads
from spring_mass.thrust import Release
from spring_mass.transient import Transient, peak_step, release_from_hold, simulate


@dataclass(frozen=True)
class SpringRow:
    """One spring: name, station, the largest post-release compression and tension of
    each case (forces, both positive where they occur; a negative maximum compression
    means the spring stays in tension), and the step references of case D."""

    spring: str
    station: float
    max_compression: dict[str, float]
    max_tension: dict[str, float]
    step_exact: float
    step_modal: float


@dataclass(frozen=True)
class ReleaseCase:
    name: str
    description: str
    transient: Transient
    max_compression: np.ndarray
    max_tension: np.ndarray

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class ReleaseStudy:
    """The four cases, the free-free step reference of case D, and the model.

    step_reference : max compression, ``T - W`` step on the free missile (exact);
    step_modal : the same by uncoupled modal superposition (seed eqs. 62-63).
    """

    model: LongitudinalModel
    cases: tuple[ReleaseCase, ...]
    step_reference: np.ndarray
    step_modal: np.ndarray
    units: UnitSystem | None = None
    options: ThrustOptions | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    @property
    def spring_names(self) -> tuple[str, ...]:
        return self.cases[0].transient.spring_names

    @property
    def stations(self) -> np.ndarray:
        return self.cases[0].transient.spring_stations

    def rows(self) -> list[SpringRow]:
        """One row per spring (see :class:`SpringRow`)."""
        return [SpringRow(name, float(self.stations[j]),
                          {c.name: float(c.max_compression[j]) for c in self.cases},
                          {c.name: float(c.max_tension[j]) for c in self.cases},
                          float(self.step_reference[j]), float(self.step_modal[j]))
                for j, name in enumerate(self.spring_names)]

    def to_frame(self) -> Any:
        """:meth:`rows` flattened: one column per case and quantity."""
        flat = [{"spring": r.spring, "station": r.station,
                 **{f"{k}_max_compression": v for k, v in r.max_compression.items()},
                 **{f"{k}_max_tension": v for k, v in r.max_tension.items()},
                 "step_exact": r.step_exact, "step_modal": r.step_modal} for r in self.rows()]
        f = self.units.force if self.units else ""
        return to_frame(flat, {k: f for k in flat[0] if k not in ("spring", "station")}
                        | {"station": self.units.length if self.units else ""})


def release_study(vehicle: Vehicle, options: ThrustOptions | None = None,
                  **overrides: Any) -> ReleaseStudy:
    """Run cases A-D on the vehicle's longitudinal model.

    Options (:class:`~loads.options.ThrustOptions`; default the vehicle's
    ``[analysis.thrust]``): the release thrust fractions of cases A and B; ``method``,
    "peaks" (default: exact propagation on a coarse output grid, the exact peak of every
    spring load between samples) or "sampled" (the fine-step propagation with maxima
    read on the samples); ``dt``, the output interval, default an eighth ("peaks") or a
    twentieth ("sampled") of the period of the chain's highest mode (an instantaneous
    release excites every mode: sampled 20 times per period a crest is read within
    1 - cos(pi/20) = 1.2 %; with "peaks" the interval only sets the output's
    resolution); ``post_release``, the time simulated after release, default 10 periods
    of the first free-free axial mode.
    """
    opts = merged(options or vehicle.options(ThrustOptions), overrides)
    return release_cases(longitudinal_model(vehicle), opts, vehicle.units)


def release_cases(model: LongitudinalModel, options: ThrustOptions | None = None,
                  units: UnitSystem | None = None) -> ReleaseStudy:
    """Cases A-D of :func:`release_study` on a longitudinal model (a chain, its damping
    calibration and thrust curve), e.g. one built without a vehicle file."""
    opts = options or ThrustOptions()
    damped = model
    method = "peaks" if opts.method == "peaks" else "exact"
    dt = opts.dt
    post = opts.post_release
    if post is None:
        f1 = damped.chain.modes("free", 1).frequency[-1]
        post = 10.0 / f1
    low, mid = opts.low_release, opts.intermediate_release
    undamped = damped.chain.undamped()
    curve = damped.thrust
    full, weight = curve.full, damped.chain.weight
    settle = _settling_time(damped)
    specs = [
        (
            "A",
            f"release at {low:.0%} thrust ({low * full / weight:.2f} W)",
            damped.chain,
            Release(thrust=low * full),
        ),
        (
            "B",
            f"release at {mid:.0%} thrust ({mid * full / weight:.2f} W)",
            damped.chain,
            Release(thrust=mid * full),
        ),
        ("C", "as B, undamped", undamped, Release(thrust=mid * full)),
        (
            "D",
            f"full thrust, released at {settle:.1f} s after the transients",
            damped.chain,
            Release(time=settle),
        ),
    ]
    cases = []
    for name, text, chain, release in specs:
        t_rel = release.instant(curve)
        # Case A waits on the launcher until the thrust exceeds the weight.
        t_go = max(t_rel, curve.time_at(weight)) if curve.full > weight else t_rel
        tr = simulate(chain, curve, release, duration=t_go + post, dt=dt, method=method)
        comp, tens = _post_release_extremes(tr)
        cases.append(ReleaseCase(name, text, tr, comp, tens))
    exact = release_from_hold(damped.chain, full, post, dt, method=method)
    # The modal reference's peaks are exact between samples at any step: the coarse
    # output step of method "peaks" is enough (it only sets how many steps are screened).
    dt_modal = peak_step(damped.chain) if dt is None else dt
    return ReleaseStudy(damped, tuple(cases), _post_release_extremes(exact)[0],
                        step_modal(damped.chain, full, dt_modal, post), units, opts)


def _post_release_extremes(tr: Transient) -> tuple[np.ndarray, np.ndarray]:
    """Max compression and max tension of every spring from the release on: the exact
    peaks where the method found them, else the maxima on the output instants."""
    if tr.peaks is not None:
        return tr.peaks.compression, tr.peaks.tension
    return tr.max_compression(after=tr.release_time)[0], tr.max_tension(after=tr.release_time)[0]


def _settling_time(model: LongitudinalModel) -> float:
    """Rise time plus the time for the least-damped target mode to decay to 1 %."""
    rise = float(model.thrust.time[-1])
    cal = model.calibration
    if cal is None:
        return rise + 5.0
    zeta_w = np.min(cal.achieved * 2 * np.pi * cal.frequency)
    return rise + float(np.log(100.0) / zeta_w)


def step_modal(chain: Chain, thrust: float, dt: float, duration: float) -> np.ndarray:
    """Max compression of every spring when a free-free missile, prestressed by full
    thrust on the hold-down, is released: the held static loads plus the response to a
    step ``T - W`` at the base, by modal superposition with the complex-mode damping
    ratios and no damping coupling (the seed's modal solution); the true largest value
    over ``[0, duration]``, between the samples ``dt`` apart included
    (:func:`step_response_extremes`)."""
    static = held_static_loads(chain, thrust)
    return static + step_response_extremes(chain, thrust - chain.weight, dt,
                                           duration).maximum


def step_response_extremes(chain: Chain, step: float, dt: float,
                           duration: float) -> Extremes:
    """Extremes (n_springs,) of the dynamic spring compressions of
    :func:`spring_mass.modal.step_response_loads` (a step force ``step`` pulling the free
    missile's base forward from ``t = 0``, dashpots in parallel included), at every time
    of ``[0, duration]``, not only at the samples.

    The modal solution (:class:`fem.transient.ModalTransient`, the force constant) is
    exact between samples, and a spring load ``k (x_f - x_a) + c (v_f - v_a)`` is linear
    in the modal state ``[q, q']`` through the mode shapes: :mod:`fem.peaks` finds its
    crests between samples."""
    modes = chain.modes("free")
    zeta = complex_damping(chain, "free")
    phi = modes.shapes
    omega = np.where(np.arange(chain.n) < modes.n_rigid, 0.0, modes.omega)
    force = np.zeros(chain.n)
    force[chain.base] = -step
    modal = phi.T @ force
    n_steps = int(round(duration / dt)) + 1
    res = ModalTransient(omega, zeta, dt).solve(np.repeat(modal[:, None], n_steps, axis=1))
    held = HeldHistory(FirstOrderHold.modal(omega, zeta, modal[:, None], dt),
                       np.vstack([res.q, res.qd]), np.ones((1, n_steps)))
    eye = np.eye(chain.n)
    stiff = chain.spring_compression(eye).T                       # (n_springs, n_nodes)
    damp = chain.spring_compression(np.zeros_like(eye), eye).T
    return held.extremes(OutputMap(np.hstack([stiff @ phi, damp @ phi])))

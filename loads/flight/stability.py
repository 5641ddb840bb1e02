"""Stability of the coupled in-flight model: closed-loop poles with damping, and the
open-loop frequency response at the actuator command with margins per loop (rigid body,
slosh, bending), computed with python-control; for an open-loop (fin-stabilized,
uncontrolled or coasting) model, its poles and the airframe's margins.

Each closed-loop pole is labelled by the uncoupled pole it grew from (an optimal
one-to-one assignment, :func:`scipy.optimize.linear_sum_assignment`, on the distance
``|s - s_ref| / (1 + |s_ref|)``): the uncontrolled rigid-body roots, each mode's
``-zeta w +- i w sqrt(1 - zeta^2)``, the servo-engine block with the airframe held,
and the compensation's poles.

Margins come from the loop broken at ``delta_c`` (negative-feedback convention,
:meth:`FlightModel.loop_transfer`), on a dense logarithmic frequency grid (python-control
FRD crossings). Bands: *rigid* below 0.7 x the lowest slosh frequency, *slosh* up to the
geometric mean of the highest slosh and the first bending frequency, *bending* above. In
each band, a loop whose gain stays below 1 at every mode peak is *gain-stabilized* (its
margin is ``-20 log10 |L|`` at the peak); one that crosses 1 is *phase-stabilized* (its
margin is the smallest phase margin at its crossings).

Open loop (:class:`AirframeStability`)
--------------------------------------
What a stability engineer asks of a rocket that does not steer with its thrust:

* static margin ``(x_cp - x_cg) / d`` in calibers (``d`` the largest bay diameter of the
  flying stack) and ``mu_alpha = N_alpha (x_cg - x_cp) / I``: statically stable
  (weathercock-stable) when the centre of pressure lies aft of the CG, margin > 0 and
  ``mu_alpha < 0``;
* the weathercock (short-period) pair: with the rigid cubic of the module
  :mod:`loads.flight.model`'s rigid partition, ``s^3 + N/(M V) s^2 - mu_alpha s +
  mu_alpha T/(M V) = 0``, two roots are the weathercock pair, ``s^2 + (N + T)/(M V) s -
  mu_alpha`` to first order, and the third the *drift* root near ``T / (M V)``: the
  lateral velocity of a flight path tilted by ``gamma`` grows as ``a_x gamma`` because the
  speed grows, which the constant-speed linearization does not see (the flight-path
  angle itself is neutral). It is reported and not counted as an instability; while
  coasting it is 0. From the coupled pair ``s_1, s_2``: ``w = sqrt(s_1 s_2)``, ``zeta =
  -(s_1 + s_2) / (2 w)``, or, when ``s_1 s_2 <= 0``, the divergence rate ``max Re s``;
* each elastic mode's damping with the aerodynamic and thrust coupling, against its
  structural damping: a bending (or slosh) pole in the right half-plane is aeroelastic
  divergence or flutter, flagged.

The open-loop poles are labelled the same way as the closed loop's, against the
uncoupled rigid cubic and the modes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import control as ct
import numpy as np
from scipy.optimize import linear_sum_assignment

from fem.compare import dataclass_eq, read_only, summary_repr
from loads.flight.model import FlightModel
from loads.vehicle.control import ControlSystem

#: Frequency grid of the margins: 0.02-1000 rad/s, 1500 points per decade, so that the
#: step (ln 10 / 1500 = 1.5e-3 relative) is far below the half-power width 2 zeta of the
#: lightest mode (0.01 at zeta = 0.005).
GRID = (2e-2, 1e3, 1500)


@dataclass(frozen=True)
class PoleRow:
    """One closed-loop pole (upper half-plane of a pair): ``s`` (1/s), frequency (Hz,
    damped-natural ``|s| / 2 pi``), damping ratio ``-Re s / |s|``, label, and the
    uncoupled pole it grew from."""

    s: complex
    frequency_hz: float
    damping: float
    label: str
    reference: complex


@dataclass(frozen=True)
class LoopMargin:
    """Margins of one band of the loop broken at the actuator command.

    Attributes
    ----------
    band : ``"rigid"``, ``"slosh"`` or ``"bending"``; band_rad_s (lo, hi).
    stabilization : ``"gain"`` (``|L| < 1`` at every peak) or ``"phase"``; ``"none"``
        if the band holds no mode peak and no crossing.
    peak_gain_db : largest ``20 log10 |L|`` in the band; peak_frequency (rad/s).
    gain_margins_db : ``-20 log10 |L|`` at each -180 deg crossing in the band (negative:
        a gain *reduction* margin, the conditionally stable low-frequency case).
    phase_crossings : rad/s of those crossings.
    phase_margins_deg : at each gain crossover in the band; gain_crossings : rad/s.
    """

    band: str
    band_rad_s: tuple[float, float]
    stabilization: str
    peak_gain_db: float
    peak_frequency: float
    gain_margins_db: tuple[float, ...]
    phase_crossings: tuple[float, ...]
    phase_margins_deg: tuple[float, ...]
    gain_crossings: tuple[float, ...]


@dataclass(frozen=True)
class ModeStability:
    """One elastic mode of the open-loop model: its structural damping ``zeta`` and
    uncoupled frequency, the coupled pole ``s`` (upper half-plane) with its frequency
    (Hz, ``|s| / 2 pi``) and damping ``-Re s / |s|``; ``aero_damping`` the coupled minus
    the structural; ``unstable``: ``Re s > 0`` (divergence or flutter)."""

    label: str
    kind: str
    zeta: float
    uncoupled_hz: float
    s: complex
    frequency_hz: float
    damping: float
    aero_damping: float
    unstable: bool


@dataclass(frozen=True)
class AirframeStability:
    """Static and dynamic stability of the open-loop airframe (module docstring).

    Attributes
    ----------
    static_margin : ``(x_cp - x_cg) / d`` (calibers); reference_diameter ``d``;
        center_of_pressure, cg : stations.
    mu_alpha : 1/s^2, > 0 statically unstable; statically_stable : ``mu_alpha < 0``.
    weathercock_rad_s, weathercock_damping : of the coupled weathercock pair (None when
        it diverges); divergence_rate : its largest ``Re s`` when > 0 (1/s), else None.
    drift : the drift pole (1/s; near ``T / (M V)``, 0 while coasting).
    modes : per elastic mode, frequency order.
    """

    static_margin: float
    reference_diameter: float
    center_of_pressure: float
    cg: float
    mu_alpha: float
    statically_stable: bool
    weathercock_rad_s: float | None
    weathercock_damping: float | None
    divergence_rate: float | None
    drift: complex
    modes: tuple[ModeStability, ...]

    @property
    def unstable_modes(self) -> tuple[ModeStability, ...]:
        return tuple(m for m in self.modes if m.unstable)

    def as_json(self) -> dict[str, Any]:
        return {"static_margin_calibers": self.static_margin,
                "reference_diameter": self.reference_diameter,
                "center_of_pressure": self.center_of_pressure, "cg": self.cg,
                "mu_alpha": self.mu_alpha, "statically_stable": self.statically_stable,
                "weathercock_rad_s": self.weathercock_rad_s,
                "weathercock_damping": self.weathercock_damping,
                "divergence_rate": self.divergence_rate,
                "drift": {"real": self.drift.real, "imag": self.drift.imag},
                "modes": [{"label": m.label, "kind": m.kind, "zeta": m.zeta,
                           "uncoupled_hz": m.uncoupled_hz, "real": m.s.real,
                           "imag": m.s.imag, "frequency_hz": m.frequency_hz,
                           "damping": m.damping, "aero_damping": m.aero_damping,
                           "unstable": m.unstable} for m in self.modes]}

    def lines(self) -> list[str]:
        wc = (f"weathercock {self.weathercock_rad_s:.4g} rad/s, damping "
              f"{self.weathercock_damping:.4f}" if self.weathercock_rad_s is not None
              else f"weathercock DIVERGENCE at {self.divergence_rate:.4g} 1/s")
        out = [f"static margin {self.static_margin:.3f} calibers (x_cp - x_cg over d = "
               f"{self.reference_diameter:g}), mu_alpha = {self.mu_alpha:.4f} 1/s^2: "
               + ("statically stable" if self.statically_stable
                  else "statically UNSTABLE (centre of pressure forward of the CG)"),
               f"{wc}; drift root {self.drift.real:.4g} 1/s (not an instability)",
               f"{'mode':>12} {'f0 (Hz)':>9} {'f (Hz)':>9} {'zeta_s':>8} {'zeta':>9} "
               f"{'aero dz':>9}"]
        for m in self.modes:
            out.append(f"{m.label:>12} {m.uncoupled_hz:9.3f} {m.frequency_hz:9.3f} "
                       f"{m.zeta:8.4f} {m.damping:9.5f} {m.aero_damping:9.5f}"
                       + ("  UNSTABLE (aeroelastic divergence/flutter)" if m.unstable
                          else ""))
        return out


@dataclass(frozen=True)
class StabilityTable:
    """Poles and margins of one flight model.

    loop, note : the model's (``"closed"``: closed-loop poles and the loop margins;
        ``"open"``: the open-loop poles and :attr:`airframe`, no margins, no loop
        response).
    stable : every closed-loop pole has ``Re s < 0`` (open loop: every pole but the
        drift root).
    open_loop_unstable : number of open-loop (loop-transfer) poles with ``Re s > 0``
        (open loop: the poles other than the drift root with ``Re s > 0``).
    compensation_unstable : the user's ``G_c`` has a right-half-plane pole.
    airframe : the open-loop margins (None for the closed loop).
    """

    label: str
    poles: tuple[PoleRow, ...]
    margins: tuple[LoopMargin, ...]
    stable: bool
    open_loop_unstable: int
    compensation_unstable: bool
    omega: np.ndarray
    loop_response: np.ndarray
    loop: str = "closed"
    note: str = ""
    airframe: AirframeStability | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def as_json(self) -> dict[str, Any]:
        return {
            "label": self.label,
            "loop": self.loop,
            "note": self.note,
            "stable": self.stable,
            "open_loop_unstable_poles": self.open_loop_unstable,
            "compensation_unstable": self.compensation_unstable,
            "poles": [{"real": p.s.real, "imag": p.s.imag, "frequency_hz": p.frequency_hz,
                       "damping": p.damping, "label": p.label} for p in self.poles],
            "margins": [{"band": m.band, "band_rad_s": list(m.band_rad_s),
                         "stabilization": m.stabilization,
                         "peak_gain_db": m.peak_gain_db, "peak_rad_s": m.peak_frequency,
                         "gain_margins_db": list(m.gain_margins_db),
                         "phase_crossings_rad_s": list(m.phase_crossings),
                         "phase_margins_deg": list(m.phase_margins_deg),
                         "gain_crossings_rad_s": list(m.gain_crossings)}
                        for m in self.margins],
            **({"airframe": self.airframe.as_json()} if self.airframe else {}),
        }

    def text(self) -> str:
        lines = [f"{self.loop}-loop poles ({self.label}): "
                 + ("STABLE" if self.stable else "UNSTABLE") + f"; {self.note}",
                 f"{'label':>24} {'Re s':>10} {'Im s':>10} {'f (Hz)':>8} {'zeta':>8}"]
        for p in self.poles:
            lines.append(f"{p.label:>24} {p.s.real:10.4f} {p.s.imag:10.4f} "
                         f"{p.frequency_hz:8.3f} {p.damping:8.4f}")
        if self.compensation_unstable:
            lines.append("WARNING: the compensation G_c has a right-half-plane pole")
        if self.airframe is not None:
            return "\n".join(lines + [""] + self.airframe.lines())
        lines += ["", f"loop broken at the actuator command ({self.open_loop_unstable} "
                  "open-loop right-half-plane pole(s))",
                  f"{'band':>8} {'stabilized':>10} {'peak |L| dB':>11} "
                  f"{'GM (dB) @ rad/s':>24} {'PM (deg) @ rad/s':>24}"]
        for m in self.margins:
            gm = ", ".join(f"{g:.1f}@{w:.2f}" for g, w in
                           zip(m.gain_margins_db, m.phase_crossings)) or "-"
            pm = ", ".join(f"{p:.1f}@{w:.2f}" for p, w in
                           zip(m.phase_margins_deg, m.gain_crossings)) or "-"
            lines.append(f"{m.band:>8} {m.stabilization:>10} {m.peak_gain_db:11.1f} "
                         f"{gm:>24} {pm:>24}")
        return "\n".join(lines)


def stability(model: FlightModel) -> StabilityTable:
    """Closed-loop poles, damping and per-band margins of ``model``; for an open-loop
    model its poles and :class:`AirframeStability`."""
    if model.loop == "open":
        return _open_loop(model)
    cl = model.closed_loop()
    poles = np.asarray(cl.poles())
    refs, labels = reference_poles(model)
    rows = _label(poles, refs, labels)
    L = model.loop_transfer()
    w = np.logspace(np.log10(GRID[0]), np.log10(GRID[1]),
                    int(GRID[2] * np.log10(GRID[1] / GRID[0])))
    resp = np.asarray(ct.frequency_response(L, w).complex).ravel()
    margins = band_margins(model, w, resp)
    return StabilityTable(
        label=model.label, poles=rows, margins=margins,
        stable=bool(np.all(poles.real < 0)),
        open_loop_unstable=int(np.sum(np.asarray(L.poles()).real > 0)),
        compensation_unstable=_control(model).compensation_unstable,
        omega=w, loop_response=resp, loop=model.loop, note=model.note,
    )


def _control(model: FlightModel) -> ControlSystem:
    c = model.control
    if c is None:
        raise AssertionError("a closed-loop model has its control system")
    return c


def _open_loop(model: FlightModel) -> StabilityTable:
    """Open-loop poles, labelled, and the airframe's margins."""
    poles = np.linalg.eigvals(model.A)
    refs, labels = reference_poles(model)
    pairs = _assign(poles, refs, labels)
    rows = _label(poles, refs, labels)
    drift = next(s for s, lb, _ in pairs if lb == "drift")
    growing = [s for s, lb, _ in pairs if lb != "drift" and s.real > 0]
    air = airframe_stability(model, pairs, drift)
    return StabilityTable(
        label=model.label, poles=rows, margins=(), stable=not growing,
        open_loop_unstable=len(growing), compensation_unstable=False,
        omega=np.zeros(0), loop_response=np.zeros(0, complex), loop=model.loop,
        note=model.note, airframe=air)


def airframe_stability(model: FlightModel, pairs: list[tuple[complex, str, complex]],
                       drift: complex) -> AirframeStability:
    """Static margin, weathercock pair and per-mode coupled damping from the labelled
    open-loop poles ``pairs`` (pole, label, reference)."""
    wc = [s for s, lb, _ in pairs if lb == "weathercock"]
    prod, total = (wc[0] * wc[1]).real, (wc[0] + wc[1]).real
    w = float(np.sqrt(prod)) if prod > 0 else None
    zeta = float(-total / (2 * w)) if w is not None else None
    top = max(s.real for s in wc)
    modes = []
    by_label: dict[str, complex] = {}
    for s, lb, _ in sorted(pairs, key=lambda p: p[0].real):
        if s.imag >= 0:
            by_label[lb] = s  # a real pair: the one with the larger Re s
    for nm, kd, om, z in zip(_mode_names(model), model.kind, model.omega, model.zeta):
        s = complex(by_label[nm])
        mag = abs(s)
        d = float(-s.real / mag) if mag > 0 else 1.0
        modes.append(ModeStability(nm, kd, float(z), float(om / (2 * np.pi)), s,
                                   mag / (2 * np.pi), d, d - float(z), s.real > 0))
    return AirframeStability(
        static_margin=model.static_margin, reference_diameter=model.reference_diameter,
        center_of_pressure=model.center_of_pressure, cg=model.cg,
        mu_alpha=model.mu_alpha, statically_stable=model.mu_alpha < 0,
        weathercock_rad_s=w, weathercock_damping=zeta,
        divergence_rate=float(top) if top > 0 else None, drift=complex(drift),
        modes=tuple(modes))


def reference_poles(model: FlightModel) -> tuple[np.ndarray, list[str]]:
    """Uncoupled poles and their labels (see the module docstring): the closed loop's
    rigid-body roots are ``"rigid body"``, the open loop's ``"weathercock"`` and
    ``"drift"`` (the root nearest ``T / (M V)``)."""
    V = model.condition.velocity
    M, T = model.mass, model.thrust
    rigid = np.roots([1.0, model.normal_force / (M * V), -model.mu_alpha,
                      model.mu_alpha * T / (M * V)])
    refs: list[complex] = list(rigid)
    if model.loop == "open":
        k = int(np.argmin(np.abs(rigid - model.drift_rate)))
        labels = ["drift" if i == k else "weathercock" for i in range(3)]
    else:
        labels = ["rigid body"] * 3
    names = _mode_names(model)
    for w, z, nm in zip(model.omega, model.zeta, names):
        d = w * np.sqrt(max(1 - z**2, 0.0))
        refs += [complex(-z * w, d), complex(-z * w, -d)]
        labels += [nm, nm]
    if model.loop == "open":
        return np.asarray(refs, complex), labels
    c = _control(model)
    ix = [model.index("delta"), model.index("delta'"), model.index("delta_a")]
    if "w" in model.state_names:
        ix.append(model.index("w"))
    servo = np.linalg.eigvals(model.A[np.ix_(ix, ix)])
    refs += list(servo)
    labels += ["servo-engine"] * len(ix)
    comp = c.compensation_poles
    refs += list(comp)
    labels += ["compensation"] * len(comp)
    return np.asarray(refs, complex), labels


def _mode_names(model: FlightModel) -> list[str]:
    """``"slosh k"`` / ``"bending k"`` in frequency order within each kind."""
    count = {"slosh": 0, "bending": 0}
    names = []
    for kd in model.kind:
        count[kd] += 1
        names.append(f"{kd} {count[kd]}")
    return names


def _assign(poles: np.ndarray, refs: np.ndarray, labels: list[str]
            ) -> list[tuple[complex, str, complex]]:
    """``(pole, label, reference)`` of each pole, by the one-to-one assignment of the
    module docstring."""
    if refs.size != poles.size:
        raise AssertionError(f"{refs.size} reference poles for {poles.size} states")
    cost = np.abs(poles[:, None] - refs[None, :]) / (1.0 + np.abs(refs[None, :]))
    r, c = linear_sum_assignment(cost)
    return [(complex(poles[i]), labels[j], complex(refs[j])) for i, j in zip(r, c)]


def _label(poles: np.ndarray, refs: np.ndarray, labels: list[str]) -> tuple[PoleRow, ...]:
    rows = []
    for s, label, ref in _assign(poles, refs, labels):
        if s.imag < 0:
            continue
        mag = abs(s)
        rows.append(PoleRow(s=s, frequency_hz=mag / (2 * np.pi),
                            damping=float(-s.real / mag) if mag > 0 else 1.0,
                            label=label, reference=ref))
    rows.sort(key=lambda p: abs(p.s))
    return tuple(rows)


def band_margins(model: FlightModel, w: np.ndarray, L: np.ndarray) -> tuple[LoopMargin, ...]:
    """Per-band margins of the loop response ``L`` sampled at ``w`` (rad/s): all
    crossings from :func:`control.stability_margins` on the FRD, binned by band."""
    slosh = model.omega[[k == "slosh" for k in model.kind]]
    bend = model.omega[[k == "bending" for k in model.kind]]
    lo_s = 0.7 * slosh.min() if slosh.size else (0.5 * bend.min() if bend.size else w[-1])
    hi_s = np.sqrt(slosh.max() * bend.min()) if slosh.size and bend.size else lo_s
    bands = [("rigid", (w[0], lo_s)), ("slosh", (lo_s, hi_s)), ("bending", (hi_s, w[-1]))]
    gm, pm, _, wpc, wgc, _ = (np.atleast_1d(np.asarray(v, float)) for v in
                              ct.stability_margins(ct.frd(L, w), returnall=True))
    mag = np.abs(L)
    out = []
    for name, (a, b) in bands:
        inb = (w >= a) & (w < b)
        if not inb.any():
            continue
        i_pk = np.flatnonzero(inb)[np.argmax(mag[inb])]
        sel_p = (wpc >= a) & (wpc < b)
        sel_g = (wgc >= a) & (wgc < b)
        if sel_g.any():
            stab = "phase"
        elif name == "rigid" or np.any((model.omega >= a) & (model.omega < b)):
            stab = "gain"
        else:
            stab = "none"
        out.append(LoopMargin(
            name, (float(a), float(b)), stab, float(20 * np.log10(mag[i_pk])),
            float(w[i_pk]), tuple(float(20 * np.log10(g)) for g in gm[sel_p]),
            tuple(float(v) for v in wpc[sel_p]), tuple(float(p) for p in pm[sel_g]),
            tuple(float(v) for v in wgc[sel_g])))
    return tuple(out)

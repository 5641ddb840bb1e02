"""Stability of the coupled in-flight model: closed-loop poles with damping, and the
open-loop frequency response at the actuator command with margins per loop (rigid body,
slosh, bending), computed with python-control.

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
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import control as ct
import numpy as np
from scipy.optimize import linear_sum_assignment

from loads.flight.model import FlightModel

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
class StabilityTable:
    """Closed-loop poles and loop margins of one flight model.

    stable : every closed-loop pole has ``Re s < 0``.
    open_loop_unstable : number of open-loop (loop-transfer) poles with ``Re s > 0``.
    compensation_unstable : the user's ``G_c`` has a right-half-plane pole.
    """

    label: str
    poles: tuple[PoleRow, ...]
    margins: tuple[LoopMargin, ...]
    stable: bool
    open_loop_unstable: int
    compensation_unstable: bool
    omega: np.ndarray
    loop_response: np.ndarray

    def as_json(self) -> dict[str, Any]:
        return {
            "label": self.label,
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
        }

    def text(self) -> str:
        lines = [f"closed-loop poles ({self.label}): "
                 + ("STABLE" if self.stable else "UNSTABLE"),
                 f"{'label':>24} {'Re s':>10} {'Im s':>10} {'f (Hz)':>8} {'zeta':>8}"]
        for p in self.poles:
            lines.append(f"{p.label:>24} {p.s.real:10.4f} {p.s.imag:10.4f} "
                         f"{p.frequency_hz:8.3f} {p.damping:8.4f}")
        if self.compensation_unstable:
            lines.append("WARNING: the compensation G_c has a right-half-plane pole")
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
    """Closed-loop poles, damping and per-band margins of ``model``."""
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
        compensation_unstable=model.control.compensation_unstable,
        omega=w, loop_response=resp,
    )


def reference_poles(model: FlightModel) -> tuple[np.ndarray, list[str]]:
    """Uncoupled poles and their labels (see the module docstring)."""
    c = model.control
    V = model.condition.velocity
    M, T = model.mass, model.thrust
    rigid = np.roots([1.0, model.normal_force / (M * V), -model.mu_alpha,
                      model.mu_alpha * T / (M * V)])
    refs: list[complex] = list(rigid)
    labels = ["rigid body"] * 3
    names = _mode_names(model)
    for w, z, nm in zip(model.omega, model.zeta, names):
        d = w * np.sqrt(max(1 - z**2, 0.0))
        refs += [complex(-z * w, d), complex(-z * w, -d)]
        labels += [nm, nm]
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


def _label(poles: np.ndarray, refs: np.ndarray, labels: list[str]) -> tuple[PoleRow, ...]:
    if refs.size != poles.size:
        raise AssertionError(f"{refs.size} reference poles for {poles.size} states")
    cost = np.abs(poles[:, None] - refs[None, :]) / (1.0 + np.abs(refs[None, :]))
    r, c = linear_sum_assignment(cost)
    rows = []
    for i, j in zip(r, c):
        s = complex(poles[i])
        if s.imag < 0:
            continue
        mag = abs(s)
        rows.append(PoleRow(s=s, frequency_hz=mag / (2 * np.pi),
                            damping=float(-s.real / mag) if mag > 0 else 1.0,
                            label=labels[j], reference=complex(refs[j])))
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

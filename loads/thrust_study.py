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
release (post-launch), including the static weight preload and the dashpot forces.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fem.export import write_table_csv
from loads.longitudinal import LongitudinalModel, longitudinal_model
from loads.vehicle import Vehicle
from spring_mass.chain import Chain
from spring_mass.thrust import Release
from spring_mass.transient import Transient, release_from_hold, resolving_step, simulate

# Release levels as fractions of full thrust (a vehicle with T/W = 1.35 has W at 0.74).
LOW, INTERMEDIATE = 0.5, 0.9
POST_RELEASE = 2.5  # s simulated after release (or lift-off), several periods of mode 1


@dataclass(frozen=True)
class ReleaseCase:
    name: str
    description: str
    transient: Transient
    max_compression: np.ndarray
    max_tension: np.ndarray


@dataclass(frozen=True)
class ReleaseStudy:
    """The four cases, the free-free step reference of case D, and the model."""

    model: LongitudinalModel
    cases: tuple[ReleaseCase, ...]
    step_reference: np.ndarray  # max compression, T - W step on the free missile (exact)
    step_modal: np.ndarray  # the same by uncoupled modal superposition (seed eqs. 62-63)

    @property
    def spring_names(self) -> tuple[str, ...]:
        return self.cases[0].transient.spring_names

    @property
    def stations(self) -> np.ndarray:
        return self.cases[0].transient.spring_stations

    def table(self) -> list[dict[str, float | str]]:
        """One row per spring: station, max post-release compression and tension of each
        case (kN, both as positive magnitudes where they occur; a negative maximum
        compression means the spring stays in tension), with the step references of
        case D."""
        rows = []
        for j, name in enumerate(self.spring_names):
            row: dict[str, float | str] = {"spring": name, "station_m": float(self.stations[j])}
            for c in self.cases:
                row[f"{c.name}_max_compression_kN"] = float(c.max_compression[j] / 1e3)
            for c in self.cases:
                row[f"{c.name}_max_tension_kN"] = float(c.max_tension[j] / 1e3)
            row["step_T-W_exact_kN"] = float(self.step_reference[j] / 1e3)
            row["step_T-W_modal_kN"] = float(self.step_modal[j] / 1e3)
            rows.append(row)
        return rows

    def to_csv(self, path: str | Path) -> Path:
        return write_table_csv(path, self.table())

    def plot(self):
        """Left: max post-release compression along the vehicle (structure springs as
        lines, tank-model springs as markers). Right: the most loaded spring's load
        against time after release, for every case."""
        import matplotlib.pyplot as plt

        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
        tank = np.array([" " in n for n in self.spring_names])
        structure = np.flatnonzero(~tank)
        order = structure[np.argsort(self.stations[structure])]
        x = self.stations[order]
        for k, c in enumerate(self.cases):
            color = f"C{k}"
            ax1.plot(
                x,
                c.max_compression[order] / 1e3,
                "o-",
                ms=3,
                color=color,
                label=f"{c.name}: {c.description}",
            )
            ax1.plot(self.stations[tank], c.max_compression[tank] / 1e3, "x", ms=5, color=color)
        ax1.plot(
            x,
            self.step_reference[order] / 1e3,
            "k--",
            lw=1,
            label="step T - W on the free missile (exact)",
        )
        ax1.set_xlabel("station (m)")
        ax1.set_ylabel("max compression after release (kN)")
        ax1.set_title("post-launch axial loads (x: tank-model springs)")
        ax1.legend(fontsize=7)
        ax1.grid(alpha=0.3)
        j = int(np.argmax(self.cases[1].max_compression))
        for k, c in enumerate(self.cases):
            tr = c.transient
            keep = (tr.t >= tr.release_time - 0.2) & (tr.t <= tr.release_time + 1.0)
            ax2.plot(
                tr.t[keep] - tr.release_time,
                tr.spring_load[keep, j] / 1e3,
                lw=0.6 if c.name == "C" else 1.2,
                color=f"C{k}",
                zorder=1 if c.name == "C" else 2,
                label=c.name,
            )
        ax2.axvline(0.0, color="0.5", lw=0.8, ls=":")
        ax2.set_xlabel("time after release (s)")
        ax2.set_ylabel("axial load (kN, compression +)")
        ax2.set_title(f"spring {self.spring_names[j]} m")
        ax2.legend(fontsize=8)
        ax2.grid(alpha=0.3)
        fig.tight_layout()
        return fig


def release_study(vehicle: Vehicle, dt: float | None = None) -> ReleaseStudy:
    """Run cases A-D on the vehicle's longitudinal model.

    ``dt`` (s), the output interval on which maxima are taken, defaults to a twentieth of
    the period of the chain's highest mode: an instantaneous release excites every mode,
    and a peak sampled 20 times per period is read within 1 - cos(pi/20) = 1.2 %."""
    damped = longitudinal_model(vehicle)
    if dt is None:
        dt = resolving_step(damped.chain)
    undamped = damped.chain.with_dashpots(())
    curve = damped.thrust
    full, weight = curve.full, damped.chain.weight
    settle = _settling_time(damped)
    specs = [
        (
            "A",
            f"release at {LOW:.0%} thrust ({LOW * full / weight:.2f} W)",
            damped.chain,
            Release(thrust=LOW * full),
        ),
        (
            "B",
            f"release at {INTERMEDIATE:.0%} thrust ({INTERMEDIATE * full / weight:.2f} W)",
            damped.chain,
            Release(thrust=INTERMEDIATE * full),
        ),
        ("C", "as B, undamped", undamped, Release(thrust=INTERMEDIATE * full)),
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
        tr = simulate(chain, curve, release, duration=t_go + POST_RELEASE, dt=dt)
        comp, _ = tr.max_compression(after=tr.release_time)
        tens, _ = tr.max_tension(after=tr.release_time)
        cases.append(ReleaseCase(name, text, tr, comp, tens))
    exact = release_from_hold(damped.chain, full, POST_RELEASE, dt)
    return ReleaseStudy(
        damped,
        tuple(cases),
        exact.max_compression()[0],
        step_modal(damped.chain, full, dt, POST_RELEASE),
    )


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
    ratios and no damping coupling (the seed's modal solution)."""
    from spring_mass.modal import held_static_loads, step_response_loads

    static = held_static_loads(chain, thrust)
    dynamic = step_response_loads(chain, thrust - chain.weight, dt, duration)
    return np.max(static[None, :] + dynamic, axis=0)

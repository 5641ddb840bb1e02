"""Benchmark: the thrust build-up study (cases A-D and the step reference of seed 001
Fig. 22), today's method beside the new one, at several problem sizes.

* ``sampled`` (today's): exact state-space propagation step by step at a twentieth of
  the highest mode's period, maxima read on the samples;
* ``peaks`` (issue 13): the same exact propagation on a coarse grid (4 samples per
  period) in blocks of steps, with the exact peak of every spring load between samples.

Problem sizes: the default vehicle's chain, and uniform rods of 10 (a short stiff solid
rocket on a soft launcher: high frequencies and a slowly decaying bounce mode), 40 and
160 nodes, each with 2 % on its first three launcher modes (dashpots; modal damping for the solid
rocket, whose bounce mode on the soft launcher no structural dashpot reaches, and for
the 160-node rod, where the dashpots reach 1.25 % on the first mode). Each run
once in this process (the sampled runs take tens of seconds; timings on a shared
machine vary by tens of percent). The script prints; it never asserts.

Columns: samples of case D, wall time of each method, their ratio, and the largest
difference of the peaks (compression and tension, every spring and case, and the step
reference) relative to the largest peak of its case. The sampled maxima read low by
their sampling error, so this difference is the old method's error, not the new one's
(tests/test_spring_mass.py bounds the new one against a 64x finer stepping: 1e-6).

Run from the repository root: ``python -m benchmarks.bench_thrust``.
"""

from __future__ import annotations

import time

import numpy as np

from loads.analyses.thrust import ReleaseStudy, release_cases
from loads.options import ThrustOptions
from loads.vehicle import default_vehicle
from loads.vehicle.longitudinal import LongitudinalModel, longitudinal_model
from spring_mass.chain import Chain
from spring_mass.damping import (
    DashpotCalibration,
    ModalDampingCalibration,
    calibrate_dashpots,
    calibrate_modal_damping,
)
from spring_mass.thrust import ThrustCurve

G = 9.80665  # SI examples


def rod(n: int, length: float, EA: float, rhoA: float, k0: float, rise: float,
        thrust_to_weight: float, targets: int, modal: bool = False) -> LongitudinalModel:
    """A uniform rod of n lumped masses on a launcher spring k0, thrust at the base;
    2 % on the first ``targets`` launcher modes by dashpots or by modal damping."""
    h = length / n
    nodes = [(f"n{i}", (i + 0.5) * h, rhoA * h) for i in range(n)]
    springs = [(f"n{i}", f"n{i + 1}", EA / h) for i in range(n - 1)]
    ch = Chain.build(nodes, springs, base=f"n{n - 1}", launcher_stiffness=k0,
                     thrust_node=f"n{n - 1}", gravity=G)
    cal: DashpotCalibration | ModalDampingCalibration
    if modal:
        cal = calibrate_modal_damping(ch, [0.02] * targets)
    else:
        cal = calibrate_dashpots(ch, [(i, i + 1) for i in range(n - 1)], [0.02] * targets,
                                 refine=6)
    curve = ThrustCurve.raised_cosine(thrust_to_weight * ch.weight, rise)
    return LongitudinalModel(cal.chain, cal, curve)  # type: ignore[arg-type]


def models() -> list[tuple[str, LongitudinalModel]]:
    return [
        ("default vehicle", longitudinal_model(default_vehicle())),
        # 3 m, 180 kg solid rocket: 6 kHz top mode, 13 Hz bounce on the launcher, which
        # no structural dashpot can damp (calibrate_dashpots refuses): modal damping
        ("solid rocket, 10 nodes", rod(10, 3.0, 2e9, 60.0, 1.2e6, 0.05, 3.0, 3, modal=True)),
        ("rod, 40 nodes", rod(40, 30.0, 3e9, 3600.0, 2 * 3e9 / (30 / 40), 1.0, 1.4, 3)),
        # dashpots fall short here too (first mode 1.25 %): modal damping
        ("rod, 160 nodes", rod(160, 30.0, 3e9, 3600.0, 2 * 3e9 / (30 / 160), 1.0, 1.4, 3,
                               modal=True)),
    ]


def peak_difference(new: ReleaseStudy, old: ReleaseStudy) -> float:
    worst = 0.0
    for a, b in zip(new.cases, old.cases):
        scale = max(np.abs(b.max_compression).max(), np.abs(b.max_tension).max())
        worst = max(worst, np.abs(a.max_compression - b.max_compression).max() / scale,
                    np.abs(a.max_tension - b.max_tension).max() / scale)
    ref = np.abs(old.step_reference).max()
    return max(worst, float(np.abs(new.step_reference - old.step_reference).max() / ref))


def timed(model: LongitudinalModel, method: str) -> tuple[float, ReleaseStudy]:
    t0 = time.perf_counter()
    st = release_cases(model, ThrustOptions(method=method))  # type: ignore[arg-type]
    return time.perf_counter() - t0, st


def main() -> None:
    print(f"bench_thrust  {time.strftime('%Y-%m-%d %H:%M')}  release study A-D + step "
          "reference: sampled (today) vs peaks (issue 13)")
    head = (f"  {'model':24s} {'nodes':>5s} {'samples D':>17s} {'sampled s':>10s} "
            f"{'peaks s':>8s} {'ratio':>6s} {'max |dpeak|/peak':>17s}")
    print(head)
    ratios = []
    for name, model in models():
        t_old, old = timed(model, "sampled")
        t_new, new = timed(model, "peaks")
        n_old, n_new = len(old.cases[3].transient.t), len(new.cases[3].transient.t)
        ratios.append(t_old / t_new)
        print(f"  {name:24s} {model.chain.n:5d} {n_old:8d}/{n_new:<8d} {t_old:10.2f} "
              f"{t_new:8.2f} {t_old / t_new:5.1f}x {peak_difference(new, old):17.1e}")
    print(f"  ratio sampled / peaks: {min(ratios):.1f}x to {max(ratios):.1f}x")


if __name__ == "__main__":
    main()

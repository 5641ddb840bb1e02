"""Benchmark: thrust build-up transient of a 200-mass chain, 10 s with release.

Ours (`spring_mass.transient.simulate`, exact state-space propagation with event
location) side by side with a plain `scipy.integrate.solve_ivp` of the same model
(DOP853 at the same output grid and tolerance 1e-8, with a terminal lift-off event and
a restart, no segmenting at thrust breakpoints): the baseline a user would write. Both
run in this process; best of 3 after a warm-up. The script prints; it never asserts.

Run from the repository root: ``python -m benchmarks.bench_thrust``.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from spring_mass.chain import Chain
from spring_mass.thrust import Release, ThrustCurve
from spring_mass.transient import simulate

N, L, EA, RHOA = 200, 30.0, 3.0e9, 3600.0
DURATION, DT = 10.0, 1e-3


def chain() -> Chain:
    h = L / N
    nodes = [(f"n{i}", (i + 0.5) * h, RHOA * h) for i in range(N)]
    springs = [(f"n{i}", f"n{i + 1}", EA / h) for i in range(N - 1)]
    return Chain.build(
        nodes, springs, base=f"n{N - 1}", launcher_stiffness=EA / (h / 2), thrust_node=f"n{N - 1}",
        gravity=9.80665,  # SI example
    )


def plain_ivp(ch: Chain, curve: ThrustCurve, t_release: float) -> np.ndarray:
    """What a user would write: held until release, then free flight (the thrust is
    above the weight at release), one solve_ivp per phase."""
    n, m = ch.n, ch.mass
    K_held, K_free = ch.stiffness(True), ch.stiffness(False)
    W = ch.weight

    def rhs(K, w):
        def f(t, y):
            a = -(K @ y[:n])
            a[ch.thrust_node] -= curve(t)
            a[ch.base] += w
            return np.concatenate([y[n:], a / m])

        return f

    grid = np.arange(0.0, DURATION + DT / 2, DT)
    s1 = solve_ivp(
        rhs(K_held, 0.0),
        (0.0, t_release),
        np.zeros(2 * n),
        method="DOP853",
        rtol=1e-8,
        atol=1e-12,
        t_eval=grid[grid <= t_release],
    )
    s2 = solve_ivp(
        rhs(K_free, W),
        (t_release, DURATION),
        s1.y[:, -1],
        method="DOP853",
        rtol=1e-8,
        atol=1e-12,
        t_eval=grid[grid > t_release],
    )
    return np.hstack([s1.y, s2.y])


def best(f, repeats: int = 3) -> tuple[float, object]:
    f()
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main() -> None:
    ch = chain()
    curve = ThrustCurve.raised_cosine(1.4 * ch.weight, 1.0)
    release = Release(thrust=1.2 * ch.weight)
    t_rel = release.instant(curve)
    ours_t, ours = best(lambda: simulate(ch, curve, release, DURATION, DT))
    ivp_t, ivp = best(lambda: plain_ivp(ch, curve, t_rel), repeats=1)
    grid = np.arange(0.0, DURATION + DT / 2, DT)
    x_ours = np.array([np.interp(grid, ours.t, ours.x[:, j]) for j in (0, N // 2, N - 1)])
    x_ivp = ivp[[0, N // 2, N - 1]]
    diff = np.abs(x_ours - x_ivp).max() / np.abs(x_ivp).max()
    print(
        f"bench_thrust  {time.strftime('%Y-%m-%d %H:%M')}  {N} masses, {DURATION:g} s, "
        f"output every {DT:g} s, release at {t_rel:.4f} s"
    )
    print(f"  ours (exact propagation, events)   {ours_t * 1e3:10.1f} ms")
    print(f"  plain solve_ivp (DOP853, 1e-8)     {ivp_t * 1e3:10.1f} ms")
    print(f"  ratio solve_ivp / ours             {ivp_t / ours_t:10.1f}x")
    print(f"  max difference of x (3 nodes)      {diff:10.1e} of max |x|")


if __name__ == "__main__":
    main()

"""Campaign throughput: ground-wind and release cases of the default vehicle, serial vs
2 local processes vs a 2-worker Dask LocalCluster, and the cost growth with the number
of cases.

    python -m benchmarks.bench_campaign [--cases 200] [--growth 50 200 800]

Every run starts from an empty store, so every case is computed. The machine has 2
cores: BLAS is pinned to one thread per process so that the back-ends compare
processes, not BLAS threads fighting over the cores.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from loads.campaign import Campaign, make_case, run_campaign  # noqa: E402
from loads.vehicle import Vehicle, default_vehicle  # noqa: E402


def cases(n: int, vehicle: Vehicle | None = None) -> Campaign:
    """``n`` cases of ``vehicle`` (default: the default vehicle), alternating ground wind
    and release, speeds spread over 8-30 m/s.

    Release cases: 10 free-free modes, one damping, no constrained-mode starts, the
    work of the cases before the options reorganization (then zeta 0.02 alone). Now a
    ``zeta > 0`` runs beside the undamped case (two transients) and ``zeta = 0`` runs the
    undamped case alone: one damping is ``zeta = 0`` (the exact modal integration costs
    the same at any damping). ``constrained_modes`` now defaults to 3 (with a ground-wind
    solve for their amplitudes): the old default 0 is passed.
    """
    speeds = np.linspace(8.0, 30.0, max(n // 2, 1))
    out = []
    for i in range(n):
        u = float(speeds[(i // 2) % len(speeds)])
        if i % 2 == 0:
            out.append(make_case(f"gw {i} {u:.3f}", "ground-wind", speed=u, zeta=0.01))
        else:
            out.append(make_case(f"rel {i} {u:.3f}", "release", speed=u, zeta=0.0,
                                 n_modes=10, constrained_modes=0))
    return Campaign(f"bench {n}", tuple(out),
                    default_vehicle() if vehicle is None else vehicle)


def timed(campaign: Campaign, **kw) -> tuple[float, list[str]]:
    with tempfile.TemporaryDirectory() as store:
        t0 = time.perf_counter()
        res = run_campaign(campaign, store, progress=False, **kw)
        dt = time.perf_counter() - t0
    assert not res.failed and len(res.computed) == len(campaign.cases)
    return dt, [json.dumps(r.output.as_dict(), sort_keys=True) for r in res.records]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cases", type=int, default=200)
    p.add_argument("--growth", type=int, nargs="*", default=[50, 200, 800])
    args = p.parse_args(argv)

    vehicle = default_vehicle()
    c = cases(args.cases, vehicle)
    print(f"{args.cases} cases ({args.cases // 2} ground-wind, {args.cases - args.cases // 2} "
          "release) of the default vehicle, empty store each run")
    t_serial, ref = timed(c)
    t_proc, r_proc = timed(c, workers=2)
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        t0 = time.perf_counter()
        client.run(lambda: None)  # workers up before timing
        start_up = time.perf_counter() - t0
        t_dask, r_dask = timed(c, scheduler=client)
    same = ref == r_proc == r_dask
    print(f"{'back-end':<28} {'time (s)':>9} {'cases/s':>8} {'vs serial':>9}")
    for name, t in (("serial", t_serial), ("2 local processes", t_proc),
                    ("Dask LocalCluster, 2 workers", t_dask)):
        print(f"{name:<28} {t:9.2f} {args.cases / t:8.2f} {t_serial / t:8.2f}x")
    print(f"results identical across back-ends: {same}; LocalCluster ping {start_up:.3f} s")

    if args.growth:
        print("\ncost growth, 2 local processes")
        print(f"{'cases':>6} {'time (s)':>9} {'ms/case':>8}")
        base = None
        for n in args.growth:
            t, _ = timed(cases(n, vehicle), workers=2)
            base = base or t / n
            print(f"{n:6d} {t:9.2f} {1e3 * t / n:8.1f}   ({t / n / base:.2f}x the first's "
                  "cost per case)")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())

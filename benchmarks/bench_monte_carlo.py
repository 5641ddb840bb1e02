"""Monte-Carlo throughput: wind-speed and damping dispersion of the default vehicle,
with and without reuse of the modal solutions between cases, serial vs 2 local
processes vs a 2-worker Dask LocalCluster.

    python -m benchmarks.bench_monte_carlo [--analysis ground-wind|release]
        [--cases 100 300 1000] [--no-reuse-cases 100]

The cases are those of a ``[[monte_carlo]]`` set (speed truncated-normal 12 +- 4 m/s
above 2 m/s, zeta lognormal 0.015 +- 0.005, one seed): every case has its own wind and
damping on the same vehicle, so its configurations and modes are the same in every
case. Paths, each from a cold vehicle (nothing solved yet):

* serial, no reuse: ``execute`` on a fresh copy of the vehicle per case (a pickle round
  trip drops the memo, which is what shipping the vehicle with each case did), timed
  around ``execute`` alone;
* serial, reuse: ``execute`` in a loop on one vehicle object (the same loop, so the two
  differ only in the reuse);
* run_campaign serial: the same with the store (claims, checksummed atomic writes);
* 2 local processes and Dask (2 workers, 1 thread each, a new LocalCluster per size,
  started outside the timer): ``run_campaign``, the vehicle sent once per worker, the
  normal path.

Module-level caches of constants (Gauss-Legendre nodes, slosh Bessel roots) stay warm
on both serial paths, as they do in a worker process after its first case: "no reuse"
drops only the per-vehicle memos. The serial paths also report the CPU time of the
calling thread, steadier than wall time on a shared machine.

No store is shared between runs (a fresh temporary one each), so every case is computed.
The no-reuse path shares nothing between cases, so its cases/s does not depend on the
count: it runs ``--no-reuse-cases`` cases (the first ones of every size, the draws being
a prefix of a larger set), before the other paths and again after them, and the faster
of the two runs is the reference of the ratios.
"""

from __future__ import annotations

import os

# Set before numpy is imported, because OpenBLAS and OpenMP read them once, when they
# load; the pool and Dask worker processes inherit the environment, so they start with
# one BLAS thread too. The machine has 2 cores: with the default pools each of 2 worker
# processes would start a BLAS thread per core, and the back-ends would compare threads
# fighting over the cores instead of processes. One thread also keeps the serial paths
# on one core, as each worker is, so the ratios compare like with like.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import datetime  # noqa: E402
import json  # noqa: E402
import pickle  # noqa: E402
import platform  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402

from loads.campaign import Campaign, Record, execute, run_campaign  # noqa: E402
from loads.campaign.dispersions import Dispersion, MonteCarlo  # noqa: E402
from loads.campaign.spec import monte_carlo_cases  # noqa: E402
from loads.vehicle import Vehicle, default_vehicle  # noqa: E402

SEED = 20261216
SPEED = Dispersion("speed", "truncated-normal", mean=12.0, std=4.0, low=2.0)
ZETA = Dispersion("zeta", "lognormal", mean=0.015, std=0.005)
# release: the dispersed damping only (by default it also runs the undamped transient,
# the same in every case but for the wind)
FIXED = {"ground-wind": (), "release": (("undamped", False),)}


def cold(vehicle: Vehicle) -> Vehicle:
    """An equal vehicle with nothing solved yet (pickling drops the memos)."""
    return pickle.loads(pickle.dumps(vehicle))


def campaign(analysis: str, n: int, vehicle: Vehicle) -> Campaign:
    """The first ``n`` cases of the Monte-Carlo set on ``vehicle`` (module docstring)."""
    mc = MonteCarlo(analysis, n, SEED, (SPEED, ZETA), fixed=FIXED[analysis])
    return Campaign(f"mc {analysis} {n}", tuple(monte_carlo_cases(mc, "mc")), vehicle)


def outputs(records: Sequence[Record]) -> list[str]:
    """Each record's output as canonical JSON (bit-for-bit comparable)."""
    return [json.dumps(r.output.as_dict(), sort_keys=True) for r in records]


# A path's measure: wall seconds, CPU seconds of the calling thread (None when the cases
# run in other processes) and the records in campaign order. The calling thread, not the
# process: a Dask client or scheduler thread left in this process must not count, and
# with BLAS on one thread the serial paths compute in this thread alone.
Timing = tuple[float, float | None, list[Record]]


def loop(c: Campaign, vehicle_for: Callable[[], Vehicle]) -> Timing:
    """Time ``execute`` over the cases, each on ``vehicle_for()`` (made outside the
    timer: the copy is not what is measured)."""
    wall, cpu, records = 0.0, 0.0, []
    for case in c.cases:
        v = vehicle_for()
        t0, c0 = time.perf_counter(), time.thread_time()
        records.append(execute(case, v))
        wall += time.perf_counter() - t0
        cpu += time.thread_time() - c0
    return wall, cpu, records


def no_reuse(c: Campaign) -> Timing:
    return loop(c, lambda: cold(c.vehicle))


def reuse(c: Campaign) -> Timing:
    v = cold(c.vehicle)
    return loop(c, lambda: v)


def stored(c: Campaign, **kw) -> Timing:
    """``run_campaign`` from an empty store on a cold vehicle, timed end to end."""
    c = Campaign(c.name, c.cases, cold(c.vehicle))
    serial = kw.get("workers", 1) == 1 and kw.get("scheduler") is None
    with tempfile.TemporaryDirectory() as store:
        t0, c0 = time.perf_counter(), time.thread_time()
        res = run_campaign(c, store, progress=False, **kw)
        wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    assert len(res.computed) == len(c.cases)
    return wall, cpu if serial else None, list(res.records)


def on_dask(c: Campaign) -> Timing:
    """``stored`` on a new LocalCluster (started outside the timer), so that no worker
    holds a vehicle solved in an earlier run."""
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        client.run(lambda: None)  # workers up before timing
        return stored(c, scheduler=client)


PATHS: dict[str, Callable[[Campaign], Timing]] = {
    "serial, reuse (execute loop)": reuse,
    "run_campaign serial (store)": stored,
    "2 local processes": lambda c: stored(c, workers=2),
    "Dask LocalCluster, 2 workers": on_dask,
}


def header(analysis: str) -> str:
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    return (f"bench_monte_carlo  {now}  {analysis}\n"
            f"  python {platform.python_version()}, numpy {np.__version__}, scipy "
            f"{scipy.__version__}; {os.cpu_count()} CPUs; load average at start {load}\n"
            f"  dispersion: speed truncated-normal {SPEED.mean} +- {SPEED.std} m/s "
            f"(> {SPEED.low}), zeta lognormal {ZETA.mean} +- {ZETA.std}; seed {SEED}"
            + ("; undamped = false" if FIXED[analysis] else ""))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    p.add_argument("--analysis", choices=sorted(FIXED), default="ground-wind")
    p.add_argument("--cases", type=int, nargs="+", default=[100, 300, 1000],
                   help="sizes of the with-reuse runs (default 100 300 1000)")
    p.add_argument("--no-reuse-cases", type=int, default=100,
                   help="cases of the no-reuse reference (default 100: ~0.1-0.3 s each "
                        "for ground wind, ~0.5-0.8 s for release)")
    args = p.parse_args(argv)

    print(header(args.analysis), flush=True)
    vehicle = default_vehicle()
    sizes = sorted(set(args.cases))
    rows: list[tuple[str, int, float, float | None]] = []

    n0 = args.no_reuse_cases
    t_ref, cpu_ref, ref = no_reuse(campaign(args.analysis, n0, vehicle))
    rows.append(("serial, no reuse", n0, t_ref, cpu_ref))
    print(f"  serial, no reuse: {n0} cases in {t_ref:.2f} s", flush=True)

    same_reuse, same_paths = True, True
    for n in sizes:
        c = campaign(args.analysis, n, vehicle)
        first = None
        for name, run in PATHS.items():
            t, cpu, recs = run(c)
            rows.append((name, n, t, cpu))
            print(f"  {name}: {n} cases in {t:.2f} s", flush=True)
            out = outputs(recs)
            errors = [r.error for r in recs if r.status != "ok"]
            if errors:
                print(f"    {len(errors)} cases failed, e.g. {errors[0]}")
            if first is None:
                first = out
                k = min(n, n0)
                same_reuse &= out[:k] == outputs(ref[:k])
            else:
                same_paths &= out == first

    # the reference again after the rest: the load of a shared machine drifts during a
    # run, and noise only adds time, so the faster of the two is the reference
    t_end, cpu_end, _ = no_reuse(campaign(args.analysis, n0, vehicle))
    rows.append(("serial, no reuse (again)", n0, t_end, cpu_end))
    t_ref, cpu_ref = min(t_ref, t_end), min(cpu_ref, cpu_end)

    print(f"\n{'path':<30} {'cases':>6} {'time (s)':>9} {'cases/s':>8} {'vs no reuse':>11}"
          f" {'CPU ms/case':>11} {'CPU ratio':>9}")
    for name, n, t, cpu in rows:
        line = f"{name:<30} {n:6d} {t:9.2f} {n / t:8.2f} {n / t / (n0 / t_ref):10.2f}x"
        if cpu is not None:
            line += f" {1e3 * cpu / n:11.1f} {cpu_ref / n0 / (cpu / n):8.2f}x"
        print(line)
    wall = [(n / t) / (n0 / t_ref) for name, n, t, _ in rows
            if name.startswith("serial, reuse")]
    cpu_r = [cpu_ref / n0 / (cpu / n) for name, n, _, cpu in rows
             if name.startswith("serial, reuse") and cpu]
    print(f"\nreuse speed-up, serial execute loops (no store), {', '.join(map(str, sizes))} "
          f"cases: wall {min(wall):.2f}x - {max(wall):.2f}x, CPU {min(cpu_r):.2f}x - "
          f"{max(cpu_r):.2f}x (target >= 5x)")
    print(f"  no reuse: {n0} cases, the first of every size, run first and last; ratios "
          "against the faster run (wall and CPU separately); nothing is shared between "
          "its cases, so its cases/s holds at any count")
    print("  CPU: time.thread_time of the calling thread (serial paths only; steadier than "
          "wall time on a loaded machine)")
    print(f"outputs with reuse identical to those without (first {min(n0, sizes[-1])} "
          f"cases of each size): {same_reuse}")
    print(f"outputs identical across the with-reuse paths: {same_paths}")
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"load average at end {load} (this run's own 1-2 included)")
    return 0 if same_reuse and same_paths else 1


if __name__ == "__main__":
    raise SystemExit(main())

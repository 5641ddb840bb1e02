"""Wall-clock benchmark: the 20 lowest modes of a uniform Timoshenko stick model.

Run from the repository root::

    python -m benchmarks.bench_modes            # N = 1,000, 3,000, 10,000 elements
    python -m benchmarks.bench_modes --sizes 1000 3000 --repeats 5

The beam is a realistic launch-vehicle stick: L = 30 m, EI = 3.8e9 N m^2,
KAG = 6.5e8 N, rhoA = 3600 kg/m, rhoI = 4000 kg m, N equal elements (2N + 2 DOFs
free-free, 2N clamped).

What is measured
----------------
ours
    ``StickModel.uniform(...)`` (+ ``.clamp(0.0)``) and ``.modes(n=20 - n_rigid)`` (20
    modes in all; ``n`` counts elastic modes, the peers count all): model
    validation, meshing, assembly, the eigen-solution (shift-invert Lanczos on the bordered
    matrix plus a Sturm-sequence check) and the mode post-processing (section loads,
    effective masses). Broken down so users see where time goes: *assemble* is
    ``beams.assembly.assemble_model`` alone, *solve* is ``fem.eigensolve`` alone on the
    assembled matrices with the supports applied as ``solve_modes`` applies them. The
    remainder is support handling and post-processing.
dense
    ``scipy.linalg.eigh(K, M, subset_by_index=[0, 19])`` on the same assembled matrices
    (converted to dense arrays outside the timer): the textbook baseline. Its cost grows
    as n^3. A size whose predicted single run exceeds ``--dense-budget`` seconds (default
    300) is not run; its time is extrapolated as n^3 from the largest measured size and
    labelled so.
OpenSees
    OpenSeesPy, the same beam built from ``ElasticTimoshenkoBeam`` elements (2D, ndf = 3,
    axial DOF fixed at every node, consistent mass ``-cMass``) and solved with
    ``ops.eigen(20)``, i.e. OpenSees's default and recommended solver
    (``-genBandArpack``: ARPACK on a banded matrix). ``-fullGenLapack`` is not used: it
    is a dense solver that OpenSees itself flags as "VERY SLOW". Timed: model building
    plus eigen-solution, the quantity the issue names.

Both the cantilever (clamped at x = 0) and the free-free beam are measured. OpenSees has
no rigid-body treatment: its free-free solve factorizes the singular K as it is (round-off
leaves tiny non-zero pivots) and returns the two rigid-body eigenvalues as round-off
(slightly negative); only elastic modes are compared. Dense runs on the free-free beam at
the smallest size only.

Timing: best of ``--repeats`` (default 3) runs with ``time.perf_counter``, after one
warm-up run that is not counted (imports, first-call allocations, BLAS thread start).
The minimum estimates the cost of the code itself: noise from other processes, caches
or clock scaling only ever adds time, so the mean would measure the machine's load as
much as the code. The dense baseline gets its warm-up at the smallest size only (LAPACK
has no per-size first-call cost, and repeating a minute-long factorization as warm-up
would only lengthen the run).

A benchmark prints; it never asserts. Targets (the issue): 20 modes of 10,000 elements in
under 1 s, and at least 10x faster than OpenSeesPy for assembly plus eigen-solution.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from dataclasses import dataclass, field
from datetime import datetime

import numpy as np
import scipy
from scipy import linalg

from beams import StickModel
from beams.assembly import assemble_model
from fem import eigensolve, surviving_rigid_modes

LENGTH = 30.0      # m
EI = 3.8e9         # N m^2
KAG = 6.5e8        # N
RHO_A = 3600.0     # kg/m
RHO_I = 4000.0     # kg m
N_MODES = 20
SIZES = (1000, 3000, 10000)
TARGET_SECONDS = 1.0
TARGET_SPEEDUP = 10.0


# --- timing --------------------------------------------------------------------------


def best_of(fn, repeats: int, warmup: bool = True):
    """Run ``fn`` (once untimed if ``warmup``), then ``repeats`` timed times.

    Returns ``(best seconds, result of the best run)``.
    """
    if warmup:
        fn()
    best, best_result = np.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        dt = time.perf_counter() - t0
        if dt < best:
            best, best_result = dt, result
    return best, best_result


def hz(eigenvalues) -> np.ndarray:
    """Frequencies (Hz) of eigenvalues omega^2, sorted; rigid-body round-off as |.|."""
    return np.sort(np.sqrt(np.abs(np.asarray(eigenvalues, float))) / (2 * np.pi))


def max_rel_diff(f: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(f - ref) / ref))


# --- the three contenders -----------------------------------------------------------


def stick(n_elements: int, clamped: bool) -> StickModel:
    m = StickModel.uniform(LENGTH, n_elements, EI=EI, KAG=KAG, rhoA=RHO_A, rhoI=RHO_I)
    return m.clamp(0.0) if clamped else m


def ours_modes(n_elements: int, clamped: bool) -> np.ndarray:
    """The whole user call: build the model and solve its 20 lowest modes (rigid-body
    ones included, as the peers count them)."""
    model = stick(n_elements, clamped)
    return model.modes(n=N_MODES - model.n_rigid).frequency


def solve_inputs(model: StickModel):
    """Assembled K, M on the free DOFs and the surviving rigid-body vectors, exactly as
    ``beams.modes.solve_modes`` hands them to ``fem.eigensolve`` (no axial load)."""
    asm = assemble_model(model)
    rigid = surviving_rigid_modes(asm.rigid_body, asm.supports)
    K = asm.stiffness + asm.supports.ground_stiffness(asm.n_dof)
    free = asm.supports.free_dofs(asm.n_dof)
    return K[free][:, free], asm.mass[free][:, free], rigid[free]


def ours_solve(K, M, rigid) -> np.ndarray:
    return hz(eigensolve(K, M, N_MODES, rigid=rigid, symmetric=True).eigenvalues)


def dense_solve(Kd: np.ndarray, Md: np.ndarray) -> np.ndarray:
    return hz(linalg.eigh(Kd, Md, subset_by_index=[0, N_MODES - 1], eigvals_only=True))


def import_opensees():
    """``(module, None)`` or ``(None, reason)``: openseespy needs libblas3/liblapack3."""
    try:
        import openseespy.opensees as ops
    except Exception as err:  # noqa: BLE001 -- ImportError, OSError (missing libblas3), ...
        return None, f"{type(err).__name__}: {err}".strip()
    return ops, None


def opensees_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("openseespy")
    except PackageNotFoundError:
        return "?"


def opensees_modes(ops, n_elements: int, clamped: bool):
    """Build the beam in OpenSees and solve 20 modes with the default solver.

    Section data: OpenSees forms the rotary inertia of the consistent mass as
    ``rho Iz / A`` (rho = mass per length), so A = 1 m^2 and Iz = rhoI / rhoA give our
    rhoI; E = EI / Iz and G Avy = KAG (Avy = A) give our EI and KAG (and the same shear
    parameter 12 EI / (KAG L^2)). The axial DOF is fixed at every node: with
    E A = 3.4e9 N the first axial mode (~8 Hz) would otherwise fall among the 20.

    Returns ``(frequencies in Hz, seconds spent in ops.eigen)``.
    """
    area = 1.0
    Iz = RHO_I / RHO_A * area
    E, G = EI / Iz, KAG / area
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for i, x in enumerate(np.linspace(0.0, LENGTH, n_elements + 1)):
        ops.node(i + 1, float(x), 0.0)
    for i in range(1, n_elements + 2):
        held = 1 if (clamped and i == 1) else 0
        ops.fix(i, 1, held, held)
    ops.geomTransf("Linear", 1)
    for e in range(1, n_elements + 1):
        ops.element("ElasticTimoshenkoBeam", e, e, e + 1, E, G, area, Iz, area, 1,
                    "-mass", RHO_A, "-cMass")
    t0 = time.perf_counter()
    lam = ops.eigen(N_MODES)
    t_eigen = time.perf_counter() - t0
    ops.wipe()
    return hz(lam), t_eigen


# --- measurement ---------------------------------------------------------------------


@dataclass
class Row:
    n_elements: int
    n_dof: int = 0
    ours: float = np.nan                   # seconds, modes() end to end
    assemble: float = np.nan
    solve: float = np.nan
    dense: float = np.nan
    dense_note: str = ""                   # "", "extrapolated ...", "skipped: ..."
    dense_repeats: int = 0
    opensees: float = np.nan               # build + eigen
    opensees_eigen: float = np.nan
    freq: np.ndarray = field(default_factory=lambda: np.zeros(0))
    diff_solve: float = np.nan             # ours modes() vs ours eigensolve (sanity)
    diff_dense: float = np.nan
    diff_opensees: float = np.nan
    freq_opensees: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def other(self) -> float:
        """modes() time not spent in assembly or the eigen-solution (each is a best of
        its own runs, so this is an estimate; clipped at zero)."""
        return max(self.ours - self.assemble - self.solve, 0.0)


def available_memory() -> float:
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return np.inf


class DenseBudget:
    """Decides whether (and how often) the dense baseline runs at a size: a single run is
    predicted as n^3 from the largest size measured so far."""

    def __init__(self, budget_s: float, repeats: int):
        self.budget_s, self.repeats = budget_s, repeats
        self.last: tuple[int, float] | None = None   # (n_dof, seconds)

    def predict(self, n_dof: int) -> float:
        if self.last is None:
            return 0.0
        n0, t0 = self.last
        return t0 * (n_dof / n0) ** 3

    def plan(self, n_dof: int) -> tuple[int, str]:
        """``(repeats, reason if skipped)``."""
        need = 4 * 8.0 * n_dof**2    # K, M dense and LAPACK's working copies
        if need > 0.8 * available_memory():
            return 0, f"needs ~{need / 1e9:.0f} GB, {available_memory() / 1e9:.0f} GB free"
        t = self.predict(n_dof)
        if t > self.budget_s:
            return 0, f"predicted {t:.0f} s > {self.budget_s:.0f} s budget"
        return max(1, min(self.repeats, int(self.budget_s // max(t, 1e-9)))), ""

    def record(self, n_dof: int, seconds: float) -> None:
        self.last = (n_dof, seconds)


def measure(n_elements: int, clamped: bool, repeats: int, ops, budget: DenseBudget | None,
            dense_warmup: bool) -> Row:
    row = Row(n_elements)
    row.ours, row.freq = best_of(lambda: ours_modes(n_elements, clamped), repeats)
    model = stick(n_elements, clamped)
    row.assemble, _ = best_of(lambda: assemble_model(model), repeats)
    K, M, rigid = solve_inputs(model)
    row.n_dof = K.shape[0]
    row.solve, f_solve = best_of(lambda: ours_solve(K, M, rigid), repeats)
    n_rigid = rigid.shape[1]
    elastic = slice(n_rigid, None)     # rigid-body "frequencies" are round-off
    row.diff_solve = max_rel_diff(row.freq[elastic], f_solve[elastic])

    if budget is None:
        row.dense_note = "not run (free-free: smallest size only)"
    else:
        n_rep, why = budget.plan(row.n_dof)
        if n_rep == 0:
            row.dense_note = f"skipped: {why}"
            if budget.last is not None:
                row.dense = budget.predict(row.n_dof)
                row.dense_note = f"extrapolated (n^3 from {budget.last[0]} DOFs); {why}"
        else:
            Kd, Md = K.toarray(), M.toarray()
            row.dense, f_dense = best_of(lambda: dense_solve(Kd, Md), n_rep,
                                         warmup=dense_warmup)
            del Kd, Md
            row.dense_repeats = n_rep
            budget.record(row.n_dof, row.dense)
            row.diff_dense = max_rel_diff(row.freq[elastic], f_dense[elastic])

    if ops is not None:
        t, (row.freq_opensees, row.opensees_eigen) = best_of(
            lambda: opensees_modes(ops, n_elements, clamped), repeats)
        row.opensees = t
        row.diff_opensees = max_rel_diff(row.freq[elastic], row.freq_opensees[elastic])
    return row


# --- report --------------------------------------------------------------------------


def ms(seconds: float) -> str:
    return "-" if not np.isfinite(seconds) else f"{1e3 * seconds:,.0f}"


def ratio(a: float, b: float) -> str:
    return "-" if not (np.isfinite(a) and np.isfinite(b)) else f"{a / b:.1f}x"


def sci(x: float) -> str:
    return "-" if not np.isfinite(x) else f"{x:.1e}"


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def header(args, ops_reason: str | None) -> None:
    load = os.getloadavg() if hasattr(os, "getloadavg") else (np.nan,) * 3
    print(f"bench_modes  {datetime.now():%Y-%m-%d %H:%M}  {platform.node()}")
    print(f"  python {platform.python_version()}, numpy {np.__version__}, scipy "
          f"{scipy.__version__}, openseespy "
          f"{opensees_version() if ops_reason is None else 'n/a'}")
    print(f"  {os.cpu_count()} CPUs ({cpu_model()}); load average at start "
          f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    print(f"  beam: L = {LENGTH:g} m, EI = {EI:.2g} N m^2, KAG = {KAG:.2g} N, rhoA = "
          f"{RHO_A:g} kg/m, rhoI = {RHO_I:g} kg m; {N_MODES} modes")
    print(f"  timing: best of {args.repeats} (time.perf_counter), warm-up excluded, ms")
    if ops_reason is not None:
        print(f"  OpenSees: skipped: openseespy not importable ({ops_reason})")
    print()


def print_case(title: str, rows: list[Row], repeats: int) -> None:
    print(f"{title}: wall-clock ms")
    print(f"{'N':>7} {'DOF':>7} | {'ours':>7} {'assemble':>9} {'solve':>7} {'other':>6} | "
          f"{'dense eigh':>11} | {'OpenSees':>9} {'(eigen)':>8}")
    for r in rows:
        dense = ms(r.dense) + ("*" if r.dense_note.startswith("extrap") else "")
        print(f"{r.n_elements:>7,} {r.n_dof:>7,} | {ms(r.ours):>7} {ms(r.assemble):>9} "
              f"{ms(r.solve):>7} {ms(r.other):>6} | {dense:>11} | {ms(r.opensees):>9} "
              f"{ms(r.opensees_eigen):>8}")
    for r in rows:
        if r.dense_note:
            mark = "*" if r.dense_note.startswith("extrap") else ""
            print(f"  dense at N = {r.n_elements:,}: {mark}{r.dense_note}")
        elif r.dense_repeats and r.dense_repeats < repeats:
            print(f"  dense at N = {r.n_elements:,}: best of {r.dense_repeats} (budget)")
    print(f"{'N':>7} | {'dense/solve':>11} {'dense/ours':>10} {'OpenSees/ours':>13} | "
          f"{'df vs dense':>11} {'df vs OpenSees':>14}")
    for r in rows:
        star = "*" if r.dense_note.startswith("extrap") else ""
        print(f"{r.n_elements:>7,} | {ratio(r.dense, r.solve) + star:>11} "
              f"{ratio(r.dense, r.ours) + star:>10} {ratio(r.opensees, r.ours):>13} | "
              f"{sci(r.diff_dense):>11} {sci(r.diff_opensees):>14}")
    print()


def print_legend(rows: list[Row]) -> None:
    print("  ours = StickModel + modes(n=20 - n_rigid) end to end; assemble = assemble_model; "
          "solve = fem.eigensolve;")
    print("  other = ours - assemble - solve (supports, post-processing: section loads, "
          "effective masses)")
    print("  OpenSees = model building + ops.eigen(20) (default -genBandArpack); "
          "(eigen) = ops.eigen alone")
    print("  ratios: how many times faster ours is; df = max relative frequency "
          "difference over the")
    print("  20 modes (elastic modes only when free-free: rigid-body values are "
          "round-off)")
    if any(r.dense_note.startswith("extrap") for r in rows):
        print("  * extrapolated, not measured")
    print()


def print_frequencies(row: Row) -> None:
    if not row.freq.size:
        return
    print(f"Cantilever frequencies at N = {row.n_elements:,} (Hz)")
    print(f"{'mode':>4} {'ours':>12} {'OpenSees':>12} {'rel. diff':>10}")
    for i, f in enumerate(row.freq):
        if row.freq_opensees.size:
            fo = row.freq_opensees[i]
            print(f"{i + 1:>4} {f:>12.6f} {fo:>12.6f} {sci(abs(fo - f) / f):>10}")
        else:
            print(f"{i + 1:>4} {f:>12.6f} {'-':>12} {'-':>10}")
    print()


def print_targets(cant: dict[int, Row], free: dict[int, Row], ops_reason) -> None:
    n = 10_000

    def line(ok: bool | None, text: str) -> None:
        verdict = "SKIP" if ok is None else ("PASS" if ok else "MISS")
        print(f"{verdict}  {text}")

    print("Targets")
    for name, rows in (("cantilever", cant), ("free-free", free)):
        r = rows.get(n)
        if r is None:
            line(None, f"20 modes of {n:,} elements < {TARGET_SECONDS:g} s ({name}): "
                       "size not run")
        else:
            line(r.ours < TARGET_SECONDS,
                 f"20 modes of {n:,} elements < {TARGET_SECONDS:g} s ({name}): "
                 f"{ms(r.ours)} ms")
    for name, rows in (("cantilever", cant), ("free-free", free)):
        r = rows.get(n)
        text = f">= {TARGET_SPEEDUP:g}x faster than OpenSeesPy (assembly + eigen) at {n:,} "
        if ops_reason is not None or r is None or not np.isfinite(r.opensees):
            line(None, text + f"elements ({name}): not measured "
                              f"({ops_reason or 'size not run'})")
        else:
            line(r.opensees / r.ours >= TARGET_SPEEDUP,
                 text + f"elements ({name}): {r.opensees / r.ours:.1f}x "
                        f"({ms(r.opensees)} vs {ms(r.ours)} ms)")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_modes",
                                description=__doc__.split("\n")[0])
    p.add_argument("--sizes", type=int, nargs="+", default=list(SIZES),
                   help="numbers of elements (default: 1000 3000 10000)")
    p.add_argument("--repeats", type=int, default=3, help="timed runs per case (best kept)")
    p.add_argument("--dense-budget", type=float, default=300.0,
                   help="skip a dense solve predicted to take longer (s); 0: never run")
    p.add_argument("--no-opensees", action="store_true", help="leave OpenSeesPy out")
    args = p.parse_args(argv)
    sizes = sorted(set(args.sizes))

    ops, ops_reason = (None, "--no-opensees") if args.no_opensees else import_opensees()
    header(args, ops_reason)

    budget = DenseBudget(args.dense_budget, args.repeats) if args.dense_budget > 0 else None
    cant, free = {}, {}
    for i, n in enumerate(sizes):
        print(f"  measuring cantilever, N = {n:,} ...", file=sys.stderr, flush=True)
        cant[n] = measure(n, True, args.repeats, ops, budget, dense_warmup=(i == 0))
    for i, n in enumerate(sizes):
        print(f"  measuring free-free, N = {n:,} ...", file=sys.stderr, flush=True)
        free_budget = DenseBudget(args.dense_budget, args.repeats) if (
            i == 0 and budget is not None) else None
        free[n] = measure(n, False, args.repeats, ops, free_budget, dense_warmup=True)

    print_case("Cantilever (clamped at x = 0)", list(cant.values()), args.repeats)
    print_case("Free-free (2 rigid-body modes + 18 elastic)", list(free.values()),
               args.repeats)
    print_legend([*cant.values(), *free.values()])
    print_frequencies(cant[sizes[-1]])
    r = free[sizes[-1]]
    rigid_ops = (", OpenSees " + ", ".join(f"{f:.1e}" for f in r.freq_opensees[:2])
                 if r.freq_opensees.size else "")
    print(f"Free-free rigid-body 'frequencies' at N = {r.n_elements:,} (Hz, round-off): ours "
          + ", ".join(f"{f:.1e}" for f in r.freq[:2]) + rigid_ops)
    print()
    sanity = max(r.diff_solve for r in [*cant.values(), *free.values()])
    print(f"modes() vs eigensolve on the assembled matrices: max relative difference "
          f"{sanity:.1e}\n  (same solver, same matrices; ARPACK starts from a random vector)")
    print()
    print_targets(cant, free, ops_reason)
    if hasattr(os, "getloadavg"):
        print(f"(1-minute load average at end {os.getloadavg()[0]:.2f}, this run's own "
              "1-2 included; more means other work competed for the cores)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Uniform Timoshenko beams against the exact frequency equation: cantilever, free-free,
pinned-pinned; thick and slender; first six modes; convergence rate vs element count."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from beams import StickModel
from validation.reference import timoshenko_frequencies
from validation.report import Check, Section, markdown_table, save

# A thin-walled aluminium tube, R = 1.5 m, t = 5 mm (a stage-1 tank wall of the
# default vehicle): shear length sqrt(EI/KAG) = 2.4 m, radius of gyration 1.06 m.
EI, KAG, RHOA, RHOI = 3.817e9, 6.48e8, 250.0, 281.25
CASES = {"thick (L = 10 m, L/r = 9.4)": 10.0, "slender (L = 100 m, L/r = 94)": 100.0}
BCS = ("clamped-free", "free-free", "pinned-pinned")


def fe_omega(bc: str, L: float, n: int, **overrides) -> np.ndarray:
    p = dict(EI=EI, KAG=KAG, rhoA=RHOA, rhoI=RHOI) | overrides
    m = StickModel.uniform(length=L, n_elements=n, **p)
    if bc == "clamped-free":
        m = m.clamp(0.0)
    elif bc == "pinned-pinned":
        m = m.pin(0.0).pin(L)
    md = m.modes(6)
    return md.omega[md.n_rigid:]


def errors(bc: str, L: float, meshes) -> np.ndarray:
    ref = timoshenko_frequencies(bc, L, EI, KAG, RHOA, RHOI, 6)
    return np.array([np.abs(fe_omega(bc, L, n) / ref - 1) for n in meshes])


def run(fast: bool = False, figures: Path | None = None) -> Section:
    meshes = (4, 8, 16, 32, 64) if fast else (4, 8, 16, 32, 64, 128, 256)
    rows = [["beam", "BC", "f1 exact (Hz)", f"max error, 6 modes, n={meshes[-1]}",
             "fitted slope (modes 1-6)"]]
    checks = []
    fig = Figure(figsize=(13, 7))
    axes = fig.subplots(2, 3, sharex=True)
    for (label, L), ax_row in zip(CASES.items(), axes):
        for bc, ax in zip(BCS, ax_row):
            err = errors(bc, L, meshes)
            # Asymptotic slope from the last three meshes (least squares in log-log).
            slopes = [-np.polyfit(np.log(meshes[-3:]), np.log(err[-3:, k]), 1)[0]
                      for k in range(6)]
            f1 = timoshenko_frequencies(bc, L, EI, KAG, RHOA, RHOI, 1)[0] / (2 * np.pi)
            rows.append([label, bc, f"{f1:.4f}", f"{err[-1].max():.2e}",
                         " ".join(f"{s:.2f}" for s in slopes)])
            checks.append(Check(f"{label}, {bc}: slowest fitted rate", min(slopes), 2.0, 0.1,
                                "two-node element, piecewise-constant shear strain: O(h^2)",
                                kind="abs"))
            checks.append(Check(f"{label}, {bc}: max error of 6 modes at n={meshes[-1]}",
                                float(err[-1].max()), 0.0, 5e-3 if fast else 5e-4,
                                "measured accuracy of this mesh, with margin", kind="abs"))
            for k in range(6):
                ax.loglog(meshes, err[:, k], "o-", ms=3, label=f"mode {k + 1}")
            ax.loglog(meshes, err[0, 5] * (meshes[0] / np.array(meshes)) ** 2, "k--", lw=0.8,
                      label="slope -2")
            ax.set_title(f"{label.split(' (')[0]}, {bc}", fontsize=9)
            ax.grid(alpha=0.3, which="both")
    for ax in axes[-1]:
        ax.set_xlabel("elements")
    for ax in axes[:, 0]:
        ax.set_ylabel("|f_FE / f_exact - 1|")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    figure = save(fig, "timoshenko_convergence", figures)

    # Limits: shear off and rotary inertia off must reach the Rayleigh / shear-beam /
    # Euler-Bernoulli solutions of the same exact equation.
    lim_rows = [["limit", "BC", "max error, 6 modes, n=64", "fitted slope"]]
    for name, over in (("KAG = inf (Rayleigh)", dict(KAG=np.inf)),
                       ("rhoI = 0 (shear beam)", dict(rhoI=0.0)),
                       ("both (Euler-Bernoulli)", dict(KAG=np.inf, rhoI=0.0))):
        for bc in BCS:
            p = dict(KAG=KAG, rhoI=RHOI) | over
            ref = timoshenko_frequencies(bc, 10.0, EI, p["KAG"], RHOA, p["rhoI"], 6)
            e = np.array([np.abs(fe_omega(bc, 10.0, n, **over) / ref - 1).max()
                          for n in (16, 32, 64)])
            slope = -np.polyfit(np.log([16, 32, 64]), np.log(e), 1)[0]
            lim_rows.append([name, bc, f"{e[-1]:.2e}", f"{slope:.2f}"])
            expect = 4.0 if "KAG = inf" in name or "both" in name else 2.0
            checks.append(Check(f"{name}, {bc}: fitted rate", slope, expect, 0.25,
                                "cubic Hermite limit O(h^4); shear beam O(h^2)", kind="abs"))
    text = """
The exact reference is the Timoshenko frequency equation solved by root bracketing and
cross-checked by Chebyshev spectral integration (`validation/reference/timoshenko.py`,
agreement 1e-11 or better). The beam is a thin-walled aluminium tube of the size of the
default vehicle's tanks (EI = 3.817e9 N m^2, KAG = 6.48e8 N, rhoA = 250 kg/m,
rhoI = 281.25 kg m); the thick case is 10 m long, the slender one 100 m.

Finding: the two-node interdependent-interpolation element converges at O(h^2) in
frequency whenever the elements are short compared with the shear length
sqrt(EI/KAG) (2.4 m here), which is the regime of every practical launch-vehicle mesh. The
trial space has a constant shear strain in each element, so the shear energy of a
smooth mode is approximated to O(h) and the eigenvalue to O(h^2). This is a property of
two-node Timoshenko elements (REFERENCES.md reports OpenSeesPy's elastic Timoshenko
beam at about 2e-4 at 200 elements on similar cases), not a defect of the mass matrix.
With shear off (KAG = inf) the element is the Hermite cubic and converges at O(h^4).
For accurate higher modes use more elements: 128 elements keep the first six modes of
the thick tube within 4e-4.
"""
    return Section("Uniform Timoshenko beams vs the exact frequency equation", text,
                   tuple(checks), (markdown_table(rows), markdown_table(lim_rows)), (figure,))

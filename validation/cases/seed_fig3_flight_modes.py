"""Seed 001 Fig. 3 for the default vehicle: free-free bending modes at t = 0, 60, 100 s."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from loads.vehicle import default_vehicle
from validation.report import Check, Section, markdown_table, save

SEED_FIG3 = {0: (2.42, 4.05, 5.87), 60: (2.44, 4.60, 8.32), 100: (2.61, 4.63, 9.55)}


def bending_modes(time: float, n_bending: int = 3):
    cfg = default_vehicle().configuration("flight", time)
    md = cfg.modes(16)
    idx = [i for i, k in enumerate(md.kind) if k == "bending"][:n_bending]
    return cfg, md, idx


def run(fast: bool = False, figures: Path | None = None) -> Section:
    times = (0.0, 60.0, 100.0)
    rows = [["t (s)", "mass (t)", "a_x (m/s^2)", "slosh modes (Hz)", "bending 1-3 (Hz)",
             "seed Fig. 3 (Hz, its vehicle)", "max residual", "rigid |f| (Hz)"]]
    fig = Figure(figsize=(13, 3.8))
    axes = fig.subplots(1, 3, sharey=True)
    checks = []
    first = []
    for t, ax in zip(times, axes):
        cfg, md, idx = bending_modes(t)
        slosh = [f"{md.frequency[i]:.3f}" for i, k in enumerate(md.kind) if k == "slosh"]
        rows.append([f"{t:g}", f"{cfg.mass / 1e3:.1f}", f"{cfg.axial_acceleration:.2f}",
                     ", ".join(slosh), ", ".join(f"{md.frequency[i]:.2f}" for i in idx),
                     ", ".join(f"{f:.2f}" for f in SEED_FIG3[int(t)]),
                     f"{md.residual.max():.1e}", f"{md.frequency[:2].max():.1e}"])
        first.append(md.frequency[idx[0]])
        w2 = md.eigenvalue[idx[0]]
        checks.append(Check(f"t={t:g} s: rigid-body modes at zero (|lambda| / lambda_b1)",
                            float(np.abs(md.eigenvalue[:2]).max() / w2), 0.0, 1e-9,
                            "round-off of the follower-thrust rigid pair", kind="abs"))
        checks.append(Check(f"t={t:g} s: eigen backward error", float(md.residual.max()), 0.0,
                            1e-12, "backward-stable shift-invert", kind="abs"))
        for j, i in enumerate(idx):
            u = md.deflection[:, i] / np.abs(md.deflection[:, i]).max()
            ax.plot(md.x, u * np.sign(u[0]), label=f"{j + 1}: {md.frequency[i]:.2f} Hz")
        ax.set_title(f"t = {t:g} s, a = {cfg.axial_acceleration:.1f} m/s^2")
        ax.set_xlabel("station x (m)")
        ax.axhline(0, color="0.6", lw=0.6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("deflection (unit max)")
    fig.suptitle("GTS-2 free-free bending modes (engine clamped, follower thrust)")
    fig.tight_layout()
    figure = save(fig, "fig3_flight_bending_modes", figures)
    text = f"""
The free-free bending-sloshing modes of the default vehicle through first-stage flight,
with the engines clamped (delta = 0) and the thrust a follower force at the gimbal, as
seed 001 Fig. 3 shows for its vehicle. The seed's vehicle is not ours, so its numbers are
context, not a reference: its first frequency varies by less than 10 % from 0 to 100 s;
ours rises by {100 * (first[2] / first[0] - 1):.0f} % because each tank's fixed liquid is
one lumped mass (the analog of the issue) and half the stage-1 propellant is gone at
100 s. The checks are what must hold for any vehicle: the rigid-body pair at zero
frequency to round-off under thrust, and a backward-stable eigen-solution.
"""
    return Section("Seed 001 Fig. 3: default-vehicle flight modes at t = 0, 60, 100 s", text,
                   tuple(checks), (markdown_table(rows),), (figure,))

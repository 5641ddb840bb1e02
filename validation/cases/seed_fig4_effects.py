"""Seed 001 Fig. 4 for the default vehicle: effect of shear deformation, rotary inertia and
axial acceleration on the first bending frequencies, on the launcher and in flight."""

from __future__ import annotations

from pathlib import Path

from loads.vehicle import default_vehicle
from validation.report import Check, Section, markdown_table

# Seed 001 Fig. 4 (its vehicle; read from the OCR'd table): f / f_n for the first
# three modes with (KAG = n, rhoI = 0) and (KAG = inf, rhoI = n), and f_0 / f_n with
# the axial acceleration omitted (first mode).
SEED = {
    "no rotary inertia": (1.005, 1.011, 1.013),
    "no shear": (1.121, 1.350, 1.538),
    "axial omitted": {"launcher": 1.27, "flight": 1.01},
}


def bending(cfg, model, axial: bool, n: int = 3):
    a = cfg.axial_acceleration if axial else 0.0
    md = model.modes(16, axial_acceleration=a, thrust_station=cfg.thrust_station)
    return [md.frequency[i] for i, k in enumerate(md.kind) if k == "bending"][:n]


def ratios(config: str, time: float = 0.0) -> dict[str, list[float]]:
    cfg = default_vehicle().configuration(config, time)
    full = bending(cfg, cfg.model, True)
    variants = {
        "no rotary inertia": cfg.model.without_rotary_inertia(),
        "no shear": cfg.model.without_shear(),
        "neither": cfg.model.without_shear().without_rotary_inertia(),
    }
    out = {
        name: [f / f0 for f, f0 in zip(bending(cfg, m, True), full)] for name, m in variants.items()
    }
    out["axial omitted"] = [f / f0 for f, f0 in zip(bending(cfg, cfg.model, False), full)]
    out["full (Hz)"] = full
    return out


def run(fast: bool = False, figures: Path | None = None) -> Section:
    rows = [
        [
            "configuration",
            "mode",
            "f (Hz)",
            "no rhoI",
            "no shear",
            "neither",
            "axial omitted",
            "seed: no rhoI / no shear / axial",
        ]
    ]
    checks = []
    for config in ("launcher", "flight"):
        r = ratios(config)
        for j in range(3):
            seed = f"{SEED['no rotary inertia'][j]} / {SEED['no shear'][j]} / " + (
                f"{SEED['axial omitted'][config]}" if j == 0 else "-"
            )
            rows.append(
                [
                    config,
                    j + 1,
                    f"{r['full (Hz)'][j]:.3f}",
                    *(
                        f"{r[k][j]:.4f}"
                        for k in ("no rotary inertia", "no shear", "neither", "axial omitted")
                    ),
                    seed,
                ]
            )
            # Courant-Fischer: less mass (rhoI = 0) or more stiffness (no shear
            # flexibility) can only raise each eigenvalue.
            checks.append(
                Check(
                    f"{config} mode {j + 1}: no rhoI raises f",
                    r["no rotary inertia"][j],
                    1.0,
                    1e-12,
                    "mass decreases (min-max principle)",
                    kind="min",
                )
            )
            checks.append(
                Check(
                    f"{config} mode {j + 1}: no shear raises f",
                    r["no shear"][j],
                    1.0,
                    1e-12,
                    "stiffness increases (min-max principle)",
                    kind="min",
                )
            )
        if config == "launcher":
            checks.append(
                Check(
                    "launcher mode 1: omitting gravity raises f",
                    r["axial omitted"][0],
                    1.0,
                    1e-12,
                    "geometric stiffness of compression is negative semi-definite",
                    kind="min",
                )
            )
    text = """
Seed 001 Fig. 4 lists, for its vehicle, the ratio of the first bending frequencies
computed without rotary inertia (rhoI = 0), without shear deformation (KAG = inf), and
without the axial acceleration, to the full Timoshenko values; on the launcher the axial
load is gravity with a fixed-direction reaction, in flight the follower thrust. The same
ratios for the default vehicle (lift-off and flight at t = 0) follow. The default
vehicle's thin-walled 3 m sections make shear a few-percent effect and its stiff launcher
makes gravity a small one, whereas the seed's vehicle (unknown) shows 12-54 % for shear
and 27 % for gravity on its launcher: the numbers describe vehicles, not the method. The
checks are the directions that the min-max principle guarantees for any vehicle.
"""
    return Section(
        "Seed 001 Fig. 4: shear, rotary inertia and axial acceleration",
        text,
        tuple(checks),
        (markdown_table(rows),),
    )

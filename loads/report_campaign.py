"""The ``campaign`` command: run a load-case matrix and write its envelopes."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fem.export import write_table_csv
from loads.campaign import (
    CampaignResult,
    Envelope,
    default_campaign_path,
    envelopes,
    load_campaign,
    run_campaign,
)


@dataclass(frozen=True)
class CampaignRun:
    result: CampaignResult
    envelopes: dict[str, Envelope]
    files: tuple[Path, ...]

    def as_json(self) -> dict[str, Any]:
        r = self.result
        return {
            "campaign": r.campaign.name,
            "store": str(r.store),
            "cases": [{"name": x["name"], "analysis": x["analysis"], "status": x["status"],
                       "error": x["error"], "elapsed_s": x["elapsed_s"],
                       "scalars": x["result"].get("scalars", {})} for x in r.records],
            "computed": list(r.computed), "reused": list(r.reused), "failed": list(r.failed),
            "envelopes": {k: e.rows() for k, e in self.envelopes.items()},
            "files": [str(f) for f in self.files],
        }

    def text(self) -> str:
        r = self.result
        lines = [f"campaign: {r.campaign.name} -- {len(r.records)} cases "
                 f"({len(r.computed)} computed now, {len(r.reused)} read from {r.store}, "
                 f"{len(r.failed)} failed)", ""]
        for x in r.records:
            status = "ok" if x["status"] == "ok" else f"FAILED: {x['error']}"
            lines.append(f"  {x['name']:<44} {x['analysis']:<12} {x['elapsed_s']:7.2f} s  "
                         f"{status}")
        width = max((len(x["name"]) for x in r.records), default=14)
        for name, e in self.envelopes.items():
            lines += ["", f"envelope of {name} over the {len(e.cases)} cases that compute it",
                      f"{'x (m)':>7} {'max':>12}  {'governing case':<{width}} {'min':>12}  "
                      "governing case"]
            tiny = 1e-9 * float(np.abs(e.maximum).max(initial=0.0))  # round-off -> 0
            for row in e.rows():
                hi, lo = (0.0 if abs(v) < tiny else v for v in (row["max"], row["min"]))
                lines.append(f"{row['station_m']:7.2f} {hi:12.4g}  "
                             f"{row['max_case']:<{width}} {lo:12.4g}  "
                             f"{row['min_case']}")
        lines += ["", "  files: " + ", ".join(str(f) for f in self.files)]
        return "\n".join(lines)


def run_campaign_command(file: Path | None, out: Path, store: Path | None, workers: int,
                         scheduler: str | None, progress: bool,
                         retry_failed: bool = False) -> CampaignRun:
    """Run the campaign in ``file`` (default: the embedded one); the store defaults to
    ``out/store``. Writes ``campaign_cases.csv``, one ``envelope_<output>.csv`` and a
    PNG per station-wise output."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    campaign = load_campaign(default_campaign_path() if file is None else file)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    result = run_campaign(campaign, out / "store" if store is None else store, workers,
                          scheduler, progress, retry_failed)
    env = envelopes(result.records)
    files = [_cases_csv(result, out / "campaign_cases.csv")]
    if env:
        files.append(envelopes_to_vtu(env, out / "campaign_envelopes.vtu"))
    for name, e in env.items():
        files.append(write_table_csv(out / f"envelope_{name}.csv", e.rows()))
        fig, ax = plt.subplots(figsize=(7, 4))
        for x in result.ok():
            o = x["result"].get("stations_outputs", {}).get(name)
            if o is not None:
                ax.plot(o["stations"], o["values"], color="0.75", lw=0.8)
        ax.plot(e.stations, e.maximum, "C3", lw=2, label="max over cases")
        ax.plot(e.stations, e.minimum, "C0", lw=2, label="min over cases")
        ax.set_xlabel("station x (m from nose)")
        ax.set_ylabel(name)
        ax.set_title(f"{campaign.name}: {name}", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        files.append(out / f"envelope_{name}.png")
        fig.savefig(files[-1], dpi=110)
        plt.close(fig)
    return CampaignRun(result, env, tuple(files))


def envelopes_to_vtu(env: dict[str, Envelope], path: Path) -> Path:
    """The envelopes as point data on a line along the vehicle axis (x = station), one
    ``<output>_max`` / ``<output>_min`` pair per output, for ParaView. Outputs on other
    stations than the first output's are left out (a campaign of one vehicle has one
    station set; its CSV files carry every output regardless)."""
    from fem.export import write_vtu

    first = next(iter(env.values()))
    x = first.stations
    data = {}
    for name, e in env.items():
        if e.stations.shape != x.shape or not np.allclose(e.stations, x):
            continue  # envelopes() already refuses mixed stations within one output
        data[f"{name}_max"], data[f"{name}_min"] = e.maximum, e.minimum
    points = np.zeros((x.size, 3))
    points[:, 0] = x
    lines = np.column_stack([np.arange(x.size - 1), np.arange(1, x.size)])
    return write_vtu(path, points, lines, data)


def _cases_csv(result: CampaignResult, path: Path) -> Path:
    scalars = sorted({k for x in result.records for k in x["result"].get("scalars", {})})
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["name", "analysis", "status", "error", "elapsed_s", "params"] + scalars)
        for x in result.records:
            s = x["result"].get("scalars", {})
            w.writerow([x["name"], x["analysis"], x["status"], x["error"],
                        f"{x['elapsed_s']:.3f}", repr(x["params"])]
                       + [s.get(k, "") for k in scalars])
    return path

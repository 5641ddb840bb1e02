"""``missile-dynamics report``: the vehicle loads report.

Runs the standard analyses of a vehicle (modes on the launcher and in flight, ground
winds, launch in a wind, thrust build-up, shock bounds, in-flight gusts) with their
default options, each writing its CSV and PNG files in its own folder, and collects
them into one self-contained HTML file: figures embedded as base64 PNG, every table
as printed by its command, the vehicle input files verbatim, the package version and
the date. A failing analysis is reported in its section (with its error) and does not
stop the others.
"""

from __future__ import annotations

import base64
import html
import importlib
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from loads.campaign import package_version
from loads.vehicle import default_vehicle_path, vehicle_from


@dataclass(frozen=True)
class Analysis:
    """One report section: a title, the command that reproduces it, and a runner
    ``f(vehicle_file, out_dir) -> result`` (a result has ``text()`` and ``files``)."""

    key: str
    title: str
    command: str
    run: Callable[[Path | None, Path], Any]


def _modes(config: str, time_s: float = 0.0):
    def run(vehicle_file, out):
        from loads.report_modes import run_modes

        return run_modes(vehicle_file, config, time_s, 12, out)
    return run


def _ground_wind(vehicle_file, out):
    from loads.report_ground_wind import run_ground_wind

    return run_ground_wind(vehicle_file, out)


def _release(vehicle_file, out):
    from loads.report_release import run_release

    return run_release(vehicle_file, out, 26.8224, 0.0, 0.55, 0.02, 10, 3, None)


def _thrust(vehicle_file, out):
    from loads.report_thrust import run_thrust

    return run_thrust(vehicle_file, out)


def _shock(vehicle_file, out):
    from loads.report_shock import run_shock

    return run_shock(vehicle_file, out)


def _flight(vehicle_file, out):
    module = importlib.import_module("loads.report_flight")
    return module.run_flight(vehicle_file, out)


ANALYSES = (
    Analysis("modes_launcher", "Modes on the launcher (lift-off)",
             "missile-dynamics modes --config launcher", _modes("launcher")),
    Analysis("modes_flight", "Modes in flight at lift-off",
             "missile-dynamics modes", _modes("flight", 0.0)),
    Analysis("modes_flight_60", "Modes in flight at maximum dynamic pressure (60 s)",
             "missile-dynamics modes --time 60", _modes("flight", 60.0)),
    Analysis("ground_wind", "Ground winds on the launcher (seed Fig. 17)",
             "missile-dynamics ground-wind", _ground_wind),
    Analysis("release", "Launch in a wind (seed Figs. 19-20)",
             "missile-dynamics release", _release),
    Analysis("thrust", "Thrust build-up and release, axial loads (seed Fig. 22)",
             "missile-dynamics thrust", _thrust),
    Analysis("shock", "Ground-shock response bounds (seed sec. 5.4)",
             "missile-dynamics shock", _shock),
    Analysis("flight", "In-flight stability and discrete gust (seed secs. 2-4)",
             "missile-dynamics flight", _flight),
)


@dataclass(frozen=True)
class Section:
    analysis: Analysis
    ok: bool
    text: str
    files: tuple[Path, ...]
    seconds: float
    error: str = ""


@dataclass(frozen=True)
class ReportRun:
    """Result of ``missile-dynamics report``: the sections and the HTML file."""

    vehicle: str
    sections: tuple[Section, ...]
    html: Path
    version: str

    @property
    def ok(self) -> bool:
        return all(s.ok for s in self.sections)

    def as_json(self) -> dict[str, Any]:
        return {"vehicle": self.vehicle, "version": self.version, "html": str(self.html),
                "sections": [{"key": s.analysis.key, "title": s.analysis.title, "ok": s.ok,
                              "seconds": s.seconds, "error": s.error,
                              "files": [str(f) for f in s.files]} for s in self.sections]}

    def text(self) -> str:
        lines = [f"{self.vehicle} -- loads report (missile-dynamics {self.version})", ""]
        for s in self.sections:
            status = "ok" if s.ok else f"FAILED: {s.error.splitlines()[-1]}"
            lines.append(f"  {s.analysis.title:<58} {s.seconds:6.1f} s  {status}")
        lines += ["", f"  report: {self.html}"]
        return "\n".join(lines)


def run_report(vehicle_file: Path | None, out: Path, progress: bool = False,
               analyses: tuple[Analysis, ...] = ANALYSES) -> ReportRun:
    """Run ``analyses`` on the vehicle and write ``out/report.html``."""
    from tqdm.auto import tqdm

    vehicle = vehicle_from(vehicle_file)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    sections = []
    for a in tqdm(analyses, desc="report", unit="analysis", disable=not progress):
        t0 = time.perf_counter()
        try:
            res = a.run(vehicle_file, out / a.key)
            sections.append(Section(a, True, res.text(), tuple(res.files),
                                    time.perf_counter() - t0))
        except Exception:  # noqa: BLE001 - one failing analysis must not lose the report
            sections.append(Section(a, False, "", (), time.perf_counter() - t0,
                                    traceback.format_exc(limit=3)))
    version = package_version()
    path = out / "report.html"
    path.write_text(render(vehicle.name, vehicle_file, sections, version, out))
    return ReportRun(vehicle.name, tuple(sections), path, version)


_CSS = """
body{font-family:system-ui,sans-serif;max-width:1200px;margin:2em auto;color:#222}
h1{font-size:1.6em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:2em}
pre{background:#f6f6f6;padding:.8em;overflow-x:auto;font-size:12px;line-height:1.3}
img{max-width:100%;border:1px solid #ddd;margin:.5em 0}
.fail{color:#a00}.meta td{padding:0 1em 0 0}code{background:#f0f0f0;padding:0 .2em}
nav li{margin:.1em 0}
"""

# Counts the embedded figures that decoded, so a headless browser can check the page.
_SELF_CHECK = """
<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  document.body.setAttribute('data-figures', ok.length + '/' + imgs.length);
});
</script>
"""


def render(name: str, vehicle_file: Path | None, sections, version: str, out: Path) -> str:
    """The report as one HTML string (no external resources)."""
    toml = default_vehicle_path() if vehicle_file is None else Path(vehicle_file)
    e = html.escape
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{e(name)} loads "
             f"report</title><style>{_CSS}</style></head><body>",
             f"<h1>{e(name)}: loads report</h1>",
             "<table class='meta'>"
             f"<tr><td>package</td><td>missile-dynamics {e(version)}</td></tr>"
             f"<tr><td>generated</td><td>{e(time.strftime('%Y-%m-%d %H:%M:%S %Z'))}</td></tr>"
             f"<tr><td>vehicle file</td><td><code>{e(str(toml))}</code></td></tr></table>",
             "<nav><ol>"]
    parts += [f"<li><a href='#{s.analysis.key}'>{e(s.analysis.title)}</a>"
              + ("" if s.ok else " <span class='fail'>(failed)</span>") + "</li>"
              for s in sections]
    parts += ["<li><a href='#inputs'>Inputs</a></li></ol></nav>"]
    for s in sections:
        parts.append(f"<h2 id='{s.analysis.key}'>{e(s.analysis.title)}</h2>")
        parts.append(f"<p>Reproduce: <code>{e(s.analysis.command)}</code> "
                     f"({s.seconds:.1f} s)</p>")
        if not s.ok:
            parts.append(f"<p class='fail'>This analysis failed:</p><pre>{e(s.error)}</pre>")
            continue
        parts.append(f"<pre>{e(s.text)}</pre>")
        for f in s.files:
            if f.suffix == ".png" and f.is_file():
                data = base64.b64encode(f.read_bytes()).decode()
                parts.append(f"<img alt='{e(f.stem)}' src='data:image/png;base64,{data}'>")
        links = [f for f in s.files if f.suffix in (".csv", ".vtu", ".bdf")]
        if links:
            parts.append("<p>Data: " + ", ".join(
                f"<a href='{e(_relative(f, out))}'>{e(f.name)}</a>" for f in links) + "</p>")
    parts.append("<h2 id='inputs'>Inputs</h2>")
    parts.append(f"<details open><summary>{e(toml.name)}</summary><pre>{e(toml.read_text())}"
                 "</pre></details>")
    csv_name = _station_csv(toml)
    if csv_name is not None:
        parts.append(f"<details><summary>{e(csv_name.name)}</summary>"
                     f"<pre>{e(csv_name.read_text())}</pre></details>")
    parts.append(_SELF_CHECK + "</body></html>")
    return "\n".join(parts)


def _relative(f: Path, out: Path) -> str:
    try:
        return f.resolve().relative_to(out.resolve()).as_posix()
    except ValueError:
        return f.resolve().as_uri()


def _station_csv(toml: Path) -> Path | None:
    import tomllib

    name = tomllib.loads(toml.read_text()).get("vehicle", {}).get("stations")
    p = toml.parent / name if name else None
    return p if p is not None and p.is_file() else None

"""``missile-dynamics report``: the vehicle loads report.

Runs the report's sections (:func:`loads.report.sections.standard_sections`: modes on
the launcher and at every flight time of the vehicle, ground winds, launch in a wind,
thrust build-up, shock bounds, flight) on one :class:`~loads.vehicle.Vehicle`, each
writing its CSV and PNG files in its own folder, and collects them into one
self-contained HTML file: tables as HTML tables, figures embedded as base64 PNG with
their alt text, the vehicle's input files verbatim, the package version and the date. A
section that does not apply to the vehicle says why in one line; a failing one shows its
error in one line with the traceback folded away, and does not stop the others.
"""

from __future__ import annotations

import base64
import html
import time
import traceback
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm.auto import tqdm

from fem.compare import summary_repr
from loads.options import Options
from loads.report.output import Output
from loads.report.sections import (
    REPORT_ANALYSES,
    SHOWN_FIRST,
    Section,
    command_line,
    standard_sections,
)
from loads.vehicle import Vehicle
from loads.version import package_version


@dataclass(frozen=True)
class SectionRun:
    """What one section did: ``status`` ``"ok"``, ``"n/a"`` (``reason`` says why) or
    ``"failed"`` (``error`` is its one line, ``trace`` the traceback)."""

    section: Section
    status: str
    command: str
    seconds: float
    output: Output | None = None
    reason: str = ""
    error: str = ""
    trace: str = ""

    __repr__ = summary_repr  # one line, not the arrays

    @property
    def ok(self) -> bool:
        return self.status != "failed"


@dataclass(frozen=True)
class ReportRun:
    """Result of ``missile-dynamics report``: the sections and the HTML file."""

    vehicle: str
    sections: tuple[SectionRun, ...]
    html: Path
    version: str

    __repr__ = summary_repr  # one line, not the arrays

    @property
    def ok(self) -> bool:
        return all(s.ok for s in self.sections)

    @property
    def failed(self) -> tuple[str, ...]:
        return tuple(s.section.key for s in self.sections if not s.ok)

    def as_json(self) -> dict[str, Any]:
        return {"vehicle": self.vehicle, "version": self.version, "html": str(self.html),
                "sections": [{"key": s.section.key, "title": s.section.title,
                              "status": s.status, "ok": s.ok, "reason": s.reason,
                              "seconds": s.seconds, "error": s.error, "command": s.command,
                              "files": [str(f) for f in (s.output.files if s.output else ())]}
                             for s in self.sections]}

    def text(self) -> str:
        lines = [f"{self.vehicle} -- loads report (missile-dynamics {self.version})", ""]
        for s in self.sections:
            status = {"ok": "ok", "n/a": f"not applicable: {s.reason}",
                      "failed": f"FAILED: {s.error}"}[s.status]
            lines.append(f"  {s.section.title:<58} {s.seconds:6.1f} s  {status}")
        lines += ["", f"  report: {self.html}"]
        if self.failed:
            lines.append("  failed sections: " + ", ".join(self.failed))
        return "\n".join(lines)


def run_report(vehicle: Vehicle, out: Path, progress: bool = False,
               analyses: tuple[str, ...] = REPORT_ANALYSES,
               options: Mapping[str, Options] | None = None,
               sections: tuple[Section, ...] | None = None) -> ReportRun:
    """Run the sections of ``analyses`` (with ``options`` replacing the vehicle's own
    per analysis), or the given ``sections``, on ``vehicle``; write ``out/report.html``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    runs = []
    done: dict[str, Any] = {}
    if sections is None:
        sections = standard_sections(vehicle, analyses, options)
    for s in tqdm(sections, desc="report", unit="section", disable=not progress):
        t0 = time.perf_counter()
        cmd = command_line(s, vehicle)
        reason = s.analysis.applies(vehicle, s.options)
        if reason is not None:
            runs.append(SectionRun(s, "n/a", cmd, 0.0, reason=reason))
            continue
        try:
            result, output = s.analysis.run(vehicle, s.options, out / s.key, done)
            done.setdefault(s.analysis.name, result)
            runs.append(SectionRun(s, "ok", cmd, time.perf_counter() - t0, output))
        except Exception as err:  # noqa: BLE001 - one failing section must not lose the report
            line = f"{type(err).__name__}: {err}".splitlines()[0]
            runs.append(SectionRun(s, "failed", cmd, time.perf_counter() - t0, error=line,
                                   trace=traceback.format_exc(limit=6)))
    # the design loads run last (they reuse the analyses) and are shown first
    runs.sort(key=lambda r: r.section.analysis.name not in SHOWN_FIRST)
    version = package_version()
    path = out / "report.html"
    path.write_text(render(vehicle, tuple(runs), version, out))
    return ReportRun(vehicle.name, tuple(runs), path, version)


_CSS = """
body{font-family:system-ui,sans-serif;max-width:1200px;margin:2em auto;color:#222}
h1{font-size:1.6em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:2em}
pre{background:#f6f6f6;padding:.8em;overflow-x:auto;font-size:12px;line-height:1.3}
img{max-width:100%;border:1px solid #ddd;margin:.5em 0}
table{border-collapse:collapse;margin:.6em 0;font-size:13px}
caption{text-align:left;font-weight:600;padding:.3em 0}
th,td{border:1px solid #ddd;padding:.15em .5em}th{background:#f0f0f0}
td.num{text-align:right;font-variant-numeric:tabular-nums}
.fail{color:#a00}.na{color:#666}.note{color:#555;font-size:12px}
.meta td{padding:0 1em 0 0;border:none}code{background:#f0f0f0;padding:0 .2em}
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


def render(vehicle: Vehicle, runs: tuple[SectionRun, ...], version: str, out: Path) -> str:
    """The report as one HTML string (no external resources)."""
    e = html.escape
    src = vehicle.source
    name = vehicle.name
    parts = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{e(name)} "
             f"loads report</title><style>{_CSS}</style></head><body>",
             f"<h1>{e(name)}: loads report</h1>",
             "<table class='meta'>"
             f"<tr><td>package</td><td>missile-dynamics {e(version)}</td></tr>"
             f"<tr><td>generated</td><td>{e(time.strftime('%Y-%m-%d %H:%M:%S %Z'))}</td></tr>"
             f"<tr><td>vehicle file</td><td><code>{e(str(src.path) if src else 'built in Python')}"
             f"</code></td></tr><tr><td>units</td><td>{e(vehicle.units.name)} "
             f"({e(vehicle.units.length)}, {e(vehicle.units.mass)}, s, "
             f"{e(vehicle.units.force)})</td></tr></table>", "<nav><ol>"]
    flag = {"ok": "", "n/a": " <span class='na'>(not applicable)</span>",
            "failed": " <span class='fail'>(failed)</span>"}
    parts += [f"<li><a href='#{r.section.key}'>{e(r.section.title)}</a>{flag[r.status]}</li>"
              for r in runs]
    parts += ["<li><a href='#inputs'>Inputs</a></li></ol></nav>"]
    for r in runs:
        parts.append(f"<h2 id='{r.section.key}'>{e(r.section.title)}</h2>")
        parts.append(f"<p>Reproduce: <code>{e(r.command)}</code>"
                     + (f" ({r.seconds:.1f} s)" if r.status != "n/a" else "") + "</p>")
        if r.status == "n/a":
            parts.append(f"<p class='na'>Not applicable: {e(r.reason)}.</p>")
            continue
        if r.status == "failed":
            parts.append(f"<p class='fail'>This section failed: {e(r.error)}</p>"
                         f"<details><summary>traceback</summary><pre>{e(r.trace)}</pre>"
                         "</details>")
            continue
        o = r.output
        assert o is not None
        if o.summary:
            parts.append("<ul>" + "".join(f"<li>{e(s)}</li>" for s in o.summary) + "</ul>")
        parts += [t.html() for t in o.tables]
        if o.notes:
            parts.append("<ul class='note'>" + "".join(f"<li>{e(n)}</li>" for n in o.notes)
                         + "</ul>")
        for f in o.figures:
            if f.path.is_file():
                data = base64.b64encode(f.path.read_bytes()).decode()
                parts.append(f"<figure><img alt='{e(f.alt)}' src='data:image/png;base64,"
                             f"{data}'><figcaption class='note'>{e(f.alt)}</figcaption>"
                             "</figure>")
        links = [f for f in o.files if f.suffix in (".csv", ".vtu", ".bdf")]
        if links:
            parts.append("<p>Data: " + ", ".join(
                f"<a href='{e(_relative(f, out))}'>{e(f.name)}</a>" for f in links) + "</p>")
    parts.append("<h2 id='inputs'>Inputs</h2>")
    if src is not None:
        parts.append(f"<details open><summary>{e(src.path.name)}</summary><pre>"
                     f"{e(src.text)}</pre></details>")
        parts.append(f"<details><summary>{e(src.stations_path.name)}</summary>"
                     f"<pre>{e(src.stations_text)}</pre></details>")
    else:
        parts.append("<p>The vehicle was built in Python (no input files).</p>")
    parts.append(_SELF_CHECK + "</body></html>")
    return "\n".join(parts)


def _relative(f: Path, out: Path) -> str:
    try:
        return f.resolve().relative_to(out.resolve()).as_posix()
    except ValueError:
        return f.resolve().as_uri()

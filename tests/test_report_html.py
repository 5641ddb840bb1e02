"""The HTML loads report: content, failure handling, and rendering in headless Chromium."""

import html
import re
import shutil
import subprocess

import pytest

from loads.report.html import ANALYSES, Analysis, run_report
from loads.vehicle import default_vehicle

CHEAP = tuple(a for a in ANALYSES if a.key in ("modes_launcher", "release"))


def _browser() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _boom(vehicle_file, out):
    raise RuntimeError("analysis exploded on purpose")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    failing = Analysis("boom", "A failing analysis", "missile-dynamics boom", _boom)
    return run_report(None, out, analyses=CHEAP + (failing,))


def test_report_holds_tables_figures_inputs_and_version(report):
    text = report.html.read_text()
    assert default_vehicle().name in text and f"missile-dynamics {report.version}" in text
    for a in CHEAP:
        assert html.escape(a.title) in text and a.command in text
    # every PNG the analyses wrote is embedded, none is linked from outside the file
    pngs = [f for s in report.sections for f in s.files if f.suffix == ".png"]
    assert len(pngs) >= 2
    assert text.count("data:image/png;base64,") == len(pngs)
    assert not re.search(r"<img[^>]+src='(?!data:)", text)
    # the inputs, verbatim
    assert "[launcher]" in text and "x_fwd,x_aft,EI,KAG" in text
    # the CSVs are written next to it and linked relatively
    for f in (f for s in report.sections for f in s.files if f.suffix == ".csv"):
        assert f.is_file() and f"href='{f.relative_to(report.html.parent).as_posix()}'" in text


def test_failing_analysis_is_reported_and_the_others_finish(report):
    keys = {s.analysis.key: s for s in report.sections}
    assert keys["modes_launcher"].ok and keys["release"].ok
    assert not keys["boom"].ok and "exploded on purpose" in keys["boom"].error
    assert not report.ok
    assert "This analysis failed" in report.html.read_text()


def test_report_renders_in_headless_chromium(report):
    browser = _browser()
    if browser is None:
        pytest.skip("no Chromium/Chrome on PATH (.ci/run installs Debian's chromium)")
    dom = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=10000",
         "--dump-dom", report.html.as_uri()],
        capture_output=True, text=True, timeout=120).stdout
    # the page's own check: every embedded figure decoded to a non-empty image
    m = re.search(r'data-figures="(\d+)/(\d+)"', dom)
    assert m is not None, dom[:500]
    assert m.group(1) == m.group(2) and int(m.group(2)) >= 2
    assert "Launch in a wind" in dom

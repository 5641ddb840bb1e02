"""The HTML loads report: content, sections that do not apply, failure handling, the
command line's exit code, and rendering in headless Chromium."""

import html
import re
import shutil
import subprocess

import pytest

from loads.cli import main
from loads.options import ModesOptions
from loads.report.html import run_report
from loads.report.sections import Analysis, Section, standard_sections
from loads.vehicle import default_vehicle, load_vehicle
from tests.conftest import vehicle_copy


def _browser() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _boom(vehicle, options, out, done):
    raise RuntimeError("analysis exploded on purpose\nsecond line of the message")


BOOM = Analysis("boom", "A failing analysis", ModesOptions, lambda v, o: None, _boom)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    v = default_vehicle()
    cheap = tuple(s for s in standard_sections(v, ("modes", "release"))
                  if s.key in ("modes_launcher", "modes_flight_t60", "release"))
    return run_report(v, out, sections=cheap + (Section("boom", "Boom", BOOM,
                                                        ModesOptions()),))


def test_report_holds_tables_figures_inputs_and_version(report):
    text = report.html.read_text()
    assert default_vehicle().name in text and f"missile-dynamics {report.version}" in text
    ok = [s for s in report.sections if s.status == "ok"]
    for s in ok:
        assert html.escape(s.section.title) in text and html.escape(s.command) in text
    # tables as HTML tables, with the units in their headings
    assert text.count("<table><caption>") >= 3 and "<th>x (m)</th>" in text
    # every PNG the sections wrote is embedded with its alt text, none linked from outside
    figs = [f for s in ok for f in s.output.figures]
    assert len(figs) >= 3
    assert text.count("data:image/png;base64,") == len(figs)
    assert all(html.escape(f.alt) in text for f in figs)
    assert not re.search(r"<img[^>]+src='(?!data:)", text)
    # the inputs, verbatim
    assert "[launcher]" in text and "x_fwd,x_aft,EI,KAG" in text
    # the CSVs are written next to it and linked relatively
    for f in (f for s in ok for f in s.output.files if f.suffix == ".csv"):
        assert f.is_file() and f"href='{f.relative_to(report.html.parent).as_posix()}'" in text


def test_reproduce_lines_name_the_vehicle_file_and_options(report):
    cmds = {s.section.key: s.command for s in report.sections}
    path = str(default_vehicle().source.path)
    assert cmds["release"] == f"missile-dynamics release --vehicle {path}"
    assert cmds["modes_flight_t60"] == (f"missile-dynamics modes --vehicle {path} --config "
                                        "flight --time 60.0")


def test_failing_section_is_one_line_with_the_traceback_folded(report):
    runs = {s.section.key: s for s in report.sections}
    assert runs["modes_launcher"].ok and runs["release"].ok
    boom = runs["boom"]
    assert boom.status == "failed" and boom.error == \
        "RuntimeError: analysis exploded on purpose"
    assert not report.ok and report.failed == ("boom",)
    text = report.html.read_text()
    assert "This section failed: RuntimeError: analysis exploded on purpose</p>" in text
    assert "<details><summary>traceback</summary><pre>Traceback" in text


def test_sections_that_do_not_apply_say_why(tmp_path):
    # the default vehicle without its [launcher] table
    path = vehicle_copy(tmp_path, lambda t: t[:t.index("# Launcher:")]
                        + t[t.index("# Longitudinal spring-mass"):])
    v = load_vehicle(path)
    assert v.launcher is None
    run = run_report(v, tmp_path / "out", analyses=("modes", "ground-wind", "thrust", "shock"))
    status = {s.section.key: (s.status, s.reason) for s in run.sections}
    assert status["modes_launcher"] == ("n/a", "the vehicle has no [launcher] table")
    assert status["ground_wind"][0] == status["shock"][0] == "n/a"
    assert status["thrust"] == ("n/a", "the launcher has no axial stiffness ([launcher] "
                                       "axial)")
    assert status["modes_flight_t0"][0] == "ok" and run.ok
    assert "Not applicable: the vehicle has no [launcher] table." in run.html.read_text()


def test_report_command_exits_non_zero_naming_the_failed_sections(tmp_path, capsys):
    # a gimbal inside a wetted tank wall: the longitudinal model refuses it
    path = vehicle_copy(tmp_path, lambda t: t.replace("gimbal = 27.8", "gimbal = 25.0"))
    assert main(["report", "--vehicle", str(path), "--out", str(tmp_path / "o"),
                 "--sections", "thrust"]) == 1
    cap = capsys.readouterr()
    assert "FAILED: InputError: stage gimbal = 25.0: lies inside a wetted tank wall" in cap.out
    assert cap.err.strip() == "error: failed sections: thrust"
    assert main(["report", "--sections", "modes,flutter"]) == 2


def test_report_flight_times_come_from_the_vehicle(tmp_path):
    path = vehicle_copy(tmp_path, lambda t: t.replace("flight_times = [0.0, 60.0, 100.0]",
                                                      "flight_times = [30.0]"))
    keys = [s.key for s in standard_sections(load_vehicle(path), ("modes",))]
    assert keys == ["modes_launcher", "modes_flight_t30"]


def test_report_renders_in_headless_chromium(report):
    browser = _browser()
    if browser is None:
        pytest.skip("no Chromium/Chrome on PATH (.ci/run installs Debian's chromium)")
    dom = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=10000",
         "--disable-background-networking", "--disable-component-update", "--no-first-run",
         "--dump-dom", report.html.as_uri()],
        capture_output=True, text=True, timeout=120).stdout
    # the page's own check: every embedded figure decoded to a non-empty image
    m = re.search(r'data-figures="(\d+)/(\d+)"', dom)
    assert m is not None, dom[:500]
    assert m.group(1) == m.group(2) and int(m.group(2)) >= 3
    assert "Launch in a wind" in dom


def test_report_section_options_reach_the_analysis(tmp_path, capsys):
    import json

    assert main(["report", "--sections", "release", "--release-zeta", "0.05",
                 "--release-n-modes", "4", "--out", str(tmp_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    (sec,) = data["sections"]
    assert sec["status"] == "ok"
    assert sec["command"] == "missile-dynamics release --vehicle " + str(
        default_vehicle().source.path) + " --zeta 0.05 --n-modes 4"
    assert (tmp_path / "release" / "release.png").is_file()
    text = (tmp_path / "report.html").read_text()
    assert "zeta=0.05" in text

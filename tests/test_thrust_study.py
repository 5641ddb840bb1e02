"""Release study on the default vehicle (seed 001 Fig. 22 cases) and the thrust CLI."""

import json

import numpy as np
import pytest

from loads.analyses.thrust import release_study
from loads.cli import main
from loads.vehicle import default_vehicle
from loads.vehicle.longitudinal import longitudinal_model

pytestmark = pytest.mark.filterwarnings("ignore::fem.CoarseStepWarning")


@pytest.fixture(scope="module")
def study():
    # The default method: exact peaks between samples on the coarse default grid.
    return release_study(default_vehicle())


def test_longitudinal_model_describes_the_same_missile():
    v = default_vehicle()
    lm = longitudinal_model(v)
    lateral = v.configuration("launcher")
    assert lm.chain.mass.sum() == pytest.approx(lateral.mass, rel=1e-12)
    np.testing.assert_allclose(lm.calibration.achieved, v.longitudinal.damping, rtol=1e-3)
    assert lm.thrust.full == v.stage_at(0.0).thrust


def test_case_order_matches_the_seed(study):
    """Seed sec. 5.3.2: releasing at the lowest thrust gives the lowest loads (smaller
    rigid-body acceleration), and damping lowers them (B < C)."""
    A, B, C, D = study.cases
    j = int(np.argmax(B.max_compression))
    assert A.max_compression[j] < B.max_compression[j] < C.max_compression[j]
    assert A.transient.liftoff_times[0] > A.transient.release_time  # waits for T > W


def test_case_d_approaches_the_step_load_on_the_free_missile(study):
    """Released after the transients died out, the missile sees a step T - W on the
    free-free model. Both peaks are exact between samples, so what remains is the
    residual build-up transients (~3e-5 of the peak at the settling time): 1e-4."""
    D = study.cases[3].max_compression
    ref = study.step_reference
    assert np.max(np.abs(D - ref)) < 1e-4 * np.max(np.abs(ref))
    # The uncoupled modal solution misses the damping coupling by a few percent: report
    # it, but it must still be close.
    assert np.max(np.abs(study.step_modal - ref)) < 0.05 * np.max(np.abs(ref))


def test_sampled_method_reads_the_peaks_low_by_its_sampling_error(study):
    """Today's method (fine steps, maxima on the samples) on case B at dt = 2e-4 s: a
    crest of the 2.08 kHz top mode sampled every 2e-4 s can read low by up to
    1 - cos(pi f dt) = 0.37 of that mode's share; the peaks come mostly from the low
    modes (measured 1e-3), so 1e-2 of the peak, and never above the exact peaks (1e-12,
    round-off: the same exact solution)."""
    old = release_study(default_vehicle(), method="sampled", dt=2e-4)
    exact, sampled = study.cases[1].max_compression, old.cases[1].max_compression
    peak = np.abs(exact).max()
    assert np.all(sampled <= exact + 1e-12 * peak)
    assert np.max(exact - sampled) < 1e-2 * peak
    assert old.cases[1].transient.peaks is None and study.cases[1].transient.peaks is not None


def test_lift_off_of_case_a_when_the_launcher_unloads(study):
    A = study.cases[0].transient
    t_lift = A.liftoff_times[0]
    i = np.searchsorted(A.t, t_lift)
    assert abs(A.launcher_force[i]) < 1e-6 * study.model.chain.weight


def test_thrust_cli_json(tmp_path, capsys):
    assert main(["thrust", "--dt", "5e-4", "--json", "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [c["name"] for c in data["cases"]] == ["A", "B", "C", "D"]
    assert (tmp_path / "thrust_release_study.csv").stat().st_size > 0
    assert (tmp_path / "thrust_release_study.png").stat().st_size > 0
    assert data["full_thrust"] > data["weight"] and data["units"]["force"] == "N"


def test_longitudinal_model_input_rules(tmp_path):
    import shutil

    from fem import InputError
    from loads.vehicle import default_vehicle_path, load_vehicle

    src = default_vehicle_path()
    for f in (src, src.parent / "default_stations.csv"):
        shutil.copy(f, tmp_path / f.name)
    path = tmp_path / src.name
    text = path.read_text()
    path.write_text(text.replace("gimbal = 27.8", "gimbal = 24.0", 1))
    with pytest.raises(InputError, match="gimbal"):
        longitudinal_model(load_vehicle(path))
    # A point mass inside a wetted length: lever rule keeps mass and first moment.
    path.write_text(text.replace('name = "guidance and control"\nx = 4.2',
                                 'name = "guidance and control"\nx = 23.0', 1))
    v = load_vehicle(path)
    ch = longitudinal_model(v, damped=False).chain
    lateral = v.configuration("launcher").model.mass_properties()
    assert ch.mass.sum() == pytest.approx(lateral.mass, rel=1e-12)
    # Segments lumped half-and-half keep their CG (uniform within a segment), point
    # masses sit on nodes or split by the lever rule, each liquid sits at its CG: the
    # chain's CG is the exact one, to round-off (stations merged within 3 mm are none
    # here).
    cg = (ch.mass @ ch.station) / ch.mass.sum()
    assert cg == pytest.approx(lateral.cg, abs=1e-9)

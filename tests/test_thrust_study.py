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
    # dt = 2e-4 s keeps the test fast; the peak-sampling error it adds is bounded in
    # the D check below (the CLI default resolves the highest mode 20 times per period).
    return release_study(default_vehicle(), dt=2e-4)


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
    free-free model. Residual transients are ~3e-5 and sampling at 2e-4 s can misread
    a 2 kHz crest, so 2e-3 of the peak is the bound (measured 2e-4 at dt = 1e-4)."""
    D = study.cases[3].max_compression
    ref = study.step_reference
    assert np.max(np.abs(D - ref)) < 2e-3 * np.max(np.abs(ref))
    # The uncoupled modal solution misses the damping coupling by a few percent: report
    # it, but it must still be close.
    assert np.max(np.abs(study.step_modal - ref)) < 0.05 * np.max(np.abs(ref))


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

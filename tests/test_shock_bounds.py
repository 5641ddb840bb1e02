"""Ground-shock bounds on the launcher: participation factors, combination rules, the
modal moment history against a direct Newmark integration of the full model, the
absolute-sum bound against the exact peak, the CLI."""

import json

import numpy as np
import pytest

from beams.assembly import assemble_model
from fem.errors import InputError, ModelError
from loads.cli import main
from loads.environment import ground_shock as records
from loads.response import shock_bounds as sb
from loads.response import shock_spectra as shock
from loads.vehicle import default_vehicle
from validation.cases.shock_spectra import newmark_comparison

G = 9.80665  # the default vehicle's (SI) standard gravity


def default_pulse():
    """The default vehicle's ground shock: 0.5 g, 50 ms half-sine at 2000 samples/s."""
    return records.half_sine(0.5, 0.05, 2000.0, G)


@pytest.fixture(scope="module")
def launcher():
    cfg = default_vehicle().configuration("launcher", 0.0)
    modes = cfg.modes(12)
    gamma = sb.base_participation(cfg.model, modes, (cfg.thrust_station,))
    return cfg, modes, gamma


def test_participation_is_seed_distribution_factor(launcher):
    cfg, modes, gamma = launcher
    # Gamma_n^2 is the modal effective mass for a unit base translation (Modes computes
    # it independently, from its own rigid motion); same numbers to round-off.
    np.testing.assert_allclose(gamma**2, modes.effective_mass[:, 0], rtol=1e-10)
    # Seed eq. 65: gamma_n = int rho phi_n / int rho phi_n^2 (any normalization).
    asm = assemble_model(cfg.model, (cfg.thrust_station,))
    phi = modes.vectors * np.linspace(1.0, 3.0, modes.n)  # rescaled modes
    r = asm.rigid_body[:, 0]
    seed = (phi.T @ (asm.mass @ r)) / np.einsum("in,in->n", phi, asm.mass @ phi)
    np.testing.assert_allclose(seed * np.linspace(1.0, 3.0, modes.n), gamma, rtol=1e-10)


def test_participation_needs_support_and_same_mesh(launcher):
    cfg, modes, _ = launcher
    flight = default_vehicle().configuration("flight", 0.0)
    with pytest.raises(ModelError, match="rigid-body"):
        sb.base_participation(flight.model, flight.modes(6), (flight.thrust_station,))
    # A mesh refined at an extra station differs from the modes' mesh.
    with pytest.raises(ModelError, match="mesh"):
        sb.base_participation(cfg.model, modes, (cfg.thrust_station, 11.1234))
    with pytest.raises(InputError):
        sb.base_participation(cfg.model, modes.normalized("tip"), (cfg.thrust_station,))


def test_combination_rules_by_hand():
    R = np.array([3.0, -4.0, 1.0])
    w = np.array([10.0, 100.0, 1000.0])
    c = sb.combine(R, w, np.full(3, 0.02))
    assert c.abs == pytest.approx(8.0)
    assert c.srss == pytest.approx(np.sqrt(26.0))
    assert c.nrl == pytest.approx(4.0 + np.sqrt(10.0))
    # Frequencies a decade apart: rho_ij ~ 8 zeta^2 r^1.5 / (1 - r^2)^2 << 1: CQC ~ SRSS.
    assert c.cqc == pytest.approx(c.srss, rel=1e-3)
    # Equal frequencies: rho = 1, CQC is the algebraic sum |sum R|.
    same = sb.combine(R, np.full(3, 50.0), np.full(3, 0.02))
    assert same.cqc == pytest.approx(abs(R.sum()))
    with pytest.raises(InputError):
        c.method("max")


def test_cqc_correlation_equal_damping_formula():
    w = np.array([5.0, 5.5, 9.0, 40.0])
    z = 0.05
    rho = sb.cqc_correlation(w, np.full(4, z))
    r = w[None, :] / w[:, None]
    ref = 8 * z**2 * (1 + r) * r**1.5 / ((1 - r**2) ** 2 + 4 * z**2 * r * (1 + r) ** 2)
    np.testing.assert_allclose(rho, ref, rtol=1e-13)
    np.testing.assert_allclose(np.diag(rho), 1.0, rtol=1e-14)
    np.testing.assert_allclose(rho, rho.T, rtol=1e-13)


def test_modal_moment_history_matches_direct_newmark():
    # The modal moment sum m_n q_n (mode displacement with Modes' element-force modal
    # moments) against the full model M u'' + C u' + K u = -M r z'' integrated by
    # Newmark, with its section loads from the element end forces k_e u + m_e u''_abs.
    nm = newmark_comparison()
    # Newmark's period error (w h)^2 / 12 = 1.3e-4 at the 62 Hz mode, the 12-mode
    # truncation (0.13 % of the mass missing, responding quasi-statically) and the
    # sampling of the peaks (1 - cos(pi / 100)): 1e-3 covers them (measured ~3e-5).
    assert nm.worst(nm.direct_moment) < 1e-3
    assert nm.modal_nose == pytest.approx(nm.direct_nose, rel=1e-3)
    # The stiffness-only recovery k_e u misses the element inertia: visibly worse.
    assert nm.worst(nm.elastic_moment) > 10 * nm.worst(nm.direct_moment)


def test_absolute_sum_never_below_exact(launcher):
    _, modes, gamma = launcher
    for rec in records.study_records(G, fast=True):
        c, bounds, exact = sb.conservatism(modes, gamma, rec)
        # The bound holds pointwise (continuous spectra >= sampled exact peaks); round-off
        # at moment nodes (both ~0) is allowed for by 1e-9 of the largest moment.
        assert np.all(bounds.moment.abs >= exact.moment - 1e-9 * exact.moment.max())
        assert np.all(bounds.deflection.abs >= exact.deflection * (1 - 1e-9))
        assert c.moment_ratio[0] >= 1.0
        # Each modal peak is |Gamma_n| SD_n times the modal shape: SD from the srs.
        sd = shock.srs(rec.acceleration, rec.sample_rate, modes.frequency, zeta=0.02,
                       kind="relative_displacement").maximax
        np.testing.assert_allclose(bounds.displacement_spectrum, sd)


def test_single_mode_bound_is_exact():
    # One mode: the absolute sum is the mode's own peak, |Gamma| SD(f) m(x), exactly the
    # exact history's peak (up to the peak sampling 1 - cos(pi / 400)).
    cfg = default_vehicle().configuration("launcher", 0.0)
    modes = cfg.modes(5)
    one = _keep_mode(modes, 4)
    gamma = sb.base_participation(cfg.model, modes, (cfg.thrust_station,))[[4]]
    rec = records.half_sine(0.5, 0.2, 2000.0, G)
    bounds = sb.shock_bounds(one, gamma, rec.acceleration, rec.sample_rate)
    exact = sb.exact_peaks(one, gamma, rec.acceleration, rec.sample_rate,
                           points_per_period=400, ring_down=5.0)
    np.testing.assert_allclose(exact.moment.max(), bounds.moment.abs.max(), rtol=5e-5)


def _keep_mode(modes, i):
    from dataclasses import replace

    sel = [i]
    return replace(modes, frequency=modes.frequency[sel], eigenvalue=modes.eigenvalue[sel],
                   kind=(modes.kind[i],), deflection=modes.deflection[:, sel],
                   rotation=modes.rotation[:, sel], moment=modes.moment[:, :, sel],
                   shear=modes.shear[:, :, sel], vectors=modes.vectors[:, sel],
                   left_vectors=modes.left_vectors[:, sel],
                   generalized_mass=modes.generalized_mass[sel])


def test_bad_inputs(launcher):
    _, modes, gamma = launcher
    rec = default_pulse()
    with pytest.raises(InputError):
        sb.shock_bounds(modes, gamma, rec.acceleration, rec.sample_rate, zeta=0.0)
    with pytest.raises(InputError):
        sb.shock_bounds(modes, gamma[:3], rec.acceleration, rec.sample_rate)
    with pytest.raises(InputError):
        sb.exact_peaks(modes, gamma, rec.acceleration, rec.sample_rate, points_per_period=2)
    with pytest.raises(InputError):
        sb.exact_peaks(modes, gamma, rec.acceleration, rec.sample_rate, ring_down=-1.0)
    with pytest.raises(InputError):
        sb.exact_peaks(modes, gamma, [np.nan, 1.0], rec.sample_rate)


def test_records_are_seeded_and_start_at_rest():
    for rec in records.study_records(G, fast=False):
        assert rec.acceleration[0] == pytest.approx(0.0, abs=1e-9)
        assert abs(rec.acceleration[-1]) < 1e-9 * np.abs(rec.acceleration).max() + 1e-12
        assert np.abs(rec.acceleration).max() <= 0.5 * G * (1 + 1e-12)
    a1 = records.earthquake_like(4, G).acceleration
    np.testing.assert_array_equal(a1, records.earthquake_like(4, G).acceleration)


@pytest.mark.parametrize("duration, rate, match", [
    (0.0, 2000.0, "duration = 0.0"), (-1.0, 2000.0, "duration = -1.0"),
    (1e-6, 2000.0, "spans 0.002 samples"), (0.05, 0.0, "sample_rate"),
    (0.0503, 2000.0, "not a whole number of samples")])
def test_half_sine_refuses_what_it_cannot_resolve(duration, rate, match):
    # formerly a 0, -1 or 1e-6 s pulse was silently replaced by a 1 ms one
    with pytest.raises(InputError, match=match):
        records.half_sine(0.5, duration, rate, G)


def test_cli_shock(tmp_path, capsys, launcher):
    _, modes, gamma = launcher
    assert main(["shock", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "abs" in text and "cqc" in text
    for name in ("shock_spectrum.csv", "shock_spectrum.png", "shock_moment_bounds.csv",
                 "shock_moment_bounds.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert main(["shock", "--out", str(tmp_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose([m["gamma"] for m in data["modes"]], gamma, rtol=1e-12)
    assert all(s["estimates"]["abs"] >= s["exact"] * (1 - 1e-9) for s in data["stations"])
    assert data["conservatism"]["moment_abs"] >= 1.0
    assert data["sample_rate"] == 2000.0  # the default vehicle's [analysis.shock]
    rec = default_pulse()
    sd = shock.srs(rec.acceleration, rec.sample_rate, modes.frequency, zeta=0.02,
                   kind="relative_displacement").maximax
    np.testing.assert_allclose([m["sd"] for m in data["modes"]], sd, rtol=1e-12)

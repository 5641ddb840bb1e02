"""Ground-shock bounds on the launcher: participation factors, combination rules, the
modal moment history against a direct Newmark integration of the full model, the
absolute-sum bound against the exact peak, the CLI."""

import json
import warnings

import numpy as np
import pytest

from beams.assembly import assemble_model
from fem.errors import InputError, ModelError
from loads.analyses.shock import shock_analysis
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


# The study records are sampled at 400/s for content below 12 Hz (33 samples per cycle
# there); the 62 Hz mode gets 6.5 per cycle of what is there: the warning is expected.
@pytest.mark.filterwarnings("ignore::loads.response.shock_spectra.UndersampledWarning")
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


# --- the analysis on any vehicle: options checked against the model -----------------


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


def one_line_error(call, **kwargs):
    with pytest.raises(InputError) as err:
        call(**kwargs)
    text = str(err.value)
    assert "\n" not in text
    return text


@pytest.mark.parametrize("overrides, start", [
    ({"duration": 0.0}, "shock option duration = 0.0: must be finite and > 0"),
    ({"duration": -1.0}, "shock option duration = -1.0: must be finite and > 0"),
    ({"duration": np.nan}, "shock option duration = nan: must be finite"),
    ({"duration": np.inf}, "shock option duration = inf: must be finite"),
    # the default vehicle's 2000 samples/s: 0.002 samples in the pulse
    ({"duration": 1e-6}, "shock option duration = 1e-06: spans 0.002 samples at 2000 "
     "samples/s: at least 4 are needed"),
    # derived rate: 20 samples need 2e7 samples/s, an exact history far too large
    ({"duration": 1e-6, "sample_rate": None}, "shock option duration = 1e-06: too short "
     "for this model"),
    ({"shape": "sine"}, "shock option shape = 'sine': must be one of 'half-sine', "
     "'haversine', 'terminal-peak-sawtooth', 'initial-peak-sawtooth', 'triangle', "
     "'square'"),
    ({"peak_g": -0.5}, "shock option peak_g = -0.5: must be finite and > 0"),
    ({"n_modes": 1000}, "shock option n_modes = 1000: the model has only"),
    ({"sample_rate": 1e7}, "shock option sample_rate = 10000000.0: too high"),
])
def test_analysis_refuses_bad_options_in_one_line(vehicle, overrides, start):
    text = one_line_error(shock_analysis, vehicle=vehicle, **overrides)
    assert text.startswith(start), text


def test_errors_say_what_to_change_in_the_cli_names(vehicle):
    short = one_line_error(shock_analysis, vehicle=vehicle, duration=1e-6,
                           sample_rate=None)
    # the shortest pulse that fits: 20 samples, 12 modes, 3 periods of mode 1
    f1 = float(vehicle.configuration("launcher", 0.0).modes(1).frequency[0])
    assert f"use a duration >= {12 * 3 / f1 * 20 / 5e7:.2g} s" in short
    assert "--duration on `shock`, --shock-duration on `report`, duration in " \
           "[analysis.shock]" in short
    assert "-n/--n-modes on `shock`" in one_line_error(shock_analysis, vehicle=vehicle,
                                                         n_modes=1000)
    odd = one_line_error(shock_analysis, vehicle=vehicle, duration=0.0503)
    assert "--sample-rate on `shock`, --shock-sample-rate on `report`" in odd


def test_cli_bad_duration_exits_2_with_one_line(tmp_path, capsys):
    for value in ("0", "-1", "1e-6"):
        assert main(["shock", "--out", str(tmp_path), "--duration", value]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"error: shock option duration = {float(value)!r}")
        assert err.count("\n") == 1


def test_report_and_shock_have_the_new_flags(capsys):
    for argv, flags in ((["report", "--help"], ("--shock-shape", "--shock-sample-rate",
                                                "--shock-duration", "--shock-peak-g")),
                        (["shock", "--help"], ("--shape", "--sample-rate",
                                               "--band-limited", "--no-band-limited"))):
        with pytest.raises(SystemExit):
            main(argv)
        text = capsys.readouterr().out
        assert all(f in text for f in flags), argv
    assert "terminal-peak-sawtooth" in text


def test_derived_sample_rate_resolves_modes_and_pulse(vehicle):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no under-sampling warning from the derived rate
        r = shock_analysis(vehicle, sample_rate=None)
    f_max, rate, T = r.modes.frequency.max(), r.record.sample_rate, r.options.duration
    assert rate >= 20 * f_max and rate >= 10 * r.spectra["relative_displacement"].frequency[-1]
    steps = rate * T
    assert steps >= 20 and abs(steps - round(steps)) < 1e-9 * steps
    assert rate < 30 * f_max + 1 / T  # the smallest whole-sample rate above 30 f_max
    assert r.summary.moment_ratio[0] >= 1.0


def test_modes_above_n_modes_are_named(vehicle):
    r = shock_analysis(vehicle)
    f13 = vehicle.configuration("launcher", 0.0).modes(13).frequency[12]
    assert r.notes[0] == f"modes 13 and up (from {f13:.3g} Hz) left out: above n_modes = 12"


def test_coarse_sample_rate_warns_and_leaves_out_modes_above_nyquist(vehicle, tmp_path):
    # A Nyquist frequency between modes 11 and 12 drops mode 12, and mode 11 gets about
    # 2 samples per cycle: a UserWarning naming the option in all three spellings and the
    # default rate for these modes and pulse.
    from loads.analyses.shock import sample_rate_for

    # the rate the message must name: the default for the 12 modes asked and the pulse
    twelve = vehicle.configuration("launcher", 0.0).modes(12)
    enough = sample_rate_for(twelve, 0.5)
    # a whole Nyquist frequency between modes 11 and 12; an even rate puts a whole number
    # of samples in a 0.5 s pulse
    nyquist = float(np.floor(twelve.frequency[10:12].mean()))
    assert twelve.frequency[10] < nyquist < twelve.frequency[11]
    rate = 2 * nyquist
    with pytest.warns(UserWarning) as caught:
        r = shock_analysis(vehicle, sample_rate=rate, duration=0.5)
    (w,) = [c for c in caught if issubclass(c.category, shock.UndersampledWarning)]
    text = str(w.message)
    for part in ("--sample-rate on `shock`", "--shock-sample-rate on `report`",
                 "sample_rate in [analysis.shock]", f"{enough:.6g} samples/s is enough"):
        assert part in text
    assert r.modes.n == 11
    nyq = [n for n in r.notes if "Nyquist" in n]
    assert nyq == [f"mode 12 ({twelve.frequency[11]:.3g} Hz) left out: above the record's "
                   f"Nyquist frequency {nyquist:g} Hz (sample_rate = {rate:g} samples/s; "
                   f"{enough:.6g} keeps them: --sample-rate on `shock`, "
                   "--shock-sample-rate on `report`, sample_rate in [analysis.shock])"]
    assert text in r.notes
    # the bound still holds on what was kept, and the presenter prints the notes
    assert np.all(r.bounds.moment.abs >= r.exact.moment * (1 - 1e-9))
    from loads.report.shock import shock_output

    out = shock_output(r, tmp_path)
    assert all(n in out.notes for n in r.notes) and out.data["notes"] == list(r.notes)


def test_band_limited_option_resamples_without_warning(vehicle):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = shock_analysis(vehicle, sample_rate=200.0, band_limited=True, n_modes=6)
    # 6 modes up to 8.16 Hz: spectra to 24.5 Hz, 8.2 per cycle at 200/s; resampled by
    # ceil(20 * 24.5 / 200) = 3.
    top = r.spectra["absolute_acceleration"].frequency[-1]
    assert r.record.sample_rate == 200.0 * np.ceil(20 * top / 200.0)
    assert "band-limited" in r.record.name
    assert r.record.duration == pytest.approx(0.05)


@pytest.mark.parametrize("shape", ["half-sine", "haversine", "terminal-peak-sawtooth",
                                   "initial-peak-sawtooth", "triangle", "square"])
def test_every_shape_keeps_the_absolute_sum_bound(vehicle, shape):
    r = shock_analysis(vehicle, shape=shape, n_modes=6)
    assert r.record.family == shape
    assert np.abs(r.record.acceleration).max() == pytest.approx(0.5 * vehicle.g, rel=1e-12)
    # Continuous spectra bound the sampled exact history (jumps included: the spectra
    # take a jump at the end as instantaneous, the exact history as one fine step).
    assert np.all(r.bounds.moment.abs >= r.exact.moment - 1e-9 * r.exact.moment.max())

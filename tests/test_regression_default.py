"""The default vehicle's results are those of the code before the reorganization of loads/
around one Vehicle (commit 68894e2, values in tests/data/default_vehicle_baseline.json,
written by tests/data/make_baseline_68894e2.py on that commit). The flight entries and
the campaign gust case were re-captured when the swivelled engine's CG-offset term
entered the flight equations (issue 15; validated on its own in test_flight_swivel.py):
it moved the poles by 1.0e-5 of their scale and the gust peaks by 9e-5 (the JSON's
``flight_recaptured`` says so). The release, gust and shock peaks were re-captured when
they became true peaks between samples (issue 15, :mod:`fem.peaks`): each at or above
the old sampled one, by at most 4.8e-4 (release), 4.3e-4 (gust) and 7.7e-7 (shock) of
its column's scale, never below it by more than round-off (``peaks_recaptured``).

Tolerance: round-off. Every quantity is compared with ``|new - old| <= 1e-9 x`` the largest
magnitude of its table column (so that near-zero entries, e.g. the moment at the free
nose, compare at the column's scale); the computations are the same floating-point
operations up to the BLAS summation order (the baseline ran with multi-threaded
BLAS), and the differences seen are below 4e-12 of the column scale.
"""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from loads.analyses.flight import flight_analysis
from loads.analyses.ground_wind import ground_wind_loads, resultant_vs_speed
from loads.analyses.modes import modes_analysis
from loads.analyses.release import launch_in_wind
from loads.analyses.shock import shock_analysis
from loads.analyses.thrust import release_study
from loads.campaign.cases import gust_case, shock_case
from loads.options import FlightOptions, ShockOptions
from loads.vehicle import default_vehicle

BASE = json.loads((Path(__file__).parent / "data" / "default_vehicle_baseline.json")
                  .read_text())
RTOL = 1e-9


def same(new, old, what, rtol=RTOL):
    new, old = np.asarray(new, float), np.asarray(old, float)
    assert new.shape == old.shape, what
    scale = np.max(np.abs(old)) if old.size else 0.0
    err = np.max(np.abs(new - old)) if old.size else 0.0
    assert err <= rtol * scale, f"{what}: {err:.3g} > {rtol:g} x {scale:.3g}"


@pytest.fixture(scope="module")
def vehicle():
    # the baseline's liquid model: each tank's fixed liquid one point mass (the default
    # is now the distributed liquid of seed 001 sec. 2.2, validated on its own)
    return replace(default_vehicle(), liquid="lumped")


@pytest.mark.parametrize("key", list(BASE["modes"]))
def test_modes(vehicle, key):
    config, t = key.split()
    # the baseline holds 12 modes in all: 10 elastic in flight (and the rigid pair)
    r = modes_analysis(vehicle, config=config, time=float(t),
                       n_modes=10 if config == "flight" else 12)
    old = BASE["modes"][key]
    md = r.modes
    el = md.n_rigid
    same(md.frequency[el:], old["frequency_hz"][el:], f"{key} frequencies")
    assert list(md.kind) == old["kind"]
    props = r.configuration.model.mass_properties()
    same([props.mass, props.cg, props.pitch_inertia, r.configuration.axial_acceleration],
         [old["mass_kg"], old["cg_m"], old["pitch_inertia"], old["axial_acceleration"]], key)
    # all modes: in flight the elastic ones are round-off beside the rigid ones' total mass
    same([x["effective_mass"] for x in md.table()], old["effective_mass_kg"],
         f"{key} effective mass")


def test_release(vehicle):
    st = launch_in_wind(vehicle, n_modes=10, constrained_modes=3, zeta=0.02)
    rows = st.envelope_table()
    old = BASE["release"]["envelope"]
    assert len(rows) == len(old)
    for key in old[0]:
        new_key = {"station_m": "station", "pre_release_moment_Nm": "pre_release_moment",
                   "expansion_moment_Nm": "expansion_moment"}.get(key, key)
        same([r[new_key] for r in rows], [r[key] for r in old], f"release {key}")


def test_ground_wind(vehicle):
    gw = ground_wind_loads(vehicle)
    old = BASE["ground_wind"]["table"]
    rows = [vars(r) for r in gw.table()]
    for key in old[0]:
        same([r[key] for r in rows], [r[key] for r in old], f"ground wind {key}")
    sw = resultant_vs_speed(vehicle, np.array(BASE["ground_wind"]["sweep_speed"]))
    same(sw.resultant, BASE["ground_wind"]["sweep_resultant"], "speed sweep")


def test_thrust(vehicle):
    # the baseline read the maxima on the samples of a fine step: the sampled method
    # reproduces it; the default now finds the exact peaks between samples, checked
    # against it below
    st = release_study(vehicle, method="sampled")
    rows = st.rows()
    exact = release_study(vehicle).rows()
    for case in "ABCD":
        # at the scale of the case's largest spring load (the convention of this file):
        # never below a sample but for the two propagations' round-off (2e-8 measured
        # against a fine reference, 1e-7 allowed); above it by the fine step's sampling
        # error (6.8e-5 measured, 1e-4 allowed)
        scale = max(abs(b.max_compression[case]) for b in rows)
        for a, b in zip(exact, rows):
            assert a.max_compression[case] >= b.max_compression[case] - 1e-7 * scale
            assert a.max_compression[case] - b.max_compression[case] <= 1e-4 * scale
    old = BASE["thrust"]["table"]
    assert [r.spring for r in rows] == [r["spring"] for r in old]
    for case in "ABCD":
        # Case C is undamped: round-off in the step's exponential is never forgotten and
        # accumulates over the run. A one-ulp random perturbation of every exponential
        # moves C's peaks by 2.7e-9 of their scale (A, B, D: below 2e-12), and numpy 2.4 /
        # scipy 1.17 move them by 1.8e-9 from the baseline's versions; so C compares at
        # 1e-8, the others at round-off.
        rtol = 1e-8 if case == "C" else RTOL
        same([r.max_compression[case] for r in rows],
             [1e3 * r[f"{case}_max_compression_kN"] for r in old], f"thrust {case}", rtol)
        same([r.max_tension[case] for r in rows],
             [1e3 * r[f"{case}_max_tension_kN"] for r in old], f"thrust {case} tension",
             rtol)
    same([r.step_exact for r in rows], [1e3 * r["step_T-W_exact_kN"] for r in old], "step")


def test_shock(vehicle):
    r = shock_analysis(vehicle)
    rows, old = r.station_rows(), BASE["shock"]["stations"]
    same([x.exact for x in rows], [x["exact_Nm"] for x in old], "shock exact")
    for m in ("abs", "srss", "nrl", "cqc"):
        same([x.estimates[m] for x in rows], [x[f"{m}_Nm"] for x in old], f"shock {m}")
    same([x.gamma for x in r.mode_rows()], [x["gamma"] for x in BASE["shock"]["modes"]],
         "participation")


def test_flight(vehicle):
    r = flight_analysis(vehicle)
    old = BASE["flight"]
    poles = r.stability.as_json()["poles"]
    same([[p["real"], p["imag"]] for p in poles],
         [[p["real"], p["imag"]] for p in old["stability"]["poles"]], "closed-loop poles")
    same(r.gust.peak_moment()[:, 0], old["gust_peak_moment"], "gust peak moments")
    same(r.random.rms_moment[:, 0], old["rms_moment"], "rms gust moments")
    same([np.abs(r.gust.alpha_T).max(), np.abs(r.gust.delta).max(), r.model.mu_alpha,
          r.model.mu_c, r.model.K0, r.model.K1],
         [old["peak_alpha_T"], old["peak_delta"], old["mu_alpha"], old["mu_c"], old["K0"],
          old["K1"]], "flight scalars")


def test_campaign_cases(vehicle):
    g = gust_case(vehicle, vehicle.options(FlightOptions))
    same(g.output("gust_peak_moment").values,
         BASE["campaign_cases"]["gust"]["stations_outputs"]["gust_peak_moment_Nm"]["values"],
         "campaign gust case")
    s = shock_case(vehicle, vehicle.options(ShockOptions))
    for m in ("abs", "srss", "cqc", "exact"):
        same(s.output(f"shock_{m}_moment").values,
             BASE["campaign_cases"]["shock"]["stations_outputs"][f"shock_{m}_moment_Nm"]
             ["values"], f"campaign shock {m}")

"""Capture the default vehicle's results with the pre-reorganization code (commit 68894e2)."""
import json, sys, tempfile
from pathlib import Path
import numpy as np
import matplotlib; matplotlib.use("Agg")

from loads.vehicle import default_vehicle
from loads.report.modes import run_modes
from loads.report.release import run_release
from loads.report.ground_wind import run_ground_wind
from loads.report.thrust import run_thrust
from loads.report.shock import run_shock
from loads.report.flight import run_flight
from loads.campaign.cases import ANALYSES

out = Path(tempfile.mkdtemp())
v = default_vehicle()
base = {"commit": "68894e2", "units": "SI (m, kg, s, N)"}

modes = {}
for cfg, t in (("launcher", 0.0), ("flight", 0.0), ("flight", 60.0), ("flight", 100.0)):
    r = run_modes(None, cfg, t, 12, out / f"m{cfg}{t}")
    md = r.modes
    modes[f"{cfg} {t:g}"] = {"frequency_hz": md.frequency.tolist(), "kind": list(md.kind),
                             "mass_kg": r.header()["mass_kg"],
                             "cg_m": r.header()["cg_station_m"],
                             "pitch_inertia": r.header()["pitch_inertia_kgm2"],
                             "axial_acceleration": r.header()["axial_acceleration_mps2"],
                             "effective_mass_kg": [row["effective_mass_kg"] for row in md.table()],
                             "base_moment_per_mode": md.moment[-1, 1, :].tolist() if cfg == "launcher" else md.moment[len(md.element_x)//2, 0, :].tolist()}
base["modes"] = modes

rel = run_release(None, out / "rel", 26.8224, 0.0, 0.55, 0.02, 10, 3, None)
base["release"] = {"envelope": rel.study.envelope_table(), "header": rel.header()}

gw = run_ground_wind(None, out / "gw")
base["ground_wind"] = {"table": [vars(r) for r in gw.loads.table()],
                       "sweep_speed": gw.sweep.speed.tolist(),
                       "sweep_resultant": gw.sweep.resultant.tolist()}

th = run_thrust(None, out / "th")
base["thrust"] = {"table": th.study.table()}

sh = run_shock(None, out / "sh")
base["shock"] = {"stations": sh.station_rows(), "modes": sh.mode_rows(),
                 "conservatism": sh.summary.row()}

fl = run_flight(None, out / "fl")
g = fl.gust
base["flight"] = {"stability": fl.stability.as_json(),
                  "gust_peak_moment": g.peak_moment()[:, 0].tolist(),
                  "gust_element_x": g.element_x[:, 0].tolist(),
                  "peak_alpha_T": float(np.abs(g.alpha_T).max()),
                  "peak_delta": float(np.abs(g.delta).max()),
                  "rms_moment": fl.random.rms_moment[:, 0].tolist(),
                  "mu_alpha": fl.model.mu_alpha, "mu_c": fl.model.mu_c,
                  "K0": fl.model.K0, "K1": fl.model.K1}

cases = {}
cases["gust"] = ANALYSES["gust"](None)
cases["shock"] = ANALYSES["shock"](None)
base["campaign_cases"] = cases

def clean(o):
    if isinstance(o, dict): return {str(k): clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)): return [clean(v) for v in o]
    if isinstance(o, (np.floating,)): return float(o)
    if isinstance(o, (np.integer,)): return int(o)
    if isinstance(o, np.ndarray): return clean(o.tolist())
    if isinstance(o, complex): return [o.real, o.imag]
    return o
Path(sys.argv[1]).write_text(json.dumps(clean(base), indent=1))
print("ok")

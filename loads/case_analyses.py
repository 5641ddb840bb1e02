"""The analyses a campaign case can name, each a pure function of the vehicle file and
its parameters returning JSON-able outputs: station-wise arrays (``stations_outputs``,
enveloped over cases) and ``scalars``.

Station-wise outputs are sampled at the vehicle's bay stations (the station table),
taking the section just aft of each node and the aft end at the last station, so that
cases of one vehicle share their stations and can be enveloped.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from loads.vehicle import vehicle_from


def _at_bay_stations(element_x: np.ndarray, values: np.ndarray, stations: np.ndarray):
    """Values on the section just aft of each station's node (the aft end at the last)."""
    from beams.conventions import node_section

    return np.array([values[node_section(element_x, s)] for s in stations])


def _release_case(vehicle: str | None, speed: float = 26.8224, exponent: float = 0.0,
                  cd: float = 0.55, zeta: float = 0.02, n_modes: int = 10,
                  constrained_modes: int = 0, duration: float | None = None) -> dict:
    from loads.release import launch_in_wind
    from loads.wind import WindProfile

    v = vehicle_from(vehicle)
    st = launch_in_wind(v, WindProfile(speed=speed, exponent=exponent), cd, n_modes,
                        (float(zeta),), constrained_modes, duration)
    x = st.system.model.stations
    peak = np.max([_at_bay_stations(st.element_x, r.peak_moment[-1], x)
                   for r in st.responses.values()], axis=0)
    pre = _at_bay_stations(st.element_x, np.abs(st.starts[0].moment), x)
    return {"stations_outputs": {
                "release_peak_moment_Nm": {"stations": x.tolist(), "values": peak.tolist()},
                "pre_release_moment_Nm": {"stations": x.tolist(), "values": pre.tolist()}},
            "scalars": {"total_drag_N": st.wind.total_drag() if st.wind else 0.0}}


def _modes_case(vehicle: str | None, config: str = "flight", time: float = 0.0,
                n: int = 8) -> dict:
    cfg = vehicle_from(vehicle).configuration(config, time)
    md = cfg.modes(n)
    return {"stations_outputs": {},
            "scalars": {f"f{i + 1}_Hz": float(f) for i, f in enumerate(md.frequency)}}


def _ground_wind_case(vehicle: str | None, speed: float = 26.8224, exponent: float = 0.0,
                     zeta: float = 0.01, n_modes: int = 12, method: str = "full",
                     correlation_diameters: float | None = None,
                     exposure_time: float | None = None) -> dict:
    from loads.ground_wind import ground_wind_loads
    from loads.wind import WindProfile

    v = vehicle_from(vehicle)
    gw = ground_wind_loads(v, WindProfile(speed=speed, exponent=exponent), zeta=zeta,
                           n_modes=n_modes, method=method,
                           correlation_diameters=correlation_diameters,
                           exposure_time=exposure_time)
    x = np.asarray(gw.bay_stations, float)
    rows = gw.table(x)
    out = {}
    for field_name, key in (("resultant", "ground_wind_resultant_moment_Nm"),
                            ("steady_drag", "ground_wind_steady_moment_Nm"),
                            ("oscillatory_drag", "ground_wind_drag_peak_moment_Nm"),
                            ("oscillatory_lift", "ground_wind_lift_peak_moment_Nm")):
        out[key] = {"stations": x.tolist(), "values": [getattr(r, field_name) for r in rows]}
    return {"stations_outputs": out,
            "scalars": {"base_resultant_moment_Nm": max(r.resultant for r in rows)}}


def _shock_case(vehicle: str | None, peak_g: float = 0.5, duration: float = 0.05,
                zeta: float = 0.02, n_modes: int = 12) -> dict:
    """Half-sine lateral ground shock on the launcher: the modal bounds of the moment."""
    from loads.shock_bounds import base_participation, conservatism, half_sine

    v = vehicle_from(vehicle)
    cfg = v.configuration("launcher", 0.0)
    modes = cfg.modes(n_modes)
    gamma = base_participation(cfg.model, modes, (cfg.thrust_station,))
    rec = half_sine(peak_g, duration)
    _, b, ex = conservatism(modes, gamma, rec, zeta)  # exact peak includes the ring-down
    x = cfg.model.stations
    out = {f"shock_{m}_moment_Nm": {"stations": x.tolist(), "values": _at_bay_stations(
        modes.element_x, b.moment.method(m), x).tolist()} for m in ("abs", "srss", "cqc")}
    out["shock_exact_moment_Nm"] = {"stations": x.tolist(), "values": _at_bay_stations(
        modes.element_x, ex.moment, x).tolist()}
    return {"stations_outputs": out, "scalars": {}}


def _gust_case(vehicle: str | None, time: float = 60.0, velocity: float = 350.0,
               density: float = 0.44, shape: str = "1-cosine", amplitude: float = 9.0,
               length: float = 60.0, n_modes: int = 10) -> dict:
    """Discrete gust through the closed loop in flight: peak total moment (mode
    acceleration) at the bay stations of the flying stack."""
    from loads.flight import flight_model
    from loads.flight_response import gust_response
    from loads.gust import FlightCondition

    v = vehicle_from(vehicle)
    fm = flight_model(v, FlightCondition(time, velocity, density), n_modes=n_modes)
    r = gust_response(fm, shape, amplitude, length)
    x = v.configuration("flight", time).model.stations
    peak = _at_bay_stations(r.element_x, np.abs(r.moment).max(axis=-1), x)
    return {"stations_outputs": {"gust_peak_moment_Nm": {"stations": x.tolist(),
                                                         "values": peak.tolist()}},
            "scalars": {"peak_alpha_T_deg": float(np.degrees(np.abs(r.alpha_T).max())),
                        "peak_engine_angle_deg": float(np.degrees(np.abs(r.delta).max()))}}


#: Analyses a case can name: ``f(vehicle_file_or_None, **params) -> dict`` with
#: ``stations_outputs`` ({name: {"stations", "values"}}) and ``scalars``.
ANALYSES: dict[str, Callable[..., dict]] = {
    "release": _release_case,
    "ground-wind": _ground_wind_case,
    "shock": _shock_case,
    "gust": _gust_case,
    "modes": _modes_case,
}

"""Command line: ``missile-dynamics <analysis>``; every analysis runs with no arguments on
the embedded default vehicle, prints a table, and writes CSV and figures under --out."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from fem.errors import InputError, ModelError
from loads.report_modes import run_modes


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "run"):
        parser.print_help()
        return 0
    try:
        return args.run(args)
    except (InputError, ModelError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into head & co.
        sys.stderr.close()
        return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="missile-dynamics",
        description="Structural dynamics of missiles: modes and loads of a stick model. "
        "Every subcommand runs on the embedded default vehicle when given no vehicle file.",
    )
    sub = p.add_subparsers(title="analyses", metavar="<analysis>")

    m = sub.add_parser("modes", help="bending-sloshing modes (flight at t=0 by default)",
                       description="Lateral bending-sloshing modes of the vehicle.")
    _common(m)
    m.add_argument("--config", choices=("launcher", "flight"), default="flight",
                   help="on the launcher at lift-off, or free-free in flight (default)")
    m.add_argument("--time", type=float, default=0.0,
                   help="flight time in s from lift-off (default 0)")
    m.add_argument("-n", type=int, default=12, help="number of modes, rigid included (12)")
    m.set_defaults(run=_modes)

    t = sub.add_parser("thrust", help="thrust build-up / release study (seed Fig. 22 cases)",
                       description="Axial loads of the thrust build-up transient for release "
                       "at low and intermediate thrust, undamped, and at full thrust.")
    _common(t)
    t.add_argument("--dt", type=float, default=None,
                   help="output interval in s (default: 1/20 of the highest mode's period)")
    t.set_defaults(run=_thrust)

    r = sub.add_parser("release", help="launch in a wind: post-release moments (seed Figs. 19-20)",
                       description="Release of the vehicle bent on its launcher by a steady "
                       "wind (and from its constrained modes): free-free transient with the "
                       "drag still acting, peak moments by mode acceleration vs mode count.")
    _common(r)
    _wind(r, 0.0, "power-law profile exponent (default 0: uniform, as seed Fig. 17 and "
                  "ground-wind; 1/7 for open terrain)")
    r.add_argument("--cd", type=float, default=0.55, help="steady drag coefficient (0.55)")
    r.add_argument("--zeta", type=float, default=0.02,
                   help="post-release modal damping run beside the undamped case (0.02)")
    r.add_argument("-n", type=int, default=10,
                   help="free-free elastic modes kept, slosh included (default 10)")
    r.add_argument("--constrained", type=int, default=3,
                   help="launcher bending modes used as extra starts (default 3)")
    r.add_argument("--duration", type=float, default=None,
                   help="transient length in s (default 5 periods of the first bending mode)")
    r.set_defaults(run=_release)

    rp = sub.add_parser("report", help="the vehicle loads report (HTML): every standard analysis",
                        description="Run the standard analyses of the vehicle (modes, ground "
                        "winds, launch in a wind, thrust build-up, shock bounds, flight) and "
                        "write one self-contained HTML report plus each analysis' CSV files.")
    _common(rp)
    rp.set_defaults(run=_report)

    c = sub.add_parser("campaign", help="run a load-case matrix and envelope it",
                       description="Run every case of a campaign file (default: the "
                       "embedded GTS-2 campaign), storing each result on disk so that an "
                       "interrupted run resumes; print and write the envelopes.")
    c.add_argument("file", nargs="?", type=Path, default=None,
                   help="campaign TOML (default: loads/data/default_campaign.toml)")
    c.add_argument("--out", type=Path, default=Path("missile-dynamics-out/campaign"),
                   help="output directory (default ./missile-dynamics-out/campaign)")
    c.add_argument("--store", type=Path, default=None,
                   help="results store directory (default OUT/store)")
    c.add_argument("--workers", type=int, default=1, help="local processes (default 1)")
    c.add_argument("--scheduler", default=None,
                   help="Dask scheduler address, e.g. tcp://host:8786 (needs the "
                        "[distributed] extra)")
    c.add_argument("--retry-failed", action="store_true",
                   help="recompute cases whose stored result is an error")
    c.add_argument("--json", action="store_true",
                   help="print the cases and envelopes as JSON on stdout instead of text")
    c.set_defaults(run=_campaign)

    g = sub.add_parser("ground-wind", help="ground-wind loads on the launcher (seed Fig. 17)",
                       description="Steady drag and random vortex-shedding lift and drag "
                       "moments of the vehicle on its launcher, combined by seed eq. 46.")
    _common(g)
    _wind(g, 0.0, "power-law profile exponent (default 0: uniform, as seed Fig. 17)")
    g.add_argument("--zeta", type=float, default=0.01,
                   help="modal damping ratio of the launcher modes (default 0.01)")
    g.add_argument("--method", choices=("full", "diagonal", "miles"), default="full",
                   help="random-response integration (default full double sum)")
    g.add_argument("-n", type=int, default=12, help="launcher modes kept (default 12)")
    g.add_argument("--correlation", type=float, default=None,
                   help="span-wise correlation length in diameters (default: fully "
                        "correlated, seed eq. 34)")
    g.add_argument("--exposure", type=float, default=None,
                   help="exposure time in s: Davenport expected peak instead of 3 sigma")
    g.set_defaults(run=_ground_wind)

    s = sub.add_parser("shock", help="ground-shock bounds on the launcher (seed sec. 5.4)",
                       description="Shock-spectrum bounds (ABS, SRSS, NRL, CQC) of the "
                       "bending moment of the vehicle on its launcher under a lateral "
                       "ground-shock pulse (default: 0.5 g, 50 ms half-sine), against the "
                       "exact modal time history.")
    _common(s)
    s.add_argument("-n", type=int, default=12, help="launcher modes kept (default 12)")
    s.add_argument("--zeta", type=float, default=0.02,
                   help="modal damping ratio of every mode (default 0.02)")
    s.set_defaults(run=_shock)

    fl = sub.add_parser("flight", help="in-flight stability and gust loads (seed Figs. 10-14)",
                        description="Coupled rigid-body, bending-sloshing, engine, actuator "
                        "and autopilot model at maximum dynamic pressure: closed-loop poles, "
                        "loop margins at the actuator command, 1-cosine gust response "
                        "(mode acceleration) and rms loads in a Dryden gust.")
    _common(fl)
    fl.add_argument("--time", type=float, default=60.0,
                    help="flight time in s (default 60: maximum dynamic pressure)")
    fl.add_argument("--velocity", type=float, default=350.0, help="m/s (default 350)")
    fl.add_argument("--density", type=float, default=0.44, help="kg/m^3 (default 0.44)")
    fl.add_argument("-n", type=int, default=10,
                    help="elastic bending-sloshing modes (default 10)")
    fl.add_argument("--gust", choices=("1-cosine", "triangular"), default="1-cosine",
                    help="discrete gust shape (default 1-cosine)")
    fl.set_defaults(run=_flight)

    na = sub.add_parser("nastran", help="NASTRAN bulk-data deck of the stick model (pyNastran)",
                        description="Write the lateral stick model as a NASTRAN deck (GRID, "
                        "CBAR, CONM2, CELAS2, SPC1; SOL 103), read it back with pyNastran "
                        "and compare its mass properties with ours. Needs the [nastran] extra.")
    _common(na)
    na.add_argument("--config", choices=("launcher", "flight"), default="launcher",
                    help="on the launcher at lift-off (default), or free-free in flight")
    na.add_argument("--time", type=float, default=0.0,
                    help="flight time in s from lift-off (default 0)")
    na.add_argument("-n", type=int, default=12,
                    help="modes requested by the EIGRL card (default 12; 0: bulk data only)")
    na.add_argument("--axial", action="store_true",
                    help="leave the axial DOF free (default: planar bending, T1 held)")
    na.set_defaults(run=_nastran)
    return p


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--vehicle", type=Path, default=None,
                   help="vehicle TOML file (default: the embedded GTS-2 vehicle)")
    p.add_argument("--out", type=Path, default=Path("missile-dynamics-out"),
                   help="directory for CSV, PNG and VTU output (default ./missile-dynamics-out)")
    p.add_argument("--json", action="store_true",
                   help="print the main table as JSON on stdout instead of text")


def _wind(p: argparse.ArgumentParser, exponent: float, exponent_help: str) -> None:
    p.add_argument("--speed", type=float, default=26.8224,
                   help="mean wind speed in m/s at the reference height (default 26.8224 = "
                        "60 mph)")
    p.add_argument("--exponent", type=float, default=exponent, help=exponent_help)
    p.add_argument("--reference-height", type=float, default=10.0,
                   help="height in m where --speed applies (default 10)")


def _emit(result, as_json: bool) -> int:
    """Print an analysis result: its main table as JSON, or its text report."""
    if as_json:
        json.dump(result.as_json(), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(result.text())
    return 0


def _modes(args: argparse.Namespace) -> int:
    return _emit(run_modes(args.vehicle, args.config, args.time, args.n, args.out), args.json)


def _thrust(args: argparse.Namespace) -> int:
    from loads.report_thrust import run_thrust

    return _emit(run_thrust(args.vehicle, args.out, args.dt), args.json)


def _report(args: argparse.Namespace) -> int:
    from loads.report_html import run_report

    progress = not args.json and sys.stderr.isatty()
    run = run_report(args.vehicle, args.out, progress)
    _emit(run, args.json)
    return 0 if run.ok else 1


def _campaign(args: argparse.Namespace) -> int:
    from loads.report_campaign import run_campaign_command

    progress = not args.json and sys.stderr.isatty()
    return _emit(run_campaign_command(args.file, args.out, args.store, args.workers,
                                      args.scheduler, progress, args.retry_failed), args.json)


def _release(args: argparse.Namespace) -> int:
    from loads.report_release import run_release

    return _emit(run_release(args.vehicle, args.out, args.speed, args.exponent, args.cd,
                             args.zeta, args.n, args.constrained, args.duration,
                             args.reference_height), args.json)


def _flight(args: argparse.Namespace) -> int:
    from loads.report_flight import run_flight

    return _emit(run_flight(args.vehicle, args.out, args.time, args.velocity, args.density,
                            args.n, args.gust), args.json)


def _shock(args: argparse.Namespace) -> int:
    from loads.report_shock import run_shock

    return _emit(run_shock(args.vehicle, args.out, args.n, args.zeta), args.json)


def _ground_wind(args: argparse.Namespace) -> int:
    from loads.report_ground_wind import run_ground_wind

    return _emit(run_ground_wind(args.vehicle, args.out, args.speed, args.exponent,
                                 args.zeta, args.method, args.n, args.correlation,
                                 args.exposure, args.reference_height), args.json)


def _nastran(args: argparse.Namespace) -> int:
    from loads.report_nastran import run_nastran

    try:
        run = run_nastran(args.vehicle, args.config, args.time, args.out,
                          args.n if args.n != 0 else None, args.axial)
    except ModuleNotFoundError as err:  # pyNastran not installed: name the extra
        print(f"error: {err}", file=sys.stderr)
        return 2
    return _emit(run, args.json)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

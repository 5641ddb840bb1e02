"""Command line: ``missile-dynamics <analysis>``. Every analysis runs with no arguments on
the embedded default vehicle, prints a table, and writes CSV and figures under --out.

The options of each subcommand are generated from its options class in
:mod:`loads.options` (one default each, shared with the report and campaigns); an option
left out takes the vehicle file's ``[analysis.<name>]`` value, else the package default.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import typing
from dataclasses import MISSING, fields
from pathlib import Path
from typing import Any, Literal

from fem.errors import InputError, ModelError
from loads.campaign import default_campaign_path, load_campaign, run_campaign
from loads.campaign.dask_backend import ClusterLost
from loads.options import Options, merged
from loads.report.campaign import campaign_output
from loads.report.check import check_output
from loads.report.html import run_report
from loads.report.output import Output
from loads.report.sections import ANALYSES, REPORT_ANALYSES
from loads.units import SI
from loads.vehicle import vehicle_from
from loads.vehicle.examples import EXAMPLES, example_path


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
    except ModuleNotFoundError as err:  # an optional extra is missing: name it
        print(f"error: {err}", file=sys.stderr)
        return 2
    except ClusterLost as err:  # the finished cases are stored: a rerun resumes
        print(f"error: {err}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # output piped into head & co.
        sys.stderr.close()
        return 0


VEHICLE_HELP = ("vehicle TOML file, or the name of an example vehicle (`missile-dynamics "
                "examples` lists them); default: the embedded default vehicle")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="missile-dynamics",
        description="Structural dynamics of missiles: modes and loads of a stick model. "
        "Every subcommand runs on the embedded default vehicle when given no vehicle file.",
    )
    sub = p.add_subparsers(title="analyses", metavar="<analysis>")
    for a in ANALYSES.values():
        s = sub.add_parser(a.name, help=_first_line(a.options),
                           description=_plain(a.options.__doc__ or ""))
        _common(s)
        _option_flags(s, a.options)
        s.set_defaults(run=_analysis, analysis=a.name)

    rp = sub.add_parser("report", help="the vehicle loads report (HTML): every standard "
                        "analysis", description="Run the standard analyses of the vehicle "
                        "(modes on the launcher and at its flight times, ground winds, launch "
                        "in a wind, thrust build-up, shock bounds, flight) and write one "
                        "self-contained HTML report plus each analysis' CSV files. Each "
                        "section's main options are --<analysis>-<option>.")
    _common(rp)
    rp.add_argument("--sections", default=",".join(REPORT_ANALYSES),
                    help="comma-separated analyses to include (default: "
                    f"{','.join(REPORT_ANALYSES)})")
    for a in ANALYSES.values():
        if a.name in REPORT_ANALYSES:
            _option_flags(rp, a.options, prefix=a.name, main_only=True)
    rp.set_defaults(run=_report)

    c = sub.add_parser("campaign", help="run a load-case matrix and envelope it",
                       description="Run every case of a campaign file (default: the "
                       "embedded campaign), storing each result on disk so that an "
                       "interrupted run resumes; print and write the envelopes.")
    c.add_argument("file", nargs="?", type=Path, default=None,
                   help="campaign TOML (default: the embedded default campaign)")
    c.add_argument("--vehicle", type=Path, default=None,
                   help="vehicle TOML file or example name, replacing the one the "
                   "campaign names")
    c.add_argument("--out", type=Path, default=Path("missile-dynamics-out/campaign"),
                   help="output directory (default ./missile-dynamics-out/campaign)")
    c.add_argument("--store", type=Path, default=None,
                   help="results store directory (default OUT/store)")
    c.add_argument("--workers", type=int, default=1, help="local processes (default 1)")
    c.add_argument("--scheduler", default=None,
                   help="Dask scheduler address, e.g. tcp://host:8786 (needs the "
                        "[distributed] extra)")
    c.add_argument("--worker-wait", type=float, default=60.0, metavar="S",
                   help="on Dask, seconds the cluster may have no worker (or the scheduler "
                   "take to answer) before the run stops naming the cases not done "
                   "(default 60)")
    c.add_argument("--retry-failed", action="store_true",
                   help="recompute cases whose stored result is an error")
    c.add_argument("--json", action="store_true",
                   help="print the cases and envelopes as JSON on stdout instead of text")
    c.set_defaults(run=_campaign)

    ck = sub.add_parser("check", help="validate a vehicle file and print its summary",
                        description="Read a vehicle file strictly and print its units, mass "
                        "properties per stage and per body, and what each analysis will "
                        "use; exit 2 with a one-line error if the file is not valid.")
    ck.add_argument("--vehicle", type=Path, default=None, help=VEHICLE_HELP)
    ck.add_argument("--json", action="store_true", help="print the summary as JSON")
    ck.set_defaults(run=_check)

    ex = sub.add_parser("examples", help="list the example vehicles shipped with the "
                        "package", description="List the example vehicles (name, class, "
                        "file); pass a name to --vehicle of any command.")
    ex.add_argument("--json", action="store_true", help="print the list as JSON")
    ex.set_defaults(run=_examples)
    return p


def _first_line(cls: type[Options]) -> str:
    """The first sentence of an options class's docstring, after its ``name:``."""
    text = _plain(cls.__doc__ or "").split(": ", 1)[-1]
    return re.split(r"\.\s+(?=[A-Z])", text, maxsplit=1)[0].rstrip(".")


def _plain(doc: str) -> str:
    """A docstring without its reST markup (``code``, :class:`name`)."""
    return re.sub(r":\w+:`~?([^`]+)`", r"\1", " ".join(doc.split()).replace("``", ""))


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--vehicle", type=Path, default=None, help=VEHICLE_HELP)
    p.add_argument("--out", type=Path, default=Path("missile-dynamics-out"),
                   help="directory for CSV, PNG and VTU output (default ./missile-dynamics-out)")
    p.add_argument("--json", action="store_true",
                   help="print the main table as JSON on stdout instead of text")


def _option_flags(p: argparse.ArgumentParser, cls: type[Options], prefix: str = "",
                  main_only: bool = False) -> None:
    """One flag per field of ``cls`` (``--<prefix>-<field>`` with a prefix); the value
    is None unless given, so that the vehicle file's setting stays the default."""
    hints = typing.get_type_hints(cls)
    for f in fields(cls):
        if main_only and not f.metadata.get("main"):
            continue
        flags = (f"--{prefix}-{f.name.replace('_', '-')}",) if prefix else \
            (f.metadata.get("flags") or (f"--{f.name.replace('_', '-')}",))
        hint = hints[f.name]
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        base = hint if typing.get_origin(hint) is Literal or not args else args[0]
        default = None if f.default is MISSING else f.default
        unit = f.metadata.get("unit")
        if unit in ("time", "frequency"):  # the same in every unit system
            help_ = f.metadata.get("help", "") + f" ({SI.label(unit)})"
        else:
            help_ = f.metadata.get("help", "") + (
                f", in the vehicle's {unit.replace('_', ' ')} unit" if unit else "")
        if default is not None:
            help_ += f" (default {default})"
        dest = f"{prefix.replace('-', '_')}__{f.name}" if prefix else f"opt__{f.name}"
        if base is bool:
            p.add_argument(*flags, dest=dest, action=argparse.BooleanOptionalAction,
                           default=None, help=help_)
        elif typing.get_origin(base) is Literal:
            p.add_argument(*flags, dest=dest, choices=typing.get_args(base), default=None,
                           help=help_)
        else:
            p.add_argument(*flags, dest=dest, type=base, default=None, help=help_,
                           metavar=f.name.upper())


def _given(args: argparse.Namespace, prefix: str) -> dict[str, Any]:
    head = f"{prefix}__"
    return {k[len(head):]: v for k, v in vars(args).items()
            if k.startswith(head) and v is not None}


def _emit(output: Output | Any, as_json: bool) -> None:
    if as_json:
        json.dump(output.as_json(), sys.stdout, indent=2, default=_jsonable)
        sys.stdout.write("\n")
    else:
        print(output.text())


def _jsonable(value: Any) -> Any:
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    if isinstance(value, complex):
        return [value.real, value.imag]
    raise TypeError(f"not JSON-able: {type(value).__name__}")


def _analysis(args: argparse.Namespace) -> int:
    a = ANALYSES[args.analysis]
    vehicle = vehicle_from(args.vehicle)
    opts = merged(vehicle.options(a.options), _given(args, "opt"))
    reason = a.applies(vehicle, opts)
    if reason is not None:
        raise InputError(f"{a.name} on {vehicle.name}", "not applicable", reason)
    _, output = a.run(vehicle, opts, args.out, {})
    _emit(output, args.json)
    return 0


def _report(args: argparse.Namespace) -> int:
    vehicle = vehicle_from(args.vehicle)
    names = tuple(s.strip() for s in args.sections.split(",") if s.strip())
    for n in names:
        if n not in REPORT_ANALYSES:
            raise InputError("--sections", n, f"must be among {', '.join(REPORT_ANALYSES)}")
    options = {n: merged(vehicle.options(ANALYSES[n].options), _given(args, n.replace("-", "_")))
               for n in names}
    progress = not args.json and sys.stderr.isatty()
    run = run_report(vehicle, args.out, progress, names, options)
    _emit(run, args.json)
    if not run.ok:
        print("error: failed sections: " + ", ".join(run.failed), file=sys.stderr)
        return 1
    return 0


def _campaign(args: argparse.Namespace) -> int:
    vehicle = None if args.vehicle is None else vehicle_from(args.vehicle)
    campaign = load_campaign(default_campaign_path() if args.file is None else args.file,
                             vehicle)
    out = Path(args.out)
    progress = not args.json and sys.stderr.isatty()
    result = run_campaign(campaign, out / "store" if args.store is None else args.store,
                          args.workers, args.scheduler, progress, args.retry_failed,
                          worker_wait_s=args.worker_wait)
    _emit(campaign_output(result, out), args.json)
    if result.failed:
        print(f"error: {len(result.failed)} of {len(campaign.cases)} cases failed: "
              + ", ".join(result.failed), file=sys.stderr)
        return 1
    if result.pending:
        print(f"error: {len(result.pending)} of {len(campaign.cases)} cases are still being "
              "computed by another run on this store (run again to collect them): "
              + ", ".join(result.pending), file=sys.stderr)
        return 1
    return 0


def _examples(args: argparse.Namespace) -> int:
    rows = [{"name": n, "description": d, "file": str(example_path(n))}
            for n, d in EXAMPLES.items()]
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        for r in rows:
            print(f"{r['name']:<20} {r['description']}\n{'':<20} {r['file']}")
    return 0


def _check(args: argparse.Namespace) -> int:
    _emit(check_output(vehicle_from(args.vehicle)), args.json)
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

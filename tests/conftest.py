"""Shared pytest configuration."""

import os

# The suite's matrices are small: multi-threaded BLAS only adds contention on a shared
# 2-core machine (measured: 6 s vs 43 s for the reference tests under load). Set before
# numpy is first imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")


def without_campaign(text: str) -> str:
    """A vehicle TOML's text without its own campaign (the ``[campaign]`` table and the
    campaign tables after it, which end the default vehicle's file), so that a test can
    append another."""
    cut = text.find("\n[campaign]")
    return text if cut < 0 else text[:cut + 1]


def vehicle_copy(folder, edit=lambda text: text, csv_edit=lambda text: text, name="v.toml"):
    """Copy the default vehicle's TOML and station CSV into ``folder`` with ``edit`` and
    ``csv_edit`` applied to their texts; returns the TOML's path."""
    from pathlib import Path

    from loads.vehicle import default_vehicle_path

    src = default_vehicle_path()
    folder = Path(folder)
    (folder / "default_stations.csv").write_text(csv_edit(
        (src.parent / "default_stations.csv").read_text()))
    path = folder / name
    path.write_text(edit(src.read_text()))
    return path


def vehicle_in_units(toml, folder, system):
    """``toml`` (a vehicle file with a computed or no trajectory) and its station CSV
    rewritten in ``system`` into ``folder``, every number converted by the quantity kind
    :mod:`loads.vehicle.schema` declares for its key or column; returns the new TOML."""
    import json
    import tomllib
    from pathlib import Path

    from loads.units import unit_system
    from loads.vehicle import schema

    toml, folder = Path(toml), Path(folder)
    doc = tomllib.loads(toml.read_text())
    src, dst = unit_system(doc["vehicle"].get("units", "SI")), unit_system(system)

    def scale(kind):
        return src.factor(kind) / dst.factor(kind)

    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)

    def convert(raw, spec):
        subs = {s.name.rsplit(".", 1)[-1]: s for s in spec.subtables}
        out = {}
        for k, v in raw.items():
            if k in subs:
                out[k] = ([convert(x, subs[k]) for x in v] if isinstance(v, list)
                          else convert(v, subs[k]))
                continue
            kind = spec.key(k).unit
            if kind is None or isinstance(v, (str, bool)):
                out[k] = v
            elif isinstance(v, list):
                out[k] = [x * scale(kind) for x in v]
            else:
                out[k] = v * scale(kind)
        return out

    lines = []
    for spec in schema.TABLES:
        for item in (doc.get(spec.name, []) if spec.array else
                     [doc[spec.name]] if spec.name in doc else []):
            t = convert(item, spec)
            if spec.name == "vehicle":
                t["units"] = system
            lines.append(spec.header)
            lines += [f"{k} = {value(v)}" for k, v in t.items()
                      if not isinstance(v, (dict, list)) or
                      (isinstance(v, list) and not (v and isinstance(v[0], dict)))]
            for k, v in t.items():
                for sub in (v if isinstance(v, list) else [v]):
                    if isinstance(sub, dict):
                        lines.append(f"[[{spec.name}.{k}]]" if isinstance(v, list)
                                     else f"[{spec.name}.{k}]")
                        lines += [f"{a} = {value(b)}" for a, b in sub.items()]
    out = folder / toml.name
    out.write_text("\n".join(lines) + "\n")
    kinds = {c: k for c, k, _ in schema.CSV_COLUMNS}
    csv = toml.parent / doc["vehicle"]["stations"]
    rows = [ln for ln in csv.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    head = rows[0].split(",")
    body = [",".join(repr(float(c) * scale(kinds[h])) if kinds.get(h) and c.strip() else c
                     for h, c in zip(head, r.split(",", len(head) - 1))) for r in rows[1:]]
    (folder / csv.name).write_text("\n".join([rows[0], *body]) + "\n")
    return out


PACKAGES = ("fem", "beams", "spring_mass", "loads")


def package_modules(packages=PACKAGES) -> list[str]:
    """The names of every module of the packages, for the tests that sweep the API."""
    import importlib
    import pkgutil

    names = []
    for pkg in packages:
        mod = importlib.import_module(pkg)
        names += [pkg] + [m.name for m in pkgutil.walk_packages(mod.__path__, pkg + ".")]
    return names


def public_classes(packages=PACKAGES) -> list:
    """Every public class defined in the packages' modules (not those they import), for
    the tests that sweep the API (type hints, frames, reprs and equality)."""
    import importlib
    import inspect

    return [obj for name in package_modules(packages)
            for attr, obj in vars(importlib.import_module(name)).items()
            if inspect.isclass(obj) and obj.__module__ == name and attr[0] != "_"]

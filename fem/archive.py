"""Save and load results: one ``.npz`` file of arrays plus a JSON description, no pickle.

:func:`save` writes any result of the packages (a frozen dataclass of arrays, tuples,
dicts, nested dataclasses) to one file written by :func:`numpy.savez_compressed`; every
array sits under a path-like key (``modes/deflection``), and the member ``__archive__``
holds, as UTF-8 bytes in a uint8 array, a JSON document of the object tree: each
dataclass's class (``"beams.modes:Modes"``) and fields, each scalar, string, tuple,
list and dict, and where each array is. The document also carries the format, the
package version and the unit system of the result (:func:`archive_info` reads them
without rebuilding anything). :func:`load` rebuilds the object.

Why not pickle: a pickle runs whatever code its file names, ties the file to the
private layout of every class it holds, and cannot be read without the package. Here
the arrays are plain ``.npy`` members (``numpy.load(path)["modes/deflection"]`` reads
one in any Python with numpy), the JSON is readable, and :func:`load` imports and
rebuilds only dataclasses of the packages ``fem``, ``beams``, ``spring_mass`` and
``loads`` (plus paths, numpy arrays and scalars and scipy's CSR/CSC matrices, which the
document names by a tag, not a class): a file naming any other class (``os:system``) is
refused with an :class:`~fem.errors.InputError` naming where, before it is imported.
``allow_pickle=False`` holds for every member.

What is kept, exactly
---------------------
* ``None``, bools, ints, strings; floats as JSON numbers (Python writes the shortest
  repr that reads back to the same double), NaN and infinities by their 64 bits;
  complex numbers, bytes;
* tuples and lists (told apart), sets; dicts whose keys are strings or tuples of
  scalars (``LaunchStudy.responses`` is keyed by ``(start, zeta)``);
* numpy arrays with their dtype, shape and memory order (``.npy``), and whether they
  were writeable: results make theirs read-only (:func:`fem.compare.read_only`) and get
  them back read-only; object arrays of strings (as unicode arrays, back as object);
  numpy scalars with their dtype;
* scipy CSR/CSC sparse arrays and matrices (data, indices, indptr, shape; the class);
* :mod:`pathlib` paths;
* dataclasses, by class and field, ``init=False`` fields included, and attributes a
  ``__post_init__`` caches beside the fields; a named tuple by class and items;
* sharing: an object reached twice (the same ``Modes`` in a study and in its modal
  system) is written once and comes back as one object.

Dataclasses are rebuilt with ``object.__new__`` and their saved fields set, *without*
``__init__`` or ``__post_init__``: what was saved comes back exactly (a validation
rerun could fail on a result the package computed, or recompute and round a field),
and loading costs no computation. A field the class has but the archive lacks (a file
of an older version) takes the field's default; a field it lacks is an error. Caches
(fields whose names start with ``_memo``: :class:`beams.StickModel` and
:class:`loads.vehicle.Vehicle` keep solutions there) are saved empty.

What is refused, on save and before anything is written, with an
:class:`~fem.errors.InputError` naming the field path (``result.model.plant``) and the
type: code (functions, methods), objects of other libraries (a python-control
``StateSpace``: save its ``A, B, C, D`` instead), dataclasses of other packages (load
would refuse them), dicts with other keys, object arrays of anything but strings.

Units: none converted; the archive records the name of the result's
:class:`loads.units.UnitSystem` (its ``units`` attribute, else the one system found in
its fields), recognised by class name so that ``fem`` imports nothing from ``loads``.

Example
-------
>>> import tempfile, pathlib
>>> from fem import DofMap
>>> from fem.archive import archive_info, load, save
>>> dofs = DofMap.from_pairs([(0, "u"), (0, "psi"), (1, "u")])
>>> path = save(dofs, pathlib.Path(tempfile.mkdtemp()) / "dofs.npz")
>>> load(path) == dofs, archive_info(path).arrays
(True, ('node',))
"""

from __future__ import annotations

import json
import os
import pathlib
import re
import struct
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import MISSING as NO_DEFAULT
from dataclasses import dataclass, field, fields, is_dataclass
from importlib import import_module
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import numpy as np
from scipy import sparse

from fem.errors import MISSING, InputError

#: The archive's format name and version (raised when the document's layout changes).
FORMAT = "missile-dynamics-archive"
FORMAT_VERSION = 1
#: The npz member holding the JSON document.
DOCUMENT = "__archive__"
#: Packages whose dataclasses :func:`load` may import and rebuild.
PACKAGES = ("fem", "beams", "spring_mass", "loads")
#: The distribution whose version the archive records (as :mod:`loads.version`).
DISTRIBUTION = "missile-dynamics"
#: The unit system's class, named rather than imported (``fem`` never imports ``loads``).
UNIT_SYSTEM = "loads.units:UnitSystem"

# Array keys savez_compressed cannot take (its own parameters: an array passed as
# allow_pickle would silently vanish) or that hold the document.
_RESERVED = frozenset({DOCUMENT, "file", "allow_pickle"})
# Characters a zip member name cannot hold as written: "/" splits the path, and the name
# is cut at a NUL (two keys would become one member)
_UNSAFE = re.compile(r"[/\x00-\x1f\x7f]")
_PATHS = {c.__name__: c for c in (pathlib.PurePath, pathlib.PurePosixPath,
                                  pathlib.PureWindowsPath, pathlib.Path,
                                  pathlib.PosixPath, pathlib.WindowsPath)}
_SPARSE = {c.__name__: c for c in (sparse.csr_array, sparse.csr_matrix,
                                   sparse.csc_array, sparse.csc_matrix)}
_NAME = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*\Z")
# numpy scalar kinds whose .item() is a Python value that reads back exactly
_SCALAR_KINDS = "biufc"


@dataclass(frozen=True)
class ArchiveInfo:
    """What an archive holds, read without rebuilding it (:func:`archive_info`).

    Attributes
    ----------
    format_version : the layout of the document (:data:`FORMAT_VERSION` when written).
    package_version : the version of ``missile-dynamics`` that wrote it ("source" from a
        source tree that is not installed).
    units : name of the result's unit system (``"SI"``, ``"US-ft"``, ``"US-in"``), None
        when it holds none or several without one of its own.
    unit_systems : every unit system's name found in it, in the order met.
    root : class of the saved object (``"loads.analyses.modes:ModesResult"``), or its
        kind (``"dict"``, ``"tuple"``...).
    arrays : keys of the arrays, in the order written.
    """

    format_version: int
    package_version: str
    units: str | None
    unit_systems: tuple[str, ...]
    root: str
    arrays: tuple[str, ...]


# --- the public API ------------------------------------------------------------------


def save(result: Any, path: str | os.PathLike[str]) -> pathlib.Path:
    """Write ``result`` to the archive ``path`` (one ``.npz`` file; see the module
    docstring for what is kept).

    The whole object is described first: something that cannot be archived raises
    before the file is touched. The file is written beside its final name and renamed
    over it, so that an interrupted save leaves no half archive.

    Returns
    -------
    pathlib.Path
        ``path`` as written (no suffix is added).

    Raises
    ------
    InputError
        A value that cannot be archived, naming its field path and type.
    """
    path = pathlib.Path(path)
    if path.is_dir():
        raise InputError("path", str(path), "is a folder, not a file name")
    arrays, document = encoded(result)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(document, allow_nan=False, separators=(",", ":"))
    members = {DOCUMENT: np.frombuffer(text.encode("utf-8"), dtype=np.uint8), **arrays}
    # beside the target (os.replace is atomic within a folder); one name per writer
    partial = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.partial")
    try:
        with open(partial, "wb") as out:  # a file object: savez adds no ".npz" to it
            np.savez_compressed(out, allow_pickle=False, **members)
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)
    return path


def load(path: str | os.PathLike[str]) -> Any:
    """The object saved in the archive ``path``, rebuilt as written (dataclasses without
    re-running their checks; read-only arrays read-only again).

    Raises
    ------
    InputError
        Not an archive of this package, a newer format, a class outside
        :data:`PACKAGES` or not in this version of the package (naming where in the
        tree), an array missing or unlike its description.
    """
    with _opened(path) as npz:
        document = _document(npz, path)
        return _Decoder(npz).decode(document["root"], "result")


def archive_info(path: str | os.PathLike[str]) -> ArchiveInfo:
    """The format, package version, unit system, root class and array keys of the
    archive ``path``, from its document alone (nothing imported or rebuilt)."""
    with _opened(path) as npz:
        document = _document(npz, path)
        root = document["root"]
        # a dataclass or named tuple by its class, anything else by its kind
        described = (str(root.get("class", root["$"])) if isinstance(root, dict)
                     else type(root).__name__)
        return ArchiveInfo(
            format_version=int(document["format_version"]),
            package_version=str(document["package_version"]),
            units=document["units"],
            unit_systems=tuple(document["unit_systems"]),
            root=described,
            arrays=tuple(document["arrays"]))


def encoded(result: Any) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """``(arrays, document)``: the arrays by key and the JSON-ready document that
    :func:`save` writes (exposed for tests and for other containers)."""
    enc = _Encoder()
    root = enc.encode(result, "result", "")
    own: Any = getattr(result, "units", None)
    units = (own.name if _class_path(type(own)) == UNIT_SYSTEM
             else enc.units[0] if len(enc.units) == 1 else None)
    document = {"format": FORMAT, "format_version": FORMAT_VERSION,
                "package_version": package_version(), "units": units,
                "unit_systems": enc.units, "arrays": list(enc.arrays), "root": root}
    return enc.arrays, document


def package_version() -> str:
    """The installed ``missile-dynamics`` version ("source" when run from a source
    tree), found as :func:`loads.version.package_version` finds it."""
    try:
        return version(DISTRIBUTION)
    except PackageNotFoundError:
        return "source"


# --- writing -------------------------------------------------------------------------


@dataclass
class _Encoder:
    """The state of one save: arrays collected by key, objects already described (by
    id, kept alive so that no id is reused), unit systems met."""

    arrays: dict[str, np.ndarray] = field(default_factory=dict)
    seen: dict[int, int] = field(default_factory=dict)
    alive: list[Any] = field(default_factory=list)
    units: list[str] = field(default_factory=list)

    def encode(self, value: Any, where: str, key: str) -> Any:
        """The document node of ``value``, found at ``where`` (the readable path for
        messages) with arrays under ``key``."""
        kind = type(value)
        if value is None or kind in (bool, int, str):
            return value
        if kind is float:
            return _float(value)
        if kind is complex:
            return {"$": "complex", "re": _float(value.real), "im": _float(value.imag)}
        if kind is bytes:
            return {"$": "bytes", "hex": value.hex()}
        if isinstance(value, np.generic):
            return self.scalar(value, where, key)
        if _PATHS.get(kind.__name__) is kind:
            return {"$": "path", "class": kind.__name__, "v": str(value)}
        if kind is tuple:
            return {"$": "tuple", "items": self.items(value, where, key)}
        if kind in (set, frozenset):
            return {"$": kind.__name__, "items": [
                self.encode(v, f"{where}{{{v!r}}}", f"{key}/{i}")
                for i, v in enumerate(sorted(value, key=repr))]}  # sorted: same file twice
        if isinstance(value, tuple) and hasattr(kind, "_fields"):
            return {"$": "namedtuple", "class": _allowed_class(kind, where),
                    "items": self.items(value, where, key)}
        if kind is np.ndarray or sparse.issparse(value) or kind in (list, dict) or (
                is_dataclass(value) and not isinstance(value, type)):
            return self.shared(value, where, key)
        raise InputError(where, _class_path(kind), f"cannot be archived: {_why_not(value)}")

    def items(self, values: Any, where: str, key: str) -> list[Any]:
        return [self.encode(v, f"{where}[{i}]", f"{key}/{i}") for i, v in enumerate(values)]

    def shared(self, value: Any, where: str, key: str) -> dict[str, Any]:
        """A mutable or large object: described once, referred to by number after."""
        if id(value) in self.seen:
            return {"$": "ref", "id": self.seen[id(value)]}
        self.seen[id(value)] = n = len(self.seen)
        self.alive.append(value)
        if type(value) is np.ndarray:
            node = self.array(value, where, key)
        elif sparse.issparse(value):
            node = self.sparse(value, where, key)
        elif type(value) is list:
            node = {"$": "list", "items": self.items(value, where, key)}
        elif type(value) is dict:
            node = {"$": "dict", "items": self.dict_items(value, where, key)}
        else:
            node = self.dataclass(value, where, key)
        return {**node, "id": n}

    def array(self, a: np.ndarray, where: str, key: str) -> dict[str, Any]:
        node: dict[str, Any] = {"$": "array", "writeable": bool(a.flags.writeable)}
        stored = a
        if a.dtype.hasobject:
            # strings in an object array (labels built row by row) go in as unicode;
            # anything else would need pickle
            flat = a.ravel().tolist() if a.dtype == object else None
            if flat is None or not all(type(s) is str for s in flat):
                held = (f"object array of {', '.join(sorted({type(s).__name__ for s in flat}))}"
                        if flat is not None else f"structured array {a.dtype}")
                raise InputError(where, held, "cannot be archived: only object arrays of "
                                 "str are")
            if any(s.endswith("\x00") for s in flat):
                raise InputError(where, "object array of str ending in NUL", "cannot be "
                                 "archived: a numpy unicode array drops trailing NULs")
            stored = np.array(flat, dtype=str).reshape(a.shape)
            node["object"] = "str"
        name = self.key(key)
        self.arrays[name] = stored
        return {**node, "key": name, "dtype": stored.dtype.str, "shape": list(stored.shape)}

    def sparse(self, m: Any, where: str, key: str) -> dict[str, Any]:
        name = type(m).__name__
        if name not in _SPARSE or _SPARSE[name] is not type(m):
            raise InputError(where, _class_path(type(m)), "cannot be archived: only CSR "
                             "and CSC sparse arrays and matrices are (convert with .tocsr())")
        return {"$": "sparse", "class": name, "shape": list(m.shape), **{
            part: self.array(getattr(m, part), f"{where}.{part}", f"{key}/{part}")
            for part in ("data", "indices", "indptr")}}

    def dict_items(self, d: dict, where: str, key: str) -> list[list[Any]]:
        out = []
        for i, (k, v) in enumerate(d.items()):
            if not (type(k) is str or (type(k) is tuple and all(_is_scalar(p) for p in k))):
                raise InputError(f"{where} key", k, "cannot be archived: dict keys must be "
                                 f"str or tuples of str and numbers, not {type(k).__name__}")
            segment = k if type(k) is str else ",".join(map(str, k))
            out.append([self.encode(k, f"{where} key", ""),
                        self.encode(v, f"{where}[{k!r}]", f"{key}/{segment or i}")])
        return out

    def dataclass(self, obj: Any, where: str, key: str) -> dict[str, Any]:
        cls = type(obj)
        path = _allowed_class(cls, where)
        if path == UNIT_SYSTEM and obj.name not in self.units:
            self.units.append(obj.name)
        names = [f.name for f in fields(obj)]
        # attributes a __post_init__ caches beside the fields come back as they were
        extra = [n for n in getattr(obj, "__dict__", {}) if n not in names]
        node: dict[str, Any] = {"$": "dataclass", "class": path, "fields": {
            n: self.member(obj, n, where, key) for n in names}}
        if extra:
            node["attrs"] = {n: self.member(obj, n, where, key) for n in extra}
        return node

    def member(self, obj: Any, name: str, where: str, key: str) -> Any:
        if name.startswith("_memo"):
            # a cache: saved empty, refilled on demand after load; a fresh dict through
            # shared() like any other (numbered, kept alive), never one shared by two
            return self.encode({}, f"{where}.{name}", f"{key}/{name}")
        return self.encode(getattr(obj, name), f"{where}.{name}", f"{key}/{name}")

    def scalar(self, value: np.generic, where: str, key: str) -> dict[str, Any]:
        dtype = value.dtype
        if dtype.kind in _SCALAR_KINDS and dtype.itemsize <= (16 if dtype.kind == "c" else 8):
            return {"$": "scalar", "dtype": dtype.str, "v": self.encode(value.item(), where, "")}
        return {"$": "scalar", "array": self.array(np.asarray(value), where, key)}

    def key(self, path: str) -> str:
        """A unique array key from a field path (``modes/deflection``); a key that
        numpy's npz would read under another name (one ending in ``.npy``, whose suffix
        ``numpy.load`` strips) gets a suffix like a taken one."""
        base = "/".join(_UNSAFE.sub("_", s) or "_" for s in path.strip("/").split("/")) or "_"
        name, n = base, 1
        while name in self.arrays or name in _RESERVED or name.endswith(".npy"):
            name, n = f"{base}~{n}", n + 1
        return name


def _float(x: float) -> Any:
    """A float as JSON: the number itself when finite (exact: Python writes the
    shortest repr that reads back to the same double); else its 64 bits, so that NaN's
    sign and payload come back too."""
    if np.isfinite(x):
        return x
    return {"$": "float", "v": repr(x), "bits": struct.pack(">d", x).hex()}


def _is_scalar(v: Any) -> bool:
    return v is None or type(v) in (bool, int, float, str)


def _class_path(cls: type) -> str:
    return f"{cls.__module__}:{cls.__qualname__}"


def _allowed_class(cls: type, where: str) -> str:
    """``module:qualname`` of a class :func:`load` will rebuild, else an error now
    (saving what cannot be read back is no save)."""
    path = _class_path(cls)
    if cls.__module__.split(".")[0] not in PACKAGES or "<" in cls.__qualname__:
        raise InputError(where, path, "cannot be archived: only classes defined at module "
                         f"level in the packages {', '.join(PACKAGES)} are rebuilt")
    if _resolved(cls.__module__, cls.__qualname__) is not cls:
        raise InputError(where, path, "cannot be archived: its name does not import back to "
                         "this class")
    return path


def _why_not(value: Any) -> str:
    module = type(value).__module__.split(".")[0]
    if module == "control":
        return ("a python-control system is rebuilt from its matrices: save its A, B, C, "
                "D (and dt) instead")
    if callable(value):
        return "code (a function, method or class) is not data"
    return ("only numbers, strings, None, tuples, lists, dicts, sets, numpy arrays, "
            "CSR/CSC sparse matrices, paths and dataclasses of the package are")


# --- reading -------------------------------------------------------------------------


@contextmanager
def _opened(path: str | os.PathLike[str]) -> Iterator[Any]:
    """``numpy.load`` of an archive, pickle refused; a missing or unreadable file is an
    InputError naming it, and so is a document that does not parse (a damaged or
    hand-edited file: its KeyError or TypeError would name nothing useful)."""
    try:
        npz = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as err:
        raise InputError("path", str(path), f"cannot be read as an archive ({err})") from None
    if not isinstance(npz, np.lib.npyio.NpzFile):
        raise InputError("path", str(path), "is a .npy array, not an archive")
    with npz:
        try:
            yield npz
        except InputError:
            raise
        except (KeyError, TypeError, ValueError, AttributeError, struct.error) as err:
            raise InputError("path", str(path), f"holds a malformed archive document "
                             f"({type(err).__name__}: {err})") from None


def _document(npz: Any, path: str | os.PathLike[str]) -> dict[str, Any]:
    if DOCUMENT not in npz.files:
        raise InputError("path", str(path), f"is an npz file without '{DOCUMENT}': not an "
                         "archive of fem.archive.save")
    document = json.loads(npz[DOCUMENT].tobytes().decode("utf-8"))
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise InputError("path", str(path), f"is not a {FORMAT} file")
    if int(document["format_version"]) > FORMAT_VERSION:
        raise InputError("path", str(path), f"archive format {document['format_version']} "
                         f"is newer than this package reads ({FORMAT_VERSION}): update it")
    return document


class _Decoder:
    """The state of one load: the npz, and the shared objects rebuilt so far by number."""

    def __init__(self, npz: Any) -> None:
        self.npz = npz
        self.objects: dict[int, Any] = {}

    def decode(self, node: Any, where: str) -> Any:
        if node is None or type(node) in (bool, int, float, str):
            return node
        if not isinstance(node, dict) or "$" not in node:
            raise InputError(where, node, "is not an archive node")
        tag = node["$"]
        if tag == "float":
            return struct.unpack(">d", bytes.fromhex(node["bits"]))[0]
        if tag == "complex":
            return complex(self.decode(node["re"], where), self.decode(node["im"], where))
        if tag == "bytes":
            return bytes.fromhex(node["hex"])
        if tag == "scalar":
            if "array" in node:
                return self.array(node["array"], where)[()]
            return np.dtype(node["dtype"]).type(self.decode(node["v"], where))
        if tag == "path":
            return _path_class(node["class"], where)(node["v"])
        if tag == "tuple":
            return tuple(self.items(node, where))
        if tag in ("set", "frozenset"):
            return (set if tag == "set" else frozenset)(self.items(node, where))
        if tag == "namedtuple":
            cls = _rebuildable(node["class"], where, lambda c: issubclass(c, tuple)
                               and hasattr(c, "_fields"), "a named tuple")
            return cls(*self.items(node, where))
        if tag == "ref":
            if node["id"] not in self.objects:
                raise InputError(where, node["id"], "refers to an object not yet read")
            return self.objects[node["id"]]
        if tag in ("array", "sparse", "list", "dict", "dataclass"):
            return self.shared(node, where)
        raise InputError(where, tag, "unknown archive node")

    def items(self, node: dict[str, Any], where: str) -> list[Any]:
        return [self.decode(v, f"{where}[{i}]") for i, v in enumerate(node["items"])]

    def shared(self, node: dict[str, Any], where: str) -> Any:
        """Rebuild an object described once; containers are registered before their
        contents, so that a reference back to them (a cycle) finds them."""
        tag = node["$"]
        out: Any
        if tag == "array":
            return self.array(node, where)
        if tag == "sparse":
            out = self.sparse(node, where)
        elif tag == "list":
            out = self.register(node, [])
            out.extend(self.items(node, where))
        elif tag == "dict":
            out = self.register(node, {})
            for k, v in node["items"]:
                key = self.decode(k, f"{where} key")
                out[key] = self.decode(v, f"{where}[{key!r}]")
        else:
            return self.dataclass(node, where)
        return self.register(node, out)

    def register(self, node: dict[str, Any], obj: Any) -> Any:
        """``obj`` under the node's number, for the references that follow. save numbers
        every list, dict, array, sparse matrix and dataclass it describes; a node
        without a number (an array inside a sparse matrix or a numpy scalar) is one
        nothing refers to."""
        if "id" in node:
            self.objects[node["id"]] = obj
        return obj

    def array(self, node: dict[str, Any], where: str) -> np.ndarray:
        key = node["key"]
        if key not in self.npz.files:
            raise InputError(where, key, "the archive holds no such array")
        a = self.npz[key]
        if a.dtype.str != node["dtype"] or list(a.shape) != node["shape"]:
            raise InputError(where, f"{a.dtype.str} {a.shape}", f"the array '{key}' is not "
                             f"the {node['dtype']} {tuple(node['shape'])} the archive describes")
        if node.get("object") == "str":
            a = a.astype(object)  # back to Python str items
        if not node["writeable"]:
            a.setflags(write=False)
        return self.register(node, a)

    def sparse(self, node: dict[str, Any], where: str) -> Any:
        if node["class"] not in _SPARSE:
            raise InputError(where, node["class"], f"refused: sparse classes are "
                             f"{', '.join(_SPARSE)}")
        parts = {p: self.array(node[p], f"{where}.{p}") for p in ("data", "indices", "indptr")}
        m = _SPARSE[node["class"]]((parts["data"], parts["indices"], parts["indptr"]),
                                   shape=tuple(node["shape"]))
        # scipy may have copied or narrowed the index arrays: put back those saved
        # (same values, so the format checks it ran still hold)
        for p, a in parts.items():
            setattr(m, p, a)
        return m

    def dataclass(self, node: dict[str, Any], where: str) -> Any:
        cls = _rebuildable(node["class"], where, lambda c: is_dataclass(c), "a dataclass")
        obj: Any = object.__new__(cls)  # no __init__/__post_init__: the values as saved
        self.register(node, obj)
        declared = {f.name: f for f in fields(cls)}
        saved = node["fields"]
        for name, value in saved.items():
            if name not in declared:
                raise InputError(f"{where}.{name}", MISSING, f"{node['class']} has no such "
                                 "field in this version of the package")
            object.__setattr__(obj, name, self.decode(value, f"{where}.{name}"))
        for name, f in declared.items():
            if name in saved:
                continue
            if f.default is not NO_DEFAULT:
                object.__setattr__(obj, name, f.default)
            elif f.default_factory is not NO_DEFAULT:
                object.__setattr__(obj, name, f.default_factory())
            else:
                raise InputError(f"{where}.{name}", MISSING, "missing from the archive, and "
                                 f"{node['class']} gives it no default")
        for name, value in node.get("attrs", {}).items():
            object.__setattr__(obj, name, self.decode(value, f"{where}.{name}"))
        return obj


def _rebuildable(path: Any, where: str, test: Any, what: str) -> type:
    """The class ``module:qualname`` if it is ``what`` (``test``) in :data:`PACKAGES`;
    the module is imported only once its name passed the check."""
    module, _, qualname = str(path).partition(":")
    if not (_NAME.match(module) and _NAME.match(qualname)
            and module.split(".")[0] in PACKAGES):
        raise InputError(where, path, f"refused: only classes of the packages "
                         f"{', '.join(PACKAGES)} are rebuilt (written 'module:qualname')")
    cls = _resolved(module, qualname)
    if cls is None:
        raise InputError(where, path, "no such class in this version of the package")
    # the class itself, not one reached through a module's imports or a class's
    # attributes ("loads.x:np.SomeClass", "...:Modes.__init__.__globals__")
    if not (isinstance(cls, type) and _class_path(cls) == path and test(cls)):
        raise InputError(where, path, f"refused: not {what} defined in the package")
    return cls


def _resolved(module: str, qualname: str) -> Any:
    try:
        obj: Any = import_module(module)
    except ImportError:
        return None
    for part in qualname.split("."):
        obj = getattr(obj, part, None)
    return obj


def _path_class(name: str, where: str) -> type:
    if name not in _PATHS:
        raise InputError(where, name, f"refused: paths are {', '.join(_PATHS)}")
    if name in ("Path", "PosixPath", "WindowsPath"):
        return pathlib.Path  # a concrete path of this system (no WindowsPath on Linux)
    return _PATHS[name]

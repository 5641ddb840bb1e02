"""Every public signature of the four packages resolves (issue 16, item 7): a script's
IDE, a dataclass validator or ``typing.get_type_hints`` sees real types, not names that
exist only under ``TYPE_CHECKING``."""

import importlib
import inspect
import typing
from pathlib import Path

import pytest

from tests.conftest import PACKAGES, package_modules


def _public(module_name: str) -> list[tuple[str, object]]:
    """The module's own public functions and classes, and the classes' public methods
    (``__init__`` included: a dataclass's fields)."""
    module = importlib.import_module(module_name)
    out = []
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module_name:
            continue
        if inspect.isfunction(obj):
            out.append((name, obj))
        elif inspect.isclass(obj):
            out.append((name, obj))
            out += [(f"{name}.{m}", f) for m, f in vars(obj).items()
                    if inspect.isfunction(f) and (not m.startswith("_") or m == "__init__")]
    return out


@pytest.mark.parametrize("module_name", package_modules())
def test_public_signatures_resolve(module_name):
    unresolved = []
    for name, obj in _public(module_name):
        try:
            typing.get_type_hints(obj)
        except Exception as err:  # noqa: BLE001 - any failure is the finding
            unresolved.append(f"{name}: {type(err).__name__}: {err}")
    assert not unresolved, unresolved


def test_the_packages_ship_py_typed():
    for pkg in PACKAGES:
        root = Path(importlib.import_module(pkg).__file__).parent
        assert (root / "py.typed").is_file(), pkg

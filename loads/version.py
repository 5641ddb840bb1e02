"""The installed package's version, for reports and campaign store keys."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version


def package_version() -> str:
    """The installed package version ("source" when run from a source tree)."""
    try:
        return version("missile-dynamics")
    except PackageNotFoundError:
        return "source"

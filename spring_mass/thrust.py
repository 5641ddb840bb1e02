"""Thrust histories and release criteria for the thrust build-up transient."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError


@dataclass(frozen=True)
class ThrustCurve:
    """Thrust (N) versus time (s), linear between the table points and constant after
    the last one; zero before the first.

    Piecewise-linear on purpose: the modal solver integrates it exactly and the direct
    integrator steps from breakpoint to breakpoint, so kinks cause no step-size
    artifacts.
    """

    time: np.ndarray
    thrust: np.ndarray

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __post_init__(self) -> None:
        t = np.asarray(self.time, float)
        f = np.asarray(self.thrust, float)
        if t.ndim != 1 or t.shape != f.shape or t.size < 2:
            raise InputError("thrust curve", (t.shape, f.shape),
                             "needs matching 1-D time and thrust tables of length >= 2")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(f))):
            raise InputError("thrust curve", "non-finite entries", "must be finite")
        if np.any(np.diff(t) <= 0):
            i = int(np.flatnonzero(np.diff(t) <= 0)[0])
            raise InputError(f"thrust curve time[{i + 1}]", t[i + 1],
                             f"must increase (previous {t[i]})")
        if t[0] < 0:
            raise InputError("thrust curve time[0]", t[0], "must be >= 0 (engine start)")
        if np.any(f < 0):
            raise InputError("thrust curve thrust", f.min(), "must be >= 0")
        if t[0] > 0 and f[0] != 0:
            raise InputError("thrust curve thrust[0]", f[0],
                             f"must be 0 when the table starts after t = 0 (at {t[0]} s): the "
                             "thrust is zero before the table, and a jump cannot be linear "
                             "between samples; start the table with a zero point")
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "thrust", f)
        read_only(self)  # its arrays as read-only views

    @classmethod
    def raised_cosine(cls, full: float, rise_time: float, delay: float = 0.0,
                      points: int = 65) -> ThrustCurve:
        """Smooth build-up ``T = full (1 - cos(pi s / rise_time)) / 2`` after ``delay``,
        tabulated at ``points`` instants (the chord error of 65 points is
        ``full (pi/64)^2 / 16 ~ 1.5e-4 full``)."""
        for name, v in (("full", full), ("rise_time", rise_time)):
            if not np.isfinite(v) or v <= 0:
                raise InputError(name, v, "must be finite and > 0")
        if not np.isfinite(delay) or delay < 0:
            raise InputError("delay", delay, "must be finite and >= 0")
        s = np.linspace(0.0, rise_time, points)
        thrust = full * 0.5 * (1.0 - np.cos(np.pi * s / rise_time))
        if delay > 0:
            return cls(np.concatenate([[0.0], delay + s]), np.concatenate([[0.0], thrust]))
        return cls(s, thrust)

    @property
    def full(self) -> float:
        return float(self.thrust[-1])

    def __call__(self, t: np.ndarray | float) -> np.ndarray:
        return np.interp(t, self.time, self.thrust, left=0.0, right=self.thrust[-1])

    def time_at(self, level: float) -> float:
        """First time the thrust reaches ``level`` (exact on the linear pieces)."""
        if level <= self.thrust[0]:
            return float(self.time[0])
        above = np.flatnonzero(self.thrust >= level)
        if above.size == 0:
            raise InputError("release thrust", level,
                             f"is never reached (the curve tops out at {self.thrust.max():.6g} N)")
        j = int(above[0])
        t0, t1, f0, f1 = self.time[j - 1], self.time[j], self.thrust[j - 1], self.thrust[j]
        return float(t0 + (level - f0) / (f1 - f0) * (t1 - t0))


@dataclass(frozen=True)
class Release:
    """When the hold-down lets go: at a thrust level (N) or at a time (s), whichever is
    given (exactly one)."""

    thrust: float | None = None
    time: float | None = None

    def __post_init__(self) -> None:
        if (self.thrust is None) == (self.time is None):
            raise InputError("release", (self.thrust, self.time),
                             "give exactly one of thrust= or time=")
        v = float(self.thrust if self.thrust is not None else self.time)  # type: ignore[arg-type]
        if not np.isfinite(v) or v < 0:
            raise InputError("release", v, "must be finite and >= 0")

    def instant(self, curve: ThrustCurve) -> float:
        if self.time is not None:
            return float(self.time)
        assert self.thrust is not None  # one of the two is set (checked on construction)
        return curve.time_at(float(self.thrust))

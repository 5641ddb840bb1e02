r"""Statistical design loads over dispersed cases: one-sided tolerance limits.

A design load signed off from a Monte-Carlo campaign is an upper tolerance limit: a value
that at least a fraction ``p`` of the population of loads stays below, with confidence
``c`` (P99.87/50, the "3-sigma" load at 50 % confidence, and P99/90 are the usual ones).

* **Normal** (the loads are taken as normally distributed): the limit is ``mean + k s``
  with the one-sided factor

  .. math:: k = \frac{t'_{c}(n - 1,\ z_p \sqrt n)}{\sqrt n},

  ``t'_c`` the ``c`` quantile of the noncentral t distribution with ``n - 1`` degrees of
  freedom and noncentrality ``z_p sqrt(n)`` (``z_p`` the standard normal ``p`` quantile);
  exact for normal samples (Owen 1963; NIST/SEMATECH e-Handbook 7.2.6.3). At ``c = 0.5``
  it tends to ``z_p`` as ``n`` grows.
* **Distribution-free**: the ``r``-th largest of ``n`` cases bounds the ``p`` quantile
  with confidence ``c`` when ``P(Binomial(n, p) <= n - r) >= c``; for the largest case
  alone (``r = 1``) that needs ``n >= ln(1 - c) / ln(p)`` cases (230 for P99/90).

Units: those of the loads given.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError
from fem.export import to_frame


@dataclass(frozen=True)
class ToleranceLimit:
    """The limit of ``n`` loads at ``probability`` and ``confidence``: ``normal`` (mean +
    k s), the ``factor`` k, the sample ``mean`` and ``std`` (ddof 1), the ``maximum``, and
    the distribution-free ``order_bound`` (the smallest order statistic that bounds the
    quantile, None when ``n`` is too small: ``cases_needed`` says how many it takes)."""

    probability: float
    confidence: float
    n: int
    mean: float
    std: float
    maximum: float
    factor: float
    normal: float
    order_bound: float | None
    cases_needed: int


def _levels(probability: float, confidence: float) -> tuple[float, float]:
    p = checks.finite("probability", probability)
    c = checks.finite("confidence", confidence)
    if not 0.0 < p < 1.0:
        raise InputError("probability", p, "must lie in (0, 1), e.g. 0.9987 or 0.99")
    if not 0.0 < c < 1.0:
        raise InputError("confidence", c, "must lie in (0, 1), e.g. 0.5 or 0.9")
    return p, c


def tolerance_factor(n: int, probability: float, confidence: float) -> float:
    """One-sided normal tolerance factor ``k`` for ``n`` samples (module docstring)."""
    n = checks.integer("n", n, minimum=2)
    p, c = _levels(probability, confidence)
    delta = stats.norm.ppf(p) * np.sqrt(n)
    return float(stats.nct.ppf(c, n - 1, delta) / np.sqrt(n))


def cases_needed(probability: float, confidence: float) -> int:
    """Cases whose largest value bounds the ``probability`` quantile with ``confidence``
    without assuming a distribution: the smallest ``n`` with ``1 - p^n >= c``."""
    p, c = _levels(probability, confidence)
    return int(np.ceil(np.log1p(-c) / np.log(p) - 1e-12))


def order_statistic_rank(n: int, probability: float, confidence: float) -> int | None:
    """The largest ``r`` such that the ``r``-th largest of ``n`` cases bounds the
    ``probability`` quantile with ``confidence`` (None: not even the largest does)."""
    n = checks.integer("n", n, minimum=1)
    p, c = _levels(probability, confidence)
    # the r-th largest exceeds the quantile unless at least n - r + 1 cases fall below it
    r = np.arange(1, n + 1)
    ok = stats.binom.cdf(n - r, n, p) >= c
    return int(r[ok].max()) if ok.any() else None


def tolerance_limit(loads, probability: float = 0.9987, confidence: float = 0.5
                    ) -> ToleranceLimit:
    """Upper tolerance limit of the dispersed ``loads`` (one value per case)."""
    x = checks.finite_array("loads", loads)
    if x.ndim != 1 or x.size < 2:
        raise InputError("loads", x.shape, "needs one value per case, two cases or more")
    p, c = _levels(probability, confidence)
    n = int(x.size)
    k = tolerance_factor(n, p, c)
    mean, std = float(x.mean()), float(x.std(ddof=1))
    r = order_statistic_rank(n, p, c)
    bound = None if r is None else float(np.sort(x)[n - r])
    return ToleranceLimit(p, c, n, mean, std, float(x.max()), k, mean + k * std, bound,
                          cases_needed(p, c))


@dataclass(frozen=True)
class Level:
    """A tolerance level: ``probability`` (of the population below the limit) and
    ``confidence``; ``label`` as loads engineers write it, e.g. ``"P99.87/50"``."""

    probability: float
    confidence: float

    def __post_init__(self) -> None:
        _levels(self.probability, self.confidence)

    @property
    def label(self) -> str:
        return f"P{100 * self.probability:g}/{100 * self.confidence:g}"

    @classmethod
    def parse(cls, text: str, where: str = "level") -> Level:
        """``"P99.87/50"`` (percentages) as a :class:`Level`."""
        t = text.strip() if isinstance(text, str) else ""
        try:
            p, c = t[1:].split("/") if t[:1] in "Pp" and t else ("", "")
            return cls(float(p) / 100, float(c) / 100)
        except (ValueError, InputError):
            raise InputError(where, text, "must read P<percent>/<confidence percent>, "
                             "e.g. \"P99.87/50\" or \"P99/90\"") from None


#: The design levels of launch-vehicle loads: the 3-sigma load at 50 % confidence and
#: P99/90 (NASA-HDBK-7005 and common practice).
DEFAULT_LEVELS = (Level(0.9987, 0.5), Level(0.99, 0.9))


@dataclass(frozen=True)
class StatisticsSpec:
    """The ``[statistics]`` table of a campaign: the tolerance ``levels`` reported."""

    levels: tuple[Level, ...] = DEFAULT_LEVELS

    def __post_init__(self) -> None:
        if not self.levels or not all(isinstance(v, Level) for v in self.levels):
            raise InputError("[statistics] levels", self.levels, "needs one Level or more")


def statistics_from(table, where: str = "[statistics]") -> StatisticsSpec:
    """``[statistics]`` of a campaign file: ``levels = ["P99.87/50", "P99/90"]``."""
    if table is None:
        return StatisticsSpec()
    if not isinstance(table, dict):
        raise InputError(where, table, "must be a table")
    unknown = set(table) - {"levels"}
    if unknown:
        key = sorted(unknown)[0]
        raise InputError(f"{where} {key}", table[key], "unknown key; [statistics] takes levels")
    raw = table.get("levels", [v.label for v in DEFAULT_LEVELS])
    if not isinstance(raw, list) or not raw:
        raise InputError(f"{where} levels", raw, "must be a non-empty list such as "
                         "[\"P99.87/50\", \"P99/90\"]")
    return StatisticsSpec(tuple(Level.parse(v, f"{where} levels[{i}]")
                                for i, v in enumerate(raw)))


@dataclass(frozen=True)
class LimitAt:
    """Tolerance limits of one output along its stations at one level: ``normal``
    (mean + k s) per station, the factor ``k``, the distribution-free ``order_bound``
    per station (None when there are fewer than ``cases_needed`` cases) and its
    ``rank`` (the r-th largest case); ``not_normal``: (n,) whether that order statistic
    lies too high for the fitted normal (:func:`too_high_for_normal`): there the loads
    are skewed and the normal limit is unconservative (None without an order bound)."""

    level: Level
    factor: float
    normal: np.ndarray
    order_bound: np.ndarray | None
    rank: int | None
    cases_needed: int
    not_normal: np.ndarray | None = None

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


@dataclass(frozen=True)
class OutputStatistics:
    """Statistics of one station-wise output over the ``n`` cases of a Monte-Carlo set:
    per station the ``mean``, ``std`` (ddof 1), ``maximum`` and the case giving it
    (``max_case``), and the tolerance ``limits`` at each level; ``cases``: the names of
    the cases, in the order they were drawn."""

    output: str
    kind: str
    stations: np.ndarray
    n: int
    mean: np.ndarray
    std: np.ndarray
    maximum: np.ndarray
    max_case: tuple[str, ...]
    limits: tuple[LimitAt, ...]
    cases: tuple[str, ...] = ()
    unit: str = ""

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def rows(self) -> list[dict]:
        """One row per station: mean, std, max, governing case and every limit."""
        out = []
        for i, x in enumerate(self.stations):
            row = {"station": float(x), "n": self.n, "mean": float(self.mean[i]),
                   "std": float(self.std[i]), "maximum": float(self.maximum[i]),
                   "max_case": self.max_case[i]}
            for lim in self.limits:
                row[f"{lim.level.label} normal"] = float(lim.normal[i])
                row[f"{lim.level.label} order"] = (None if lim.order_bound is None
                                                   else float(lim.order_bound[i]))
            out.append(row)
        return out

    def to_frame(self) -> Any:
        """:meth:`rows` as a ``pandas.DataFrame`` (pandas optional), every value column in
        ``unit``."""
        rows = self.rows()
        plain = ("station", "n", "max_case")
        return to_frame(rows, {k: self.unit for k in rows[0] if k not in plain}
                        if rows else {})


def output_statistics(output: str, kind: str, stations: np.ndarray, values: np.ndarray,
                      cases: tuple[str, ...], levels: tuple[Level, ...] = DEFAULT_LEVELS,
                      unit: str = "") -> OutputStatistics:
    """Statistics of ``values`` (n_cases, n_stations) of the named ``cases``."""
    v = checks.finite_array(f"{output} values", values)
    if v.ndim != 2 or v.shape[0] != len(cases) or v.shape[0] < 2:
        raise InputError(f"{output} values", v.shape, "needs (cases, stations), two cases "
                         "or more, one name per case")
    n = v.shape[0]
    mean, std = v.mean(axis=0), v.std(axis=0, ddof=1)
    ordered = np.sort(v, axis=0)
    limits = []
    for lv in levels:
        k = tolerance_factor(n, lv.probability, lv.confidence)
        r = order_statistic_rank(n, lv.probability, lv.confidence)
        bound, flag = None, None
        if r is not None:
            bound = ordered[n - r]
            flag = too_high_for_normal(bound, mean, std, n, r)
        limits.append(LimitAt(lv, k, mean + k * std, bound, r,
                              cases_needed(lv.probability, lv.confidence), flag))
    i_max = v.argmax(axis=0)
    return OutputStatistics(output, kind, np.asarray(stations, float), n, mean, std,
                            v.max(axis=0), tuple(cases[i] for i in i_max), tuple(limits),
                            tuple(cases), unit)


#: Significance of the normality flag: a normal sample is flagged at a station 1 % of
#: the time (so about one station in a hundred of exactly normal loads).
NOT_NORMAL_ALPHA = 0.01


def too_high_for_normal(value: np.ndarray, mean: np.ndarray, std: np.ndarray, n: int,
                        rank: int) -> np.ndarray:
    """Whether the ``rank``-th largest of ``n`` cases, ``value``, is improbably high for a
    normal population of the sample ``mean`` and ``std``: under the fitted normal
    ``u = Phi((value - mean) / std)`` of that order statistic is Beta(n - r + 1, r)
    distributed, and it is flagged above the Beta's 1 - NOT_NORMAL_ALPHA quantile.
    (Comparing the order bound with the normal limit instead would flag normal loads:
    the largest of 1,000 normal cases lies near 3.2 sigma, above k = 3.01.) Stations
    without scatter are never flagged."""
    v, m, s = (np.asarray(a, float) for a in (value, mean, std))
    live = s > 1e-12 * np.maximum(np.abs(m), np.abs(v)).max(initial=0.0)
    z = np.where(live, (v - m) / np.where(live, s, 1.0), -np.inf)
    u_max = stats.beta.isf(NOT_NORMAL_ALPHA, n - rank + 1, rank)
    return live & (stats.norm.cdf(z) > u_max)


def convergence(values: np.ndarray, level: Level, counts: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """The normal tolerance limit of the first ``n`` cases for growing ``n``, at the
    station where the limit of all cases is largest: ``(counts, limits)``. A Monte-Carlo
    set's cases are a prefix-stable sequence (:mod:`loads.campaign.dispersions`), so
    this is how the limit would have moved had the campaign stopped at ``n`` cases."""
    v = checks.finite_array("values", values)
    n_all = v.shape[0]
    if n_all < 3:
        raise InputError("values", v.shape, "needs three cases or more for a convergence")
    k_all = tolerance_factor(n_all, level.probability, level.confidence)
    j = int(np.argmax(v.mean(axis=0) + k_all * v.std(axis=0, ddof=1)))
    col = v[:, j]
    if counts is None:
        counts = np.unique(np.geomspace(3, n_all, num=min(40, n_all - 2)).astype(int))
    lim = np.array([col[:m].mean() + tolerance_factor(int(m), level.probability,
                                                      level.confidence)
                    * col[:m].std(ddof=1) for m in counts])
    return np.asarray(counts), lim

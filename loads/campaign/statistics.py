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

import numpy as np
from scipy import stats

from fem import checks
from fem.errors import InputError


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

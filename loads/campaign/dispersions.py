r"""Monte-Carlo dispersions: cases drawn reproducibly from declared distributions.

A ``[[monte_carlo]]`` table of a campaign file names an analysis, a case count, a seed,
the parameters it fixes and those it disperses (inline tables)::

    [[monte_carlo]]
    analysis = "release"
    cases = 1000
    seed = 20261216
    undamped = false
    speed = { distribution = "truncated-normal", mean = 15.0, std = 4.0, low = 0.0 }
    zeta = { distribution = "lognormal", mean = 0.02, std = 0.005 }
    exponent = { distribution = "uniform", low = 0.1, high = 0.2 }
    correlation = [{ pair = ["speed", "exponent"], coefficient = -0.4 }]

Distributions (parameters in the units of the dispersed value):

* ``normal``: ``mean``, ``std``;
* ``truncated-normal``: ``mean``, ``std`` of the parent normal, and ``low`` and/or
  ``high`` (a wind speed that cannot be negative, a damping ratio in [0, 1));
* ``uniform``: ``low``, ``high``;
* ``lognormal``: ``mean`` and ``std`` of the value itself (not of its logarithm:
  ``s^2 = ln(1 + (std/mean)^2)``, ``mu = ln(mean) - s^2 / 2``), for positive quantities
  such as damping ratios and scale factors.

Correlated pairs use a Gaussian copula: every case draws standard normal scores ``z``
with the declared correlation matrix (Cholesky factor), and each parameter is its
distribution's quantile of ``Phi(z)``. The coefficient is the Pearson correlation of the
normal scores, equal to the parameters' own correlation for normal pairs (for others
their rank correlation is ``(6 / pi) asin(rho / 2)``).

Reproducibility: the scores of all cases are drawn in this process from
``numpy.random.default_rng(seed)`` before anything runs, row by row, so the same seed
gives the same cases on any number of workers, and a campaign of ``n`` cases holds the
first ``n`` cases of a larger one with the same seed (growing a campaign reuses the
stored cases).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from fem import checks
from fem.errors import MISSING, InputError

DISTRIBUTIONS = ("normal", "truncated-normal", "uniform", "lognormal")
_NEEDS = {"normal": ("mean", "std"), "truncated-normal": ("mean", "std"),
          "uniform": ("low", "high"), "lognormal": ("mean", "std")}
_ALLOWED = {"normal": {"mean", "std"}, "truncated-normal": {"mean", "std", "low", "high"},
            "uniform": {"low", "high"}, "lognormal": {"mean", "std"}}


@dataclass(frozen=True)
class Dispersion:
    """One dispersed parameter and its distribution (module docstring)."""

    parameter: str
    distribution: str
    mean: float | None = None
    std: float | None = None
    low: float | None = None
    high: float | None = None

    def __post_init__(self) -> None:
        where = f"dispersion of {self.parameter}"
        checks.choice(f"{where} distribution", self.distribution, DISTRIBUTIONS)
        given = {k for k in ("mean", "std", "low", "high") if getattr(self, k) is not None}
        for k in _NEEDS[self.distribution]:
            if k not in given:
                raise InputError(f"{where} {k}", MISSING,
                                 f"is required for a {self.distribution} distribution")
        for k in sorted(given - _ALLOWED[self.distribution]):
            raise InputError(f"{where} {k}", getattr(self, k), f"is not a parameter of a "
                             f"{self.distribution} distribution (it takes "
                             + ", ".join(sorted(_ALLOWED[self.distribution])) + ")")
        for k in given:
            object.__setattr__(self, k, checks.finite(f"{where} {k}", getattr(self, k)))
        if self.std is not None:
            checks.positive(f"{where} std", self.std)
        if self.distribution == "lognormal":
            checks.positive(f"{where} mean", self.mean)
        if self.distribution == "truncated-normal" and not given & {"low", "high"}:
            raise InputError(f"{where} low", MISSING, "a truncated normal needs low and/or "
                             "high (else write distribution = \"normal\")")
        if self.low is not None and self.high is not None and not self.high > self.low:
            raise InputError(f"{where} high", self.high, f"must exceed low = {self.low:g}")
        if self.distribution == "truncated-normal":
            a, b = self._bounds()
            if stats.norm.cdf(b) - stats.norm.cdf(a) < 1e-12:
                raise InputError(f"{where} low", self.low, "the truncation keeps no "
                                 "probability of the normal (mean and std lie far outside)")

    def _bounds(self) -> tuple[float, float]:
        assert self.mean is not None and self.std is not None
        a = -np.inf if self.low is None else (self.low - self.mean) / self.std
        b = np.inf if self.high is None else (self.high - self.mean) / self.std
        return a, b

    def values(self, z: np.ndarray) -> np.ndarray:
        """The parameter for standard normal scores ``z`` (the copula's marginal)."""
        z = np.asarray(z, float)
        if self.distribution == "normal":
            assert self.mean is not None and self.std is not None
            return self.mean + self.std * z
        if self.distribution == "lognormal":
            assert self.mean is not None and self.std is not None
            s2 = math.log1p((self.std / self.mean) ** 2)
            return np.exp(math.log(self.mean) - s2 / 2 + math.sqrt(s2) * z)
        # the upper tail through the survival function: Phi(z) rounds to 1 beyond z ~ 8
        u, upper = stats.norm.cdf(z), stats.norm.sf(z)
        if self.distribution == "uniform":
            assert self.low is not None and self.high is not None
            return np.where(z < 0, self.low + (self.high - self.low) * u,
                            self.high - (self.high - self.low) * upper)
        a, b = self._bounds()
        assert self.mean is not None and self.std is not None
        dist = stats.truncnorm(a, b, loc=self.mean, scale=self.std)
        return np.where(z < 0, dist.ppf(u), dist.isf(upper))

    def distribution_object(self) -> Any:
        """The scipy.stats frozen distribution of the parameter (for checks and plots)."""
        assert self.distribution in DISTRIBUTIONS
        if self.distribution == "normal":
            return stats.norm(self.mean, self.std)
        if self.distribution == "uniform":
            assert self.low is not None and self.high is not None
            return stats.uniform(self.low, self.high - self.low)
        if self.distribution == "lognormal":
            assert self.mean is not None and self.std is not None
            s2 = math.log1p((self.std / self.mean) ** 2)
            return stats.lognorm(math.sqrt(s2), scale=self.mean * math.exp(-s2 / 2))
        a, b = self._bounds()
        return stats.truncnorm(a, b, loc=self.mean, scale=self.std)


@dataclass(frozen=True)
class Correlation:
    """Correlation coefficient of the normal scores of two dispersed parameters."""

    first: str
    second: str
    coefficient: float

    def __post_init__(self) -> None:
        where = f"correlation of {self.first} and {self.second}"
        r = checks.finite(f"{where} coefficient", self.coefficient)
        if not -1.0 < r < 1.0:
            raise InputError(f"{where} coefficient", r, "must lie in (-1, 1)")
        if self.first == self.second:
            raise InputError(f"{where} pair", [self.first, self.second],
                             "must name two different parameters")


@dataclass(frozen=True)
class MonteCarlo:
    """``cases`` draws of the ``dispersions`` (the other ``fixed`` parameters as given)."""

    analysis: str
    cases: int
    seed: int
    dispersions: tuple[Dispersion, ...]
    correlations: tuple[Correlation, ...] = ()
    fixed: tuple[tuple[str, Any], ...] = ()
    name: str = ""

    def __post_init__(self) -> None:
        checks.integer("monte_carlo cases", self.cases, minimum=1)
        checks.integer("monte_carlo seed", self.seed, minimum=0)
        if not self.dispersions:
            raise InputError("monte_carlo", self.analysis, "disperses no parameter (give "
                             "one as an inline table, e.g. speed = { distribution = "
                             "\"normal\", mean = 15.0, std = 3.0 })")
        names = [d.parameter for d in self.dispersions]
        fixed = {k for k, _ in self.fixed}
        for n in names:
            if n in fixed:
                raise InputError(f"monte_carlo {n}", n, "is both fixed and dispersed")
        seen: set[frozenset[str]] = set()
        for c in self.correlations:
            for p in (c.first, c.second):
                if p not in names:
                    raise InputError("monte_carlo correlation pair", [c.first, c.second],
                                     f"'{p}' is not a dispersed parameter (dispersed: "
                                     + ", ".join(names) + ")")
            pair = frozenset((c.first, c.second))
            if pair in seen:
                raise InputError("monte_carlo correlation pair", [c.first, c.second],
                                 "is given twice")
            seen.add(pair)
        self.cholesky()  # a correlation matrix that is not positive definite is an error

    @property
    def parameters(self) -> tuple[str, ...]:
        return tuple(d.parameter for d in self.dispersions)

    def correlation_matrix(self) -> np.ndarray:
        names = self.parameters
        c = np.eye(len(names))
        for r in self.correlations:
            i, j = names.index(r.first), names.index(r.second)
            c[i, j] = c[j, i] = r.coefficient
        return c

    def cholesky(self) -> np.ndarray:
        c = self.correlation_matrix()
        try:
            return np.linalg.cholesky(c)
        except np.linalg.LinAlgError:
            raise InputError("monte_carlo correlation", [vars(r) for r in self.correlations],
                             "these coefficients together are not a valid correlation "
                             "matrix (not positive definite)") from None

    def scores(self) -> np.ndarray:
        """(cases, parameters) correlated standard normal scores: row i depends only on
        the seed and i (drawn in order, so a smaller count is a prefix)."""
        rng = np.random.default_rng(self.seed)
        z = rng.standard_normal((self.cases, len(self.dispersions)))
        return z @ self.cholesky().T

    def samples(self) -> np.ndarray:
        """(cases, parameters) values of the dispersed parameters."""
        z = self.scores()
        return np.column_stack([d.values(z[:, k]) for k, d in enumerate(self.dispersions)])

    def case_parameters(self) -> list[dict[str, Any]]:
        """Each case's parameters: the fixed ones and its draw (plain floats, exact in
        JSON, so that the store recognises a case drawn again)."""
        fixed = dict(self.fixed)
        return [fixed | {p: float(v) for p, v in zip(self.parameters, row)}
                for row in self.samples()]

    def case_name(self, index: int, params: Mapping[str, Any], set_number: int | None = None
                  ) -> str:
        """The name of case ``index`` (1-based): ``name`` formatted with ``index`` and
        the parameters, default ``"<analysis> MC <index>"`` zero-padded (``"<analysis>
        MC<set_number> <index>"`` when the campaign has several sets)."""
        width = len(str(self.cases))
        if not self.name:
            tag = "MC" if set_number is None else f"MC{set_number}"
            return f"{self.analysis} {tag} {index:0{width}d}"
        try:
            return self.name.format(index=index, **params)
        except KeyError as err:
            raise InputError("monte_carlo name", self.name,
                             f"names an unknown parameter {err}") from None
        except (ValueError, IndexError) as err:
            raise InputError("monte_carlo name", self.name,
                             f"is not a valid format string: {err}") from None


RESERVED = ("analysis", "cases", "seed", "name", "correlation")


def monte_carlo_from(table: Mapping[str, Any], where: str) -> MonteCarlo:
    """A :class:`MonteCarlo` from one ``[[monte_carlo]]`` table (errors name ``where``)."""
    t = dict(table)
    for key in ("analysis", "cases", "seed"):
        if key not in t:
            raise InputError(f"{where} {key}", MISSING, "is required")
    dispersions, fixed = [], []
    for k, v in t.items():
        if k in RESERVED:
            continue
        if isinstance(v, Mapping):
            spec = dict(v)
            if "distribution" not in spec:
                if spec and all(isinstance(x, Mapping) for x in spec.values()):
                    inner = next(iter(spec))
                    raise InputError(f"{where} {k}", spec, f"looks like an unquoted dotted "
                                     f"key: write \"{k}.{inner}\" = {{ distribution = ... }}")
                raise InputError(f"{where} {k}", spec, "a dispersed parameter needs a "
                                 "distribution: " + ", ".join(DISTRIBUTIONS))
            unknown = set(spec) - {"distribution", "mean", "std", "low", "high"}
            if unknown:
                u = sorted(unknown)[0]
                raise InputError(f"{where} {k} {u}", spec[u], "unknown; a dispersion takes "
                                 "distribution, mean, std, low, high")
            try:
                dispersions.append(Dispersion(k, **spec))
            except InputError as err:
                raise InputError(f"{where} {err.field}", err.value, err.expected) from None
        else:
            fixed.append((k, v))
    corr = []
    raw = t.get("correlation", [])
    if not isinstance(raw, list):
        raise InputError(f"{where} correlation", raw, "must be a list of "
                         "{ pair = [a, b], coefficient = r }")
    for i, c in enumerate(raw):
        if not (isinstance(c, Mapping) and set(c) == {"pair", "coefficient"}
                and isinstance(c["pair"], list) and len(c["pair"]) == 2):
            raise InputError(f"{where} correlation[{i}]", c,
                             "must be { pair = [a, b], coefficient = r }")
        try:
            corr.append(Correlation(str(c["pair"][0]), str(c["pair"][1]), c["coefficient"]))
        except InputError as err:
            raise InputError(f"{where} {err.field}", err.value, err.expected) from None
    try:
        return MonteCarlo(str(t["analysis"]), t["cases"], t["seed"], tuple(dispersions),
                          tuple(corr), tuple(sorted(fixed)), str(t.get("name", "")))
    except InputError as err:
        raise InputError(f"{where} {err.field}", err.value, err.expected) from None

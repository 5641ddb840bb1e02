"""Statistical design loads: one-sided tolerance limits against published factors, an
independent Monte-Carlo coverage check and the binomial order-statistic bound."""

import numpy as np
import pytest

from fem.errors import InputError
from loads.campaign.statistics import (
    cases_needed,
    order_statistic_rank,
    tolerance_factor,
    tolerance_limit,
)


@pytest.mark.parametrize(("n", "p", "c", "k"), [
    # Natrella, Experimental Statistics (NBS Handbook 91), Table A-7, one-sided factors
    # K printed to 3 decimals: n = 10, 95 % confidence, 90 % and 99 % coverage
    (10, 0.90, 0.95, 2.355),
    (10, 0.99, 0.95, 3.981),
    # n = 20, 95 % confidence, 90 % coverage
    (20, 0.90, 0.95, 1.926),
])
def test_factor_matches_the_published_table(n, p, c, k):
    # the table prints 3 decimals: half a unit of the last one
    assert tolerance_factor(n, p, c) == pytest.approx(k, abs=5e-4)


def test_factor_at_50_percent_confidence_tends_to_the_normal_quantile():
    """P99.87/50: the '3-sigma' load; k -> z_p = 3.0 as n grows (the noncentral t's
    median tends to its noncentrality), from above for small samples."""
    ks = [tolerance_factor(n, 0.99865, 0.5) for n in (10, 100, 10_000)]
    assert ks[0] > ks[1] > ks[2] and ks[2] == pytest.approx(3.0, abs=2e-3)


def test_normal_limit_covers_its_probability_at_its_confidence():
    """Independent check by simulation: over 4000 samples of 20 normal loads, the
    fraction of limits above the true P99 quantile is the confidence 0.90 (binomial
    standard error of the fraction 0.0047: 4 sigma allowed)."""
    rng = np.random.default_rng(7)
    true_q = 5.0 + 2.0 * 2.3263478740408408  # N(5, 2) at 0.99
    above = [tolerance_limit(rng.normal(5.0, 2.0, 20), 0.99, 0.90).normal > true_q
             for _ in range(4000)]
    assert np.mean(above) == pytest.approx(0.90, abs=4 * 0.0047)


def test_order_statistic_bound():
    # the largest of n bounds the p quantile with confidence 1 - p^n: P99/90 needs 230
    assert cases_needed(0.99, 0.90) == 230 and 1 - 0.99**229 < 0.90 <= 1 - 0.99**230
    assert order_statistic_rank(229, 0.99, 0.90) is None
    assert order_statistic_rank(230, 0.99, 0.90) == 1
    # 1000 cases: the rank r with P(Binomial(1000, 0.99) <= 1000 - r) >= 0.9, by hand
    from scipy.stats import binom

    r = order_statistic_rank(1000, 0.99, 0.90)
    assert binom.cdf(1000 - r, 1000, 0.99) >= 0.90 > binom.cdf(1000 - r - 1, 1000, 0.99)
    lim = tolerance_limit(np.arange(1000.0), 0.99, 0.90)
    assert lim.order_bound == float(1000 - r) and lim.maximum == 999.0


@pytest.mark.parametrize(("kw", "message"), [
    (dict(loads=[1.0]), "loads = (1,): needs one value per case"),
    (dict(loads=[1.0, np.nan]), "must be finite"),
    (dict(loads=[1.0, 2.0], probability=1.0), "probability = 1.0: must lie in (0, 1)"),
    (dict(loads=[1.0, 2.0], confidence=0.0), "confidence = 0.0: must lie in (0, 1)"),
])
def test_bad_inputs(kw, message):
    with pytest.raises(InputError) as err:
        tolerance_limit(**kw)
    assert message in str(err.value) and "\n" not in str(err.value)

"""The binomial log-likelihood and the smoothed simulated rate."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import binom

from biteband_sim.fitting.likelihood import cell_log_likelihood, predicted_rate


def test_the_predicted_rate_never_reaches_zero_or_one():
    assert predicted_rate(0, 30) == pytest.approx(0.5 / 31)
    assert predicted_rate(30, 30) == pytest.approx(30.5 / 31)
    assert predicted_rate(0, 0) == 0.5


def test_the_log_likelihood_is_the_binomial_log_pmf_at_the_predicted_rate():
    p = predicted_rate(20, 30)
    assert cell_log_likelihood(7, 10, 20, 30) == pytest.approx(binom.logpmf(7, 10, p))
    out = cell_log_likelihood([10, 0], [10, 10], [30, 30], [30, 30])
    assert np.all(np.isfinite(out)) and out[0] > out[1]

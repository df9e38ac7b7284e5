"""The Wilson score interval of a success rate."""

import pytest

from biteband_sim.evaluation.proportions import wilson_interval


def test_the_wilson_interval_brackets_the_rate_and_narrows_with_more_trials():
    lo10, hi10 = wilson_interval(0.5, 10)
    lo100, hi100 = wilson_interval(0.5, 100)
    assert lo10 < lo100 < 0.5 < hi100 < hi10
    assert wilson_interval(1.0, 10)[1] == pytest.approx(1.0)
    # The textbook value: 5 of 10 at z = 1.96 gives 0.2366-0.7634.
    assert wilson_interval(0.5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    assert wilson_interval(0.3, 0) == (0.0, 1.0)

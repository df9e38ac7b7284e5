import numpy as np
import pytest

from biteband_sim.online.stats import bootstrap_mean_ci, compare, permutation_p


def test_bootstrap_interval_brackets_the_mean_and_is_seeded():
    x = np.array([10.0, 12, 11, 15, 9, 13, 12, 14])
    a = bootstrap_mean_ci(x, np.random.default_rng(1), 2000)
    b = bootstrap_mean_ci(x, np.random.default_rng(1), 2000)
    assert a == b
    mean, low, high = a
    assert low < mean < high and mean == pytest.approx(x.mean())
    assert high - low < x.max() - x.min()


def test_bootstrap_per_column_and_single_sample():
    curves = np.array([[0, 1, 1], [1, 1, 2], [0, 0, 1]], float)
    mean, low, high = bootstrap_mean_ci(curves, np.random.default_rng(0), 500)
    assert mean.shape == (3,) and np.all(low <= mean) and np.all(mean <= high)
    m, lo, hi = bootstrap_mean_ci(np.array([3.0]), np.random.default_rng(0), 100)
    assert m == lo == hi == 3.0
    with pytest.raises(ValueError):
        bootstrap_mean_ci(np.array([]), np.random.default_rng(0), 10)


def test_permutation_test_separates_distinct_samples_only():
    rng = np.random.default_rng(0)
    a = np.array([5.0, 6, 5, 7, 6, 5, 6, 7])
    b = a + 6
    assert permutation_p(a, b, rng, 5000) < 0.002
    assert permutation_p(a, a.copy(), rng, 2000) == 1.0


def test_compare_reports_both_tests():
    t = compare("linucb", np.array([3.0, 4, 5, 3]), "greedy", np.array([9.0, 8, 10, 9]),
                np.random.default_rng(0), 3000)
    assert t.mean_difference == pytest.approx(-5.25)
    assert t.permutation_p < 0.05 and t.mann_whitney_p is not None and t.mann_whitney_p < 0.05
    same = compare("a", np.array([1.0, 1]), "b", np.array([1.0, 1]), np.random.default_rng(0), 100)
    assert same.mann_whitney_p is None and same.permutation_p == 1.0

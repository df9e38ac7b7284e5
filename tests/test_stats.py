import numpy as np
import pytest

from biteband_sim.bandit import mean_ci95
from biteband_sim.stats import (bootstrap_mean_ci, fraction_ci, holm, normal_ci95,
                                paired_compare, paired_permutation_p, wilcoxon, with_holm)


def test_t_interval():
    m, lo, hi = mean_ci95(np.array([1.0, 2.0, 3.0]))
    assert m == 2.0
    assert hi - m == pytest.approx(4.302652729911275 * 1.0 / np.sqrt(3))
    assert m - lo == pytest.approx(hi - m)


def test_single_sample_and_bad_input():
    assert mean_ci95(np.array([4.0])) == (4.0, 4.0, 4.0)
    with pytest.raises(ValueError):
        mean_ci95(np.array([]))


def test_the_normal_interval_uses_the_1_96_quantile():
    m, lo, hi = normal_ci95(np.array([0.0, 2.0]))
    assert hi - m == pytest.approx(1.959963984540054 * np.sqrt(2) / np.sqrt(2))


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


def test_a_fraction_has_a_bootstrap_interval_that_is_a_point_when_all_agree():
    assert fraction_ci([True] * 30, np.random.default_rng(0), 1000) == (1.0, 1.0, 1.0)
    frac, low, high = fraction_ci([True] * 27 + [False] * 3, np.random.default_rng(0), 2000)
    assert frac == pytest.approx(0.9) and 0.7 < low < 0.9 < high <= 1.0


def test_the_paired_permutation_test_sees_a_shift_the_unpaired_spread_hides():
    rng = np.random.default_rng(0)
    a = np.array([1.0, 5, 9, 13, 17, 21, 25, 29])  # wide spread across seeds ...
    b = a + 1  # ... but b is one worse on every seed
    assert paired_permutation_p(a, b, rng, 5000) < 0.01  # 2^8 sign flips: exact
    assert paired_permutation_p(a, a.copy(), rng, 100) == 1.0


def test_the_paired_permutation_test_is_seeded():
    a, b = np.arange(20.0), np.arange(20.0) + np.tile([1.0, -0.5], 10)
    first = paired_permutation_p(a, b, np.random.default_rng(3), 999)
    assert first == paired_permutation_p(a, b, np.random.default_rng(3), 999)


def test_wilcoxon_is_undefined_without_two_nonzero_differences():
    assert wilcoxon(np.array([1.0, 2, 3]), np.array([1.0, 2, 3])) == (None, None)
    stat, p = wilcoxon(np.array([3.0, 4, 5, 3]), np.array([9.0, 8, 10, 9]))
    assert stat == 0.0 and p == pytest.approx(0.125)  # exact: 2 / 2^4


def test_holm_multiplies_the_ranked_p_values_and_keeps_them_monotone():
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert holm([0.5, None, 0.6]) == [pytest.approx(1.0), None, pytest.approx(1.0)]
    assert holm([]) == []


def test_paired_compare_pairs_by_seed_and_leaves_out_unshared_seeds():
    a = {0: 3.0, 1: 4.0, 2: 5.0, 3: 3.0, 7: 100.0}
    b = {0: 9.0, 1: 8.0, 2: 10.0, 3: 9.0}
    t = paired_compare("linucb", a, "greedy", b, np.random.default_rng(0), 3000)
    assert t.seeds == (0, 1, 2, 3) and t.n_pairs == 4
    assert t.mean_difference == pytest.approx(-5.25)
    assert t.permutation_p == pytest.approx(0.125)  # exact: the two all-same-sign flips of 16
    assert paired_compare("a", {0: 1.0}, "b", {1: 1.0}, np.random.default_rng(0), 10) is None


def test_holm_is_applied_across_the_family_of_pairs():
    rng = np.random.default_rng(0)
    x = {s: float(s) for s in range(10)}
    worse = {s: float(s) + 1 for s in range(10)}
    tests = with_holm([paired_compare("a", x, "b", worse, rng, 2000),
                       paired_compare("a", x, "c", dict(x), rng, 2000)])
    assert tests[0].permutation_p_holm == pytest.approx(2 * tests[0].permutation_p)
    assert tests[1].permutation_p_holm == 1.0 and tests[1].wilcoxon_p_holm is None
    assert tests[0].to_dict()["seeds"] == list(range(10))


def test_a_single_pair_has_the_exact_sign_flip_p_value_one():
    from biteband_sim.stats import paired_permutation_p

    assert paired_permutation_p(np.array([3.0]), np.array([1.0]), np.random.default_rng(0), 100) == 1.0

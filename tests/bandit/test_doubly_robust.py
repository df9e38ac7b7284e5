import numpy as np
import pytest

from biteband_sim.bandit import (
    LoggedDataset,
    action_means,
    dr_losses,
    herding_imputation,
    herding_losses,
)
from biteband_sim.bandit.errors import DatasetError


def test_dr_is_unbiased_while_herding_is_biased(small_log):
    """Re-log the same items many times: the mean DR vector converges to the item's truth."""
    ds, truth = small_log.dataset, small_log.expected_loss
    rng = np.random.default_rng(0)
    reps = 1500
    dr_sum = np.zeros_like(truth)
    literal_sum = np.zeros_like(truth)
    herd_sum = np.zeros_like(truth)
    for _ in range(reps):
        a = rng.integers(0, 6, ds.n)
        loss = (rng.random(ds.n) < truth[np.arange(ds.n), a]).astype(float)
        log = LoggedDataset(ds.features, ds.food, ds.food_names, a, loss, ds.propensity)
        dr_sum += dr_losses(log)
        literal_sum += dr_losses(log, leave_one_out=False)
        herd_sum += herding_losses(log)
    dr_bias = dr_sum / reps - truth
    herd_bias = herd_sum / reps - truth
    # Monte Carlo std of a DR entry is about sqrt(5 / reps) ~ 0.06; averaged over n items ~0.002.
    assert abs(dr_bias.mean()) < 0.01
    assert np.sqrt(np.mean(dr_bias**2)) < 0.08  # pure sampling noise
    assert np.sqrt(np.mean(herd_bias**2)) > 0.05  # systematic per-item bias
    # The per-item error of herding is explained by the item's deviation from its food mean;
    # DR's is not (correlation with the truth's within-food deviation).
    dev = truth - np.array([truth[ds.food == f].mean(axis=0) for f in ds.food])
    assert np.corrcoef(herd_bias.ravel(), dev.ravel())[0, 1] < -0.9
    assert abs(np.corrcoef(dr_bias.ravel(), dev.ravel())[0, 1]) < 0.1
    # The paper's literal formula reuses the item's own loss in l_hat: a small herding pull
    # (about 1 / cell size, here ~7 items per cell), which leave-one-out removes.
    literal_bias = literal_sum / reps - truth
    assert np.corrcoef(literal_bias.ravel(), dev.ravel())[0, 1] < -0.3


def test_dr_formula_on_a_tiny_log():
    log = LoggedDataset(np.ones((4, 1)), np.array([0, 0, 0, 0]), ("apple",),
                        np.array([0, 0, 1, 1]), np.array([1.0, 0.0, 1.0, 1.0]),
                        np.array([0.5, 0.5, 0.25, 0.25]), n_actions=2)
    np.testing.assert_allclose(herding_imputation(log), [[0.5, 1.0]])
    literal = np.array([[0.5 + 0.5 / 0.5, 1.0], [0.5 - 0.5 / 0.5, 1.0], [0.5, 1.0], [0.5, 1.0]])
    np.testing.assert_allclose(dr_losses(log, leave_one_out=False), literal)
    # leave-one-out: item 0's logged cell mean without itself is 0.0, item 1's is 1.0
    loo = np.array([[0.0 + 1.0 / 0.5, 1.0], [1.0 - 1.0 / 0.5, 1.0], [0.5, 1.0], [0.5, 1.0]])
    np.testing.assert_allclose(dr_losses(log), loo)


def test_an_action_never_logged_is_an_error_unless_a_fallback_is_given():
    # Every try of action 2 was discarded on these foods: nothing to impute from, unless the
    # caller names a fallback (another log's per-action means); logged entries are unchanged.
    log = LoggedDataset(np.ones((4, 1)), np.array([0, 0, 1, 1]), ("carrot", "celery"),
                        np.array([0, 1, 0, 1]), np.array([1.0, 0.0, 1.0, 1.0]),
                        np.full(4, 1.0 / 3.0), n_actions=3)
    with pytest.raises(DatasetError, match=r"actions \[2\] never logged"):
        herding_imputation(log)
    with pytest.raises(DatasetError, match=r"actions \[2\] never logged"):
        herding_imputation(log, fallback=np.array([0.5, 0.5, np.nan]))
    with pytest.raises(DatasetError, match="shape"):
        herding_imputation(log, fallback=np.zeros(2))
    l_hat = herding_imputation(log, fallback=np.array([9.0, 9.0, 0.25]))
    np.testing.assert_allclose(l_hat, [[1.0, 0.0, 0.25], [1.0, 1.0, 0.25]])
    with_fb = dr_losses(log, fallback=np.array([9.0, 9.0, 0.25]))
    np.testing.assert_allclose(with_fb[:, 2], 0.25)
    # The logged actions' entries do not depend on the fallback.
    np.testing.assert_array_equal(with_fb[:, :2],
                                  dr_losses(log, fallback=np.array([0.0, 0.0, 0.75]))[:, :2])


def test_action_means_are_over_all_foods_and_nan_where_never_logged():
    log = LoggedDataset(np.ones((3, 1)), np.array([0, 1, 1]), ("a", "b"), np.array([0, 0, 2]),
                        np.array([1.0, 0.0, 1.0]), np.full(3, 0.5), n_actions=3)
    np.testing.assert_array_equal(action_means(log), [0.5, np.nan, 1.0])

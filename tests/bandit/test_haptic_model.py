"""The haptic model: fitted on logged rows with haptic features, it reads a food's losses."""

from __future__ import annotations

import numpy as np
import pytest

from biteband_sim.bandit import (DatasetError, HapticModelConfig, LoggedDataset,
                                 fit_haptic_model, food_action_losses)
from biteband_sim.bandit.errors import InvalidInput
from biteband_sim.bandit.haptic_model import NO_HAPTIC_MESSAGE
from biteband_sim.errors import ConfigError

K, H = 6, 4
# Two foods: food 0 fails with actions 0-2, food 1 with actions 3-5; they feel different.
LOSSES = np.array([[1, 1, 1, 0, 0, 0], [0, 0, 0, 1, 1, 1]], dtype=np.float64)


def _logged(n: int = 240, haptic: bool = True, seed: int = 0) -> LoggedDataset:
    rng = np.random.default_rng(seed)
    food = rng.integers(0, 2, n)
    action = rng.integers(0, K, n)
    loss = LOSSES[food, action]
    h = np.where(food[:, None] == 0, 2.0, 8.0) + rng.normal(0.0, 0.5, (n, H))
    return LoggedDataset(np.ones((n, 1)), food, ("soft", "hard"), action, loss,
                         np.full(n, 1 / K), haptic=h if haptic else None)


def test_the_model_reads_each_foods_losses_from_how_it_felt():
    model = fit_haptic_model(_logged(), HapticModelConfig(prior_count=0.0))
    soft = model.predict(4, np.full(H, 2.0))
    hard = model.predict(4, np.full(H, 8.0))
    np.testing.assert_allclose(soft, LOSSES[0], atol=0.1)
    np.testing.assert_allclose(hard, LOSSES[1], atol=0.1)
    assert model.n_features == H and model.n_actions == K and model.rows.sum() == 240


def test_predictions_are_losses_in_zero_one():
    model = fit_haptic_model(_logged())
    out = model.predict(0, np.full(H, 100.0))
    assert out.shape == (K,) and (out >= 0).all() and (out <= 1).all()


def test_a_data_set_without_haptic_features_is_refused_in_one_line():
    with pytest.raises(DatasetError, match=NO_HAPTIC_MESSAGE):
        fit_haptic_model(_logged(haptic=False))
    all_nan = _logged()
    nan = LoggedDataset(all_nan.features, all_nan.food, all_nan.food_names, all_nan.action,
                        all_nan.loss, all_nan.propensity, haptic=np.full((240, H), np.nan))
    with pytest.raises(DatasetError, match="re-collect with this code"):
        fit_haptic_model(nan)


def test_rows_with_unknown_haptic_features_are_left_out():
    data = _logged()
    h = np.array(data.haptic)
    h[:40] = np.nan
    model = fit_haptic_model(LoggedDataset(data.features, data.food, data.food_names,
                                           data.action, data.loss, data.propensity, haptic=h))
    assert model.rows.sum() == 200


def test_food_action_losses_shrink_toward_the_action_mean():
    food, action, loss = np.array([0, 0, 1]), np.array([0, 0, 0]), np.array([1.0, 1.0, 0.0])
    table = food_action_losses(food, action, loss, 2, 2, prior_count=1.0)
    assert table[0, 0] == pytest.approx((2 + 2 / 3) / 3)
    assert table[1, 1] == pytest.approx(0.5)  # never tried anywhere: 0.5


def test_full_loss_gives_every_action_of_every_row():
    food = np.array([0, 1])
    full = np.array([[1.0, 0.0], [0.0, 1.0]])
    table = food_action_losses(food, np.array([0, 0]), full[:, 0], 2, 2, 0.0, full)
    np.testing.assert_array_equal(table, full)


def test_bad_inputs_are_refused():
    model = fit_haptic_model(_logged())
    with pytest.raises(InvalidInput, match="haptic"):
        model.predict(0, np.zeros(H + 1))
    with pytest.raises(InvalidInput):
        model.predict(K, np.zeros(H))
    with pytest.raises(ConfigError):
        HapticModelConfig(lam=0.0)


def test_the_fit_is_deterministic():
    a, b = fit_haptic_model(_logged()), fit_haptic_model(_logged())
    assert np.array_equal(a.weights, b.weights)

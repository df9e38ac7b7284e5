from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import torch

from biteband_sim.bandit import LoggedDataset
from biteband_sim.bandit.doubly_robust import dr_losses, herding_imputation
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.features.errors import TrainingDataError
from biteband_sim.features.targets import dr_success_targets, masked_mse, placeholder_log, usable_rows


def _table(n: int = 60, seed: int = 0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    loss = (rng.random(n) < 0.4).astype(float)
    discarded = rng.random(n) < 0.1
    loss[discarded] = np.nan
    return pd.DataFrame({
        "food": rng.choice(["apple", "banana"], size=n), "action_id": rng.integers(0, 6, size=n),
        "propensity": np.full(n, 1 / 6), "loss": loss, "discarded": discarded,
    })


def test_usable_rows_drop_discarded_attempts():
    t = _table()
    keep = usable_rows(t)
    assert np.array_equal(keep, ~t["discarded"].to_numpy())


def test_targets_are_one_minus_the_bandit_dr_losses():
    t = _table()
    t = t[usable_rows(t)]
    log = placeholder_log(t, ("apple", "banana"))
    np.testing.assert_array_equal(dr_success_targets(log), 1.0 - dr_losses(log))


def test_targets_at_the_logged_action_are_importance_corrected():
    t = _table(seed=1)
    t = t[usable_rows(t)]
    train, val = t.iloc[:35], t.iloc[35:]
    train_log, val_log = placeholder_log(train, ("apple", "banana")), placeholder_log(val, ("apple", "banana"))
    s = dr_success_targets(val_log, reference=train_log)
    l_hat = herding_imputation(train_log)[val_log.food]
    rows = np.arange(val_log.n)
    expected = 1.0 - (l_hat[rows, val_log.action] + (val_log.loss - l_hat[rows, val_log.action]) * 6.0)
    np.testing.assert_allclose(s[rows, val_log.action], expected)
    other = np.ones_like(s, dtype=bool)
    other[rows, val_log.action] = False
    np.testing.assert_allclose(s[other], 1.0 - l_hat[other])


def test_placeholder_log_refuses_unknown_food_and_empty_table():
    t = _table()
    t = t[usable_rows(t)]
    with pytest.raises(TrainingDataError, match="not among"):
        placeholder_log(t, ("apple",))
    with pytest.raises(TrainingDataError):
        placeholder_log(t.iloc[:0], ("apple", "banana"))


def test_masked_mse_ignores_masked_and_nan_entries():
    pred = torch.tensor([[0.5, 0.5], [0.0, 1.0]])
    target = torch.tensor([[1.5, float("nan")], [0.0, 100.0]])
    mask = torch.tensor([[True, True], [True, False]])
    assert float(masked_mse(pred, target, mask)) == pytest.approx((1.0 + 0.0) / 2)
    assert float(masked_mse(pred, torch.full_like(pred, float("nan")))) == 0.0


def test_an_action_never_logged_on_the_scored_foods_takes_the_fallback_logs_mean():
    # Excluded-food evaluation: carrot's TA-0 tries were all discarded, so its success there
    # is imputed with the training foods' mean for that action.
    scored = LoggedDataset(np.ones((2, 1)), np.array([0, 0]), ("carrot",), np.array([0, 1]),
                           np.array([1.0, 0.0]), np.full(2, 1.0 / 3.0), n_actions=3)
    train = LoggedDataset(np.ones((3, 1)), np.array([0, 0, 0]), ("apple",), np.array([2, 2, 0]),
                          np.array([1.0, 0.0, 0.0]), np.full(3, 1.0 / 3.0), n_actions=3)
    with pytest.raises(DatasetError, match="never logged"):
        dr_success_targets(scored)
    s = dr_success_targets(scored, fallback_from=train)
    np.testing.assert_allclose(s[:, 2], 0.5)

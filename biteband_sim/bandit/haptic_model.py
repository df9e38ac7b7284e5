"""The haptic model: from an attempt's post hoc haptic features to its food's loss per action.

Gordon, Ghosh, Kumar and Srinivasa, "Leveraging Post Hoc Context for Faster Learning in Bandit
Settings with Applications in Robot-Assisted Feeding" (ICRA 2021): after an attempt with action
``a`` the robot has its F/T trace (``primitives.haptics``: H features), which says something
about how *every* strategy would have fared on that item. Trained on a logged data set, per
logged action ``a``::

    z     = [1, (h - mean) / scale]                        # (H + 1,), h the haptic features
    W_a   = argmin sum_i ||z_i W - y_i||^2 + lam ||W[1:]||^2 over the rows logged with a
    y_i   = the food's loss per action (K,), estimated from the data set   # the target
    predict(a, h) = clip(z W_a, 0, 1)                      # (K,) expected loss of each action

The target of a row is its food's per-action mean loss (from ``full_loss`` where the data set
has it, else from the logged losses), shrunk toward the action's mean over all foods by
``prior_count`` pseudo-rows, so a (food, action) pair seen a few times does not read 0 or 1.
Rows whose haptic features are unknown (NaN: logged before them) are left out. Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biteband_sim.bandit._validate import check_action, check_phi, require_real
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.bandit.logged_bites import LoggedDataset

NO_HAPTIC_MESSAGE = "the data set has no haptic features: re-collect with this code"
# Features whose spread over the training rows is below this are left unscaled (constant).
_MIN_SCALE = 1e-12


@dataclass(frozen=True)
class HapticModelConfig:
    """Hyper-parameters of the haptic model.

    Attributes:
        lam: ridge penalty on the standardized features' weights (> 0; the intercept is free).
        prior_count: pseudo-rows shrinking each (food, action) mean loss toward the action's
            mean over all foods (>= 0).
    """

    lam: float = 1.0
    prior_count: float = 2.0

    def __post_init__(self) -> None:
        require_real(self.lam, "lam", low=0.0, low_open=True)
        require_real(self.prior_count, "prior_count", low=0.0)


@dataclass(frozen=True, eq=False)
class HapticModel:
    """A fitted haptic model (see the module docstring).

    Attributes:
        mean: the training rows' feature means. (H,)
        scale: their standard deviations (1 where constant). (H,)
        weights: per logged action, the map from ``z`` to the K losses. (K, H + 1, K)
        rows: training rows per logged action. (K,)
    """

    mean: np.ndarray  # (H,)
    scale: np.ndarray  # (H,)
    weights: np.ndarray  # (K, H + 1, K)
    rows: np.ndarray  # (K,)

    @property
    def n_features(self) -> int:
        return int(self.mean.shape[0])

    @property
    def n_actions(self) -> int:
        return int(self.weights.shape[0])

    def predict(self, action: int, haptic: np.ndarray) -> np.ndarray:
        """The expected loss of every action on the item, given that ``action`` was tried and
        felt like ``haptic`` (H,); (K,) in [0, 1].

        Raises:
            InvalidInput: an action outside [0, K) or features of another shape, or not finite.
        """
        a = check_action(action, self.n_actions)
        h = check_phi(haptic, self.n_features, "haptic")
        z = np.concatenate(([1.0], (h - self.mean) / self.scale))
        return np.clip(z @ self.weights[a], 0.0, 1.0)


def food_action_losses(food: np.ndarray, action: np.ndarray, loss: np.ndarray, n_foods: int,
                       n_actions: int, prior_count: float,
                       full_loss: np.ndarray | None = None) -> np.ndarray:
    """Each food's loss per action, (n_foods, n_actions): the mean over its rows (every action
    of every row with ``full_loss`` (n, K), else the logged action's loss), shrunk toward the
    action's mean over all rows by ``prior_count`` pseudo-rows."""
    if full_loss is not None:
        total = np.zeros((n_foods, n_actions))
        np.add.at(total, food, full_loss)
        count = np.repeat(np.bincount(food, minlength=n_foods)[:, None], n_actions, axis=1)
        overall = full_loss.mean(axis=0)
    else:
        total = np.zeros((n_foods, n_actions))
        count = np.zeros((n_foods, n_actions))
        np.add.at(total, (food, action), loss)
        np.add.at(count, (food, action), 1.0)
        seen = count.sum(axis=0)
        overall = np.where(seen > 0, total.sum(axis=0) / np.maximum(seen, 1.0), 0.5)
    return (total + prior_count * overall) / np.maximum(count + prior_count, 1e-12)


def _ridge(z: np.ndarray, y: np.ndarray, lam: float) -> np.ndarray:
    """argmin ||z W - y||^2 + lam ||W[1:]||^2: (H + 1, K) for z (m, H + 1), y (m, K)."""
    penalty = lam * np.eye(z.shape[1])
    penalty[0, 0] = 0.0  # the intercept is not shrunk
    return np.linalg.solve(z.T @ z + penalty + 1e-12 * np.eye(z.shape[1]), z.T @ y)


def fit_haptic_model(data: LoggedDataset,
                     config: HapticModelConfig | None = None) -> HapticModel:
    """Fit the haptic model on ``data``'s rows with known haptic features.

    An action never logged with haptic features predicts the training foods' mean loss.

    Raises:
        DatasetError: ``data`` has no haptic features (``NO_HAPTIC_MESSAGE``).
    """
    cfg = config or HapticModelConfig()
    if not data.has_haptic:
        raise DatasetError(f"{data.source}: {NO_HAPTIC_MESSAGE}")
    assert data.haptic is not None
    known = np.isfinite(data.haptic).all(axis=1)
    h = data.haptic[known]
    food, action = data.food[known], data.action[known]
    full = None if data.full_loss is None else data.full_loss[known]
    table = food_action_losses(food, action, data.loss[known], len(data.food_names),
                               data.n_actions, cfg.prior_count, full)
    mean = h.mean(axis=0)
    scale = h.std(axis=0)
    scale = np.where(scale > _MIN_SCALE, scale, 1.0)
    z = np.hstack([np.ones((h.shape[0], 1)), (h - mean) / scale])
    y = table[food]  # (m, K): each row's food's losses
    K, H = data.n_actions, h.shape[1]
    weights = np.zeros((K, H + 1, K))
    rows = np.bincount(action, minlength=K)
    for a in range(K):
        mask = action == a
        if mask.any():
            weights[a] = _ridge(z[mask], y[mask], cfg.lam)
        else:
            weights[a, 0] = y.mean(axis=0)
    return HapticModel(mean, scale, weights, rows.astype(np.int64))


__all__ = ["NO_HAPTIC_MESSAGE", "HapticModel", "HapticModelConfig", "fit_haptic_model",
           "food_action_losses"]

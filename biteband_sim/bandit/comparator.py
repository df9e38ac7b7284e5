"""``pi*``: the paper's comparator, full-feedback ridge regression on the unseen foods.

For each action ``theta*_a = (lam I + X^T X)^{-1} X^T L[:, a]`` fitted on every pool item with
its whole loss vector ``L`` (DR or full binary), and ``pi*(x) = argmin_a theta*_a . x``
(lowest index on exact ties). Its expected loss is the mean of ``L[i, pi*(x_i)]`` over the pool
with a normal 95 % interval (the pool has hundreds of items). It is the best the linear class
does with full feedback, so it is the regret baseline (Sec. III-A).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from biteband_sim._lazy import lazy_import

scipy_linalg = lazy_import("scipy.linalg")

from biteband_sim.bandit._validate import require_real
from biteband_sim.stats import normal_ci95


@dataclass(frozen=True, eq=False)
class PiStar:
    """The fitted comparator.

    Attributes:
        theta: (n_actions, dim) full-feedback estimate.
        actions: (m,) pi*'s action on each pool item.
        losses: (m,) its cost on each pool item.
        mean_loss, ci_low, ci_high: expected loss per attempt and its 95 % interval.
    """

    theta: np.ndarray
    actions: np.ndarray
    losses: np.ndarray
    mean_loss: float
    ci_low: float
    ci_high: float


def fit_pi_star(features: np.ndarray, costs: np.ndarray, lam: float) -> PiStar:
    """Fit ``pi*`` on features (m, dim) and costs (m, n_actions) with ridge ``lam > 0``.

    Raises:
        ConfigError: ``lam <= 0``.
    """
    lam = require_real(lam, "lam", low=0.0, low_open=True)
    X = np.asarray(features, dtype=np.float64)
    L = np.asarray(costs, dtype=np.float64)
    gram = lam * np.eye(X.shape[1]) + X.T @ X
    theta = scipy_linalg.cho_solve(scipy_linalg.cho_factor(gram), X.T @ L).T  # (K, dim)
    actions = np.argmin(X @ theta.T, axis=1)
    losses = L[np.arange(X.shape[0]), actions]
    mean, low, high = normal_ci95(losses)
    return PiStar(theta, actions, losses, mean, low, high)

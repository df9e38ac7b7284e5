"""Herding imputation and the doubly robust loss vectors (Gordon et al. 2020, Sec. IV-A;
Dudik, Langford and Li, "Doubly Robust Policy Evaluation and Learning", ICML 2011).

The logged data carry bandit feedback: one action's loss per item. Herding imputes the other
actions by the food's mean loss, ``l_hat[food, a]``, which is biased for any item that differs
from its food's average. The doubly robust vector corrects it with the one observed loss::

    l_DR(x_i, a) = l_hat[food_i, a] + (l_i - l_hat[food_i, a]) * 1{a_i = a} / p(a_i | x_i)

whose expectation over the logging draw is the item's true loss for every action, at the cost
of variance (values leave [0, 1]: with p = 1/6, from -5 to 6).

That expectation argument needs ``l_hat`` independent of item i's own draw. The plain food
mean contains ``l_i`` itself (weight ``1 / n_cell``), which biases the logged entry by
O(1 / n_cell) towards herding; so by default the logged entry uses the leave-one-out mean of
the *other* items (cross-fitting; Chernozhukov et al., "Double/debiased machine learning",
Econometrics Journal 2018). Non-logged entries never contain the item's data, so they are
the plain food means. ``leave_one_out=False`` gives the paper's literal formula.
"""

from __future__ import annotations

import numpy as np

from biteband_sim.bandit.errors import DatasetError
from biteband_sim.bandit.logged_bites import LoggedDataset


def action_means(dataset: LoggedDataset) -> np.ndarray:
    """Mean logged loss of each action over all foods, (n_actions,); NaN where never logged."""
    k = dataset.n_actions
    sums = np.bincount(dataset.action, weights=dataset.loss, minlength=k).astype(np.float64)
    counts = np.bincount(dataset.action, minlength=k).astype(np.float64)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, sums / np.maximum(counts, 1.0), np.nan)


def herding_imputation(dataset: LoggedDataset, fallback: np.ndarray | None = None) -> np.ndarray:
    """``l_hat[food, a]``: mean logged loss of action a on that food, (n_foods, n_actions).

    A (food, action) pair never logged falls back to that action's mean over all foods; an
    action never logged on any of the log's foods (every try of it discarded) to ``fallback``
    (n_actions,), e.g. ``action_means`` of another log, when given.

    Raises:
        DatasetError: an action never logged at all and no finite fallback for it.
    """
    n_foods, k = len(dataset.food_names), dataset.n_actions
    sums = np.zeros((n_foods, k))
    counts = np.zeros((n_foods, k))
    np.add.at(sums, (dataset.food, dataset.action), dataset.loss)
    np.add.at(counts, (dataset.food, dataset.action), 1.0)
    per_action = counts.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        across = sums.sum(axis=0) / per_action  # (K,), NaN where never logged
    never = per_action == 0
    if np.any(never):
        if fallback is not None:
            fallback = np.asarray(fallback, np.float64)
            if fallback.shape != (k,):
                raise DatasetError(f"fallback must have shape ({k},), got {fallback.shape}")
            across = np.where(never, fallback, across)
        missing = [int(a) for a in np.flatnonzero(never & ~np.isfinite(across))]
        if missing:
            raise DatasetError(f"actions {missing} never logged; herding cannot impute them")
    with np.errstate(invalid="ignore", divide="ignore"):
        means = np.where(counts > 0, sums / np.maximum(counts, 1.0), across[None, :])
    return means


def _leave_one_out_observed(dataset: LoggedDataset, fallback: np.ndarray | None) -> np.ndarray:
    """Herding mean of each item's logged (food, action) cell without the item itself, (n,)."""
    n_foods, k = len(dataset.food_names), dataset.n_actions
    sums = np.zeros((n_foods, k))
    counts = np.zeros((n_foods, k))
    np.add.at(sums, (dataset.food, dataset.action), dataset.loss)
    np.add.at(counts, (dataset.food, dataset.action), 1.0)
    cell_sum = sums[dataset.food, dataset.action] - dataset.loss
    cell_n = counts[dataset.food, dataset.action] - 1.0
    # Alone in its cell: fall back to the action's mean over the other foods' items.
    act_sum = sums.sum(axis=0)[dataset.action] - dataset.loss
    act_n = counts.sum(axis=0)[dataset.action] - 1.0
    plain = herding_imputation(dataset, fallback)[dataset.food, dataset.action]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(
            cell_n > 0,
            cell_sum / np.maximum(cell_n, 1.0),
            np.where(act_n > 0, act_sum / np.maximum(act_n, 1.0), plain),
        )


def dr_losses(
    dataset: LoggedDataset, imputed: np.ndarray | None = None, *, leave_one_out: bool = True,
    fallback: np.ndarray | None = None,
) -> np.ndarray:
    """Doubly robust loss vector of every logged item, (n, n_actions).

    Args:
        dataset: the log.
        imputed: (n_foods, n_actions) ``l_hat`` from elsewhere (independent data, so used as
            is); default herding on ``dataset``.
        leave_one_out: with the default herding, impute each item's logged entry from the
            other items (see module docstring); False is the paper's literal formula.
        fallback: with the default herding, the loss imputed for an action never logged on
            any of the log's foods, (n_actions,) (see ``herding_imputation``).

    Raises:
        DatasetError: ``imputed`` of the wrong shape, or an action never logged.
    """
    if imputed is None:
        l_hat = herding_imputation(dataset, fallback)
    else:
        l_hat = np.asarray(imputed, np.float64)
        leave_one_out = False
    if l_hat.shape != (len(dataset.food_names), dataset.n_actions):
        raise DatasetError(
            f"imputed must have shape ({len(dataset.food_names)}, {dataset.n_actions}), "
            f"got {l_hat.shape}"
        )
    rows = np.arange(dataset.n)
    out = l_hat[dataset.food].copy()  # (n, K)
    if leave_one_out:
        observed = _leave_one_out_observed(dataset, fallback)
    else:
        observed = out[rows, dataset.action]
    out[rows, dataset.action] = observed + (dataset.loss - observed) / dataset.propensity
    return out


def herding_losses(dataset: LoggedDataset) -> np.ndarray:
    """The herding-only loss vector of every item, (n, n_actions) (the biased baseline)."""
    return herding_imputation(dataset)[dataset.food]

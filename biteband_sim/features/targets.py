"""Training targets: doubly robust success estimates of all six actions (Gordon et al. 2020,
Sec. IV-A), and the masked squared error the network minimises.

The logged data hold one action's loss per context. The doubly robust vector
``l_DR(x_i, a) = l_hat[food_i, a] + (l_i - l_hat[food_i, a]) 1{a = a_i} / p(a_i | x_i)`` is an
unbiased estimate of every action's loss on that context (``biteband_sim.bandit.doubly_robust``
computes it; this module only adapts the attempt table to a ``LoggedDataset`` and flips loss
to success, ``s = 1 - l``). Its entries leave [0, 1] (from -5 to 6 with p = 1/6), so the loss
is a squared error, not a cross-entropy: the minimiser of ``E[(f(x) - s_DR)^2]`` is the true
success probability, which the network's sigmoid can represent.

Discarded attempts (perception or planning failures, ``loss`` NaN) carry no outcome and are
dropped before anything here sees them.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import torch

from biteband_sim.actions import N_ACTIONS
from biteband_sim.bandit.doubly_robust import action_means, dr_losses, herding_imputation
from biteband_sim.bandit.logged_bites import LoggedDataset
from biteband_sim.features.errors import TrainingDataError


def usable_rows(table: pd.DataFrame) -> np.ndarray:
    """Boolean (n_rows,) mask of the attempts with an outcome (not discarded, finite loss)."""
    loss = table["loss"].to_numpy(dtype=np.float64)
    keep = np.isfinite(loss)
    if "discarded" in table.columns:
        keep &= ~table["discarded"].to_numpy(dtype=bool)
    return keep


def placeholder_log(table: pd.DataFrame, food_names: tuple[str, ...]) -> LoggedDataset:
    """The usable rows of ``table`` as a ``LoggedDataset`` with a one-column zero feature
    (the DR estimator reads only food, action, loss and propensity).

    Raises:
        TrainingDataError: no rows, or a row whose food is not in ``food_names``.
    """
    if len(table) == 0:
        raise TrainingDataError("no usable (non-discarded) attempts to build targets from")
    foods = table["food"].astype(str).to_numpy()
    index = {name: i for i, name in enumerate(food_names)}
    unknown = sorted(set(foods) - set(index))
    if unknown:
        raise TrainingDataError(f"foods {unknown} not among {list(food_names)}")
    return LoggedDataset(
        features=np.zeros((len(table), 1)),
        food=np.array([index[f] for f in foods], dtype=np.int64),
        food_names=food_names,
        action=table["action_id"].to_numpy(dtype=np.int64),
        loss=table["loss"].to_numpy(dtype=np.float64),
        propensity=table["propensity"].to_numpy(dtype=np.float64),
        n_actions=N_ACTIONS,
    )


def dr_success_targets(log: LoggedDataset, reference: LoggedDataset | None = None,
                       fallback_from: LoggedDataset | None = None) -> np.ndarray:
    """Doubly robust success estimates ``1 - l_DR``, (n, 6).

    Args:
        log: the attempts to build targets for.
        reference: where the herding imputation comes from. None: ``log`` itself, with the
            leave-one-out correction of ``dr_losses`` (training targets). A disjoint log (the
            training split, for validation rows): its food means, used as is, which keeps the
            validation estimate unbiased and independent of the validation outcomes' imputation.
        fallback_from: without ``reference``, the log whose per-action mean loss is imputed
            for an action that ``log`` never logged (every try of it on these foods discarded,
            e.g. TA-0 on carrot sticks); without it such an action is an error.
    """
    if reference is None:
        fallback = None if fallback_from is None else action_means(fallback_from)
        return 1.0 - dr_losses(log, fallback=fallback)
    return 1.0 - dr_losses(log, imputed=herding_imputation(reference))


def masked_mse(pred: torch.Tensor, target: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
    """Mean squared error over the entries where ``mask`` (same shape, bool) is true.

    ``pred`` and ``target`` are (n, 6); without a mask every entry counts. Entries with a
    non-finite target are always left out (so a NaN never reaches the gradient).
    """
    valid = torch.isfinite(target)
    if mask is not None:
        valid = valid & mask
    n_valid = valid.sum()
    if int(n_valid) == 0:
        return pred.sum() * 0.0
    diff = torch.where(valid, pred - torch.nan_to_num(target), torch.zeros_like(pred))
    return (diff * diff).sum() / n_valid

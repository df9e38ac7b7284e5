"""Warm start (the paper's Experiment 2): fit a policy's oracle from a logged data set.

Two estimates are offered; ``"dr"`` is the default because it is what Experiment 2 did
(``theta`` "trained on all ~8000 attempts ... from the doubly robust simulated environment"):

* ``"dr"``: full-feedback regression on the doubly robust loss vectors: every logged item
  updates every action ``a`` with cost ``l_DR(x_i, a)`` and weight 1 (the DR vector is already
  an unbiased estimate of the whole loss vector, so no importance weight is applied).
* ``"ips"``: Algorithm 2 applied to the log as it is: item ``i`` updates only its logged action
  with its observed loss and weight ``1 / p_i`` (weight 1 for policies whose oracle is
  unweighted, LinTS and SquareCB).

The batch is added in O(n d^2 + d^3); the policy's round counter and generator are untouched.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from biteband_sim.bandit.doubly_robust import dr_losses
from biteband_sim.bandit.logged_bites import LoggedDataset
from biteband_sim.bandit.policy import Policy
from biteband_sim.errors import ConfigError, InvalidChoice

WarmStartEstimate = Literal["dr", "ips"]
ESTIMATES: tuple[str, ...] = ("dr", "ips")


def warm_start(policy: Policy, dataset: LoggedDataset, estimate: WarmStartEstimate = "dr") -> None:
    """Add ``dataset`` to ``policy``'s oracle with the chosen estimate (see module docstring).

    Raises:
        InvalidChoice: an unknown ``estimate``.
        ConfigError: the data set's dim or n_actions differs from the policy's.
    """
    if estimate not in ESTIMATES:
        raise InvalidChoice("warm-start estimate", estimate, ESTIMATES)
    if dataset.dim != policy.dim or dataset.n_actions != policy.n_actions:
        raise ConfigError(
            f"data set has dim={dataset.dim}, n_actions={dataset.n_actions}; "
            f"policy has dim={policy.dim}, n_actions={policy.n_actions}"
        )
    X = np.asarray(dataset.features)
    if estimate == "dr":
        L = dr_losses(dataset)  # (n, K)
        ones = np.ones(dataset.n)
        for a in range(policy.n_actions):
            policy.oracle.fit_batch(X, np.full(dataset.n, a), L[:, a], ones)
        return
    weights = 1.0 / dataset.propensity if policy.importance_weighted else np.ones(dataset.n)
    policy.oracle.fit_batch(X, dataset.action, dataset.loss, weights)

"""LinUCB that learns from post hoc context (Gordon, Ghosh, Kumar and Srinivasa, ICRA 2021).

The post hoc context (the attempt's haptic features, ``primitives.haptics``) exists only after
the action, so it is used to learn, never to choose: the choice is LinUCB's. After an attempt
with action ``a``, cost ``c`` and haptic features ``h``, the update is::

    A_a += w_t phi phi^T,  b_a += w_t c phi            # LinUCB's own update (w_t = 1 / p)
    c_hat = haptic_model.predict(a, h)                  # (K,) the item's loss per action
    for b != a:
        A_b += w_ph phi phi^T,  b_b += w_ph c_hat_b phi  # pseudo-observations

``w_ph`` is ``posthoc_weight``: how much one felt attempt counts for an untried action against
one real try of it (1). So the estimates of the actions not taken move toward what the haptic
model reads from the trace, and their confidence widths shrink with them. Without post hoc
features (``learn`` called without them, or no haptic model) it is LinUCB, draw for draw.

A saved policy keeps its hyper-parameters and learned state, not its haptic model: a loaded one
has none (``haptic_model`` None) until the caller sets it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biteband_sim.actions import N_ACTIONS
from biteband_sim.bandit._validate import check_action, check_phi, require_real
from biteband_sim.bandit.haptic_model import HapticModel
from biteband_sim.bandit.linucb import LinUCB, LinUCBConfig
from biteband_sim.bandit.policy import SeedLike
from biteband_sim.errors import ConfigError

DEFAULT_POSTHOC_WEIGHT = 0.5


@dataclass(frozen=True)
class PostHocConfig(LinUCBConfig):
    """LinUCB's hyper-parameters plus the weight of a post hoc pseudo-observation (> 0)."""

    posthoc_weight: float = DEFAULT_POSTHOC_WEIGHT

    def __post_init__(self) -> None:
        super().__post_init__()
        require_real(self.posthoc_weight, "posthoc_weight", low=0.0, low_open=True)


class PostHocLinUCB(LinUCB):
    """LinUCB plus the haptic model's pseudo-observations for the actions not taken.

    Args:
        n_actions, dim, lam, alpha, seed, refactor_every, dual_limit: as ``LinUCB``.
        haptic_model: maps (action, haptic features) to the K losses; None: plain LinUCB.
        posthoc_weight: weight of each pseudo-observation (> 0).

    Raises:
        ConfigError: a hyper-parameter outside its range, or a haptic model for another K.
    """

    kind = "posthoc_linucb"
    config_type = PostHocConfig
    haptic_model: HapticModel | None = None

    def __init__(
        self,
        *,
        n_actions: int = N_ACTIONS,
        dim: int,
        lam: float = 100.0,
        alpha: float = 0.01,
        seed: SeedLike,
        haptic_model: HapticModel | None = None,
        posthoc_weight: float = DEFAULT_POSTHOC_WEIGHT,
        refactor_every: int | None = None,
        dual_limit: int | None = None,
    ) -> None:
        config = PostHocConfig(n_actions, dim, lam, refactor_every, dual_limit, alpha,
                               posthoc_weight)
        if haptic_model is not None and haptic_model.n_actions != n_actions:
            raise ConfigError(f"the haptic model predicts {haptic_model.n_actions} actions, "
                              f"the policy has {n_actions}")
        self._setup(config, seed)
        self.haptic_model = haptic_model

    @property
    def posthoc_weight(self) -> float:
        return float(self.config.posthoc_weight)  # type: ignore[attr-defined]

    def learn(self, phi: np.ndarray, action: int, cost: float, prob: float,
              posthoc: np.ndarray | None = None) -> None:
        """LinUCB's update, then the haptic model's pseudo-observations for the other actions
        (see the module docstring); ``posthoc``: the attempt's haptic features (H,), or None.

        Raises:
            InvalidInput: any argument outside its range (``posthoc`` of another length than
                the haptic model's, or not finite); nothing changes then.
        """
        model = self.haptic_model
        if posthoc is None or model is None:
            super().learn(phi, action, cost, prob)
            return
        x = check_phi(phi, self.dim)
        a = check_action(action, self.n_actions)
        predicted = model.predict(a, posthoc)  # validates posthoc before any change
        super().learn(x, a, cost, prob)
        for other in range(self.n_actions):
            if other != a:
                self.oracle.update(x, other, float(predicted[other]), self.posthoc_weight)


__all__ = ["DEFAULT_POSTHOC_WEIGHT", "PostHocConfig", "PostHocLinUCB"]

"""LinUCB in loss form (Gordon et al. 2020, Alg. 4; Li, Chu, Langford and Schapire, WWW 2010;
Chu, Li, Reyzin and Schapire, AISTATS 2011; Abbasi-Yadkori, Pal and Szepesvari, NeurIPS 2011).

Chooses, with probability 1, the action minimising the lower confidence bound on its loss::

    lcb_a = theta_a . phi - alpha * sqrt(phi^T A_a^{-1} phi)

(equivalently, maximising the reward UCB). ``alpha = 0`` is greedy. The regret is
O(sqrt(T)) even against adversarially chosen contexts; the paper found it flat over orders
of magnitude of ``alpha`` and used ``alpha = 0.01`` on the robot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biteband_sim.actions import N_ACTIONS
from biteband_sim.bandit._validate import check_phi, require_real
from biteband_sim.bandit.oracle import OracleConfig
from biteband_sim.bandit.policy import Policy, SeedLike, greedy_probs, tie_shared_probs


@dataclass(frozen=True)
class LinUCBConfig(OracleConfig):
    """Oracle hyper-parameters plus the confidence width ``alpha >= 0``."""

    alpha: float = 0.01

    def __post_init__(self) -> None:
        super().__post_init__()
        require_real(self.alpha, "alpha", low=0.0)


class LinUCB(Policy):
    """LinUCB over the importance-weighted ridge oracle.

    Args:
        n_actions: K >= 1.  dim: d >= 1.  lam: > 0.  alpha: >= 0.
        seed: int seed or the caller's ``np.random.Generator`` (breaks exact ties).
        refactor_every, dual_limit: see ``OracleConfig``.

    Raises:
        ConfigError (a ValueError): a hyper-parameter outside its range.
    """

    kind = "linucb"
    config_type = LinUCBConfig

    def __init__(
        self,
        *,
        n_actions: int = N_ACTIONS,
        dim: int,
        lam: float = 100.0,
        alpha: float = 0.01,
        seed: SeedLike,
        refactor_every: int | None = None,
        dual_limit: int | None = None,
    ) -> None:
        self._setup(LinUCBConfig(n_actions, dim, lam, refactor_every, dual_limit, alpha), seed)

    @property
    def alpha(self) -> float:
        return float(self.config.alpha)  # type: ignore[attr-defined]

    def lower_bounds(self, phi: np.ndarray) -> np.ndarray:
        """``theta_a . phi - alpha * sqrt(phi^T A_a^{-1} phi)`` for every action, (n_actions,)."""
        return self._lcb(check_phi(phi, self.dim))

    def _lcb(self, phi: np.ndarray) -> np.ndarray:
        costs, widths = self.oracle.predict_with_width(phi)
        return costs - self.alpha * np.sqrt(widths)

    def _probs(self, phi: np.ndarray) -> np.ndarray:
        return greedy_probs(self._lcb(phi), self.rng)

    def _propensities(self, phi: np.ndarray) -> np.ndarray:
        return tie_shared_probs(self._lcb(phi))  # a tie of k lower bounds: 1 / k each

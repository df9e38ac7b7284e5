"""Epsilon-greedy and greedy (Gordon et al. 2020, Alg. 3; Sutton and Barto 2018, Sec. 2.2).

``p(a) = epsilon / K + (1 - epsilon) * 1{a = argmin_a theta_a . phi}``: the oracle's greedy
action with probability ``1 - epsilon``, uniform exploration otherwise. ``epsilon = 0`` is the
purely greedy policy, often empirically competitive (Bietti, Agarwal and Langford, "A
Contextual Bandit Bake-off", JMLR 2021). The regret with tuned epsilon is O(T^{2/3}).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biteband_sim.actions import N_ACTIONS
from biteband_sim.bandit._validate import require_real
from biteband_sim.bandit.oracle import OracleConfig
from biteband_sim.bandit.policy import Policy, SeedLike, greedy_probs, tie_shared_probs
from biteband_sim.errors import ConfigError


@dataclass(frozen=True)
class EpsilonGreedyConfig(OracleConfig):
    """Oracle hyper-parameters plus ``epsilon`` in ``[0, 1)`` (the paper's best: 0.1)."""

    epsilon: float = 0.1

    def __post_init__(self) -> None:
        super().__post_init__()
        require_real(self.epsilon, "epsilon", low=0.0, high=1.0)


class EpsilonGreedy(Policy):
    """Epsilon-greedy over the importance-weighted ridge oracle.

    Args:
        n_actions: K >= 1.  dim: d >= 1.  lam: > 0.  epsilon: in [0, 1).
        seed: int seed or the caller's ``np.random.Generator``.
        refactor_every, dual_limit: see ``OracleConfig``.

    Raises:
        ConfigError (a ValueError): a hyper-parameter outside its range.
    """

    kind = "epsilon_greedy"
    config_type = EpsilonGreedyConfig

    def __init__(
        self,
        *,
        n_actions: int = N_ACTIONS,
        dim: int,
        lam: float = 100.0,
        epsilon: float = 0.1,
        seed: SeedLike,
        refactor_every: int | None = None,
        dual_limit: int | None = None,
    ) -> None:
        self._setup(
            EpsilonGreedyConfig(n_actions, dim, lam, refactor_every, dual_limit, epsilon), seed
        )

    @property
    def epsilon(self) -> float:
        return float(self.config.epsilon)  # type: ignore[attr-defined]

    def _probs(self, phi: np.ndarray) -> np.ndarray:
        eps = self.epsilon
        return eps / self.n_actions + (1.0 - eps) * greedy_probs(self.oracle.predict(phi), self.rng)

    def _propensities(self, phi: np.ndarray) -> np.ndarray:
        # the greedy mass shared by the tied actions: the tie-break picks each with 1 / k
        eps = self.epsilon
        return eps / self.n_actions + (1.0 - eps) * tie_shared_probs(self.oracle.predict(phi))


class Greedy(EpsilonGreedy):
    """The purely greedy policy: ``EpsilonGreedy`` with ``epsilon = 0``."""

    kind = "greedy"

    def __init__(
        self,
        *,
        n_actions: int = N_ACTIONS,
        dim: int,
        lam: float = 100.0,
        seed: SeedLike,
        refactor_every: int | None = None,
        dual_limit: int | None = None,
    ) -> None:
        self._setup(EpsilonGreedyConfig(n_actions, dim, lam, refactor_every, dual_limit, 0.0), seed)

    def _setup(self, config: OracleConfig, seed: SeedLike) -> None:
        # A loaded or hand-built config must not smuggle exploration into "greedy".
        if isinstance(config, EpsilonGreedyConfig) and config.epsilon != 0.0:
            raise ConfigError(f"Greedy needs epsilon = 0, got {config.epsilon}")
        super()._setup(config, seed)

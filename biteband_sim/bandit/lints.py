"""Linear Thompson sampling (Agrawal and Goyal, "Thompson Sampling for Contextual Bandits with
Linear Payoffs", ICML 2013; Russo et al., "A Tutorial on Thompson Sampling", 2018).

Each round TS draws ``theta~_a ~ N(theta_a, v^2 A_a^{-1})`` independently per action and plays
``argmin_a theta~_a . phi``. Only the scalar ``theta~_a . phi ~ N(theta_a . phi,
v^2 phi^T A_a^{-1} phi)`` matters for that decision, so instead of sampling ``dim``-vectors
``explore`` computes the exact probability that each action wins::

    p(a) = integral  f_a(s) * prod_{b != a} (1 - F_b(s)) ds

by midpoint quadrature on ``QUAD_POINTS`` points spanning +-8 standard deviations (absolute
error about 1e-4 on each probability, renormalised to sum to 1). ``choose`` then draws from
these probabilities, which is Thompson sampling in distribution, and the propensity handed to
``learn`` is the one the draw really used. Following the reference, the posterior is the
unweighted ridge fit (``learn`` checks ``prob`` but does not importance-weight).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr

from biteband_sim.actions import N_ACTIONS
from biteband_sim.bandit._validate import require_real
from biteband_sim.bandit.oracle import OracleConfig
from biteband_sim.bandit.policy import Policy, SeedLike, tie_shared_probs

# Quadrature resolution for the win probabilities (see module docstring).
QUAD_POINTS = 1024
# Half-width of the integration range in posterior standard deviations.
QUAD_SIGMAS = 8.0


@dataclass(frozen=True)
class LinTSConfig(OracleConfig):
    """Oracle hyper-parameters plus the posterior scale ``v >= 0`` (0 is greedy)."""

    v: float = 0.1

    def __post_init__(self) -> None:
        super().__post_init__()
        require_real(self.v, "v", low=0.0)


def win_probabilities(mean: np.ndarray, std: np.ndarray) -> np.ndarray:
    """P(action a has the smallest score) for independent N(mean_a, std_a^2) scores, (K,).

    ``std`` may contain zeros (point masses). With every ``std`` zero this is the greedy
    distribution, ties sharing the mass equally (the exact win probability of a fair draw).
    """
    if not np.any(std > 0.0):
        return tie_shared_probs(mean)
    lo = float(np.min(mean - QUAD_SIGMAS * std))
    hi = float(np.max(mean + QUAD_SIGMAS * std))
    grid = np.linspace(lo, hi, QUAD_POINTS + 1)  # (M + 1,)
    mid = 0.5 * (grid[1:] + grid[:-1])  # (M,)
    safe = np.where(std > 0.0, std, 1.0)[:, None]
    cdf = np.where(std[:, None] > 0.0, ndtr((grid - mean[:, None]) / safe), grid >= mean[:, None])
    survive = 1.0 - np.where(
        std[:, None] > 0.0, ndtr((mid - mean[:, None]) / safe), mid >= mean[:, None]
    )  # (K, M)
    mass = np.diff(cdf, axis=1)  # (K, M): P(score_a in cell)
    probs = np.empty(mean.shape[0])
    for a in range(mean.shape[0]):
        others = np.prod(np.delete(survive, a, axis=0), axis=0)
        probs[a] = float(mass[a] @ others)
    total = probs.sum()
    if not total > 0.0:  # degenerate overlap of point masses
        return tie_shared_probs(mean)
    return probs / total


class LinTS(Policy):
    """Linear Thompson sampling over the (unweighted) ridge posterior.

    Args:
        n_actions: K >= 1.  dim: d >= 1.  lam: > 0 (prior precision).  v: >= 0.
        seed: int seed or the caller's ``np.random.Generator``.
        refactor_every, dual_limit: see ``OracleConfig``.

    Raises:
        ConfigError (a ValueError): a hyper-parameter outside its range.
    """

    kind = "lints"
    config_type = LinTSConfig
    importance_weighted = False

    def __init__(
        self,
        *,
        n_actions: int = N_ACTIONS,
        dim: int,
        lam: float = 100.0,
        v: float = 0.1,
        seed: SeedLike,
        refactor_every: int | None = None,
        dual_limit: int | None = None,
    ) -> None:
        self._setup(LinTSConfig(n_actions, dim, lam, refactor_every, dual_limit, v), seed)

    @property
    def v(self) -> float:
        return float(self.config.v)  # type: ignore[attr-defined]

    def _probs(self, phi: np.ndarray) -> np.ndarray:
        costs, widths = self.oracle.predict_with_width(phi)
        return win_probabilities(costs, self.v * np.sqrt(widths))

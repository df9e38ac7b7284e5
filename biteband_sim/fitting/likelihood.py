"""The binomial log-likelihood of the real trials given a simulated cell.

A cell's simulated success probability is the Jeffreys posterior mean of its simulated counts,
``p = (s + 1/2) / (m + 1)``: it never reaches 0 or 1, so a cell the simulator gets right 30 of
30 times but the real robot failed once still has a finite likelihood, and a cell with no counted
attempt (every one discarded) predicts 1/2. The real robot's ``k`` of ``n`` then has the log
probability ``log C(n, k) + k log p + (n - k) log(1 - p)`` (the binomial coefficient included,
so the figure is the log probability of the real outcomes and a perfect simulator's figure is
on the same scale). Summed over cells, it is what a calibration maximises.
"""

from __future__ import annotations

import numpy as np
from scipy.special import gammaln

JEFFREYS = 0.5  # the prior's pseudo-count per outcome


def predicted_rate(sim_successes: np.ndarray | int, sim_counted: np.ndarray | int) -> np.ndarray:
    """``(s + 1/2) / (m + 1)``, element-wise: the simulated cell's success probability."""
    s = np.asarray(sim_successes, dtype=float)
    m = np.asarray(sim_counted, dtype=float)
    return (s + JEFFREYS) / (m + 2 * JEFFREYS)


def binomial_log_likelihood(real_successes: np.ndarray | int, real_trials: np.ndarray | int,
                            p: np.ndarray | float) -> np.ndarray:
    """``log P(k | n, p)`` of a binomial, element-wise (natural log)."""
    k = np.asarray(real_successes, dtype=float)
    n = np.asarray(real_trials, dtype=float)
    p = np.asarray(p, dtype=float)
    log_choose = gammaln(n + 1) - gammaln(k + 1) - gammaln(n - k + 1)
    return log_choose + k * np.log(p) + (n - k) * np.log1p(-p)


def cell_log_likelihood(real_successes: np.ndarray | int, real_trials: np.ndarray | int,
                        sim_successes: np.ndarray | int, sim_counted: np.ndarray | int
                        ) -> np.ndarray:
    """The real counts' log-likelihood under the simulated cells' predicted rates."""
    return binomial_log_likelihood(real_successes, real_trials,
                                   predicted_rate(sim_successes, sim_counted))


__all__ = ["JEFFREYS", "binomial_log_likelihood", "cell_log_likelihood", "predicted_rate"]

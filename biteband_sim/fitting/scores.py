"""The figures a set of cells scores against the real robot.

- ``log_likelihood``: the sum of the cells' binomial log-likelihoods (``likelihood``);
- ``mae``: the mean absolute difference of simulated and real rates, over the cells with a
  counted simulated attempt (as ``biteband success-table`` takes it);
- ``spearman``: Spearman's rank correlation of simulated and real cell rates over the same
  cells (``scipy.stats.spearmanr``; None when either side is constant);
- ``best_agree``: the foods whose simulated best strategy agrees with the real best within the
  real noise, by the success table's rule, on each food's cells pooled over the backgrounds
  (``evaluation.noise_floor.agreeing_foods``), out of ``foods``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
from scipy.stats import spearmanr

from biteband_sim.evaluation.noise_floor import RealCell, agreeing_foods
from biteband_sim.fitting.cells import Cell
from biteband_sim.fitting.likelihood import cell_log_likelihood


@dataclass(frozen=True)
class Figures:
    """The figures of one set of cells (see the module docstring)."""

    cells: int
    log_likelihood: float
    mae: float | None
    spearman: float | None
    best_agree: int
    foods: int

    def to_json_dict(self) -> dict[str, object]:
        return asdict(self)


def log_likelihoods(cells: Sequence[Cell]) -> np.ndarray:
    """Each cell's log-likelihood. (cells,)"""
    return cell_log_likelihood([c.real_successes for c in cells], [c.real_trials for c in cells],
                               [c.sim_successes for c in cells], [c.sim_counted for c in cells])


def spearman(sim: np.ndarray, real: np.ndarray) -> float | None:
    """Spearman's rho of two rate vectors; None with fewer than 3 cells or a constant side."""
    if len(sim) < 3 or np.ptp(sim) == 0.0 or np.ptp(real) == 0.0:
        return None
    return float(spearmanr(sim, real).statistic)


def pooled_by_food(cells: Sequence[Cell]) -> list[RealCell]:
    """One ``RealCell`` per food x strategy with counted attempts, summed over backgrounds."""
    sums: dict[tuple[str, str], list[int]] = {}
    for c in cells:
        if c.sim_counted == 0:
            continue
        acc = sums.setdefault((c.food, c.action), [0, 0, 0, 0])
        for i, v in enumerate((c.real_successes, c.real_trials, c.sim_successes, c.sim_counted)):
            acc[i] += v
    return [RealCell(food, action, *acc) for (food, action), acc in sums.items()]


def best_agree(cells: Sequence[Cell]) -> int:
    """Foods whose simulated best strategy (pooled over backgrounds) agrees with the real."""
    pooled = pooled_by_food(cells)
    if not pooled:
        return 0
    rates = np.array([[c.sim_rate for c in pooled]])
    return int(agreeing_foods(pooled, rates)[0])


def figures(cells: Sequence[Cell]) -> Figures:
    """The figures of ``cells``."""
    counted = [c for c in cells if c.sim_counted > 0]
    sim = np.array([c.sim_rate for c in counted], dtype=float)
    real = np.array([c.real_rate for c in counted], dtype=float)
    mae = float(np.mean(np.abs(sim - real))) if counted else None
    return Figures(cells=len(cells), log_likelihood=float(log_likelihoods(cells).sum()), mae=mae,
                   spearman=spearman(sim, real), best_agree=best_agree(cells),
                   foods=len({c.food for c in cells}))


__all__ = ["Figures", "best_agree", "figures", "log_likelihoods", "pooled_by_food", "spearman"]

"""The noise floor of each figure: what a simulator with the real robot's true rates scores.

The real robot tried each cell ten times (five for the grapes), so even a simulator whose
success probability equals the real robot's in every cell does not match the observed rates.
Per draw, each cell's true rate is drawn from its posterior given the real k of n (Jeffreys'
prior) and the perfect simulator's successes from a binomial over the cell's counted simulated
attempts (``evaluation.noise_floor.perfect_draws``, the draws behind the success table's MAE
floor); each figure of ``scores`` is then taken on those counts against the real ones. A perfect
simulator needs no fitting, so its cross-validated figures are its in-sample ones: one floor
serves both.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from biteband_sim.evaluation.noise_floor import RealCell, perfect_draws
from biteband_sim.fitting.cells import Cell
from biteband_sim.fitting.scores import figures

FIGURES = ("log_likelihood", "mae", "spearman", "best_agree")


@dataclass(frozen=True)
class FigureFloor:
    """The distribution of one figure over the perfect simulator's draws."""

    figure: str
    mean: float
    q05: float
    q95: float

    def to_json_dict(self) -> dict[str, object]:
        return {"mean": self.mean, "q05": self.q05, "q95": self.q95}


def noise_floor(cells: Sequence[Cell], draws: int = 2000, seed: int = 0) -> dict[str, FigureFloor]:
    """Each figure's floor over ``cells`` (their real counts and counted attempts; a cell
    without a counted attempt is drawn as if it had one).

    Raises:
        ConfigError: fewer than 1 draw.
    """
    real = [RealCell(c.food, c.action, c.real_successes, c.real_trials, 0, max(c.sim_counted, 1))
            for c in cells]
    s = perfect_draws(real, draws, seed)
    values: dict[str, list[float]] = {f: [] for f in FIGURES}
    for row in s:
        drawn = [Cell(c.food, c.background, c.action, c.real_successes, c.real_trials, int(k),
                      r.sim_counted) for c, r, k in zip(cells, real, row)]
        fig = figures(drawn)
        for name in FIGURES:
            value = getattr(fig, name)
            if value is not None:
                values[name].append(float(value))
    return {name: FigureFloor(name, float(np.mean(v)), float(np.quantile(v, 0.05)),
                              float(np.quantile(v, 0.95)))
            for name, v in values.items() if v}


__all__ = ["FIGURES", "FigureFloor", "noise_floor"]

"""What MAE a perfect simulator would score against the real trials, and which cells are off.

The real robot tried each cell 10 times (5 for the grapes), so its rates are noisy, and a
simulator whose success probability equals the real robot's in every cell still differs from
the observed rates. This module puts a number on that floor for a success table's cells:

- the real cell's true rate is drawn from its posterior given the observed k of n (a Beta prior,
  Jeffreys' Beta(1/2, 1/2) by default), the perfect simulator's successes from a binomial with
  that rate over the cell's counted simulated attempts, and the MAE over the cells is taken
  against the observed real rates, as ``biteband success-table`` does;
- over many draws this gives the distribution of the MAE a perfect simulator scores, and the
  fraction of draws at least as large as the table's MAE (a goodness-of-fit p-value: how likely
  the table's error is if the simulator were right everywhere);
- the same draws give how many foods' best strategy a perfect simulator gets to agree, by the
  success table's rule (the simulated best's real rate within the real best's 95 % Wilson
  interval);
- per cell, the two-sided Fisher exact p-value of the simulated against the real counts says
  whether that cell's difference is more than the two samples' noise.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.compare import fisher_exact_p
from biteband_sim.evaluation.proportions import wilson_interval
from biteband_sim.primitives.types import Outcome

PRIORS = {"jeffreys": 0.5, "uniform": 1.0}


@dataclass(frozen=True)
class RealCell:
    """A food x strategy cell with real trials and counted simulated attempts."""

    food: str
    action: str
    real_successes: int
    real_trials: int
    sim_successes: int
    sim_counted: int

    @property
    def real_rate(self) -> float:
        return self.real_successes / self.real_trials

    @property
    def sim_rate(self) -> float:
        return self.sim_successes / self.sim_counted

    @property
    def p_value(self) -> float:
        """Two-sided Fisher exact p-value of the simulated against the real counts."""
        return fisher_exact_p(self.sim_successes, self.sim_counted, self.real_successes,
                              self.real_trials)


@dataclass(frozen=True)
class Floor:
    """The MAE of a perfect simulator over the cells, from ``draws`` posterior draws."""

    cells: tuple[RealCell, ...]
    prior: str
    draws_mae: np.ndarray
    draws_agree: np.ndarray  # foods whose best strategy agrees, per draw

    @property
    def foods(self) -> int:
        return len({c.food for c in self.cells})

    @property
    def observed_agree(self) -> int:
        """Foods whose best strategy agrees in the table itself."""
        return int(_agreeing(self.cells, np.array([[c.sim_rate for c in self.cells]]))[0])

    @property
    def agree_at_most_observed(self) -> float:
        """Share of the perfect simulator's draws agreeing for no more foods than the table."""
        return float(np.mean(self.draws_agree <= self.observed_agree))

    @property
    def observed_mae(self) -> float:
        return float(np.mean([abs(c.sim_rate - c.real_rate) for c in self.cells]))

    @property
    def mean(self) -> float:
        return float(self.draws_mae.mean())

    def quantile(self, q: float) -> float:
        return float(np.quantile(self.draws_mae, q))

    def fraction_at_most(self, mae: float) -> float:
        """Share of the perfect simulator's draws with an MAE of at most ``mae``."""
        return float(np.mean(self.draws_mae <= mae))

    @property
    def p_value(self) -> float:
        """Share of the perfect simulator's draws at least as far off as the table."""
        return float(np.mean(self.draws_mae >= self.observed_mae))

    def to_json_dict(self, alpha: float = 0.05) -> dict[str, object]:
        return {
            "prior": self.prior,
            "draws": int(self.draws_mae.size),
            "cells": len(self.cells),
            "observed_mae": self.observed_mae,
            "perfect_mae": {"mean": self.mean, "q05": self.quantile(0.05),
                            "q95": self.quantile(0.95)},
            "p_value": self.p_value,
            "foods": self.foods,
            "observed_best_agree": self.observed_agree,
            "perfect_best_agree": {"mean": float(self.draws_agree.mean()),
                                   "q05": float(np.quantile(self.draws_agree, 0.05)),
                                   "at_most_observed": self.agree_at_most_observed},
            "cells_off": [{"food": c.food, "action": c.action, "sim_rate": c.sim_rate,
                           "sim_counted": c.sim_counted, "real_rate": c.real_rate,
                           "real_trials": c.real_trials, "p_value": c.p_value}
                          for c in self.cells if c.p_value < alpha],
        }


def table_cells(doc: dict[str, Any]) -> list[RealCell]:
    """The cells of a success-table document that its MAE is taken over (real data and at
    least one counted simulated attempt).

    Raises:
        ConfigError: the document has no real trial counts, or no such cell.
    """
    cells = cells_with_real_data(doc)
    if not cells:
        raise ConfigError("the table has no cell with real data and a counted attempt")
    return cells


def cells_with_real_data(doc: dict[str, Any]) -> list[RealCell]:
    """``table_cells``, possibly none.

    Raises:
        ConfigError: the document has no real trial counts.
    """
    if "real_trials" not in doc:
        raise ConfigError("the table has no 'real_trials' (write it with a current "
                          "'biteband success-table --json')")
    cells = []
    for food, row in doc["real"].items():
        for action, rate in row.items():
            out = doc["outcomes"].get(food, {}).get(action)
            if out is None:
                continue
            counted = out[Outcome.SUCCESS] + out[Outcome.FAILURE]
            n = int(doc["real_trials"][food][action])
            if counted == 0 or n == 0:
                continue
            cells.append(RealCell(food, action, int(round(rate * n)), n, int(out[Outcome.SUCCESS]),
                                  counted))
    return cells


def perfect_simulator_floor(cells: list[RealCell], draws: int = 20000, seed: int = 0,
                            prior: str = "jeffreys") -> Floor:
    """Draw the MAE a simulator with the real robot's true rates would score on ``cells``.

    Raises:
        ConfigError: an unknown prior, or fewer than 1 draw.
    """
    s = perfect_draws(cells, draws, seed, prior)
    k = np.array([c.real_successes for c in cells], dtype=float)
    n = np.array([c.real_trials for c in cells], dtype=float)
    m = np.array([c.sim_counted for c in cells])
    mae = np.mean(np.abs(s / m - k / n), axis=1)
    return Floor(tuple(cells), prior, mae, _agreeing(cells, s / m))


def perfect_draws(cells: list[RealCell] | tuple[RealCell, ...], draws: int = 20000,
                  seed: int = 0, prior: str = "jeffreys") -> np.ndarray:
    """A perfect simulator's successes, (draws, cells): per draw, each cell's true rate from
    its posterior given the real k of n (``prior``), its successes binomial over the cell's
    counted simulated attempts.

    Raises:
        ConfigError: an unknown prior, or fewer than 1 draw.
    """
    if prior not in PRIORS:
        raise ConfigError(f"prior must be one of {', '.join(PRIORS)}, got {prior!r}")
    if draws < 1:
        raise ConfigError(f"draws must be >= 1, got {draws}")
    a = PRIORS[prior]
    k = np.array([c.real_successes for c in cells], dtype=float)
    n = np.array([c.real_trials for c in cells], dtype=float)
    m = np.array([c.sim_counted for c in cells])
    rng = np.random.default_rng(seed)
    p = rng.beta(k + a, n - k + a, size=(draws, len(cells)))
    return rng.binomial(m, p)


def agreeing_foods(cells: list[RealCell] | tuple[RealCell, ...],
                   sim_rates: np.ndarray) -> np.ndarray:
    """Per row of ``sim_rates`` (draws x cells, one cell per food x strategy), the number of
    foods whose simulated best strategy agrees with the real best within the real noise, by
    ``SuccessTable.best_agrees``' rule."""
    return _agreeing(cells, sim_rates)


def _agreeing(cells: list[RealCell] | tuple[RealCell, ...], sim_rates: np.ndarray) -> np.ndarray:
    """Per row of ``sim_rates`` (draws x cells), the foods whose simulated best strategy agrees
    with the real best within the real noise, as ``SuccessTable.best_agrees`` decides it."""
    agree = np.zeros(sim_rates.shape[0], dtype=int)
    for food in dict.fromkeys(c.food for c in cells):
        idx = sorted((i for i, c in enumerate(cells) if c.food == food),
                     key=lambda i: ACTION_NAMES.index(cells[i].action))
        real = np.array([cells[i].real_rate for i in idx])
        best = int(np.argmax(real))  # ties: the first strategy in ACTION_NAMES order
        low, _ = wilson_interval(real[best], cells[idx[best]].real_trials)
        sim_best = np.argmax(sim_rates[:, idx], axis=1)
        agree += real[sim_best] >= low
    return agree


def format_floor(floor: Floor, alpha: float = 0.05, goal: float = 0.12) -> str:
    """The cells that differ by more than noise, then the floor, how often a perfect simulator
    meets ``goal`` (the MAE the food-physics issue asks for), and the table's place on it."""
    off = sorted((c for c in floor.cells if c.p_value < alpha), key=lambda c: c.p_value)
    lines = [f"{'food':<14}{'action':<7}{'sim (n)':>12}{'real (n)':>12}{'p':>9}"]
    for c in off:
        lines.append(f"{c.food:<14}{c.action:<7}{c.sim_rate:6.2f} ({c.sim_counted:>3})"
                     f"{c.real_rate:6.2f} ({c.real_trials:>3}){c.p_value:9.2g}")
    lines.append(f"{len(off)} of {len(floor.cells)} cells differ from the real robot at "
                 f"p < {alpha:g} (two-sided Fisher exact)")
    lines.append(f"a perfect simulator's MAE over these cells ({floor.prior} prior, "
                 f"{floor.draws_mae.size} draws): mean {floor.mean:.3f}, 90 % within "
                 f"{floor.quantile(0.05):.3f}-{floor.quantile(0.95):.3f}, "
                 f"<= {goal:g} in {100 * floor.fraction_at_most(goal):.0f} % of draws")
    share = ("none" if floor.p_value == 0.0 else f"{100 * floor.p_value:.2g} %") + " of the draws"
    lines.append(f"this table: MAE {floor.observed_mae:.3f}; a perfect simulator scores at "
                 f"least that in {share}")
    lines.append(f"best strategy agreeing: {floor.observed_agree} of {floor.foods} foods in this "
                 f"table; a perfect simulator {floor.draws_agree.mean():.1f} on average, and "
                 f"{floor.observed_agree} or fewer in {100 * floor.agree_at_most_observed:.0f} % of "
                 f"draws")
    return "\n".join(lines)

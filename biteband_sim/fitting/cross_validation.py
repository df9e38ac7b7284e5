"""Cross-validation over foods, from a study's stored evaluations (nothing is simulated).

The calibration foods are split into folds: leave-one-food-out (one fold per food, the default)
or ``K`` folds (K >= 4; the foods shuffled by a seed, then dealt round-robin). For each fold the
evaluated point of largest log-likelihood on the *training* foods' cells (every other fold's
foods, all backgrounds) is chosen, and the held-out foods' cells are scored with that point's
stored simulated counts. Choosing among the study's points per fold is a legitimate
cross-validation because the choice sees only training foods: the held-out food's real trials
enter nothing but its own score. (Every point was evaluated on every food, so the held-out
food's simulations exist; they are not used to pick the point.)

The cross-validated figures (``scores.figures`` over the held-out cells of all folds together)
stand beside the in-sample ones (the best point overall on all cells) and beside the noise
floor of each (``floor``: what a simulator with the real robot's true rates would score).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from biteband_sim.errors import ConfigError
from biteband_sim.fitting.cells import Cell
from biteband_sim.fitting.errors import CalibrationError
from biteband_sim.fitting.evaluations import Evaluation, best_evaluation
from biteband_sim.fitting.scores import Figures, figures, log_likelihoods

MIN_FOLDS = 4


def make_folds(foods: Sequence[str], folds: int | None = None,
               seed: int = 0) -> tuple[tuple[str, ...], ...]:
    """Leave-one-food-out (``folds`` None), or ``folds`` groups of foods.

    Raises:
        ConfigError: ``folds`` < 4 or more than the foods.
    """
    foods = tuple(foods)
    if folds is None:
        return tuple((f,) for f in foods)
    if not MIN_FOLDS <= folds <= len(foods):
        raise ConfigError(f"folds must be in [{MIN_FOLDS}, {len(foods)}] (the foods), got {folds}")
    order = np.random.default_rng(seed).permutation(len(foods))
    return tuple(tuple(foods[i] for i in sorted(order[k::folds])) for k in range(folds))


@dataclass(frozen=True)
class Fold:
    """One fold: the held-out foods, the point chosen on the others, its held-out score."""

    held_out: tuple[str, ...]
    chosen: int  # the evaluation's index
    params: dict[str, float]
    train_log_likelihood: float
    held_out_log_likelihood: float

    def to_json_dict(self) -> dict[str, object]:
        return {"held_out": list(self.held_out), "chosen_evaluation": self.chosen,
                "params": self.params, "train_log_likelihood": self.train_log_likelihood,
                "held_out_log_likelihood": self.held_out_log_likelihood}


@dataclass(frozen=True)
class CrossValidation:
    """The folds, the cross-validated and the in-sample figures."""

    folds: tuple[Fold, ...]
    cross_validated: Figures
    in_sample: Figures
    in_sample_best: int  # the evaluation's index
    predicted_cells: tuple[Cell, ...]  # each held-out cell as its fold's point simulated it
    evaluations: int


def _food_sums(evaluation: Evaluation, foods: set[str]) -> float:
    lls = log_likelihoods(evaluation.cells)
    return float(sum(ll for c, ll in zip(evaluation.cells, lls) if c.food in foods))


def choose_point(evaluations: Sequence[Evaluation], train: set[str]) -> Evaluation:
    """The evaluation of largest log-likelihood on the ``train`` foods' cells (first of equals)."""
    return max(evaluations, key=lambda e: (_food_sums(e, train), -e.index))


def cross_validate(evaluations: Sequence[Evaluation], folds: int | None = None,
                   seed: int = 0) -> CrossValidation:
    """Score every fold (module docstring).

    Raises:
        CalibrationError: no evaluation, or evaluations over different cells.
        ConfigError: a bad number of folds, or fewer than two foods.
    """
    if not evaluations:
        raise CalibrationError("the study has no evaluation to cross-validate")
    keys = [c.key for c in evaluations[0].cells]
    if any([c.key for c in e.cells] != keys for e in evaluations):
        raise CalibrationError("the evaluations do not share their cells (edited study?)")
    foods = tuple(dict.fromkeys(k[0] for k in keys))
    if len(foods) < 2:
        raise ConfigError(f"cross-validation over foods needs at least 2 foods, got {len(foods)}")
    out_folds, predicted = [], {}
    for held in make_folds(foods, folds, seed):
        train = set(foods) - set(held)
        point = choose_point(evaluations, train)
        cells = [c for c in point.cells if c.food in held]
        predicted.update({c.key: c for c in cells})
        out_folds.append(Fold(held, point.index, point.params, _food_sums(point, train),
                              float(log_likelihoods(cells).sum())))
    cells = tuple(predicted[k] for k in keys)
    best = best_evaluation(evaluations)
    return CrossValidation(tuple(out_folds), figures(cells), figures(best.cells), best.index,
                           cells, len(evaluations))


__all__ = ["MIN_FOLDS", "CrossValidation", "Fold", "choose_point", "cross_validate",
           "make_folds"]

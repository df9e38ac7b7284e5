"""Folds over foods, the per-fold choice on training foods only, and the figures."""

from __future__ import annotations

import pytest

from biteband_sim.errors import ConfigError
from biteband_sim.fitting.cells import Cell
from biteband_sim.fitting.cross_validation import cross_validate, make_folds
from biteband_sim.fitting.evaluations import Evaluation

FOODS = ("apple", "banana", "carrot", "grape")


def _point(index: int, sim: dict[str, int]) -> Evaluation:
    """A point whose cells of food f simulate sim[f] successes of 10 in VS-0 and 5 in TA-0."""
    cells = []
    for food in FOODS:
        cells.append(Cell(food, "isolated", "VS-0", 8, 10, sim[food], 10))
        cells.append(Cell(food, "isolated", "TA-0", 3, 10, 5, 10))
    return Evaluation(index, index, {"grip_scale": 1.0 + index}, tuple(cells))


def test_leave_one_food_out_has_one_fold_per_food():
    assert make_folds(FOODS) == (("apple",), ("banana",), ("carrot",), ("grape",))


def test_k_folds_deal_every_food_once_and_depend_on_the_seed_only():
    foods = tuple(f"f{i}" for i in range(12))
    folds = make_folds(foods, 4, seed=1)
    assert len(folds) == 4 and sorted(f for fold in folds for f in fold) == sorted(foods)
    assert folds == make_folds(foods, 4, seed=1) and {len(f) for f in folds} == {3}


@pytest.mark.parametrize("k", [3, 5])
def test_too_few_or_too_many_folds_are_refused(k):
    with pytest.raises(ConfigError, match=r"folds must be in \[4, 4\]"):
        make_folds(FOODS, k)


def test_each_fold_chooses_its_point_on_the_training_foods_only():
    # Point 0 fits apple (8/10) but nothing else; point 1 fits every other food.
    p0 = _point(0, {"apple": 8, "banana": 0, "carrot": 0, "grape": 0})
    p1 = _point(1, {"apple": 0, "banana": 8, "carrot": 8, "grape": 8})
    cv = cross_validate([p0, p1])
    chosen = {fold.held_out: fold.chosen for fold in cv.folds}
    # Holding apple out, the others pick point 1 and apple is scored badly by it; holding out
    # banana, point 1 still wins on apple+carrot+grape (2 foods to 1).
    assert chosen == {("apple",): 1, ("banana",): 1, ("carrot",): 1, ("grape",): 1}
    apple = [c for c in cv.predicted_cells if c.food == "apple" and c.action == "VS-0"][0]
    assert apple.sim_successes == 0
    assert cv.in_sample_best == 1
    assert cv.cross_validated.log_likelihood <= cv.in_sample.log_likelihood + 1e-12


def test_the_figures_are_taken_over_the_held_out_cells():
    p = _point(0, {"apple": 8, "banana": 8, "carrot": 8, "grape": 8})
    cv = cross_validate([p])
    assert cv.cross_validated.mae == pytest.approx(0.1)  # VS-0 exact, TA-0 0.5 vs 0.3
    assert cv.cross_validated.best_agree == 4 and cv.cross_validated.foods == 4
    assert cv.cross_validated.cells == 8


def test_one_food_cannot_be_cross_validated():
    p = Evaluation(0, 0, {}, (Cell("apple", "isolated", "VS-0", 1, 2, 1, 2),))
    with pytest.raises(ConfigError, match="at least 2 foods"):
        cross_validate([p])

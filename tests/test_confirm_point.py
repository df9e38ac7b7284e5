"""experiments/confirm_point.py: a stored point scored on another draw, beside its floor."""

from __future__ import annotations

from script_loader import load_script

from biteband_sim.fitting.cells import Cell
from biteband_sim.fitting.evaluations import Evaluation


def _script():
    return load_script("confirm_point")


class _Model:
    seed = 1

    def __init__(self, counts):
        self.counts, self.asked = counts, []

    def simulate(self, params, keys, scratch=None):
        self.asked.append((params, tuple(keys)))
        return {k: self.counts[k] for k in keys}


def test_the_point_is_re_simulated_on_its_cells_and_scored_beside_the_floor():
    confirm = _script()
    cells = (Cell("apple", "isolated", "VS-0", 7, 10, 5, 5),
             Cell("apple", "wall", "VS-0", 2, 10, 5, 5),
             Cell("carrot", "isolated", "TA-0", 0, 10, 1, 5))
    evaluation = Evaluation(3, 3, {"grip_scale": 0.5, "positioning_error_scale": 0.4}, cells)
    model = _Model({c.key: (c.sim_successes, c.sim_counted) for c in cells})
    same = confirm.confirm(evaluation, model)
    assert same["study_seed"] == same["new_seed"]
    params, keys = model.asked[0]
    assert params.grip_scale == 0.5 and params.positioning_error_scale == 0.4
    assert keys == tuple(c.key for c in cells)
    assert set(same["new_seed_floor"]) >= {"mae", "log_likelihood"}
    better = confirm.confirm(evaluation, _Model({cells[0].key: (4, 5), cells[1].key: (1, 5),
                                                 cells[2].key: (0, 5)}))
    assert better["new_seed"]["log_likelihood"] > better["study_seed"]["log_likelihood"]


def test_a_point_is_compared_with_the_first_food_by_food_with_its_simulation_spread():
    confirm = _script()
    base = (Cell("apple", "isolated", "VS-0", 2, 10, 10, 10),
            Cell("carrot", "isolated", "TA-0", 0, 10, 0, 10))
    other = (Cell("apple", "isolated", "VS-0", 2, 10, 3, 10),
             Cell("carrot", "isolated", "TA-0", 0, 10, 1, 10))
    result = confirm.paired(base, other, draws=500, seed=3)
    assert result["foods"] == 2 and result["foods_raised"] == 1
    assert result["by_food"]["apple"] > 0 > result["by_food"]["carrot"]
    assert abs(result["delta_log_likelihood"] - sum(result["by_food"].values())) < 1e-9
    assert result["sim_sd"] > 0
    assert confirm.paired(base, base, draws=500, seed=3)["delta_log_likelihood"] == 0

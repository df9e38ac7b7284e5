"""The noise floor of each figure, on synthetic cells."""

from __future__ import annotations

import pytest

from biteband_sim.evaluation.noise_floor import RealCell, perfect_simulator_floor
from biteband_sim.fitting.cells import Cell
from biteband_sim.fitting.floor import noise_floor

CELLS = tuple(Cell(food, "isolated", action, k, 10, 0, 30)
              for food, ks in (("apple", (9, 5, 2)), ("carrot", (3, 8, 6)), ("grape", (10, 1, 4)))
              for action, k in zip(("VS-0", "TV-0", "TA-0"), ks))


def test_the_mae_floor_is_the_success_tables_on_the_same_draws():
    floor = noise_floor(CELLS, draws=300, seed=4)
    table = perfect_simulator_floor([RealCell(c.food, c.action, c.real_successes, 10, 0, 30)
                                     for c in CELLS], draws=300, seed=4)
    assert floor["mae"].mean == pytest.approx(table.mean, rel=1e-12)


def test_every_figure_has_a_floor_in_its_range_and_the_same_seed_repeats_it():
    floor = noise_floor(CELLS, draws=300, seed=4)
    assert set(floor) == {"log_likelihood", "mae", "spearman", "best_agree"}
    assert floor["log_likelihood"].mean < 0 and 0 < floor["mae"].mean < 0.2
    assert 0.5 < floor["spearman"].mean <= 1 and floor["best_agree"].q95 <= 3
    assert floor["spearman"].q05 <= floor["spearman"].mean <= floor["spearman"].q95
    assert noise_floor(CELLS, draws=300, seed=4) == floor

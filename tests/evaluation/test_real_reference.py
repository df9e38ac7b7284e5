"""The real robot's rows on other backgrounds as a prediction of one background's rows."""

from __future__ import annotations

import json

import pytest
from script_loader import load_script

from biteband_sim.calibration.real_trials import load_real_rates
from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.noise_floor import RealCell
from biteband_sim.evaluation.real_reference import cross_background


def _cell(food: str, action: str, background: str, sim: tuple[int, int]) -> RealCell:
    """A cell with the real counts of ``background`` and ``sim`` = (successes, counted)."""
    real = load_real_rates((background,))
    return RealCell(food, action, real.successes[food][action], real.trials[food][action], *sim)


def _counts(food: str, action: str, *backgrounds: str) -> tuple[int, int]:
    real = load_real_rates(backgrounds)
    return real.successes[food][action], real.trials[food][action]


def test_each_cell_is_predicted_by_the_other_backgrounds_pooled_and_by_all_rows():
    cells = [_cell("apple", "VS-0", "isolated", (30, 30)),
             _cell("carrot", "VS-90", "isolated", (15, 30))]
    ref = cross_background(cells, "isolated")
    assert ref.others == ("wall", "lettuce") and ref.cells == 2
    other, every, table = [], [], []
    for c in cells:
        k, n = _counts(c.food, c.action, "wall", "lettuce")
        ka, na = _counts(c.food, c.action, "isolated", "wall", "lettuce")
        assert na == n + c.real_trials  # the three backgrounds' rows partition the cell's
        other.append(abs(k / n - c.real_rate))
        every.append(abs(ka / na - c.real_rate))
        table.append(abs(c.sim_rate - c.real_rate))
    assert ref.other_mae == pytest.approx(sum(other) / 2)
    assert ref.all_mae == pytest.approx(sum(every) / 2)
    assert ref.table_mae == pytest.approx(sum(table) / 2)
    assert ref.other_mae > 0.0  # apple VS-0: 0.7 on the bare plate, 0.45 elsewhere


def test_cells_without_trials_on_the_other_backgrounds_are_left_out():
    # Pineapple TV-0 was tried on the bare plate only.
    assert _counts("pineapple", "TV-0", "isolated")[1] > 0
    with_other = _cell("apple", "TA-90", "isolated", (30, 30))
    ref = cross_background([with_other, _cell("pineapple", "TV-0", "isolated", (0, 30))],
                           "isolated")
    assert ref.cells == 1
    assert ref.table_mae == pytest.approx(abs(1.0 - with_other.real_rate))
    with pytest.raises(ConfigError, match="no cell of the table has real trials on wall"):
        cross_background([_cell("pineapple", "TV-0", "isolated", (0, 30))], "isolated")
    with pytest.raises(ConfigError, match="valid: isolated, wall, lettuce"):
        cross_background([with_other], "plate")


def test_the_floor_script_prints_the_reference_for_one_table_only(tmp_path, capsys):
    k, n = _counts("apple", "VS-0", "isolated")
    doc = {"config": {}, "rates": {"apple": {"VS-0": 1.0}},
           "outcomes": {"apple": {"VS-0": {"success": 30, "failure": 0, "discarded": 0}}},
           "real": {"apple": {"VS-0": k / n}}, "real_trials": {"apple": {"VS-0": n}},
           "real_backgrounds": ["isolated"]}
    path = tmp_path / "bare.json"
    path.write_text(json.dumps(doc))
    wall = {**doc, "config": {"background": "wall"}, "real_backgrounds": ["wall"]}
    wall_path = tmp_path / "wall.json"
    wall_path.write_text(json.dumps(wall))
    module = load_script("mae_floor")
    assert module.main([str(path), "--draws", "50"]) == 0
    assert "prediction of its isolated rows, over the 1 cells" in capsys.readouterr().out
    assert module.main([str(path), str(wall_path), "--draws", "50"]) == 0
    assert "prediction of its" not in capsys.readouterr().out
    # A table whose cells were tried on the bare plate only still gets its floor.
    k, n = _counts("pineapple", "TV-0", "isolated")
    only_bare = {**doc, "rates": {"pineapple": {"TV-0": 1.0}},
                 "outcomes": {"pineapple": {"TV-0": {"success": 30, "failure": 0,
                                                      "discarded": 0}}},
                 "real": {"pineapple": {"TV-0": k / n}},
                 "real_trials": {"pineapple": {"TV-0": n}}}
    path.write_text(json.dumps(only_bare))
    assert module.main([str(path), "--draws", "50"]) == 0
    out = capsys.readouterr().out
    assert "a perfect simulator's MAE" in out and "prediction of its" not in out

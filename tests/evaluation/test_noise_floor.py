"""The perfect simulator's MAE floor and the per-cell test against the real counts."""

from __future__ import annotations

import json

import numpy as np
import pytest
from script_loader import load_script

from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.noise_floor import (
    RealCell,
    format_floor,
    perfect_simulator_floor,
    table_cells,
)


def _doc(cells: dict[tuple[str, str], tuple[int, int, float, int]]) -> dict[str, object]:
    """A success-table document: per (food, action) sim successes, failures, real rate, real n."""
    outcomes: dict[str, dict[str, dict[str, int]]] = {}
    real: dict[str, dict[str, float]] = {}
    trials: dict[str, dict[str, int]] = {}
    for (food, action), (s, f, r, n) in cells.items():
        outcomes.setdefault(food, {})[action] = {"success": s, "failure": f, "discarded": 0}
        real.setdefault(food, {})[action] = r
        trials.setdefault(food, {})[action] = n
    rates = {f: {a: c["success"] / max(1, c["success"] + c["failure"]) for a, c in row.items()}
             for f, row in outcomes.items()}
    return {"rates": rates, "outcomes": outcomes, "real": real, "real_trials": trials,
            "real_backgrounds": ["isolated"]}


def test_one_cell_floor_matches_the_posterior_mean() -> None:
    # Real 0 of 10: the observed rate is 0, so the expected |sim - 0| is the posterior mean of
    # the true rate, 0.5 / 11 under Jeffreys' prior and 1 / 12 under the uniform one.
    cell = [RealCell("apple", "TA-0", 0, 10, 0, 30)]
    jeffreys = perfect_simulator_floor(cell, draws=200_000, seed=1)
    uniform = perfect_simulator_floor(cell, draws=200_000, seed=1, prior="uniform")
    assert jeffreys.mean == pytest.approx(0.5 / 11, rel=0.02)
    assert uniform.mean == pytest.approx(1 / 12, rel=0.02)


def test_the_floor_grows_with_fewer_real_trials_and_is_seeded() -> None:
    ten = [RealCell("f", "VS-0", 5, 10, 15, 30)] * 5
    five = [RealCell("f", "VS-0", 2, 5, 15, 30)] * 5
    a, b = perfect_simulator_floor(ten, 5000, seed=3), perfect_simulator_floor(ten, 5000, seed=3)
    assert np.array_equal(a.draws_mae, b.draws_mae)
    assert perfect_simulator_floor(five, 5000, seed=3).mean > a.mean + 0.02


def test_a_right_table_fits_and_a_wrong_one_does_not() -> None:
    right = _doc({("apple", "VS-0"): (21, 9, 0.7, 10), ("banana", "TA-0"): (6, 24, 0.2, 10),
                  ("grape", "VS-0"): (24, 6, 0.8, 5)})
    wrong = _doc({("apple", "VS-0"): (0, 30, 0.7, 10), ("banana", "TA-0"): (30, 0, 0.2, 10),
                  ("grape", "VS-0"): (0, 30, 0.8, 5)})
    fit = perfect_simulator_floor(table_cells(right), 5000)
    off = perfect_simulator_floor(table_cells(wrong), 5000)
    assert fit.observed_mae == pytest.approx(0.0)
    assert fit.p_value == 1.0
    assert off.observed_mae == pytest.approx((0.7 + 0.8 + 0.8) / 3)
    assert off.p_value == 0.0
    assert all(c.p_value > 0.05 for c in fit.cells)
    assert {c.food for c in off.cells if c.p_value < 0.05} == {"apple", "banana", "grape"}
    text = format_floor(off)
    assert "3 of 3 cells differ" in text and "none of the draws" in text


def test_cells_follow_the_table_mae_definition() -> None:
    # A cell with every attempt discarded and one without real data are left out.
    doc = _doc({("apple", "VS-0"): (3, 7, 0.5, 10), ("carrot", "TA-0"): (0, 0, 0.0, 10)})
    doc["outcomes"]["apple"]["TV-0"] = {"success": 1, "failure": 0, "discarded": 0}
    cells = table_cells(doc)
    assert [(c.food, c.action, c.real_successes, c.sim_counted) for c in cells] == [
        ("apple", "VS-0", 5, 10)]


def test_bad_input_is_refused() -> None:
    with pytest.raises(ConfigError, match="prior must be one of"):
        perfect_simulator_floor([RealCell("a", "VS-0", 1, 10, 1, 10)], prior="flat")
    with pytest.raises(ConfigError, match="real_trials"):
        table_cells({"real": {}, "outcomes": {}})
    with pytest.raises(ConfigError, match="no cell"):
        table_cells(_doc({("carrot", "TA-0"): (0, 0, 0.0, 10)}))


def _script():
    return load_script("mae_floor")


def test_script_writes_json_and_rejects_bad_input(tmp_path, capsys) -> None:
    table = tmp_path / "t.json"
    table.write_text(json.dumps(_doc({("apple", "VS-0"): (30, 0, 0.7, 10)})))
    out = tmp_path / "floor.json"
    assert _script().main([str(table), "--draws", "200", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["cells"] == 1 and doc["draws"] == 200
    assert doc["observed_mae"] == pytest.approx(0.3)
    capsys.readouterr()
    assert _script().main([str(tmp_path / "missing.json")]) == 2
    assert _script().main([str(table), "--goal", "2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("error: ") for line in err)


def test_best_strategy_agreement_follows_the_table_rule() -> None:
    # apple: the real best (VS-0, 10 of 10) is clear; the table picks TA-0, whose real rate is
    # outside VS-0's Wilson interval. banana: the table's best (TA-0) is the real best.
    doc = _doc({("apple", "VS-0"): (0, 30, 1.0, 10), ("apple", "TA-0"): (30, 0, 0.0, 10),
                ("banana", "VS-0"): (1, 29, 0.0, 10), ("banana", "TA-0"): (25, 5, 0.9, 10)})
    floor = perfect_simulator_floor(table_cells(doc), 4000)
    assert floor.foods == 2 and floor.observed_agree == 1
    # A simulator with the real rates nearly always picks both foods' clear best strategies.
    assert floor.draws_agree.mean() > 1.9
    assert "1 of 2 foods" in format_floor(floor)

"""Success tables of several backgrounds pooled against the real rows of all of them."""

from __future__ import annotations

import json

import pytest
from script_loader import load_script

from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.pooled import pool_tables, table_background


def _doc(background: str | None, cells: dict[tuple[str, str], tuple[int, int, float, int]],
         real_backgrounds: list[str] | None = None) -> dict[str, object]:
    """A success-table document simulated on ``background`` (None: written before the option):
    per (food, action) simulated successes, failures, the real rate and the real trials."""
    outcomes: dict[str, dict[str, dict[str, int]]] = {}
    real: dict[str, dict[str, float]] = {}
    trials: dict[str, dict[str, int]] = {}
    for (food, action), (s, f, r, n) in cells.items():
        outcomes.setdefault(food, {})[action] = {"success": s, "failure": f, "discarded": 0}
        if n:
            real.setdefault(food, {})[action] = r
            trials.setdefault(food, {})[action] = n
    rates = {f: {a: c["success"] / max(1, c["success"] + c["failure"]) for a, c in row.items()}
             for f, row in outcomes.items()}
    config = {} if background is None else {"background": background}
    rows = real_backgrounds or [background or "isolated"]
    return {"config": config, "rates": rates, "outcomes": outcomes, "real": real,
            "real_trials": trials, "real_backgrounds": rows}


def test_each_cell_sums_the_simulated_and_real_counts_of_the_backgrounds_it_has():
    bare = _doc(None, {("apple", "VS-0"): (30, 0, 0.7, 10),
                       ("banana", "TA-0"): (29, 1, 0.2, 10)})
    wall = _doc("wall", {("apple", "VS-0"): (27, 3, 0.2, 10),
                         ("banana", "TA-0"): (30, 0, 0.9, 10)})
    # The bed has apple VS-0 attempts but no real trials of it, and no counted banana attempt.
    bed = _doc("lettuce", {("apple", "VS-0"): (20, 10, 0.0, 0),
                           ("banana", "TA-0"): (0, 0, 0.6, 10)})
    cells = {(c.food, c.action): c for c in pool_tables([bare, wall, bed])}
    apple, banana = cells[("apple", "VS-0")], cells[("banana", "TA-0")]
    assert (apple.sim_successes, apple.sim_counted) == (57, 60)
    assert (apple.real_successes, apple.real_trials) == (9, 20)
    assert (banana.sim_successes, banana.sim_counted) == (59, 60)
    assert (banana.real_successes, banana.real_trials) == (11, 20)
    assert banana.real_rate == pytest.approx(0.55) and banana.sim_rate == pytest.approx(59 / 60)


def test_a_table_written_before_the_background_option_is_the_bare_plates():
    assert table_background(_doc(None, {("apple", "VS-0"): (1, 0, 1.0, 10)})) == "isolated"
    assert table_background(_doc("wall", {("apple", "VS-0"): (1, 0, 1.0, 10)})) == "wall"


def test_pooling_refuses_two_tables_of_one_background_and_foreign_real_rows():
    a = _doc("wall", {("apple", "VS-0"): (1, 0, 1.0, 10)})
    with pytest.raises(ConfigError, match="two tables"):
        pool_tables([a, a])
    scored_elsewhere = _doc("wall", {("apple", "VS-0"): (1, 0, 1.0, 10)},
                            real_backgrounds=["isolated", "wall", "lettuce"])
    with pytest.raises(ConfigError, match="own background"):
        pool_tables([scored_elsewhere])
    with pytest.raises(ConfigError, match="at least one"):
        pool_tables([])
    with pytest.raises(ConfigError, match="no cell"):
        pool_tables([_doc("lettuce", {("apple", "VS-0"): (0, 0, 0.5, 10)})])


def test_the_floor_script_pools_several_tables(tmp_path, capsys):
    paths = []
    for name, cell in (("isolated", (30, 0, 0.5, 10)), ("wall", (0, 30, 0.5, 10))):
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(_doc(name, {("apple", "VS-0"): cell})))
        paths.append(str(path))
    module = load_script("mae_floor")
    out = tmp_path / "floor.json"
    assert module.main([*paths, "--draws", "100", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    # Each table alone is 0.5 off its real rate; pooled, 30 of 60 against 10 of 20.
    assert doc["cells"] == 1 and doc["observed_mae"] == pytest.approx(0.0)
    capsys.readouterr()
    assert module.main([paths[0], paths[0]]) == 2
    assert "two tables" in capsys.readouterr().err

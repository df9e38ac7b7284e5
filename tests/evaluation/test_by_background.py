"""A data set's rates against the real robot per background."""

from __future__ import annotations


import pandas as pd
import pytest
from script_loader import load_script

from biteband_sim.calibration import load_real_rates
from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.by_background import (
    background_cells,
    format_scores,
    score_backgrounds,
)


def _rows(spec: list[tuple[str, str, str, int, int, int]]) -> pd.DataFrame:
    """Rows per (food, background, action): successes, failures, discards."""
    rows = []
    for food, background, action, s, f, d in spec:
        rows += [(food, background, action, "success", False)] * s
        rows += [(food, background, action, "failure", False)] * f
        rows += [(food, background, action, "discarded", True)] * d
    return pd.DataFrame(rows, columns=["food", "background", "action", "outcome", "discarded"])


def test_cells_take_the_real_counts_of_their_own_background() -> None:
    wall = load_real_rates(("wall",))
    lettuce = load_real_rates(("lettuce",))
    table = _rows([("apple", "wall", "VS-0", 5, 15, 3), ("apple", "lettuce", "VS-0", 20, 0, 0),
                   ("apple", "wall", "TV-0", 0, 0, 4)])
    cells = background_cells(table, "wall")
    assert [(c.food, c.action) for c in cells] == [("apple", "VS-0")]  # TV-0: all discarded
    (c,) = cells
    assert (c.sim_successes, c.sim_counted) == (5, 20)
    assert (c.real_successes, c.real_trials) == (wall.successes["apple"]["VS-0"],
                                                 wall.trials["apple"]["VS-0"])
    (d,) = background_cells(table, "lettuce")
    assert d.real_rate == pytest.approx(lettuce.rate("apple", "VS-0"))


def test_scores_per_background_and_the_cells_off() -> None:
    real = load_real_rates(("wall",))
    n = real.trials["apple"]["VS-0"]
    k = real.successes["apple"]["VS-0"]
    # The wall cell matches the real rate exactly; the isolated one is as far off as it can be.
    iso = load_real_rates(("isolated",))
    iso_rate = iso.rate("apple", "VS-90")
    wrong = (0, 30) if iso_rate >= 0.5 else (30, 0)
    table = _rows([("apple", "wall", "VS-0", 3 * k, 3 * (n - k), 0),
                   ("apple", "isolated", "VS-90", *wrong, 0)])
    scores = score_backgrounds(table, draws=2000)
    assert [s.background for s in scores] == ["isolated", "wall"]
    by = {s.background: s for s in scores}
    assert by["wall"].floor.observed_mae == pytest.approx(0.0)
    assert by["wall"].off(0.05) == []
    assert by["isolated"].floor.observed_mae == pytest.approx(max(iso_rate, 1 - iso_rate))
    assert [c.action for c in by["isolated"].off(0.05)] == ["VS-90"]
    text = format_scores(scores)
    assert "isolated: sim (n) / real (n), p" in text and "wall:" not in text


def test_no_real_cell_is_refused() -> None:
    with pytest.raises(ConfigError, match="no attempt in a cell with real trials"):
        score_backgrounds(_rows([("kiwi", "isolated", "VS-0", 3, 3, 0)]))


def test_script_rejects_a_missing_data_set(tmp_path, capsys) -> None:
    module = load_script("backgrounds_vs_real")
    assert module.main([str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")

"""Comparing two success tables: Fisher p-values, common-cell errors, bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from script_loader import load_script

from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.compare import (
    compare_tables,
    fisher_exact_p,
    format_comparison,
    load_table,
)


def _table(outcomes: dict[str, dict[str, tuple[int, int]]], real: dict[str, dict[str, float]],
           best: int = 0, seed: int = 0, trials: int = 10) -> dict[str, object]:
    """A minimal success-table document: outcomes as (successes, failures) per cell."""
    out = {f: {a: {"success": s, "failure": n, "discarded": 0} for a, (s, n) in row.items()}
           for f, row in outcomes.items()}
    rates = {f: {a: (s / (s + n) if s + n else None) for a, (s, n) in row.items()}
             for f, row in outcomes.items()}
    return {"config": {"seed": seed, "trials": trials}, "rates": rates, "outcomes": out,
            "real": real, "real_backgrounds": ["isolated"], "best_agree_count": best}


def test_fisher_matches_reference_values() -> None:
    # 3/10 against 8/10: the textbook two-sided value (R's fisher.test gives 0.06978).
    assert fisher_exact_p(3, 10, 8, 10) == pytest.approx(0.069779, abs=1e-5)
    # 10/10 against 0/10: only the two extreme tables, 2 / C(20, 10).
    assert fisher_exact_p(10, 10, 0, 10) == pytest.approx(2 / math.comb(20, 10), rel=1e-9)
    assert fisher_exact_p(3, 10, 8, 10) == pytest.approx(fisher_exact_p(8, 10, 3, 10))
    assert fisher_exact_p(5, 10, 5, 10) == pytest.approx(1.0)
    assert fisher_exact_p(0, 0, 3, 4) == 1.0  # nothing counted on one side
    with pytest.raises(ValueError):
        fisher_exact_p(11, 10, 0, 10)


def test_errors_cover_only_cells_both_tables_counted() -> None:
    real = {"apple": {"VS-0": 0.7, "TA-0": 0.1}, "banana": {"TA-0": 0.2}}
    base = _table({"apple": {"VS-0": (10, 0), "TA-0": (0, 0)}, "banana": {"TA-0": (9, 1)}},
                  real, best=1)
    new = _table({"apple": {"VS-0": (7, 3), "TA-0": (1, 4)}, "banana": {"TA-0": (2, 8)}},
                 real, best=2)
    cmp = compare_tables(base, new)
    # apple TA-0 has no rate in the base table, so neither error counts it.
    assert cmp.real_cells == 2
    assert cmp.summed_error("base") == pytest.approx(0.3 + 0.7)
    assert cmp.summed_error("new") == pytest.approx(0.0 + 0.0)
    assert cmp.mae("base") == pytest.approx(0.5) and cmp.mae("new") == pytest.approx(0.0)
    assert (cmp.base_best_agree, cmp.new_best_agree, cmp.paired) == (1, 2, True)
    banana = next(c for c in cmp.cells if c.food == "banana")
    assert banana.changed and banana.p_value == pytest.approx(fisher_exact_p(9, 10, 2, 10))
    text = format_comparison(cmp)
    assert "banana" in text and "3 of 3 cells changed" in text
    assert "MAE 0.500 -> 0.000" in text


def test_unchanged_cells_are_listed_only_on_request() -> None:
    real = {"apple": {"VS-0": 0.7}}
    t = _table({"apple": {"VS-0": (10, 0), "VS-90": (4, 6)}}, real)
    cmp = compare_tables(t, t)
    assert not any(c.changed for c in cmp.cells)
    assert "VS-90" not in format_comparison(cmp)
    assert "VS-90" in format_comparison(cmp, show_all=True)
    unpaired = compare_tables(t, _table({"apple": {"VS-0": (10, 0)}}, real, seed=1))
    assert not unpaired.paired and len(unpaired.cells) == 1


def test_tables_scored_against_other_rows_or_disjoint_do_not_compare() -> None:
    real = {"apple": {"VS-0": 0.7}}
    a = _table({"apple": {"VS-0": (10, 0)}}, real)
    b = dict(a, real_backgrounds=["isolated", "wall"])
    with pytest.raises(ConfigError, match="different real rows"):
        compare_tables(a, b)
    with pytest.raises(ConfigError, match="share no"):
        compare_tables(a, _table({"banana": {"VS-0": (1, 9)}}, real))


def test_load_table_rejects_what_is_not_a_table(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such file"):
        load_table(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ConfigError, match="not readable JSON"):
        load_table(bad)
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"rates": {}}))
    with pytest.raises(ConfigError, match="missing outcomes, real, real_backgrounds"):
        load_table(other)


def _script():
    return load_script("compare_tables")


def test_script_writes_json_and_fails_cleanly(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    real = {"apple": {"VS-0": 0.7}}
    base, new = tmp_path / "base.json", tmp_path / "new.json"
    base.write_text(json.dumps(_table({"apple": {"VS-0": (10, 0)}}, real)))
    new.write_text(json.dumps(_table({"apple": {"VS-0": (6, 4)}}, real)))
    out = tmp_path / "cmp.json"
    main = _script().main
    assert main([str(base), str(new), "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["mae"]["base"] == pytest.approx(0.3) and doc["mae"]["new"] == pytest.approx(0.1)
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []
    capsys.readouterr()
    assert main([str(base), str(tmp_path / "nope.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such file" in err[0]
    assert main([str(base), str(new), "--alpha", "2"]) == 2
    assert main([str(base), str(new), "--json", str(tmp_path / "no" / "dir.json")]) == 2

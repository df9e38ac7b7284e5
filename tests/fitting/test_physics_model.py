"""The physics model: runs grouped by background and strategies, and one real evaluation."""

from __future__ import annotations

import json

import pytest

from biteband_sim.cli import main
from biteband_sim.fitting.physics_model import run_groups


def test_runs_group_the_foods_that_share_their_strategies_per_background():
    keys = [("banana", "wall", "VS-0"), ("apple", "isolated", "VS-0"),
            ("apple", "isolated", "TA-0"), ("carrot", "isolated", "VS-0"),
            ("carrot", "isolated", "TA-0"), ("banana", "isolated", "VS-0")]
    assert run_groups(keys) == [("isolated", ("VS-0", "TA-0"), ("apple", "carrot")),
                                ("isolated", ("VS-0",), ("banana",)),
                                ("wall", ("VS-0",), ("banana",))]


@pytest.mark.slow
def test_a_small_real_calibration_and_its_cross_validation_run_end_to_end(tmp_path, capsys):
    study = tmp_path / "study"
    code = main(["calibrate", "--out", str(study), "--foods", "banana,carrot", "--backgrounds",
                 "isolated", "--actions", "VS-0", "--trials", "1", "--evaluations", "2",
                 "--params", "grip_scale", "--workers", "1", "--no-progress"])
    assert code == 0, capsys.readouterr().err
    lines = (study / "evaluations.jsonl").read_text().splitlines()
    cells = [json.loads(line)["cells"] for line in lines]
    assert [[c[:3] for c in e] for e in cells] == [[["banana", "isolated", "VS-0"],
                                                    ["carrot", "isolated", "VS-0"]]] * 2
    assert all(c[6] <= 1 for e in cells for c in e)  # one trial a cell
    assert not (study / "running").exists()
    assert main(["cv", str(study), "--draws", "50"]) == 0
    out = capsys.readouterr().out
    assert "leave-one-food-out, 2 folds, 2 evaluated points" in out
    assert json.loads((study / "cv.json").read_text())["scheme"] == "leave-one-food-out"

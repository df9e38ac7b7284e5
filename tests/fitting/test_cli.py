"""``biteband calibrate`` and ``biteband cv``: bad input is one line and exit status 2."""

from __future__ import annotations

import importlib.util
import json

import pytest

from biteband_sim.cli import main
from biteband_sim.fitting.cli import parse_ranges
from biteband_sim.fitting.search import SearchSpace
from biteband_sim.fitting.study import StudyConfig, run_study
from tests.fitting import synthetic


def _error(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("biteband: error: ")
    return err


@pytest.mark.parametrize("extra, message", [
    (["--params", "grip"], "unknown physics parameter 'grip'"),
    (["--range", "grip_scale=0.1:2"], "range of grip_scale must satisfy"),
    (["--range", "grip_scale"], "--range takes NAME=LOW:HIGH"),
    (["--foods", "kiwi"], "calibration food"),
    (["--backgrounds", "sand"], "background"),
    (["--sampler", "random"], "sampler"),
    (["--evaluations", "0"], "evaluations must be >= 1"),
    (["--trials", "0"], "trials and workers must be >= 1"),
])
def test_bad_calibrate_options_are_one_line_naming_what_is_valid(tmp_path, capsys, extra, message):
    err = _error(capsys, ["calibrate", "--out", str(tmp_path / "s"), *extra])
    assert message in err
    assert not (tmp_path / "s").exists()


@pytest.mark.skipif(importlib.util.find_spec("cmaes") is not None, reason="cmaes is installed")
def test_the_cmaes_sampler_without_cmaes_is_refused(tmp_path, capsys):
    assert "pip install cmaes" in _error(capsys, ["calibrate", "--out", str(tmp_path),
                                                  "--sampler", "cmaes"])


def test_parse_ranges_reads_name_low_high():
    assert parse_ranges(["grip_scale=0.5:2", " aim_error_scale = 1:3"]) == {
        "grip_scale": (0.5, 2.0), "aim_error_scale": (1.0, 3.0)}


def test_cv_of_a_synthetic_study_prints_and_writes_its_report(tmp_path, capsys):
    run_study(tmp_path, StudyConfig(SearchSpace.build(("grip_scale",)), "tpe", 0, 6),
              synthetic.model(), synthetic.target(), plots=False)
    assert main(["cv", str(tmp_path), "--folds", "4", "--draws", "50"]) == 0
    out = capsys.readouterr().out
    assert "| MAE |" in out and "4-fold" in out
    doc = json.loads((tmp_path / "cv.json").read_text())
    assert set(doc["noise_floor"]) == {"log_likelihood", "mae", "spearman", "best_agree"}
    assert len(doc["folds"]) == 4 and (tmp_path / "cv.md").read_text().startswith("Cross-")


def test_cv_of_a_folder_without_a_study_is_refused(tmp_path, capsys):
    assert "no readable config.json" in _error(capsys, ["cv", str(tmp_path)])
    run_study(tmp_path, StudyConfig(SearchSpace.build(("grip_scale",)), "tpe", 0, 2),
              synthetic.model(), synthetic.target(), plots=False)
    assert "folds must be in [4, 6]" in _error(capsys, ["cv", str(tmp_path), "--folds", "9"])

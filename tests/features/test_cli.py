from __future__ import annotations

import json

import numpy as np
import pytest

from biteband_sim.bandit.logged_bites import load_dataset
from biteband_sim.cli import main


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    return err


@pytest.fixture(scope="module")
def cli_checkpoint(tiny_dataset_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_models") / "no_carrot.pt"
    rc = main(["train-featurizer", "--data", str(tiny_dataset_dir), "--exclude", "carrot", "--dim", "8",
               "--epochs", "1", "--threads", "1", "--seed", "2", "--quiet", "--out", str(out)])
    assert rc == 0
    return out


@pytest.mark.slow
def test_train_featurizer_writes_checkpoint_and_model_card(cli_checkpoint, tiny_dataset_dir):
    card = json.loads(cli_checkpoint.with_suffix(".json").read_text())
    assert card["format"] == "biteband-featurizer-card"
    assert card["excluded_foods"] == ["carrot"] and card["dim"] == 8 and card["seed"] == 2
    assert card["data"]["path"] == str(tiny_dataset_dir)
    assert card["checkpoint_bytes"] == cli_checkpoint.stat().st_size < 25e6
    md = cli_checkpoint.with_suffix(".md").read_text()
    assert "| excluded foods | carrot |" in md and "carrot | excluded" in md


@pytest.mark.slow
def test_export_features_writes_the_learners_dataset(cli_checkpoint, tiny_dataset_dir, tmp_path, capsys):
    out = tmp_path / "no_carrot.npz"
    rc = main(["export-features", "--data", str(tiny_dataset_dir), "--checkpoint", str(cli_checkpoint),
               "--quiet", "--out", str(out)])
    assert rc == 0
    assert load_dataset(out).dim == 8
    assert "d = 8" in capsys.readouterr().out


@pytest.mark.parametrize("argv, needle", [
    (["--exclude", "carot"], "unknown food in --exclude 'carot'; valid: apple"),
    (["--exclude", "apple,banana,carrot"], "leaves no food to train on"),
    (["--data", "/nonexistent/attempts"], "does not exist"),
    (["--out", "/nonexistent/dir/x.pt"], "does not exist"),
    (["--epochs", "0"], "epochs must be >= 1"),
])
def test_train_featurizer_refuses_bad_input_in_one_line(tiny_dataset_dir, tmp_path, capsys, argv, needle):
    args = {"--data": str(tiny_dataset_dir), "--out": str(tmp_path / "x.pt")}
    extra = []
    for i in range(0, len(argv), 2):
        if argv[i] in args:
            args[argv[i]] = argv[i + 1]
        else:
            extra += argv[i:i + 2]
    flat = [x for kv in args.items() for x in kv]
    assert main(["train-featurizer", *flat, *extra, "--quiet"]) == 2
    assert needle in _one_error_line(capsys)
    assert not (tmp_path / "x.pt").exists()


@pytest.mark.slow
def test_wrong_dimension_and_corrupt_checkpoints_are_refused_in_one_line(cli_checkpoint, tiny_dataset_dir,
                                                                        tmp_path, capsys):
    base = ["export-features", "--data", str(tiny_dataset_dir), "--out", str(tmp_path / "x.npz"), "--quiet"]
    assert main([*base, "--checkpoint", str(cli_checkpoint), "--dim", "2048"]) == 2
    assert "d = 8, but d = 2048 was asked for" in _one_error_line(capsys)
    bad = tmp_path / "bad.pt"
    bad.write_bytes(cli_checkpoint.read_bytes()[:5000])
    assert main([*base, "--checkpoint", str(bad)]) == 2
    assert "not a featurizer checkpoint" in _one_error_line(capsys)
    assert main([*base, "--checkpoint", str(tmp_path / "missing.pt")]) == 2
    assert "does not exist" in _one_error_line(capsys)


@pytest.mark.slow
def test_featurize_prints_a_finite_vector_of_length_d(cli_checkpoint, capsys):
    pytest.importorskip("mujoco")
    assert main(["featurize", "--checkpoint", str(cli_checkpoint), "--food", "banana", "--seed", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    phi = np.array(out["features"])
    assert out["dim"] == phi.size == 8 and np.all(np.isfinite(phi)) and np.all(phi >= 0)
    assert main(["featurize", "--checkpoint", str(cli_checkpoint), "--food", "banana", "--seed", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["checksum"] == out["checksum"]  # same seed, same context


@pytest.mark.slow
def test_featurize_refuses_an_unknown_food_before_rendering(cli_checkpoint, capsys):
    assert main(["featurize", "--checkpoint", str(cli_checkpoint), "--food", "bananas"]) == 2
    assert "unknown food 'bananas'" in _one_error_line(capsys)

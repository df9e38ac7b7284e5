import json

import pytest

from biteband_sim.online.errors import RunFolderError
from biteband_sim.online.run_folder import FORMAT_NAME, check_run_folder


def _claim(folder, key, experiment="exp1"):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "config.json").write_text(json.dumps(
        {"format": FORMAT_NAME, "experiment_key": key, "config": {"experiment": experiment}}))


def test_a_missing_or_empty_folder_is_used(tmp_path):
    check_run_folder(tmp_path / "new" / "run", "k", force=False)
    assert (tmp_path / "new" / "run").is_dir()
    check_run_folder(tmp_path / "new" / "run", "k", force=False)


def test_a_folder_with_a_different_experiment_is_refused_even_with_force(tmp_path):
    _claim(tmp_path / "run", "other", "exp2")
    with pytest.raises(RunFolderError, match="different experiment, exp2"):
        check_run_folder(tmp_path / "run", "mine", force=True)


def test_the_same_experiment_needs_force(tmp_path):
    _claim(tmp_path / "run", "mine")
    with pytest.raises(RunFolderError, match="--force"):
        check_run_folder(tmp_path / "run", "mine", force=False)
    check_run_folder(tmp_path / "run", "mine", force=True)


def test_a_folder_of_unrelated_files_is_refused(tmp_path):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "notes.txt").write_text("x")
    with pytest.raises(RunFolderError, match="not empty"):
        check_run_folder(tmp_path / "run", "k", force=True)


def test_the_same_experiment_may_be_resumed(tmp_path):
    _claim(tmp_path / "run", "mine")
    with pytest.raises(RunFolderError, match="--resume to finish it or --force"):
        check_run_folder(tmp_path / "run", "mine", force=False)
    check_run_folder(tmp_path / "run", "mine", force=False, resume=True)
    _claim(tmp_path / "other", "theirs")
    with pytest.raises(RunFolderError, match="different experiment"):
        check_run_folder(tmp_path / "other", "mine", force=False, resume=True)

"""The Figs. 2/3 generalization study on a tiny synthetic data set."""

import json

import pytest

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.features.generalization import StudyConfig, run_study, write_outputs

from .conftest import FOODS, tiny_config


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    from biteband_sim.dataset.reader import AttemptDataset
    from biteband_sim.features.synthetic import SyntheticDatasetConfig, write_synthetic_dataset

    root = tmp_path_factory.mktemp("study")
    foods = FOODS + ("grape", "kiwi")
    path = write_synthetic_dataset(root / "data", SyntheticDatasetConfig(foods=foods, n_per_food=24, seed=5))
    config = StudyConfig(study_foods=("banana",), food_counts=(1, 3), attempt_counts=(30, 60),
                         train=tiny_config(epochs=1))
    return run_study(AttemptDataset.open(path), config, log=lambda m: None), root


@pytest.mark.slow
def test_fig2_scores_each_study_food_in_and_out_of_training(study):
    result, _ = study
    row = result["fig2"]["banana"]
    for key in ("in_training_dr", "excluded_dr", "random_dr", "best_fixed_dr"):
        assert isinstance(row[key], float)
    # one network on every food, one without banana, two by food count, two by attempts
    assert [r["label"] for r in result["runs"]] == [
        "all_foods", "without_banana", "1_other_foods", "3_other_foods", "30_attempts", "60_attempts"]


@pytest.mark.slow
def test_fig3_never_trains_on_a_study_food_and_grows_the_training_set(study):
    result, _ = study
    for run in result["runs"][2:]:
        assert "banana" in run["exclude"]
    assert [r["n_foods"] for r in result["fig3_by_foods"]] == [1, 3]
    by_attempts = [r["n_train"] for r in result["fig3_by_attempts"]]
    assert by_attempts == sorted(by_attempts) and by_attempts[0] == 30


@pytest.mark.slow
def test_outputs_are_written(study):
    result, root = study
    paths = write_outputs(result, root / "out")
    assert {p.name for p in paths} == {"generalization.json", "generalization.md",
                                       "generalization_fig2.png", "generalization_fig3.png"}
    assert json.loads((root / "out" / "generalization.json").read_text())["fig2"]
    assert "| banana |" in (root / "out" / "generalization.md").read_text()


def test_bad_study_foods_are_refused():
    with pytest.raises(InvalidChoice):
        StudyConfig(study_foods=("pizza",))
    with pytest.raises(ConfigError):
        StudyConfig(study_foods=())


@pytest.mark.slow
def test_the_trainings_run_as_worker_tasks_with_the_same_results(study, tmp_path):
    from biteband_sim.dataset.reader import AttemptDataset
    from biteband_sim.worker_pool import Backend

    result, root = study
    config = StudyConfig(study_foods=("banana",), food_counts=(1, 3), attempt_counts=(30, 60),
                         train=tiny_config(epochs=1))
    spread = run_study(AttemptDataset.open(root / "data"), config, log=lambda m: None,
                       workers=2, backend=Backend("ray"))
    def timeless(runs):
        return [{k: v for k, v in run.items() if k != "wall_s"} for run in runs]

    assert timeless(spread["runs"]) == timeless(result["runs"])
    assert spread["fig2"] == result["fig2"] and spread["fig3_by_foods"] == result["fig3_by_foods"]

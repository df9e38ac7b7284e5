from __future__ import annotations

import numpy as np
import pytest
import torch

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.features.errors import TrainingDataError
from biteband_sim.features.targets import usable_rows
from biteband_sim.features.train import TrainConfig, split_contexts, train_featurizer

from .conftest import tiny_config


@pytest.mark.slow
def test_tiny_training_run_lowers_the_loss(tiny_dataset):
    result = train_featurizer(tiny_dataset, tiny_config(epochs=6, learning_rate=3e-3), progress=False)
    history = result.report["history"]
    # Margins: with a learning rate of ~0 (batch-norm statistics alone) the validation loss
    # rises by 0.0006 and the training loss falls by 0.001; learning gives 0.013 and 0.022.
    assert result.report["val_loss"] < result.report["initial_val_loss"] - 0.005
    assert history[-1]["train_loss"] < history[0]["train_loss"] - 0.01


@pytest.mark.slow
def test_same_seed_gives_the_same_weights_and_another_seed_does_not(tiny_dataset):
    runs = [train_featurizer(tiny_dataset, tiny_config(seed=s), progress=False) for s in (5, 5, 6)]
    a, b, c = (r.model.state_dict() for r in runs)
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert not all(torch.equal(a[k], c[k]) for k in a)
    assert runs[0].report["history"][-1]["train_loss"] == runs[1].report["history"][-1]["train_loss"]


@pytest.mark.slow
def test_training_restores_the_thread_count(tiny_dataset):
    before = torch.get_num_threads()
    train_featurizer(tiny_dataset, tiny_config(epochs=1, num_threads=2), progress=False)
    assert torch.get_num_threads() == before


def test_split_holds_out_contexts_of_every_food_and_keeps_excluded_apart(tiny_dataset):
    table = tiny_dataset.table
    split, included, excluded = split_contexts(table, tiny_config(exclude=("carrot",), val_fraction=0.2))
    assert included == ("apple", "banana") and excluded == ("carrot",)
    assert not set(split.train) & set(split.val)
    foods = table["food"].to_numpy()
    assert set(foods[split.val]) == {"apple", "banana"}
    assert set(foods[split.excluded]) == {"carrot"}
    keep = usable_rows(table)
    assert set(split.train) | set(split.val) == set(np.flatnonzero(keep & (foods != "carrot")))
    assert keep[split.excluded].all()


def test_max_train_caps_the_training_contexts_and_is_seeded(tiny_dataset):
    a, _, _ = split_contexts(tiny_dataset.table, tiny_config(max_train=20, seed=1))
    b, _, _ = split_contexts(tiny_dataset.table, tiny_config(max_train=20, seed=1))
    assert a.train.size == 20 and np.array_equal(a.train, b.train)


def test_report_has_per_food_validation_and_excluded_greedy_success(trained):
    r = trained.report
    assert set(r["validation"]["per_food"]) == {"apple", "banana"}
    assert set(r["excluded"]["per_food"]) == {"carrot"}
    entry = r["excluded"]["per_food"]["carrot"]
    assert {"greedy_success_dr", "random_success_dr", "best_action_dr", "greedy_success_true"} <= set(entry)
    assert r["excluded_foods"] == ["carrot"] and r["included_foods"] == ["apple", "banana"]
    assert r["timing"]["s_per_epoch_per_1000"] > 0
    assert r["versions"]["torch"] == torch.__version__


def test_unknown_food_in_exclude_is_refused_naming_the_valid_ones():
    with pytest.raises(InvalidChoice, match="valid: apple, banana"):
        TrainConfig(exclude=("carot",))


def test_excluding_every_food_is_refused(tiny_dataset):
    with pytest.raises(TrainingDataError, match="leaves no food"):
        train_featurizer(tiny_dataset, tiny_config(exclude=("apple", "banana", "carrot")), progress=False)


@pytest.mark.parametrize("kw", [dict(epochs=0), dict(batch_size=1), dict(val_fraction=0.0),
                                dict(val_fraction=1.0), dict(max_train=1), dict(num_threads=0), dict(dim=0),
                                dict(seed=-1)])
def test_invalid_training_config_is_refused(kw):
    with pytest.raises(ConfigError):
        TrainConfig(**kw)

"""Shared fixtures of the featurizer tests: a tiny drawn data set and a tiny network."""

from __future__ import annotations

import pytest
import torch

from biteband_sim.features.synthetic import SyntheticDatasetConfig, write_synthetic_dataset
from biteband_sim.features.train import TrainConfig

torch.set_num_threads(1)

FOODS = ("apple", "banana", "carrot")
TINY_WIDTHS = (8, 8, 16, 16, 16)
TINY_DIM = 8


@pytest.fixture(scope="session")
def tiny_dataset_dir(tmp_path_factory):
    """3 foods x 30 attempts, with counterfactual losses."""
    root = tmp_path_factory.mktemp("attempts")
    return write_synthetic_dataset(root, SyntheticDatasetConfig(foods=FOODS, n_per_food=30, all_actions=True, seed=3))


@pytest.fixture(scope="session")
def tiny_dataset(tiny_dataset_dir):
    from biteband_sim.dataset.reader import AttemptDataset

    return AttemptDataset.open(tiny_dataset_dir)


def tiny_config(**kw) -> TrainConfig:
    base = dict(dim=TINY_DIM, widths=TINY_WIDTHS, epochs=2, batch_size=16, num_threads=1, seed=0)
    base.update(kw)
    return TrainConfig(**base)


@pytest.fixture(scope="session")
def trained(tiny_dataset):
    """One tiny training run (carrot excluded) shared by the read-only tests."""
    from biteband_sim.features.train import train_featurizer

    return train_featurizer(tiny_dataset, tiny_config(exclude=("carrot",), epochs=3), progress=False)


@pytest.fixture(scope="session")
def checkpoint_path(trained, tmp_path_factory):
    from biteband_sim.features.checkpoint import save_checkpoint

    path = tmp_path_factory.mktemp("models") / "tiny.pt"
    save_checkpoint(trained.model, trained.meta, path)
    return path

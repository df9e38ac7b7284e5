from __future__ import annotations

import numpy as np
import pytest

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.features.synthetic import SyntheticDatasetConfig, draw_crop, food_success_profile, write_synthetic_dataset


def test_same_seed_writes_the_same_data_set(tmp_path):
    from biteband_sim.dataset.reader import AttemptDataset

    cfg = SyntheticDatasetConfig(foods=("kiwi", "grape"), n_per_food=5, seed=9)
    a = AttemptDataset.open(write_synthetic_dataset(tmp_path / "a", cfg))
    b = AttemptDataset.open(write_synthetic_dataset(tmp_path / "b", cfg))
    assert a.table.drop(columns=["config_hash"]).equals(b.table.drop(columns=["config_hash"]))
    for x, y in zip(a.crops(np.arange(len(a))), b.crops(np.arange(len(b)))):
        np.testing.assert_array_equal(x, y)
    assert len(a) == 10 and set(a.table["food"]) == {"kiwi", "grape"}


def test_crops_have_the_data_set_types_and_the_item_is_raised_above_the_plate():
    rgb, depth_mm = draw_crop("banana", np.random.default_rng(0))
    assert rgb.shape == (144, 144, 3) and rgb.dtype == np.uint8
    assert depth_mm.shape == (144, 144) and depth_mm.dtype == np.uint16
    valid = depth_mm[depth_mm > 0]
    assert valid.min() < np.median(valid) - 3  # the item is closer to the camera than the plate


def test_foods_have_different_success_profiles():
    assert not np.allclose(food_success_profile("apple", 0), food_success_profile("banana", 0))


def test_bad_synthetic_config_is_refused():
    with pytest.raises(InvalidChoice):
        SyntheticDatasetConfig(foods=("pizza",))
    with pytest.raises(ConfigError):
        SyntheticDatasetConfig(n_per_food=0)
    with pytest.raises(ConfigError):
        SyntheticDatasetConfig(backgrounds=("moon",))

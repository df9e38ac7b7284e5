"""Shared data sets: a synthetic one (no physics) and one small physical collection."""

from __future__ import annotations

from pathlib import Path

import pytest

from biteband_sim.dataset.collect import CollectConfig, collect
from biteband_sim.dataset.synthetic import write_synthetic

# The physical collection: one food, one background, N = 1 -> 6 attempts, in 2 chunks.
PHYSICAL = CollectConfig(foods=("banana",), backgrounds=("isolated",), attempts_per_action=1,
                         seed=7, workers=1, chunk_units=4)


@pytest.fixture(scope="session")
def synthetic_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("synthetic") / "ds"
    return write_synthetic(root, foods=("apple", "banana"), backgrounds=("isolated", "wall"),
                           units_per=35, seed=3, all_actions=True)


@pytest.fixture(scope="session")
def physical_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("physical") / "ds"
    collect(root, PHYSICAL, progress=False)
    return root

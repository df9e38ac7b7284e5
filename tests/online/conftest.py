"""Shared fixtures: a tiny random-init featurizer checkpoint and a hand-made best-set table."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from biteband_sim.online.best_sets import best_sets_payload

# Hand-made success rates (30 trials each): apple's best set is {TV-90}, banana's {TA-0, TA-90},
# grape's {VS-0, VS-90}, carrot's {VS-0}.
HAND_RATES = {
    "apple": {"VS-0": 0.2, "VS-90": 0.3, "TV-0": 0.6, "TV-90": 0.9, "TA-0": 0.5, "TA-90": 0.4},
    "banana": {"VS-0": 0.3, "VS-90": 0.2, "TV-0": 0.5, "TV-90": 0.4, "TA-0": 0.9, "TA-90": 0.8},
    "grape": {"VS-0": 0.9, "VS-90": 0.85, "TV-0": 0.6, "TV-90": 0.6, "TA-0": 0.5, "TA-90": 0.4},
    "carrot": {"VS-0": 0.9, "VS-90": 0.5, "TV-0": 0.6, "TV-90": 0.6, "TA-0": 0.5, "TA-90": 0.4},
}


@pytest.fixture(scope="session")
def best_sets_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    counts = {f: {a: 30 for a in r} for f, r in HAND_RATES.items()}
    doc = best_sets_payload({"rates": HAND_RATES, "counts": counts}, {"hand_made": True})
    path = tmp_path_factory.mktemp("best") / "best_sets.json"
    path.write_text(json.dumps(doc))
    return path


@pytest.fixture(scope="session")
def tiny_checkpoint(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A random-init SPANet-like network with d = 8 (the real architecture, narrow widths)."""
    import torch

    from biteband_sim.features.checkpoint import CheckpointMeta, save_checkpoint
    from biteband_sim.features.model import ModelConfig, SpanetLike

    torch.set_num_threads(1)
    torch.manual_seed(0)
    config = ModelConfig(dim=8, widths=(4, 8))
    path = tmp_path_factory.mktemp("ckpt") / "tiny.pt"
    save_checkpoint(SpanetLike(config), CheckpointMeta(config, excluded_foods=("apple", "banana", "grape")),
                    path)
    return path

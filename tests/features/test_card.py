from __future__ import annotations

import json

import pytest

from biteband_sim.features.card import card_paths, write_model_card
from biteband_sim.features.checkpoint import save_checkpoint

pytestmark = pytest.mark.slow  # trains a featurizer


def test_card_records_data_foods_dimension_losses_and_versions(trained, tmp_path):
    ckpt = tmp_path / "no_carrot.pt"
    save_checkpoint(trained.model, trained.meta, ckpt)
    md_path, json_path = write_model_card(trained.report, ckpt)
    assert (md_path, json_path) == card_paths(ckpt)
    card = json.loads(json_path.read_text())
    for key in ("data", "excluded_foods", "included_foods", "dim", "train_loss", "val_loss",
                "validation", "timing", "versions", "seed", "checkpoint_sha256"):
        assert key in card, key
    assert card["checkpoint_bytes"] == ckpt.stat().st_size
    md = md_path.read_text()
    assert "| excluded foods | carrot |" in md
    assert "| apple | validation |" in md and "| carrot | excluded |" in md
    assert f"| d | {trained.meta.dim} |" in md

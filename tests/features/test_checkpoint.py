from __future__ import annotations

import io
import json

import numpy as np
import pytest
import torch

from biteband_sim.features.checkpoint import load_checkpoint, save_checkpoint
from biteband_sim.features.errors import FeaturizerError
from biteband_sim.features.featurize import Featurizer
from biteband_sim.features.synthetic import draw_crop
from biteband_sim.features.inputs import depth_mm_to_m


def _crops(n: int = 4):
    rng = np.random.default_rng(0)
    pairs = [draw_crop("apple", rng) for _ in range(n)]
    return np.stack([p[0] for p in pairs]), depth_mm_to_m(np.stack([p[1] for p in pairs]))


def test_round_trip_gives_identical_features(trained, checkpoint_path):
    rgb, depth = _crops()
    before = Featurizer(trained.model, trained.meta).featurize_batch(rgb, depth)
    after = Featurizer.load(checkpoint_path).featurize_batch(rgb, depth)
    np.testing.assert_array_equal(before, after)


def test_round_trip_keeps_the_metadata(trained, checkpoint_path):
    _, meta = load_checkpoint(checkpoint_path)
    assert meta.dim == trained.meta.dim
    assert meta.model_config == trained.meta.model_config
    assert meta.excluded_foods == ("carrot",)
    assert meta.included_foods == ("apple", "banana")
    assert meta.train_config["seed"] == 0


def _one_line(exc: pytest.ExceptionInfo) -> str:
    text = str(exc.value)
    assert "\n" not in text
    return text


def test_wrong_dimension_is_refused(checkpoint_path, trained):
    with pytest.raises(FeaturizerError) as exc:
        load_checkpoint(checkpoint_path, expected_dim=trained.meta.dim + 1)
    assert f"d = {trained.meta.dim}" in _one_line(exc)


def test_missing_checkpoint_is_refused(tmp_path):
    with pytest.raises(FeaturizerError, match="does not exist"):
        load_checkpoint(tmp_path / "none.pt")


def test_corrupt_checkpoints_are_refused(tmp_path, checkpoint_path):
    blob = checkpoint_path.read_bytes()
    cases = {"garbage.pt": b"not a checkpoint at all", "truncated.pt": blob[: len(blob) // 2],
             "empty.pt": b"", "flipped.pt": blob[:2000] + bytes(b ^ 0xFF for b in blob[2000:4000]) + blob[4000:]}
    for name, data in cases.items():
        path = tmp_path / name
        path.write_bytes(data)
        with pytest.raises(FeaturizerError) as exc:
            load_checkpoint(path)
        assert str(path) in _one_line(exc), name


def test_a_torch_file_of_another_kind_is_refused(tmp_path):
    path = tmp_path / "other.pt"
    torch.save({"weights": torch.zeros(3)}, path)
    with pytest.raises(FeaturizerError, match="not a biteband-featurizer checkpoint"):
        load_checkpoint(path)
    json_path = tmp_path / "card.json"
    json_path.write_text(json.dumps({"format": "biteband-featurizer"}))
    with pytest.raises(FeaturizerError):
        load_checkpoint(json_path)


def test_an_unknown_format_version_is_refused(tmp_path, checkpoint_path):
    payload = torch.load(checkpoint_path, weights_only=True)
    payload["format_version"] = 99
    path = tmp_path / "future.pt"
    torch.save(payload, path)
    with pytest.raises(FeaturizerError, match="format_version 99 unsupported"):
        load_checkpoint(path)


def test_weights_that_do_not_fit_are_refused(tmp_path, checkpoint_path):
    payload = torch.load(checkpoint_path, weights_only=True)
    payload["model_config"]["widths"] = [4, 4]
    path = tmp_path / "mismatch.pt"
    torch.save(payload, path)
    with pytest.raises(FeaturizerError, match="do not fit"):
        load_checkpoint(path)


def test_save_is_atomic_and_refuses_a_missing_folder(trained, tmp_path):
    from biteband_sim.errors import OutputPathError

    with pytest.raises(OutputPathError):
        save_checkpoint(trained.model, trained.meta, tmp_path / "nope" / "x.pt")
    size = save_checkpoint(trained.model, trained.meta, tmp_path / "x.pt")
    assert size == (tmp_path / "x.pt").stat().st_size
    assert [p.name for p in tmp_path.iterdir()] == ["x.pt"]  # no temp file left behind
    torch.load(io.BytesIO((tmp_path / "x.pt").read_bytes()), weights_only=True)

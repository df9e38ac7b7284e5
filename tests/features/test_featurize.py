from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from biteband_sim.features.errors import FeaturizerError
from biteband_sim.features.featurize import Featurizer, feature_checksum
from biteband_sim.features.inputs import depth_mm_to_m
from biteband_sim.features.synthetic import draw_crop


@dataclass
class _Ctx:  # the two fields of PerceivedContext the featurizer reads
    crop_rgb: np.ndarray
    crop_depth_m: np.ndarray


def _ctx(food: str = "banana", seed: int = 0) -> _Ctx:
    rgb, depth_mm = draw_crop(food, np.random.default_rng(seed))
    return _Ctx(rgb, depth_mm_to_m(depth_mm))


def test_featurize_gives_a_finite_nonnegative_vector_of_length_d(checkpoint_path):
    fz = Featurizer.load(checkpoint_path)
    phi = fz.featurize(_ctx())
    assert phi.shape == (fz.dim,) and phi.dtype == np.float32
    assert np.all(np.isfinite(phi)) and np.all(phi >= 0)


def test_context_tuple_and_batch_agree(checkpoint_path):
    fz = Featurizer.load(checkpoint_path)
    ctxs = [_ctx(seed=s) for s in range(3)]
    single = np.stack([fz.featurize(c) for c in ctxs])
    as_tuple = fz.featurize((ctxs[0].crop_rgb, ctxs[0].crop_depth_m))
    batch = fz.featurize_batch(np.stack([c.crop_rgb for c in ctxs]), np.stack([c.crop_depth_m for c in ctxs]))
    np.testing.assert_array_equal(single[0], as_tuple)
    np.testing.assert_allclose(single, batch, rtol=1e-5, atol=1e-6)


def test_same_input_same_checksum_and_different_items_differ(checkpoint_path):
    fz = Featurizer.load(checkpoint_path)
    a, b = fz.featurize(_ctx(seed=1)), fz.featurize(_ctx(seed=1))
    assert feature_checksum(a) == feature_checksum(b)
    assert feature_checksum(a) != feature_checksum(fz.featurize(_ctx("carrot", seed=2)))


def test_success_estimates_are_probabilities(checkpoint_path):
    fz = Featurizer.load(checkpoint_path)
    c = _ctx()
    p = fz.predict_success(c.crop_rgb, c.crop_depth_m)
    assert p.shape == (1, 6) and np.all((p > 0) & (p < 1))


@pytest.mark.parametrize("bad", [
    (np.zeros((100, 100, 3), np.uint8), np.zeros((100, 100), np.float32)),
    (np.zeros((144, 144, 3), np.float32), np.zeros((144, 144), np.float32)),
    (np.zeros((144, 144, 3), np.uint8), np.zeros((144, 144), np.uint16)),
    (np.zeros((144, 144, 3), np.uint8), np.full((144, 144), np.nan, np.float32)),
    (np.zeros((144, 144, 3), np.uint8), np.full((144, 144), -1.0, np.float32)),
])
def test_bad_crops_are_refused(checkpoint_path, bad):
    fz = Featurizer.load(checkpoint_path)
    with pytest.raises(FeaturizerError):
        fz.featurize(bad)


def test_a_non_context_is_refused(checkpoint_path):
    with pytest.raises(FeaturizerError, match="PerceivedContext"):
        Featurizer.load(checkpoint_path).featurize("apple")

"""The observation: the RGBD crop channels first, or the featurizer's context."""

from pathlib import Path

import numpy as np
import pytest

from biteband_sim.envs.config import EnvConfig
from biteband_sim.envs.observation import CropEncoder, crop_observation, crop_space, make_encoder
from biteband_sim.perception.context import PerceivedContext, undetected_context

CHECKPOINT = str(Path(__file__).resolve().parents[2] / "models" / "spanet_no_banana.pt")


def _context() -> PerceivedContext:
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, (144, 144, 3), dtype=np.uint8)
    depth = rng.uniform(0.2, 0.5, (144, 144)).astype(np.float32)
    depth[:10] = 0.0  # no reading
    return PerceivedContext(rgb, depth, (10, 10, 50, 50), True, np.zeros(3), 0.02, 0.0,
                            "isolated")


def test_the_crop_is_rgb_in_0_1_then_depth_in_metres_channels_first():
    ctx = _context()
    obs = crop_observation(ctx)
    assert obs.shape == (4, 144, 144) and obs.dtype == np.float32 and obs.flags.c_contiguous
    np.testing.assert_array_equal(obs[:3], np.moveaxis(ctx.crop_rgb, 2, 0) / np.float32(255))
    np.testing.assert_array_equal(obs[3], ctx.crop_depth_m)
    assert obs in crop_space()


def test_each_observation_is_a_new_array():
    ctx = _context()
    enc = CropEncoder()
    a, b = enc.encode(ctx), enc.encode(ctx)
    assert not np.shares_memory(a, b) and not np.shares_memory(a, ctx.crop_depth_m)


def test_an_undetected_item_is_an_all_zero_crop_inside_the_space():
    obs = crop_observation(undetected_context("isolated"))
    assert not obs.any() and obs in crop_space()


def test_the_crop_space_bounds_rgb_by_1_and_depth_by_the_sensor_range():
    space = crop_space()
    assert space.shape == (4, 144, 144) and space.dtype == np.float32
    assert space.high[:3].max() == 1.0 and space.high[3].max() == 3.0 and space.low.max() == 0.0


@pytest.mark.slow  # loads a featurizer checkpoint (torch)
def test_the_context_is_the_featurizers_phi_of_the_crop():
    from biteband_sim.features import Featurizer

    enc = make_encoder(EnvConfig(observation="context", checkpoint=CHECKPOINT))
    ctx = _context()
    phi = enc.encode(ctx)
    assert phi.shape == enc.space.shape == (Featurizer.load(CHECKPOINT).dim,)
    assert phi.dtype == np.float32 and phi in enc.space
    np.testing.assert_array_equal(phi, Featurizer.load(CHECKPOINT).featurize(ctx))

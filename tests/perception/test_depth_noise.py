import numpy as np
import pytest

from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.perception.depth_noise import add_depth_noise, depth_sigma_m


def test_the_noise_grows_with_depth_squared_as_in_intels_model():
    cfg = PerceptionConfig()
    f_px = 460.0
    s1 = depth_sigma_m(np.array(0.3), f_px, cfg)
    assert s1 == pytest.approx(0.3**2 * 0.08 / (f_px * 0.055))
    assert depth_sigma_m(np.array(0.6), f_px, cfg) == pytest.approx(4 * s1)


def test_the_noise_has_the_models_spread_and_no_bias():
    cfg = PerceptionConfig(edge_dropout=0.0)
    z = np.full((200, 200), 0.4, np.float32)
    noisy = add_depth_noise(z, 460.0, np.random.default_rng(0), cfg)
    sigma = float(depth_sigma_m(np.array(0.4), 460.0, cfg))
    assert np.std(noisy - z) == pytest.approx(sigma, rel=0.05)
    assert abs(np.mean(noisy - z)) < 0.05 * sigma


def test_below_the_minimum_range_there_is_no_reading():
    z = np.array([[0.10, 0.15, 0.17, 0.30]], np.float32)
    out = add_depth_noise(z, 460.0, np.random.default_rng(0), PerceptionConfig(depth_noise=False))
    assert out[0, 0] == 0.0 and out[0, 1] == 0.0
    assert out[0, 2] == pytest.approx(0.17) and out[0, 3] == pytest.approx(0.30)


def test_the_far_side_of_a_depth_edge_drops_out():
    z = np.full((50, 40), 0.30, np.float32)
    z[:, 20:] = 0.34  # a 4 cm step: the right side is farther
    out = add_depth_noise(z, 460.0, np.random.default_rng(1), PerceptionConfig(edge_dropout=1.0))
    assert np.all(out[:, 20] == 0.0)
    assert np.all(out[:, 19] > 0.0) and np.all(out[:, 21] > 0.0)


def test_without_noise_the_depth_is_unchanged_in_range():
    z = np.random.default_rng(0).uniform(0.2, 0.5, (30, 30)).astype(np.float32)
    out = add_depth_noise(z, 460.0, np.random.default_rng(0), PerceptionConfig(depth_noise=False))
    np.testing.assert_array_equal(out, z)

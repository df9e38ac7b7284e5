import pytest

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.perception.config import PerceptionConfig


def test_the_default_perceives_with_the_camera_and_noisy_depth():
    cfg = PerceptionConfig()
    assert cfg.mode == "camera" and cfg.depth_noise


def test_an_unknown_mode_names_the_valid_ones():
    with pytest.raises(InvalidChoice, match="camera, ground_truth"):
        PerceptionConfig(mode="lidar")


@pytest.mark.parametrize("kw", [
    {"seg_downscale": 3}, {"box_error_frac": -0.1}, {"light_scale_range": (1.0, 0.5)},
    {"plate_rgb_range": (0.9, 1.2)}, {"baseline_m": 0.0}, {"edge_dropout": 1.5},
    {"min_box_px": 0}, {"width_px": 4000},
])
def test_out_of_range_values_are_refused(kw):
    with pytest.raises(ConfigError):
        PerceptionConfig(**kw)

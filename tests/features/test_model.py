from __future__ import annotations

import pytest
import torch

from biteband_sim.errors import ConfigError
from biteband_sim.features.model import CROP_SIZE_PX, ModelConfig, SpanetLike, count_parameters


def _raw_batch(n: int) -> torch.Tensor:
    g = torch.Generator().manual_seed(0)
    x = torch.rand(n, 4, CROP_SIZE_PX, CROP_SIZE_PX, generator=g)
    x[:, :3] *= 255.0
    x[:, 3] *= 0.5
    x[:, 3, :4, :4] = 0.0  # invalid depth pixels
    return x


def test_forward_gives_six_success_estimates_in_unit_interval():
    model = SpanetLike(ModelConfig(dim=16, widths=(8, 8, 16))).eval()
    y = model(_raw_batch(3))
    assert y.shape == (3, 6)
    assert torch.all((y > 0) & (y < 1))


def test_features_have_dimension_d_and_are_relu_outputs():
    model = SpanetLike(ModelConfig(dim=24, widths=(8, 8, 16))).eval()
    phi = model.features(_raw_batch(2))
    assert phi.shape == (2, 24)
    assert torch.all(phi >= 0)


def test_default_network_is_spanet_sized_and_small():
    model = SpanetLike(ModelConfig())
    assert model.fc_phi.out_features == 2048
    assert model.head.in_features == 2048 and model.head.out_features == 6
    assert count_parameters(model) * 4 < 25e6  # float32 checkpoint under 25 MB


def test_normalise_adds_validity_mask_and_zeroes_invalid_depth():
    model = SpanetLike(ModelConfig(dim=4, widths=(4,)))
    x = _raw_batch(1)
    z = model.normalise(x)
    assert z.shape == (1, 5, CROP_SIZE_PX, CROP_SIZE_PX)
    assert torch.all(z[0, 4, :4, :4] == 0) and torch.all(z[0, 3, :4, :4] == 0)
    assert torch.all(z[0, 4, 10:, 10:] == 1)


def test_wrong_input_channels_are_refused():
    model = SpanetLike(ModelConfig(dim=4, widths=(4,)))
    with pytest.raises(ValueError, match="shape"):
        model(torch.zeros(1, 3, CROP_SIZE_PX, CROP_SIZE_PX))


@pytest.mark.parametrize("kw", [dict(dim=0), dict(widths=()), dict(widths=(8, 0)), dict(dropout=1.0),
                                dict(depth_scale_m=0.0)])
def test_invalid_config_is_refused(kw):
    with pytest.raises(ConfigError):
        ModelConfig(**kw)


def test_config_round_trips_through_dict():
    cfg = ModelConfig(dim=12, widths=(4, 8), dropout=0.1)
    assert ModelConfig.from_dict(cfg.to_dict()) == cfg

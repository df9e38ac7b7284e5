"""A SPANet-like CNN: an RGBD crop in, six per-action success estimates out.

SPANet (Feng et al., "Robot-Assisted Feeding: Generalizing Skewering Strategies across Food
Items on a Realistic Plate", ISRR 2019) reads a 144 x 144 RGBD crop of one item and ends in a
2048-wide penultimate layer whose ReLU activations Gordon et al. (IROS 2020, Sec. III-A) use as
the bandit's context ``phi(x)``; its last linear layer maps ``phi`` to the six strategies'
success rates. This network keeps that interface (input size, a configurable penultimate
width ``dim`` defaulting to 2048, ReLU'd, then one linear layer and a sigmoid) with a backbone
small enough to train on two CPU cores in minutes: five stride-2 convolutions with batch norm
and ReLU (RGBD + validity mask -> 32 -> 64 -> 128 -> 256 -> 256 channels, 144 -> 72 -> 36 ->
18 -> 9 -> 5 pixels; 5 x 5 kernel first, 3 x 3 after), global average pooling,
``fc 256 -> dim`` (ReLU: ``phi``) and ``fc dim -> 6`` (sigmoid).
See ``docs/featurizer.md`` for the cost figures.

Input normalisation is part of the module (fixed buffers, saved with the checkpoint), so a
caller passes the raw crop: channels 0-2 RGB in [0, 255], channel 3 depth in metres with 0
meaning "no depth return". Inside, RGB becomes ``(rgb / 255 - 0.5) / 0.25``, valid depth is
centred on ``depth_centre_m`` and scaled by ``depth_scale_m``, invalid depth becomes 0, and a
fifth channel holds the validity mask, so the network can tell "no return" from "at the
centre depth".
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import torch
from torch import nn

from biteband_sim.actions import N_ACTIONS
from biteband_sim.errors import ConfigError

CROP_SIZE_PX = 144  # SPANet's input side (Feng et al. 2019)
N_INPUT_CHANNELS = 4  # R, G, B, depth_m
# Fixed input centring, measured on crops of the simulator's view pose (`biteband collect`,
# apple / banana / carrot, 72 crops): valid depth p1 0.311 m, median 0.324 m, p99 0.339 m; so
# items and plate map to about -1..+0.5 and an item's few-cm relief is an O(1) signal.
DEFAULT_DEPTH_CENTRE_M = 0.33
DEFAULT_DEPTH_SCALE_M = 0.02
_RGB_CENTRE = 0.5
_RGB_SCALE = 0.25


@dataclass(frozen=True)
class ModelConfig:
    """Architecture hyper-parameters (everything needed to rebuild the network).

    Attributes:
        dim: width of the penultimate layer, the bandit's feature dimension d.
        widths: output channels of the stride-2 convolutions, one per layer.
        depth_centre_m / depth_scale_m: fixed centring of the depth channel [m].
        dropout: dropout probability on ``phi`` during training (0 disables it).
    """

    dim: int = 2048
    widths: tuple[int, ...] = field(default=(32, 64, 128, 256, 256))
    depth_centre_m: float = DEFAULT_DEPTH_CENTRE_M
    depth_scale_m: float = DEFAULT_DEPTH_SCALE_M
    dropout: float = 0.0
    n_actions: int = N_ACTIONS

    def __post_init__(self) -> None:
        object.__setattr__(self, "widths", tuple(int(w) for w in self.widths))
        if not isinstance(self.dim, int) or self.dim < 1:
            raise ConfigError(f"dim must be a positive integer, got {self.dim!r}")
        if len(self.widths) < 1 or any(w < 1 for w in self.widths):
            raise ConfigError(f"widths must be positive channel counts, got {self.widths}")
        if not (self.depth_scale_m > 0.0):
            raise ConfigError(f"depth_scale_m must be > 0, got {self.depth_scale_m}")
        if not (0.0 <= self.dropout < 1.0):
            raise ConfigError(f"dropout must be in [0, 1), got {self.dropout}")
        if self.n_actions < 1:
            raise ConfigError(f"n_actions must be >= 1, got {self.n_actions}")

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["widths"] = list(self.widths)
        return out

    @classmethod
    def from_dict(cls, raw: dict[str, Any]) -> ModelConfig:
        known = {k: raw[k] for k in cls.__dataclass_fields__ if k in raw}
        if "widths" in known:
            known["widths"] = tuple(known["widths"])
        return cls(**known)


def _conv_bn_relu(c_in: int, c_out: int, kernel: int, stride: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(c_in, c_out, kernel, stride=stride, padding=kernel // 2, bias=False),
        nn.BatchNorm2d(c_out),
        nn.ReLU(inplace=True),
    )


class SpanetLike(nn.Module):
    """The network. ``forward(x)`` -> success estimates (n, 6) in (0, 1);
    ``features(x)`` -> ``phi`` (n, dim) >= 0. ``x``: (n, 4, H, W) float32 raw crop."""

    def __init__(self, config: ModelConfig) -> None:
        super().__init__()
        self.config = config
        self.register_buffer("rgb_centre", torch.tensor(_RGB_CENTRE))
        self.register_buffer("rgb_scale", torch.tensor(_RGB_SCALE))
        self.register_buffer("depth_centre_m", torch.tensor(float(config.depth_centre_m)))
        self.register_buffer("depth_scale_m", torch.tensor(float(config.depth_scale_m)))
        layers: list[nn.Module] = []
        c_in = N_INPUT_CHANNELS + 1  # + the depth-validity mask
        for i, c_out in enumerate(config.widths):
            layers.append(_conv_bn_relu(c_in, c_out, 5 if i == 0 else 3, 2))
            c_in = c_out
        self.backbone = nn.Sequential(*layers)
        self.pool = nn.AdaptiveAvgPool2d(1)
        self.fc_phi = nn.Linear(c_in, config.dim)
        self.dropout = nn.Dropout(config.dropout)
        self.head = nn.Linear(config.dim, config.n_actions)

    def normalise(self, x: torch.Tensor) -> torch.Tensor:
        """Raw (n, 4, H, W) -> normalised (n, 5, H, W) with the depth-validity mask."""
        if x.ndim != 4 or x.shape[1] != N_INPUT_CHANNELS:
            raise ValueError(f"input must have shape (n, {N_INPUT_CHANNELS}, H, W), got {tuple(x.shape)}")
        rgb = (x[:, :3] / 255.0 - self.rgb_centre) / self.rgb_scale
        depth = x[:, 3:4]
        valid = (depth > 0.0).to(x.dtype)
        depth_n = (depth - self.depth_centre_m) / self.depth_scale_m * valid
        return torch.cat([rgb, depth_n, valid], dim=1)

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """``phi(x)``: the ReLU'd penultimate activations, (n, dim)."""
        h = self.pool(self.backbone(self.normalise(x))).flatten(1)
        return torch.relu(self.fc_phi(h))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.sigmoid(self.head(self.dropout(self.features(x))))


def count_parameters(model: nn.Module) -> int:
    return int(sum(p.numel() for p in model.parameters()))

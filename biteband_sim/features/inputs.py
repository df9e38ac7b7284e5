"""Raw crops -> the network's input tensor (n, 4, 144, 144): RGB in [0, 255], depth in metres.

Two sources feed the network: a live ``PerceivedContext`` (``crop_rgb`` uint8 (144, 144, 3),
``crop_depth_m`` float32 (144, 144), 0 = invalid) and the logged data set's crops (RGB uint8,
depth in whole millimetres as uint16, 0 = invalid). Both end up here as depth in metres, so a
featurizer trained on the data set reads live contexts the same way.
"""

from __future__ import annotations

import numpy as np
import torch

from biteband_sim.features.errors import FeaturizerError
from biteband_sim.features.model import CROP_SIZE_PX

MM_PER_M = 1000.0


def depth_mm_to_m(depth_mm: np.ndarray) -> np.ndarray:
    """uint16 millimetres (0 = invalid) -> float32 metres (0.0 = invalid), same shape."""
    return np.asarray(depth_mm, dtype=np.float32) / np.float32(MM_PER_M)


def check_crops(rgb: np.ndarray, depth_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Validate a batch (n, 144, 144, 3) uint8 RGB and (n, 144, 144) depth [m]; single crops
    (without the leading n) are promoted to a batch of one.

    Raises:
        FeaturizerError: a wrong shape or dtype, a non-finite or negative depth.
    """
    rgb = np.asarray(rgb)
    depth_m = np.asarray(depth_m)
    if rgb.ndim == 3:
        rgb = rgb[None]
    if depth_m.ndim == 2:
        depth_m = depth_m[None]
    side = CROP_SIZE_PX
    if rgb.ndim != 4 or rgb.shape[1:] != (side, side, 3):
        raise FeaturizerError(f"RGB crops must have shape (n, {side}, {side}, 3), got {rgb.shape}")
    if rgb.dtype != np.uint8:
        raise FeaturizerError(f"RGB crops must be uint8, got {rgb.dtype}")
    if depth_m.shape != rgb.shape[:3]:
        raise FeaturizerError(f"depth crops must have shape {rgb.shape[:3]}, got {depth_m.shape}")
    if not np.issubdtype(depth_m.dtype, np.floating):
        raise FeaturizerError(f"depth crops must be float metres, got {depth_m.dtype}")
    if not np.all(np.isfinite(depth_m)) or np.any(depth_m < 0.0):
        raise FeaturizerError("depth crops must be finite and >= 0 m (0 = invalid pixel)")
    return rgb, depth_m


def to_tensor(rgb: np.ndarray, depth_m: np.ndarray) -> torch.Tensor:
    """(n, 144, 144, 3) uint8 + (n, 144, 144) metres -> float32 (n, 4, 144, 144) (unchecked)."""
    x = np.empty((rgb.shape[0], 4, rgb.shape[1], rgb.shape[2]), dtype=np.float32)
    x[:, :3] = np.moveaxis(rgb, -1, 1)
    x[:, 3] = depth_m
    return torch.from_numpy(x)

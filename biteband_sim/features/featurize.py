"""``Featurizer``: a loaded checkpoint that maps an RGBD crop to the bandit's context phi(x).

    fz = Featurizer.load("models/no_apple_banana_grape.pt")
    phi = fz.featurize(ctx)               # (d,) float32, >= 0, finite
    Phi = fz.featurize_batch(rgb, depth_m)  # (n, d)

``ctx`` is a ``biteband_sim.perception.context.PerceivedContext`` (any object with
``crop_rgb`` uint8 (144, 144, 3) and ``crop_depth_m`` float32 (144, 144), 0 = invalid) or a
tuple ``(rgb, depth_m)``. The network runs in eval mode (batch norm uses its running
statistics), so a crop's features do not depend on the other crops of its batch beyond
floating-point summation order.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import numpy as np
import torch

from biteband_sim.features.checkpoint import CheckpointMeta, load_checkpoint
from biteband_sim.features.errors import FeaturizerError
from biteband_sim.features.inputs import check_crops, to_tensor
from biteband_sim.features.model import SpanetLike

DEFAULT_BATCH = 32  # fastest per crop on one core (docs/featurizer.md)


def feature_checksum(phi: np.ndarray) -> str:
    """First 16 hex digits of the SHA-256 of the float32 little-endian bytes of ``phi``."""
    data = np.ascontiguousarray(np.asarray(phi, dtype="<f4")).tobytes()
    return hashlib.sha256(data).hexdigest()[:16]


class Featurizer:
    """A frozen SPANet-like network used as the feature map phi (penultimate layer)."""

    def __init__(self, model: SpanetLike, meta: CheckpointMeta, source: str = "memory") -> None:
        # channels-last: oneDNN's faster convolution layout on CPU (same values, other strides)
        self.model = model.eval().to(memory_format=torch.channels_last)
        self.meta = meta
        self.source = source

    @classmethod
    def load(cls, path: str | Path, expected_dim: int | None = None) -> Featurizer:
        """Load a checkpoint (see ``checkpoint.load_checkpoint`` for the refusals)."""
        model, meta = load_checkpoint(path, expected_dim)
        return cls(model, meta, str(path))

    @property
    def dim(self) -> int:
        return self.meta.dim

    def _crop_of(self, ctx: Any) -> tuple[np.ndarray, np.ndarray]:
        if isinstance(ctx, tuple) and len(ctx) == 2:
            return ctx[0], ctx[1]
        try:
            return ctx.crop_rgb, ctx.crop_depth_m
        except AttributeError:
            raise FeaturizerError(
                f"cannot featurize a {type(ctx).__name__}; give a PerceivedContext or (rgb, depth_m)"
            ) from None

    def featurize(self, ctx: Any) -> np.ndarray:
        """phi of one context, (d,) float32.

        Raises:
            FeaturizerError: a crop of the wrong shape or type; non-finite features.
        """
        rgb, depth_m = self._crop_of(ctx)
        rgb, depth_m = check_crops(rgb, depth_m)
        if rgb.shape[0] != 1:
            raise FeaturizerError(f"featurize takes one crop; got {rgb.shape[0]} (use featurize_batch)")
        return self.featurize_batch(rgb, depth_m)[0]

    def featurize_batch(self, rgb: np.ndarray, depth_m: np.ndarray, batch_size: int = DEFAULT_BATCH) -> np.ndarray:
        """phi of n crops, (n, d) float32: rgb (n, 144, 144, 3) uint8, depth_m (n, 144, 144) [m]."""
        return self._run(rgb, depth_m, batch_size, heads=False)

    def predict_success(self, rgb: np.ndarray, depth_m: np.ndarray, batch_size: int = DEFAULT_BATCH) -> np.ndarray:
        """The network's own per-action success estimates, (n, 6) in (0, 1)."""
        return self._run(rgb, depth_m, batch_size, heads=True)

    def _run(self, rgb: np.ndarray, depth_m: np.ndarray, batch_size: int, heads: bool) -> np.ndarray:
        rgb, depth_m = check_crops(rgb, depth_m)
        width = self.model.config.n_actions if heads else self.dim
        out = np.empty((rgb.shape[0], width), dtype=np.float32)
        with torch.inference_mode():
            for start in range(0, rgb.shape[0], batch_size):
                stop = start + batch_size
                x = to_tensor(rgb[start:stop], depth_m[start:stop]).contiguous(memory_format=torch.channels_last)
                y = self.model(x) if heads else self.model.features(x)
                out[start:stop] = y.numpy()
        if not np.all(np.isfinite(out)):
            raise FeaturizerError(f"{self.source}: the network produced non-finite outputs")
        return out

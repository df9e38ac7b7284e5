"""What the agent observes of a perceived item: the RGBD crop, or the featurizer's context.

``crop``: (4, 144, 144) float32, channels first: R, G, B scaled to [0, 1] and depth in [m]
(0 where the sensor has no reading; the D415's range ends at ``D415_MAX_DEPTH_M``), the crop
the project's perception makes (``PerceivedContext.crop_rgbd``) and the featurizer's input
layout. ``context``: (d,) float32 phi(x) of that crop from a featurizer checkpoint (finite,
>= 0: the ReLU'd penultimate layer). An undetected item's crop is all zeros.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from biteband_sim.envs.config import EnvConfig
from biteband_sim.envs.requirement import import_gymnasium
from biteband_sim.perception.context import CROP_SIZE_PX, PerceivedContext
from biteband_sim.scene.camera import D415_MAX_DEPTH_M

spaces = import_gymnasium().spaces

CROP_CHANNELS = 4  # R, G, B, depth
FLOAT32_MAX = float(np.finfo(np.float32).max)  # phi's bound: finite, with no tighter one known


class Encoder(Protocol):
    """Maps a perceived context to an observation of ``space``."""

    space: Any  # a gymnasium.spaces.Box

    def encode(self, context: PerceivedContext) -> np.ndarray: ...


def crop_space() -> Any:
    """The Box of the RGBD crop: (4, 144, 144) float32, RGB in [0, 1], depth in [0, 3] m."""
    shape = (CROP_CHANNELS, CROP_SIZE_PX, CROP_SIZE_PX)
    high = np.ones(shape, np.float32)
    high[3] = D415_MAX_DEPTH_M
    return spaces.Box(low=np.zeros(shape, np.float32), high=high, dtype=np.float32)


def crop_observation(context: PerceivedContext) -> np.ndarray:
    """(4, 144, 144) float32, a new array: RGB / 255 and depth [m], channels first."""
    return np.ascontiguousarray(np.moveaxis(context.crop_rgbd, 2, 0), dtype=np.float32)


class CropEncoder:
    """The observation is the RGBD crop itself."""

    def __init__(self) -> None:
        self.space = crop_space()

    def encode(self, context: PerceivedContext) -> np.ndarray:
        return crop_observation(context)


class ContextEncoder:
    """The observation is phi(x) of a featurizer checkpoint (loaded once; imports torch).

    Raises:
        FeaturizerError: the checkpoint cannot be loaded (``features.checkpoint``).
    """

    def __init__(self, checkpoint: str) -> None:
        from biteband_sim.features.featurize import Featurizer  # torch: only for this mode

        self.featurizer = Featurizer.load(checkpoint)
        self.space = spaces.Box(low=0.0, high=FLOAT32_MAX, shape=(self.featurizer.dim,),
                                dtype=np.float32)

    def encode(self, context: PerceivedContext) -> np.ndarray:
        return np.array(self.featurizer.featurize(context), dtype=np.float32)


def make_encoder(config: EnvConfig) -> Encoder:
    """The encoder of ``config.observation``."""
    if config.observation == "context":
        assert config.checkpoint is not None  # EnvConfig refuses "context" without one
        return ContextEncoder(str(config.checkpoint))
    return CropEncoder()


__all__ = ["ContextEncoder", "CropEncoder", "Encoder", "crop_observation", "crop_space",
           "make_encoder"]

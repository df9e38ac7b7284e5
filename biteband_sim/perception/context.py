"""What perception hands to planning and to the featurizer: one perceived context."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CROP_SIZE_PX = 144  # SPANet's input size (Feng et al., 2019)


@dataclass(frozen=True)
class PerceivedContext:
    """One perceived item before an attempt.

    Attributes:
        crop_rgb: (144, 144, 3) uint8 colour crop around the detection box.
        crop_depth_m: (144, 144) float32 metric depth [m], 0.0 where the sensor has no reading.
        box_px: detection box (x0, y0, x1, y1) in the full image [px], x1/y1 exclusive.
        detected: False when the item is not in view (then the crops are zeros and the box is
            (0, 0, 0, 0)).
        centre_m: (3,) perceived item centre in the world frame [m].
        top_z_m: perceived height of the item's top in the world frame [m].
        yaw_rad: perceived major-axis yaw in the world xy plane [rad] (a line: modulo pi).
        background: the scene's background name (see ``biteband_sim.scene.background``).
    """

    crop_rgb: np.ndarray
    crop_depth_m: np.ndarray
    box_px: tuple[int, int, int, int]
    detected: bool
    centre_m: np.ndarray
    top_z_m: float
    yaw_rad: float
    background: str

    @property
    def crop_rgbd(self) -> np.ndarray:
        """(144, 144, 4) float32: RGB scaled to 0..1 and depth [m] as the fourth channel."""
        rgb = self.crop_rgb.astype(np.float32) / 255.0
        return np.concatenate([rgb, self.crop_depth_m[..., None]], axis=2)


def undetected_context(background: str) -> PerceivedContext:
    """The context of a frame in which no item was found."""
    return PerceivedContext(
        crop_rgb=np.zeros((CROP_SIZE_PX, CROP_SIZE_PX, 3), np.uint8),
        crop_depth_m=np.zeros((CROP_SIZE_PX, CROP_SIZE_PX), np.float32),
        box_px=(0, 0, 0, 0), detected=False, centre_m=np.full(3, np.nan),
        top_z_m=float("nan"), yaw_rad=float("nan"), background=background)

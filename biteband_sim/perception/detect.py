"""Detection: a RetinaNet stand-in that boxes the target item from the segmentation.

The box is the bounding box of the item's pixels in the (reduced-resolution) segmentation,
scaled to the full image, with each edge moved by a seeded Gaussian error proportional to the
box's size (a detector's localization error). Too few item pixels: nothing detected.
"""

from __future__ import annotations

import numpy as np

from biteband_sim.perception.config import PerceptionConfig


def item_mask(segment_geom: np.ndarray, item_geom_ids: np.ndarray) -> np.ndarray:
    """(h, w) bool: pixels whose geom is one of the item's."""
    return np.isin(segment_geom, item_geom_ids)


def detect_box(mask: np.ndarray, downscale: int, image_wh_px: tuple[int, int],
               rng: np.random.Generator, config: PerceptionConfig
               ) -> tuple[int, int, int, int] | None:
    """Detection box (x0, y0, x1, y1) [px, full image, x1/y1 exclusive], or None.

    Args:
        mask: (h, w) item pixels at the segmentation resolution.
        downscale: full resolution / segmentation resolution.
        image_wh_px: full image (width, height) [px].
        rng: draws the box error.
        config: ``box_error_frac`` and ``min_box_px``.
    """
    n_px = int(mask.sum()) * downscale * downscale
    if n_px < config.min_box_px:
        return None
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    box = np.array([cols[0], rows[0], cols[-1] + 1, rows[-1] + 1], float) * downscale
    size = np.array([box[2] - box[0], box[3] - box[1]] * 2)
    if config.box_error_frac > 0.0:
        box += rng.normal(0.0, config.box_error_frac, 4) * size
    w, h = image_wh_px
    x0 = int(np.clip(np.floor(box[0]), 0, w - 2))
    y0 = int(np.clip(np.floor(box[1]), 0, h - 2))
    x1 = int(np.clip(np.ceil(box[2]), x0 + 2, w))
    y1 = int(np.clip(np.ceil(box[3]), y0 + 2, h))
    return x0, y0, x1, y1


def box_iou(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> float:
    """Intersection over union of two (x0, y0, x1, y1) boxes."""
    ix = max(0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0

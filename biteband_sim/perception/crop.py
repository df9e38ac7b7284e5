"""The square crop around a detection box, resampled to SPANet's 144 x 144 input."""

from __future__ import annotations

import numpy as np

from biteband_sim.perception.context import CROP_SIZE_PX


def crop_window(box_px: tuple[int, int, int, int], margin_frac: float) -> tuple[float, float, float]:
    """(x0, y0, side) [px] of the square window centred on the box, side = longer side x
    (1 + margin_frac). It may extend beyond the image (that part reads as zeros)."""
    x0, y0, x1, y1 = box_px
    side = max(x1 - x0, y1 - y0) * (1.0 + margin_frac)
    return 0.5 * (x0 + x1) - 0.5 * side, 0.5 * (y0 + y1) - 0.5 * side, side


def sample_grid(window: tuple[float, float, float], size_px: int = CROP_SIZE_PX
                ) -> tuple[np.ndarray, np.ndarray]:
    """Sub-pixel x (size,) and y (size,) image coordinates of the crop's pixel centres
    (pixel (i, j) of the image covers [j, j + 1) x [i, i + 1))."""
    x0, y0, side = window
    t = (np.arange(size_px) + 0.5) * (side / size_px) - 0.5
    return x0 + t, y0 + t


def resample_rgb(rgb: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Bilinear sample of (H, W, 3) uint8 at the grid xs x ys; outside the image: 0."""
    h, w = rgb.shape[:2]
    x0 = np.floor(xs).astype(np.intp)
    y0 = np.floor(ys).astype(np.intp)
    fx = (xs - x0).astype(np.float32)[None, :, None]
    fy = (ys - y0).astype(np.float32)[:, None, None]
    xa, xb = np.clip(x0, 0, w - 1), np.clip(x0 + 1, 0, w - 1)
    ya, yb = np.clip(y0, 0, h - 1), np.clip(y0 + 1, 0, h - 1)
    rows_a, rows_b = rgb[ya], rgb[yb]  # only the rows the crop reads
    top = rows_a[:, xa].astype(np.float32) * (1 - fx) + rows_a[:, xb] * fx
    bot = rows_b[:, xa].astype(np.float32) * (1 - fx) + rows_b[:, xb] * fx
    out = top * (1 - fy) + bot * fy
    inside = ((xs > -1) & (xs < w))[None, :] & ((ys > -1) & (ys < h))[:, None]
    out[~inside] = 0.0
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def resample_nearest(image: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Nearest-neighbour sample of a (H, W) image at the grid xs x ys; outside: 0.

    Depth is not interpolated: blending across an edge, or with a 0 (no reading), would
    invent depths that no surface has."""
    h, w = image.shape[:2]
    xi = np.rint(xs).astype(np.intp)
    yi = np.rint(ys).astype(np.intp)
    out = image[np.clip(yi, 0, h - 1)][:, np.clip(xi, 0, w - 1)]
    inside = ((xi >= 0) & (xi < w))[None, :] & ((yi >= 0) & (yi < h))[:, None]
    out = out.copy()
    out[~inside] = 0
    return out

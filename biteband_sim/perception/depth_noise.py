"""D415-like depth: axial noise growing with z^2, a minimum range, dropouts at depth edges.

Intel's stereo depth RMS error model (Intel RealSense "Tuning depth cameras for best
performance", 2019; D400 datasheet): sigma_z = z^2 * subpixel / (f_px * baseline), with the
D415's 55 mm baseline and a typical subpixel accuracy of 0.08 px. Below the minimum range
(0.16 m at full resolution) or beyond the maximum range the sensor reports no reading (0).
Stereo matching also fails in the occluded band beside a depth discontinuity: a pixel on the
far side of a horizontal depth jump loses its reading with probability ``edge_dropout``.
"""

from __future__ import annotations

import numpy as np

from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.scene.camera import D415_MAX_DEPTH_M, D415_MIN_DEPTH_M


def depth_sigma_m(depth_m: np.ndarray, f_px: float, config: PerceptionConfig) -> np.ndarray:
    """Axial noise std dev [m] at depth ``depth_m`` [m] for focal length ``f_px`` [px]."""
    return depth_m * depth_m * (config.subpixel / (f_px * config.baseline_m))


def add_depth_noise(depth_m: np.ndarray, f_px: float, rng: np.random.Generator,
                    config: PerceptionConfig) -> np.ndarray:
    """A noisy copy of the noiseless depth image (or window) ``depth_m`` (H, W) [m].

    Pixels out of the sensor's range, and with ``edge_dropout`` the far side of depth edges,
    become 0.0 (no reading). With ``config.depth_noise`` off only the range limits apply.
    """
    z = np.asarray(depth_m, dtype=np.float32)
    out = z.copy()
    if config.depth_noise:
        noise = rng.standard_normal(z.shape, dtype=np.float32)
        out += noise * depth_sigma_m(z, f_px, config).astype(np.float32)
        if config.edge_dropout > 0.0 and z.shape[1] > 1:
            jump = z[:, 1:] - z[:, :-1]  # > 0: the right pixel is farther
            far_right = jump > config.edge_jump_m
            far_left = jump < -config.edge_jump_m
            edge = np.zeros(z.shape, bool)
            edge[:, 1:] |= far_right
            edge[:, :-1] |= far_left
            n_edge = int(edge.sum())
            if n_edge:
                drop = rng.random(n_edge) < config.edge_dropout
                idx = np.flatnonzero(edge)[drop]
                out.reshape(-1)[idx] = 0.0
    out[(z < D415_MIN_DEPTH_M) | (z > D415_MAX_DEPTH_M)] = 0.0
    return out

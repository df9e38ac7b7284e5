"""Localization from depth: the item's centre, top and major axis from the pixels in its box.

The depth pixels inside the detection box are back-projected to the world with the camera's
pose and pinhole intrinsics. Heights are taken relative to a known plate model (flat well, a
rim rising at its slope: the robot knows its plate, as ADA's plate detector does); the support
level under the item (plate, or a bed of leaves) is a low percentile of those heights in the
crop window around the box. Foreground = points standing clearly above that support:
``support + max(foreground_min_m, 0.3 * (item height))``. Then:

- centre xy: the foreground points' centroid;
- top z: the 95th percentile of their heights;
- centre z: halfway between the support under the centre and the top;
- yaw: the principal axis of the foreground points' xy spread (PCA), modulo pi.

No ground truth is read: a bad box or noisy depth gives a bad estimate, and a box without
enough foreground points gives none (the attempt is then discarded).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.scene.camera import CameraIntrinsics
from biteband_sim.scene.environment import (PLATE_RIM_SLOPE_RAD, PLATE_RIM_WIDTH_M,
                                            PLATE_WELL_RADIUS_M)

# Percentile of the window's heights taken as the support level (the item covers at most
# about half of a crop window; the rest is support).
SUPPORT_PERCENTILE = 30.0
TOP_PERCENTILE = 95.0
FOREGROUND_HEIGHT_FRACTION = 0.3
MIN_FOREGROUND_POINTS = 12


@dataclass(frozen=True)
class ItemEstimate:
    """Localization result in the world frame: centre (3,) [m], top z [m], yaw [rad]."""

    centre_m: np.ndarray
    top_z_m: float
    yaw_rad: float
    n_points: int


def backproject(depth_m: np.ndarray, us: np.ndarray, vs: np.ndarray, intr: CameraIntrinsics,
                pos_world_camera_m: np.ndarray, R_world_camera: np.ndarray) -> np.ndarray:
    """World points (n, 3) [m] of pixels (us, vs) (column, row; integer indices) with depth
    ``depth_m`` (n,) along the optical axis. MuJoCo camera: x right, y up, looking along -z."""
    x = (us + 0.5 - intr.cx_px) / intr.fx_px * depth_m
    y = -(vs + 0.5 - intr.cy_px) / intr.fy_px * depth_m
    pts_cam = np.stack([x, y, -depth_m], axis=1)
    return pts_cam @ R_world_camera.T + pos_world_camera_m


def plate_height_m(xy_m: np.ndarray, plate_centre_xy_m: np.ndarray,
                   plate_surface_z_m: float) -> np.ndarray:
    """World z [m] of the known plate's top surface at points xy (n, 2)."""
    r = np.linalg.norm(xy_m - plate_centre_xy_m, axis=1)
    rise = np.clip(r - PLATE_WELL_RADIUS_M, 0.0, PLATE_RIM_WIDTH_M * np.cos(PLATE_RIM_SLOPE_RAD))
    return plate_surface_z_m + rise * np.tan(PLATE_RIM_SLOPE_RAD)


def localize(depth_window_m: np.ndarray, window_origin_px: tuple[int, int],
             box_px: tuple[int, int, int, int], intr: CameraIntrinsics,
             pos_world_camera_m: np.ndarray, R_world_camera: np.ndarray,
             plate_centre_xy_m: np.ndarray, plate_surface_z_m: float,
             config: PerceptionConfig) -> ItemEstimate | None:
    """Estimate the item from the (noisy) depth of a window of the image.

    Args:
        depth_window_m: (h, w) metric depth [m] of the image window starting at
            ``window_origin_px`` = (column, row); 0 = no reading.
        box_px: the detection box (x0, y0, x1, y1) in the full image, inside the window.
        intr, pos_world_camera_m, R_world_camera: the camera.
        plate_centre_xy_m, plate_surface_z_m: the known plate.
        config: ``foreground_min_m``.

    Returns:
        The estimate, or None if the box holds too few depth readings. When too few of them
        stand above the support (a flat leaf), the item is taken to lie flat on the support
        over the whole box.
    """
    wx0, wy0 = window_origin_px
    vv, uu = np.nonzero(depth_window_m > 0.0)
    if len(uu) < MIN_FOREGROUND_POINTS:
        return None
    z = depth_window_m[vv, uu]
    us, vs = uu + wx0, vv + wy0
    pts = backproject(z, us, vs, intr, pos_world_camera_m, R_world_camera)
    height = pts[:, 2] - plate_height_m(pts[:, :2], plate_centre_xy_m, plate_surface_z_m)
    support = float(np.percentile(height, SUPPORT_PERCENTILE))
    x0, y0, x1, y1 = box_px
    in_box = (us >= x0) & (us < x1) & (vs >= y0) & (vs < y1)
    if in_box.sum() < MIN_FOREGROUND_POINTS:
        return None
    item_h = float(np.percentile(height[in_box], 99.0)) - support
    threshold = support + max(config.foreground_min_m, FOREGROUND_HEIGHT_FRACTION * item_h)
    fg = in_box & (height > threshold)
    n = int(fg.sum())
    if n < MIN_FOREGROUND_POINTS:
        # A flat item (a leaf: 0.3-1 mm) does not stand out of the depth noise: it lies on
        # the support, so it is located where its detection box meets the support surface.
        fg = in_box
        n = int(fg.sum())
    p = pts[fg]
    xy = p[:, :2].mean(axis=0)
    top_z = float(np.percentile(p[:, 2], TOP_PERCENTILE))
    base_z = float(plate_height_m(xy[None], plate_centre_xy_m, plate_surface_z_m)[0]) + support
    centre = np.array([xy[0], xy[1], 0.5 * (base_z + top_z)])
    d = p[:, :2] - xy
    cov = d.T @ d / n
    evals, evecs = np.linalg.eigh(cov)
    major = evecs[:, 1]
    yaw = float(np.arctan2(major[1], major[0]))
    return ItemEstimate(centre, max(top_z, float(centre[2])), yaw, n)

"""The wrist RGBD camera: an Intel RealSense D415 stand-in.

The D415's colour imager has a 69.4 x 42.5 deg field of view at 1920 x 1080 (16:9), its depth
imager 65 x 40 deg at up to 1280 x 720, minimum depth ~0.16 m at full resolution (Intel
RealSense D400 series datasheet, rev. 2019). We render colour and depth from one MuJoCo camera at
a 16:9 640 x 360 resolution with the colour imager's 42.5 deg vertical field of view.

The camera sits on the wrist, beside the fork's handle, and looks along the fork, pitched a
little towards the tines so that the tips and the food under them are in view.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

D415_FOVY_DEG = 42.5
D415_WIDTH_PX = 640
D415_HEIGHT_PX = 360
D415_MIN_DEPTH_M = 0.16
D415_MAX_DEPTH_M = 3.0


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels."""

    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float


def d415_intrinsics(width_px: int = D415_WIDTH_PX, height_px: int = D415_HEIGHT_PX,
                    fovy_deg: float = D415_FOVY_DEG) -> CameraIntrinsics:
    """Intrinsics of a MuJoCo camera with vertical field of view ``fovy_deg`` (square pixels)."""
    fy = 0.5 * height_px / np.tan(0.5 * np.deg2rad(fovy_deg))
    return CameraIntrinsics(width_px, height_px, fy, fy, 0.5 * width_px, 0.5 * height_px)


# Camera placement in the fork (sensor) frame, as assets/forque/forque.xml has it (tested): 6 cm
# off the handle on the fork's back side, 2 cm behind the sensor face, aimed at the fork axis
# 25 cm ahead (near the tips and the food), its x axis along the tine row.
CAMERA_POS_IN_FORK_M = (0.0, -0.06, 0.02)
CAMERA_AIM_IN_FORK_M = (0.0, 0.0, 0.25)


def camera_xyaxes() -> tuple[float, ...]:
    """MJCF ``xyaxes`` of the wrist camera in the fork frame (MuJoCo cameras look along -z)."""
    pos = np.asarray(CAMERA_POS_IN_FORK_M)
    look = np.asarray(CAMERA_AIM_IN_FORK_M) - pos
    look /= np.linalg.norm(look)
    z_cam = -look
    x_cam = np.array([1.0, 0.0, 0.0])
    y_cam = np.cross(z_cam, x_cam)
    return tuple(np.concatenate([x_cam, y_cam]).tolist())

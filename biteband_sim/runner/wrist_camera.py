"""The wrist camera's images for a recording (RGB and metric depth)."""

from __future__ import annotations

import mujoco
import numpy as np


class WristRenderer:
    """Renders the wrist camera's RGB and metric depth (only used when recording)."""

    def __init__(self, model: mujoco.MjModel, camera: str) -> None:
        from biteband_sim.scene.camera import D415_HEIGHT_PX, D415_WIDTH_PX

        self._rgb = mujoco.Renderer(model, D415_HEIGHT_PX, D415_WIDTH_PX)
        self._depth = mujoco.Renderer(model, D415_HEIGHT_PX, D415_WIDTH_PX)
        self._depth.enable_depth_rendering()
        self._camera = camera

    def render(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        self._rgb.update_scene(data, camera=self._camera)
        self._depth.update_scene(data, camera=self._camera)
        return self._rgb.render().copy(), self._depth.render().astype(np.float32)

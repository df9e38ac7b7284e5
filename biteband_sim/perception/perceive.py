"""The perception chain of one context: render -> detect -> crop -> localize.

``ContextPerceiver`` owns the renderer of one compiled scene and the perception generator; the
simulator moves the arm to the view pose and then calls ``perceive(data)``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.perception.context import CROP_SIZE_PX, PerceivedContext, undetected_context
from biteband_sim.perception.crop import crop_window, resample_nearest, resample_rgb, sample_grid
from biteband_sim.perception.depth_noise import add_depth_noise
from biteband_sim.perception.detect import detect_box, item_mask
from biteband_sim.perception.localize import localize
from biteband_sim.perception.render import RGBDFrame, WristRGBDRenderer
from biteband_sim.scene.compose import Scene

# Timings of the last context [s], by stage (the benchmark reads them).
STAGES = ("render", "detect", "crop", "localize")


@dataclass(frozen=True)
class Perception:
    """A context together with the frame it came from (for recordings and tests)."""

    context: PerceivedContext
    frame: RGBDFrame
    noisy_window_depth_m: np.ndarray  # depth of the crop window (clipped to the image) [m]
    window_origin_px: tuple[int, int]
    timings_s: dict[str, float]


class ContextPerceiver:
    """Perceives the item of one scene from its wrist camera.

    Args:
        scene: the compiled scene (a new perceiver per scene: the renderer is per model).
        config: perception parameters.
        rng: draws depth noise and detection error (advanced by every ``perceive``).
    """

    def __init__(self, scene: Scene, config: PerceptionConfig, rng: np.random.Generator) -> None:
        m = scene.model
        self._scene = scene
        self._config = config
        self._rng = rng
        self.renderer = WristRGBDRenderer(m, scene.names.camera, config.width_px,
                                          config.height_px, config.seg_downscale,
                                          shadows=config.shadows,
                                          antialias=config.antialias)
        food = m.body(scene.names.food_body).id if scene.names.food_body else -1
        self._item_geoms = np.flatnonzero(m.geom_bodyid == food).astype(np.int32)
        self._plate_xy = np.asarray(scene.plate_centre_xy_m, float)
        self._plate_z = float(scene.plate_surface_z_m)
        self._background = scene.background.name

    def close(self) -> None:
        self.renderer.close()

    def perceive(self, data: mujoco.MjData) -> Perception:
        """Render the current state and perceive the item (kinematics of ``data`` current)."""
        cfg, rng = self._config, self._rng
        t0 = time.perf_counter()
        frame = self.renderer.render(data)
        t1 = time.perf_counter()
        mask = item_mask(frame.segment_geom, self._item_geoms)
        box = detect_box(mask, frame.seg_downscale, (cfg.width_px, cfg.height_px), rng, cfg)
        t2 = time.perf_counter()
        if box is None:
            ctx = undetected_context(self._background)
            return Perception(ctx, frame, np.zeros((0, 0), np.float32), (0, 0),
                              {"render": t1 - t0, "detect": t2 - t1, "crop": 0.0,
                               "localize": 0.0})
        window = crop_window(box, cfg.box_margin_frac)
        wx0 = max(0, int(np.floor(window[0])))
        wy0 = max(0, int(np.floor(window[1])))
        wx1 = min(cfg.width_px, int(np.ceil(window[0] + window[2])) + 1)
        wy1 = min(cfg.height_px, int(np.ceil(window[1] + window[2])) + 1)
        f_px = frame.intrinsics.fx_px
        depth_win = add_depth_noise(frame.depth_m[wy0:wy1, wx0:wx1], f_px, rng, cfg)
        xs, ys = sample_grid(window, CROP_SIZE_PX)
        crop_rgb = resample_rgb(frame.rgb, xs, ys)
        crop_depth = resample_nearest(depth_win, xs - wx0, ys - wy0).astype(np.float32)
        # Window pixels outside the image read as no depth, like outside-image colour.
        outside = ((xs < -0.5) | (xs > cfg.width_px - 0.5))[None, :] | \
            ((ys < -0.5) | (ys > cfg.height_px - 0.5))[:, None]
        crop_depth[outside] = 0.0
        t3 = time.perf_counter()
        est = localize(depth_win, (wx0, wy0), box, frame.intrinsics, frame.pos_world_camera_m,
                       frame.R_world_camera, self._plate_xy, self._plate_z, cfg)
        t4 = time.perf_counter()
        timings = {"render": t1 - t0, "detect": t2 - t1, "crop": t3 - t2, "localize": t4 - t3}
        if est is None:  # a box, but no item standing out of the depth in it
            ctx = replace(undetected_context(self._background), box_px=box)
        else:
            ctx = PerceivedContext(crop_rgb, crop_depth, box, True, est.centre_m, est.top_z_m,
                                   est.yaw_rad, self._background)
        return Perception(ctx, frame, depth_win, (wx0, wy0), timings)

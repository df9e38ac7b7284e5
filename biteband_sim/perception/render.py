"""One-pass wrist RGBD rendering with a low-resolution segmentation pass, for perception.

``mujoco.Renderer`` renders colour and depth in two separate passes (and segmentation in a
third). Here one ``mjr_render`` fills the colour and depth buffers of the same frame, both are
read back by one ``mjr_readPixels``, and the segmentation that only feeds the detection box is
rendered into a small corner of the same offscreen buffer (``seg_downscale`` times fewer pixels
per side). The scene is updated once per context.

The depth buffer is converted to metric depth [m] along the optical axis exactly as
``mujoco.Renderer`` does (reverse-Z, near/far planes at ``model.vis.map.znear/zfar *
model.stat.extent``).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from biteband_sim.scene.camera import CameraIntrinsics, d415_intrinsics

# One OpenGL context per process and thread: creating an EGL context costs tens of ms, and the
# model-specific state lives in the MjrContext, which is rebuilt per model.
_GL: dict[str, object] = {}


def _gl_context(width_px: int, height_px: int) -> object:
    key = "gl"
    if key not in _GL:
        from mujoco import gl_context

        ctx = gl_context.GLContext(max(width_px, 1280), max(height_px, 720))
        ctx.make_current()
        _GL[key] = ctx
    ctx = _GL[key]
    ctx.make_current()  # type: ignore[attr-defined]
    return ctx


def scene_capacity(model: mujoco.MjModel) -> int:
    """Geoms an ``MjvScene`` of ``model`` must hold: each model geom once (the perception
    options draw no decor, contacts or frames), with room to spare."""
    return 2 * model.ngeom + 64


@dataclass(frozen=True)
class RGBDFrame:
    """One rendered wrist frame (row 0 at the top of the image).

    Attributes:
        rgb: (H, W, 3) uint8 colour.
        depth_m: (H, W) float32 noiseless metric depth along the optical axis [m].
        segment_geom: (h, w) int32 geom id per pixel at the segmentation resolution
            (H / seg_downscale), -1 where no geom is seen.
        seg_downscale: integer factor between the full and the segmentation resolution.
        intrinsics: pinhole intrinsics of the full-resolution images.
        pos_world_camera_m: (3,) camera position in the world [m].
        R_world_camera: (3, 3) camera orientation (MuJoCo convention: x right, y up, looks
            along -z).
    """

    rgb: np.ndarray
    depth_m: np.ndarray
    segment_geom: np.ndarray
    seg_downscale: int
    intrinsics: CameraIntrinsics
    pos_world_camera_m: np.ndarray
    R_world_camera: np.ndarray


# Make each renderer's offscreen buffer its image's size (False: the model's, as before).
FIT_OFFSCREEN_BUFFER = True


class WristRGBDRenderer:
    """Renders RGB + metric depth in one pass and a reduced-resolution segmentation.

    Args:
        model: the compiled scene (its MjrContext is built here; build a new renderer per model).
        camera: the camera's name.
        width_px, height_px: full image size [px].
        seg_downscale: segmentation image is (height / seg_downscale, width / seg_downscale).
        shadows: render shadows (costly in software rendering).
        reflections: render reflections.
        antialias: keep the model's multisample anti-aliasing (``vis.quality.offsamples``).
    """

    def __init__(self, model: mujoco.MjModel, camera: str, width_px: int, height_px: int,
                 seg_downscale: int = 4, shadows: bool = False,
                 reflections: bool = False, antialias: bool = False) -> None:
        self._model = model
        self._width = int(width_px)
        self._height = int(height_px)
        self._seg_down = int(seg_downscale)
        self._seg_w = self._width // self._seg_down
        self._seg_h = self._height // self._seg_down
        _gl_context(self._width, self._height)
        # Room for every model geom plus decor, with a margin: a scene is allocated per model,
        # and 2000 slots took a third of the renderer's construction.
        self._scene = mujoco.MjvScene(model, maxgeom=scene_capacity(model))
        self._option = mujoco.MjvOption()
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = model.camera(camera).id
        self._camera_id = self._cam.fixedcamid
        # Multisample anti-aliasing is fixed when the context is made: software rendering
        # (llvmpipe) spends most of a frame on 4x MSAA, so perception renders without it.
        # The offscreen buffer is made as large as the model asks (1280 x 720, for recordings)
        # and the shadow map 2048^2: a context for this renderer's image alone, and a 1-texel
        # shadow map where there are no shadows, is made in a fraction of the time and renders
        # the same pixels (tests/perception/test_render.py).
        vis = model.vis
        kept = (vis.quality.offsamples, vis.global_.offwidth, vis.global_.offheight,
                vis.quality.shadowsize)
        if not antialias:
            vis.quality.offsamples = 0
        if FIT_OFFSCREEN_BUFFER:
            vis.global_.offwidth, vis.global_.offheight = self._width, self._height
            if not shadows:
                vis.quality.shadowsize = 1
        try:
            self._ctx = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50)
        finally:
            (vis.quality.offsamples, vis.global_.offwidth, vis.global_.offheight,
             vis.quality.shadowsize) = kept
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        self._ctx.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._shadows = bool(shadows)
        self._reflections = bool(reflections)
        self._rect = mujoco.MjrRect(0, 0, self._width, self._height)
        self._seg_rect = mujoco.MjrRect(0, 0, self._seg_w, self._seg_h)
        self._rgb_buf = np.empty((self._height, self._width, 3), np.uint8)
        self._depth_buf = np.empty((self._height, self._width), np.float32)
        self._seg_buf = np.empty((self._seg_h, self._seg_w, 3), np.uint8)
        extent = model.stat.extent
        znear = np.float32(model.vis.map.znear * extent)
        zfar = np.float32(model.vis.map.zfar * extent)
        c = -(zfar + znear) / (zfar - znear)
        d = -(np.float32(2) * zfar * znear) / (zfar - znear)
        # Reverse-Z (mjDEPTH_ZEROFAR) perspective: metric = d' / (buffer + c').
        self._c_coef = float(np.float32(-0.5) * c - np.float32(0.5))
        self._d_coef = float(np.float32(-0.5) * d)
        fovy = float(model.cam_fovy[self._camera_id])
        self.intrinsics = d415_intrinsics(self._width, self._height, fovy)

    @property
    def seg_downscale(self) -> int:
        return self._seg_down

    def render(self, data: mujoco.MjData) -> RGBDFrame:
        """Render the current state of ``data`` (kinematics must be up to date)."""
        _gl_context(self._width, self._height)
        scn, ctx = self._scene, self._ctx
        mujoco.mjv_updateScene(self._model, data, self._option, None, self._cam,
                               mujoco.mjtCatBit.mjCAT_ALL, scn)
        flags = scn.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = self._shadows
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = self._reflections
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = False
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = False
        mujoco.mjr_render(self._rect, scn, ctx)
        mujoco.mjr_readPixels(self._rgb_buf, self._depth_buf, self._rect, ctx)
        rgb = np.flipud(self._rgb_buf).copy()
        depth = np.flipud(self._depth_buf)
        depth_m = (self._d_coef / (depth.astype(np.float64) + self._c_coef)).astype(np.float32)
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        mujoco.mjr_render(self._seg_rect, scn, ctx)
        mujoco.mjr_readPixels(self._seg_buf, None, self._seg_rect, ctx)
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = False
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = False
        seg = np.flipud(self._seg_buf).astype(np.int32)
        segid = seg[..., 0] + (seg[..., 1] << 8) + (seg[..., 2] << 16)  # 0: background
        lut = np.full(scn.ngeom + 1, -1, np.int32)
        for i in range(scn.ngeom):
            g = scn.geoms[i]
            if g.segid >= 0 and g.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                lut[g.segid + 1] = g.objid
        segment_geom = lut[np.clip(segid, 0, scn.ngeom)]
        pos = data.cam_xpos[self._camera_id].copy()
        R = data.cam_xmat[self._camera_id].reshape(3, 3).copy()
        return RGBDFrame(rgb, depth_m, segment_geom, self._seg_down, self.intrinsics, pos, R)

    def close(self) -> None:
        """Free the model's GPU resources (the shared GL context stays)."""
        if self._ctx is not None:
            _gl_context(self._width, self._height)
            self._ctx.free()
            self._ctx = None  # type: ignore[assignment]

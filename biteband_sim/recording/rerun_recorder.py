"""A rerun recording of one skewering attempt, written atomically to a `.rrd` file.

The only module that imports rerun. One `AttemptRecorder` owns one dedicated
`rr.RecordingStream` with a single file sink (no viewer, no network), so attempts never share
a recording. Data goes to a hidden temporary file next to the target and is moved onto the
target by `close()`; on any failure the temporary file is deleted, so `path` either holds a
complete recording (footer included, passes `rerun rrd verify`) or does not exist.

Entity layout (all poses in the MuJoCo world frame, z up, metres; paths in `entities.py`):

    world                         view coordinates (right-handed, z up), static
    world/<body>                  Transform3D of the body per step (data.xpos, data.xquat)
    world/<body>/<geom>           Mesh3D of each visible geom in the body frame, static
    world/camera                  Transform3D (camera pose) and Pinhole (intrinsics): with a named
                                  `camera`, the pose per step and the pinhole (from the camera's
                                  fovy and the image size, MuJoCo's x right, y up, looking along
                                  -z) once; else both as `log_images` is given them
    world/camera/rgb              wrist RGB image
    world/camera/depth            wrist metric depth image [m]
    world/plan/path               the plan's key tool positions, as a line strip (log_plan)
    world/plan/key_positions      the same, labelled points
    world/plan/tool_axes          the tool orientation the plan holds, at the first key position
    world/setpoint                the tool's Cartesian set-point, per tick (log_tick)
    wrench/force/{x,y,z,norm}     tared force in the sensor frame [N], per step
    wrench/force/threshold        the strategy's force threshold [N], per step after log_plan
    wrench/torque/{x,y,z}         tared torque in the sensor frame [N m], per step
    joints/<joint>/{measured,command}   joint angles [rad], per tick
    tool/{x,y,z}/{setpoint,measured,target}   tool position [m], per tick
    tines/{touching,pierced}/<k>  0/1 per tine, per tick; tines/inside_mm/<k> [mm]
    hold/force/{lateral,lateral_cap,axial,axial_cap}   the weld's load and the flesh's caps [N]
    hold/torque/{x,y,z}[_cap]     the weld's moment about the channels and its caps [N m]
    perception/view               the view-pose RGB image a context was perceived from
    perception/view/box           its detection box
    perception/crop_rgb           the 144 x 144 crop (RGB) and perception/crop_depth (depth [m])
    events/phase                  text log: the state-machine phase, when it changes
    events/plan                   text log: the plan (threshold, reachability)
    events/tines                  text log: a tine touches, pierces, comes out of the item
    events/outcome                text log: the outcome, at the end
    outcome                       text document: the full outcome record

Every recording carries the blueprint of `blueprint.py`, so the viewer opens it in one layout.
Time is the simulated time on the duration timeline `sim_time`; the wall-clock `log_time`
timeline is turned off, so a recording depends only on the simulation.
"""

from __future__ import annotations

import json
import math
import os
import pathlib
import tempfile
import weakref
from collections.abc import Collection, Mapping, Sequence
from types import TracebackType
from typing import Self

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from rerun.error_utils import catch_and_log_exceptions

from biteband_sim.atomic import publish_permissions
from biteband_sim.errors import ConfigError, InvalidChoice, OutputPathError
from biteband_sim.recording import entities as ent
from biteband_sim.recording.blueprint import attempt_blueprint
from biteband_sim.recording.geom_mesh import geom_mesh_in_body, geom_rgba
from biteband_sim.recording.output_path import check_rrd_path

SIM_TIMELINE = "sim_time"
# Depth is stored as uint16 millimetres: the largest storable depth [mm].
DEPTH_MM_MAX = float(np.iinfo(np.uint16).max)

# Geom groups MuJoCo's viewer shows by default (mjvOption.geomgroup = 1 1 1 0 0 0); Menagerie-style
# models put collision geoms in group 3, so by default the recording shows what the viewer shows.
MUJOCO_DEFAULT_VISIBLE_GEOM_GROUPS = (0, 1, 2)

# JPEG quality for the RGB stream: a 640x480 frame drops from 0.9 MB raw to about 50 kB, and the
# image still reads as the camera's. None stores raw pixels.
DEFAULT_RGB_JPEG_QUALITY = 90

# Distance [m] at which the viewer draws the camera's image plane: about the wrist camera's
# distance to the plate at the start of an approach, so the frustum stays in the scene.
_IMAGE_PLANE_DISTANCE_M = 0.1

# Per-step data is kept in preallocated arrays and sent to rerun as columns every this many steps
# (10 s at a 50 Hz control rate), so a step costs a few array copies and no rerun call.
_STEP_BUFFER_ROWS = 500

# Longest wait [s] for the writer thread to drain to disk before the recording counts as failed.
_FLUSH_TIMEOUT_S = 60.0

_WRENCH_SERIES = (
    (f"{ent.WRENCH_FORCE}/x", "F_x [N]"),
    (f"{ent.WRENCH_FORCE}/y", "F_y [N]"),
    (f"{ent.WRENCH_FORCE}/z", "F_z [N]"),
    (f"{ent.WRENCH_TORQUE}/x", "T_x [N m]"),
    (f"{ent.WRENCH_TORQUE}/y", "T_y [N m]"),
    (f"{ent.WRENCH_TORQUE}/z", "T_z [N m]"),
)
_FORCE_NORM_PATH, _FORCE_NORM_NAME = f"{ent.WRENCH_FORCE}/norm", "|F| [N]"
_THRESHOLD_NAME = "force threshold [N] (stops descend, skewer)"
_RED, _GREY = (220, 40, 40), (150, 150, 150)
# One colour per joint / tine, shared by a joint's measured and commanded line (Tableau 10).
_PALETTE = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
            (227, 119, 194), (127, 127, 127))
_SETPOINT_RADIUS_M = 0.003
_PLAN_RADIUS_M = 0.001
_TOOL_AXIS_LENGTH_M = 0.03

_OUTCOME_LOG_LEVEL = {
    "success": rr.TextLogLevel.INFO,
    "failure": rr.TextLogLevel.WARN,
    "discarded": rr.TextLogLevel.WARN,
}

_WXYZ_TO_XYZW = [1, 2, 3, 0]


def _strict() -> catch_and_log_exceptions:
    """Make rerun raise on misuse instead of printing a warning and dropping the data."""
    return catch_and_log_exceptions(context="biteband recording", strict=True)


def _remove_if_present(path: pathlib.Path) -> None:
    path.unlink(missing_ok=True)


class AttemptRecorder:
    """Records one attempt: static geometry, per-step poses and wrench, images, phase, outcome,
    and through the optional hooks `log_plan` / `log_tick` the plan, the set-points, the joints,
    the tines and the hold.

    Use as a context manager (an exception in the block discards the file), or end with `close()`
    (keep) or `discard()` (delete); a recorder garbage-collected unclosed deletes its temporary file.

    Raises:
        OutputPathError: at construction if `path` does not end in `.rrd`, its folder is missing
            or not writable, or rerun logging is disabled (RERUN=off); at `close()` if the file
            could not be completed or moved into place.
        InvalidChoice: if a body or camera name is not in the model.
        ConfigError: if body names repeat, or a logged array has the wrong shape or dtype.
    """

    def __init__(
        self,
        path: pathlib.Path,
        model: mujoco.MjModel,
        body_names: Sequence[str],
        *,
        application_id: str = "biteband",
        geom_groups: Collection[int] = MUJOCO_DEFAULT_VISIBLE_GEOM_GROUPS,
        rgb_jpeg_quality: int | None = DEFAULT_RGB_JPEG_QUALITY,
        camera: str | None = None,
        look_at_m: Sequence[float] | None = None,
    ) -> None:
        """Open the recording and log the static geometry of `body_names`.

        Args:
            path: the `.rrd` file to produce; its folder must exist.
            model: the compiled model whose bodies are recorded.
            body_names: bodies whose pose (per step) and geometry (once) are recorded.
            application_id: rerun application id (groups recordings in the viewer).
            geom_groups: only geoms in these groups are drawn (default: MuJoCo viewer's default).
            rgb_jpeg_quality: JPEG quality 1-100 for RGB images, or None for raw pixels.
            camera: the model camera the images of `log_images` come from: its pose is recorded
                at every step and its pinhole (the camera's fovy, the images' size) with the
                first image. None: pose and intrinsics only as `log_images` is given them.
            look_at_m: (3,) world point the 3D view starts looking at (e.g. the plate's centre);
                None: the viewer frames the whole scene.
        """
        self._path = check_rrd_path(path)
        if rgb_jpeg_quality is not None and not 1 <= rgb_jpeg_quality <= 100:
            raise ConfigError(f"rgb_jpeg_quality must be in 1..100 or None, got {rgb_jpeg_quality}")
        if len(set(body_names)) != len(body_names):
            raise ConfigError(f"body names must be unique, got {list(body_names)}")
        self._body_ids = np.array([_body_id(model, name) for name in body_names], dtype=np.intp)
        self._body_paths = [f"world/{rr.escape_entity_path_part(name)}" for name in body_names]
        self._rgb_jpeg_quality = rgb_jpeg_quality
        self._camera_id = None if camera is None else _camera_id(model, camera)
        self._camera_fovy_deg = None if camera is None else float(model.cam_fovy[self._camera_id])
        self._look_at_m = None if look_at_m is None else tuple(float(v) for v in look_at_m)

        self._init_buffers(len(body_names))
        self._open_stream(application_id, model, body_names, geom_groups)

    def _open_stream(self, application_id: str, model: mujoco.MjModel, body_names: Sequence[str],
                     geom_groups: Collection[int]) -> None:
        """Start the stream into a temporary file beside the target, send the blueprint and the
        static geometry; on any failure nothing is left behind."""
        rec = rr.RecordingStream(application_id)
        if not rec.is_enabled():
            raise OutputPathError(
                f"cannot write recording {str(self._path)!r}: rerun logging is disabled (RERUN=off); unset RERUN"
            )
        try:
            fd, tmp_name = tempfile.mkstemp(dir=self._path.parent, prefix=f".{self._path.name}.", suffix=".partial")
            os.close(fd)
        except OSError as err:
            raise OutputPathError(f"cannot write recording {str(self._path)!r}: {err.strerror}") from err
        self._tmp_path = pathlib.Path(tmp_name)
        self._remove_tmp = weakref.finalize(self, _remove_if_present, self._tmp_path)

        try:
            rec.set_log_time_enabled(False)
            rec.save(self._tmp_path)
            self._rec = rec
            with _strict():
                rec.send_recording_name(self._path.stem)
                # Active and default: the file opens in this layout whatever layout the viewer held.
                rec.send_blueprint(attempt_blueprint(self._extra_blueprint_tabs(), self._look_at_m), make_active=True)
                self._log_static(model, body_names, geom_groups)
        except BaseException:
            rec.disconnect()
            self._remove_tmp()
            raise

    def _init_buffers(self, n_bodies: int) -> None:
        self._time_s = np.zeros(_STEP_BUFFER_ROWS)  # (rows,) [s]
        self._pos_world_body = np.zeros((_STEP_BUFFER_ROWS, n_bodies, 3))  # [m]
        self._quat_world_body_wxyz = np.zeros((_STEP_BUFFER_ROWS, n_bodies, 4))
        self._wrench_tared = np.zeros((_STEP_BUFFER_ROWS, 6))  # force [N], torque [N m]
        self._pos_world_camera = np.zeros((_STEP_BUFFER_ROWS, 3))  # [m]
        self._quat_world_camera_wxyz = np.zeros((_STEP_BUFFER_ROWS, 4))
        self._threshold_n = np.full(_STEP_BUFFER_ROWS, np.nan)  # NaN: before log_plan
        self._force_threshold_n: float | None = None
        self._series = _SeriesBuffer()
        self._setpoints: list[tuple[float, np.ndarray]] = []  # (time [s], position (3,) [m])
        self._last_tines: tuple[np.ndarray, np.ndarray] | None = None  # touched, pierced
        self._n_buffered = 0
        self._n_steps = 0
        self._last_phase: str | None = None
        self._logged_intrinsics: tuple[float, float, float, float, int, int] | None = None
        self._closed = False

    @property
    def path(self) -> pathlib.Path:
        """The `.rrd` file `close()` produces."""
        return self._path

    @property
    def n_steps(self) -> int:
        """Number of `log_step` calls so far."""
        return self._n_steps

    def log_step(self, data: mujoco.MjData, wrench_tared: np.ndarray, phase: str) -> None:
        """Record the body poses, the tared wrench and (if it changed) the phase at `data.time`.

        Args:
            data: the simulation state (after mj_step / mj_forward: xpos, xquat are read).
            wrench_tared: (6,) tared force [N] then torque [N m], in the sensor frame.
            phase: the state machine's current phase; logged only when it differs from the last.
        """
        self._check_open()
        wrench = np.asarray(wrench_tared)
        if wrench.shape != (6,):
            raise ConfigError(f"wrench_tared must have shape (6,) (force [N], torque [N m]), got {wrench.shape}")
        row = self._n_buffered
        self._time_s[row] = data.time
        # mode="clip" lets numpy write straight into the buffer (ids are valid by construction).
        np.take(data.xpos, self._body_ids, axis=0, out=self._pos_world_body[row], mode="clip")
        np.take(data.xquat, self._body_ids, axis=0, out=self._quat_world_body_wxyz[row], mode="clip")
        self._wrench_tared[row] = wrench
        if self._camera_id is not None:
            self._pos_world_camera[row] = data.cam_xpos[self._camera_id]
            mujoco.mju_mat2Quat(self._quat_world_camera_wxyz[row], data.cam_xmat[self._camera_id])
        self._threshold_n[row] = np.nan if self._force_threshold_n is None else self._force_threshold_n
        self._n_buffered += 1
        self._n_steps += 1
        if phase != self._last_phase:
            self._last_phase = phase
            with _strict():
                self._rec.set_time(SIM_TIMELINE, duration=float(data.time))
                self._rec.log(ent.PHASE_LOG, rr.TextLog(f"phase: {phase}", level=rr.TextLogLevel.INFO), strict=True)
        if self._n_buffered == _STEP_BUFFER_ROWS:
            self._send_buffered_steps()

    def log_images(
        self,
        time_s: float,
        rgb: np.ndarray,
        depth_m: np.ndarray,
        *,
        intrinsics: tuple[float, float, float, float] | None = None,
        T_world_camera: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> None:
        """Record one wrist RGBD frame.

        Args:
            time_s: simulated time of the frame [s].
            rgb: (H, W, 3) uint8, row 0 at the top of the image.
            depth_m: (H, W) floating metric depth [m], same H and W as `rgb`.
            intrinsics: (fx, fy, cx, cy) [px]; if given, the camera is drawn as a pinhole and the
                images are projected in the 3D view.
            T_world_camera: (position (3,) [m], quaternion (4,) wxyz) of the camera in the world,
                in MuJoCo's camera convention: x right, y up, looking along -z.
        """
        self._check_open()
        rgb, depth_m = np.asarray(rgb), np.asarray(depth_m)
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise ConfigError(f"rgb must be (H, W, 3) uint8, got {rgb.shape} {rgb.dtype}")
        if depth_m.shape != rgb.shape[:2] or not np.issubdtype(depth_m.dtype, np.floating):
            raise ConfigError(
                f"depth_m must be (H, W) = {rgb.shape[:2]} floating metres, got {depth_m.shape} {depth_m.dtype}"
            )
        height, width = rgb.shape[:2]
        if self._camera_fovy_deg is not None:
            if intrinsics is not None or T_world_camera is not None:
                raise ConfigError("this recorder takes the camera's pose and intrinsics from the model camera "
                                  "it was given; pass neither intrinsics nor T_world_camera")
            # MuJoCo renders with the vertical field of view fovy, square pixels, centred.
            f_px = 0.5 * height / math.tan(0.5 * math.radians(self._camera_fovy_deg))
            intrinsics = (f_px, f_px, 0.5 * width, 0.5 * height)
        with _strict():
            self._rec.set_time(SIM_TIMELINE, duration=float(time_s))
            if T_world_camera is not None:
                pos_world_camera, quat_world_camera_wxyz = T_world_camera
                self._rec.log(ent.CAMERA, _transform(pos_world_camera, quat_world_camera_wxyz), strict=True)
            if intrinsics is not None:
                self._log_pinhole(intrinsics, width, height)
            image = rr.Image(rgb)
            if self._rgb_jpeg_quality is not None:
                image = image.compress(jpeg_quality=self._rgb_jpeg_quality)
            self._rec.log(ent.CAMERA_RGB, image, strict=True)
            # Depth as uint16 millimetres (half the size of float32 metres; a D415 resolves
            # about 1 mm at the working distance); 0 = no reading, beyond 65.5 m saturates.
            depth_mm = np.clip(np.nan_to_num(depth_m, nan=0.0, posinf=0.0) * 1000.0, 0.0,
                               DEPTH_MM_MAX)
            depth_image = rr.DepthImage(np.rint(depth_mm).astype(np.uint16), meter=1000.0)
            self._rec.log(ent.CAMERA_DEPTH, depth_image, strict=True)

    def _log_pinhole(self, intrinsics: tuple[float, float, float, float], width: int, height: int) -> None:
        key = (*(float(v) for v in intrinsics), width, height)
        if key == self._logged_intrinsics:
            return
        fx, fy, cx, cy = key[:4]
        pinhole = rr.Pinhole(
            focal_length=[fx, fy],
            principal_point=[cx, cy],
            width=width,
            height=height,
            camera_xyz=rr.ViewCoordinates.RUB,
            image_plane_distance=_IMAGE_PLANE_DISTANCE_M,
        )
        # Static with a model camera: one pinhole, the frustum drawn at all times.
        self._rec.log(ent.CAMERA, pinhole, static=self._camera_fovy_deg is not None, strict=True)
        self._logged_intrinsics = key

    def log_context(
        self,
        time_s: float,
        rgb: np.ndarray,
        box_px: tuple[int, int, int, int],
        crop_rgb: np.ndarray,
        crop_depth_m: np.ndarray,
    ) -> None:
        """Record the perceived context before the attempt: the view image with the detection box
        and the crop the featurizer sees.

        Args:
            time_s: simulated time of the frame [s].
            rgb: (H, W, 3) uint8 view image.
            box_px: detection box (x0, y0, x1, y1) [px]; (0, 0, 0, 0): nothing detected.
            crop_rgb: (h, w, 3) uint8 crop.
            crop_depth_m: (h, w) floating metric depth of the crop [m], 0 = no reading.
        """
        self._check_open()
        rgb, crop_rgb, crop_depth_m = np.asarray(rgb), np.asarray(crop_rgb), np.asarray(crop_depth_m)
        for name, image in (("rgb", rgb), ("crop_rgb", crop_rgb)):
            if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
                raise ConfigError(f"{name} must be (H, W, 3) uint8, got {image.shape} {image.dtype}")
        if crop_depth_m.shape != crop_rgb.shape[:2] or not np.issubdtype(crop_depth_m.dtype, np.floating):
            raise ConfigError(f"crop_depth_m must be (h, w) = {crop_rgb.shape[:2]} floating metres")
        x0, y0, x1, y1 = (int(v) for v in box_px)
        with _strict():
            self._rec.set_time(SIM_TIMELINE, duration=float(time_s))
            image = rr.Image(rgb)
            if self._rgb_jpeg_quality is not None:
                image = image.compress(jpeg_quality=self._rgb_jpeg_quality)
            self._rec.log(ent.PERCEPTION_VIEW, image, strict=True)
            if x1 > x0 and y1 > y0:
                box = rr.Boxes2D(array=[x0, y0, x1, y1], array_format=rr.Box2DFormat.XYXY, labels=["item"])
                self._rec.log(ent.PERCEPTION_BOX, box, strict=True)
            self._rec.log(ent.PERCEPTION_CROP_RGB, rr.Image(crop_rgb), strict=True)
            depth_mm = np.rint(np.clip(crop_depth_m * 1000.0, 0.0, DEPTH_MM_MAX)).astype(np.uint16)
            self._rec.log(ent.PERCEPTION_CROP_DEPTH, rr.DepthImage(depth_mm, meter=1000.0), strict=True)

    def log_plan(
        self,
        time_s: float,
        *,
        key_positions_m: Mapping[str, np.ndarray],
        R_world_tool: np.ndarray,
        force_threshold_n: float,
        planning_error: str | None = None,
    ) -> None:
        """Record the plan: its key tool positions as a path in the 3D scene, the strategy's
        force threshold (drawn beside the force from here on) and the reachability verdict.

        Args:
            time_s: simulated time of planning [s].
            key_positions_m: name -> (3,) tool position in the world [m], in the order the motion
                visits them (e.g. above, approach, deepest, lift).
            R_world_tool: (3, 3) the tool orientation the plan holds.
            force_threshold_n: the tared force magnitude that stops the push [N].
            planning_error: why the plan cannot be executed, or None.
        """
        self._check_open()
        names = list(key_positions_m)
        positions = np.array([np.asarray(key_positions_m[name], dtype=np.float64) for name in names])
        if positions.ndim != 2 or positions.shape[1:] != (3,) or len(names) < 2:
            raise ConfigError(
                f"key_positions_m must map at least two names to (3,) positions [m], got {positions.shape}")
        R_world_tool = np.asarray(R_world_tool, dtype=np.float64)
        if R_world_tool.shape != (3, 3):
            raise ConfigError(f"R_world_tool must be (3, 3), got {R_world_tool.shape}")
        if not math.isfinite(force_threshold_n) or force_threshold_n <= 0.0:
            raise ConfigError(f"force_threshold_n must be a positive force [N], got {force_threshold_n}")
        self._force_threshold_n = float(force_threshold_n)
        verdict = "reachable" if planning_error is None else planning_error
        message = (f"plan: {' -> '.join(names)}; force threshold {force_threshold_n:.2f} N; {verdict}")
        with _strict():
            self._rec.set_time(SIM_TIMELINE, duration=float(time_s))
            self._rec.log(ent.PLAN_PATH, rr.LineStrips3D([positions], radii=[_PLAN_RADIUS_M], colors=[_GREY]),
                          strict=True)
            self._rec.log(
                ent.PLAN_KEY_POSITIONS,
                rr.Points3D(positions, radii=[2 * _PLAN_RADIUS_M], colors=[_GREY], labels=names, show_labels=True),
                strict=True,
            )
            # The held tool orientation, drawn at the first key position: x red, y green, z blue.
            axes = rr.Arrows3D(vectors=_TOOL_AXIS_LENGTH_M * R_world_tool.T,
                               origins=np.repeat(positions[:1], 3, axis=0),
                               colors=[(230, 60, 60), (60, 180, 60), (60, 90, 230)])
            self._rec.log(ent.PLAN_TOOL_AXES, axes, strict=True)
            level = rr.TextLogLevel.INFO if planning_error is None else rr.TextLogLevel.WARN
            self._rec.log(ent.PLAN_LOG, rr.TextLog(message, level=level), strict=True)

    def log_tick(
        self,
        time_s: float,
        *,
        joint_names: Sequence[str],
        q_measured_rad: np.ndarray,
        q_command_rad: np.ndarray,
        setpoint_pos_m: np.ndarray,
        target_pos_m: np.ndarray,
        tool_pos_m: np.ndarray,
        tine_touching: np.ndarray,
        tine_touched: np.ndarray,
        tine_pierced: np.ndarray,
        tine_inside_m: np.ndarray,
        hold: Mapping[str, object] | None = None,
    ) -> None:
        """Record one control tick: joints, tool and set-point, tines, the hold.

        Series are buffered and sent as columns (like `log_step`); a tine's events (touched,
        pierced, came out) go to the text log when its state changes from the last tick, so an
        event shorter than a tick is seen only in the latched `tine_touched`.

        Args:
            time_s: simulated time of the tick [s].
            joint_names: the arm's joints, in the order of the angle vectors.
            q_measured_rad, q_command_rad: (n_joints,) joint angles and servo targets [rad].
            setpoint_pos_m, target_pos_m, tool_pos_m: (3,) the Cartesian set-point, the state
                machine's target and the tool's actual position, world [m].
            tine_touching: (n_tines,) bool, the tine touches the item now.
            tine_touched: (n_tines,) bool, the tine has touched the item in this attempt.
            tine_pierced: (n_tines,) bool, the tine is inside the item.
            tine_inside_m: (n_tines,) the length of each tine inside the item [m].
            hold: None while no tine is inside, else the weld's load and the flesh's caps:
                lateral_n, lateral_cap_n, axial_n, axial_cap_n [N], torque_n_m,
                torque_cap_n_m ((3,) about the fork's x, y, z [N m]).
        """
        self._check_open()
        q_measured, q_command = np.asarray(q_measured_rad, float), np.asarray(q_command_rad, float)
        if q_measured.shape != (len(joint_names),) or q_command.shape != q_measured.shape:
            raise ConfigError(f"joint angles must have one value per joint ({len(joint_names)}), "
                              f"got {q_measured.shape} and {q_command.shape}")
        positions = [np.asarray(v, float) for v in (setpoint_pos_m, tool_pos_m, target_pos_m)]
        if any(v.shape != (3,) for v in positions):
            raise ConfigError("setpoint_pos_m, target_pos_m and tool_pos_m must be (3,) positions [m]")
        touching, touched, pierced = (np.asarray(v, bool) for v in (tine_touching, tine_touched, tine_pierced))
        inside_m = np.asarray(tine_inside_m, float)
        if not touching.shape == touched.shape == pierced.shape == inside_m.shape or touching.ndim != 1:
            raise ConfigError("the tine arrays must all be (n_tines,)")
        t = float(time_s)
        self._add_tick_series(t, joint_names, (q_measured, q_command), positions, (touching, pierced, inside_m))
        if hold is not None:
            self._add_hold(t, hold)
        self._setpoints.append((t, positions[0].copy()))
        self._log_tine_events(t, touched, pierced)
        if len(self._setpoints) >= _STEP_BUFFER_ROWS:
            with _strict():
                self._send_buffered_ticks()

    def _add_tick_series(self, t: float, joint_names: Sequence[str], joints: tuple[np.ndarray, np.ndarray],
                         positions: list[np.ndarray], tines: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
        add = self._series.add
        q_measured, q_command = joints
        touching, pierced, inside_m = tines
        for k, joint in enumerate(joint_names):
            path, color = f"{ent.JOINTS}/{rr.escape_entity_path_part(joint)}", _PALETTE[k % len(_PALETTE)]
            add(f"{path}/measured", t, q_measured[k], f"{joint} measured", color, 2.0)
            add(f"{path}/command", t, q_command[k], f"{joint} command", color, 1.0)
        for axis, (setpoint, tool, target) in zip("xyz", zip(*positions, strict=True), strict=True):
            add(f"{ent.TOOL}/{axis}/setpoint", t, setpoint, f"set-point {axis}", _PALETTE[0], 1.0)
            add(f"{ent.TOOL}/{axis}/measured", t, tool, f"tool {axis}", _PALETTE[1], 2.0)
            add(f"{ent.TOOL}/{axis}/target", t, target, f"state machine target {axis}", _GREY, 1.0)
        for k in range(touching.shape[0]):
            color = _PALETTE[k % len(_PALETTE)]
            add(f"{ent.TINES}/touching/{k}", t, float(touching[k]), f"tine {k} touching", color, 2.0)
            add(f"{ent.TINES}/pierced/{k}", t, float(pierced[k]), f"tine {k} pierced", color, 2.0)
            depth_mm = 1000.0 * float(inside_m[k]) if pierced[k] else 0.0
            add(f"{ent.TINES}/inside_mm/{k}", t, depth_mm, f"tine {k} inside [mm]", color, 2.0)

    def _add_hold(self, t: float, hold: Mapping[str, object]) -> None:
        add = self._series.add
        force = f"{ent.HOLD}/force"
        try:
            add(f"{force}/lateral", t, float(hold["lateral_n"]), "across the tines [N]", _PALETTE[0], 2.0)
            add(f"{force}/lateral_cap", t, float(hold["lateral_cap_n"]), "cap across (tears) [N]", _PALETTE[0], 1.0)
            add(f"{force}/axial", t, abs(float(hold["axial_n"])), "|along the tines| [N]", _PALETTE[1], 2.0)
            add(f"{force}/axial_cap", t, float(hold["axial_cap_n"]), "cap along (slides) [N]", _PALETTE[1], 1.0)
            torque = np.asarray(hold["torque_n_m"], float)
            caps = np.asarray(hold["torque_cap_n_m"], float)
        except KeyError as err:
            raise ConfigError(f"hold lacks {err}; it needs lateral_n, lateral_cap_n, axial_n, axial_cap_n, "
                              "torque_n_m, torque_cap_n_m") from err
        if torque.shape != (3,) or caps.shape != (3,):
            raise ConfigError("hold torque_n_m and torque_cap_n_m must be (3,) [N m]")
        for k, axis in enumerate("xyz"):
            color = _PALETTE[k]
            add(f"{ent.HOLD}/torque/{axis}", t, abs(float(torque[k])), f"|T_{axis}| [N m]", color, 2.0)
            add(f"{ent.HOLD}/torque/{axis}_cap", t, float(caps[k]), f"cap {axis} (turns) [N m]", color, 1.0)

    def _log_tine_events(self, t: float, touched: np.ndarray, pierced: np.ndarray) -> None:
        was_touched, was_pierced = self._last_tines or (np.zeros_like(touched), np.zeros_like(pierced))
        events = []
        for k in range(touched.shape[0]):
            if touched[k] and not was_touched[k]:
                events.append((f"tine {k} touched the item", rr.TextLogLevel.INFO))
            if pierced[k] and not was_pierced[k]:
                events.append((f"tine {k} pierced the item", rr.TextLogLevel.INFO))
            if was_pierced[k] and not pierced[k]:
                events.append((f"tine {k} came out of the item", rr.TextLogLevel.WARN))
        self._last_tines = (touched.copy(), pierced.copy())
        if events:
            with _strict():
                self._rec.set_time(SIM_TIMELINE, duration=t)
                for text, level in events:
                    self._rec.log(ent.TINE_LOG, rr.TextLog(text, level=level), strict=True)

    def log_outcome(self, time_s: float, result: Mapping[str, object]) -> None:
        """Record the attempt's outcome: a one-line text log entry and the full record as a table.

        The log level follows `result["outcome"]`: INFO for success, WARN for failure or
        discarded, INFO for anything else.
        """
        self._check_open()
        outcome = str(result.get("outcome", "unknown"))
        summary = f"outcome: {outcome}"
        if "reason" in result:
            summary += f" ({result['reason']})"
        rows = "\n".join(f"| `{key}` | {json.dumps(value, default=str)} |" for key, value in result.items())
        document = f"# Attempt outcome\n\n| field | value |\n|---|---|\n{rows}\n"
        with _strict():
            self._rec.set_time(SIM_TIMELINE, duration=float(time_s))
            level = _OUTCOME_LOG_LEVEL.get(outcome, rr.TextLogLevel.INFO)
            self._rec.log(ent.OUTCOME_LOG, rr.TextLog(summary, level=level), strict=True)
            self._rec.log(ent.OUTCOME, rr.TextDocument(document, media_type=rr.MediaType.MARKDOWN), strict=True)

    def close(self) -> None:
        """Finish the file and move it onto `path`. Idempotent.

        Raises:
            OutputPathError: if the file could not be completed or moved; nothing is left behind.
        """
        if self._closed:
            return
        self._closed = True
        try:
            with _strict():
                self._send_buffered_steps()
                self._send_buffered_ticks()
            self._rec.flush(timeout_sec=_FLUSH_TIMEOUT_S)
            self._rec.disconnect()  # drops the file sink, which writes the footer and closes the file
            if not rr.bindings.check_for_rrd_footer(self._tmp_path):
                raise OutputPathError(f"recording {str(self._path)!r} was not completed: no footer in the file")
            publish_permissions(self._tmp_path)
            os.replace(self._tmp_path, self._path)
        except OSError as err:
            self._remove_tmp()
            raise OutputPathError(f"cannot write recording {str(self._path)!r}: {err}") from err
        except BaseException:
            self._remove_tmp()
            raise
        self._remove_tmp.detach()

    def discard(self) -> None:
        """Stop recording and delete everything written so far; `path` is not touched. Idempotent."""
        if self._closed:
            return
        self._closed = True
        try:
            self._rec.disconnect()
        finally:
            self._remove_tmp()

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc_val: BaseException | None,
        exc_tb: TracebackType | None,
    ) -> None:
        if exc_type is None:
            self.close()
        else:
            self.discard()

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError(f"recorder for {str(self._path)!r} is already closed")

    def _log_static(self, model: mujoco.MjModel, body_names: Sequence[str], geom_groups: Collection[int]) -> None:
        self._rec.log(ent.WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, strict=True)
        for entity, name in _WRENCH_SERIES + ((_FORCE_NORM_PATH, _FORCE_NORM_NAME),):
            self._rec.log(entity, rr.SeriesLines(names=name), static=True, strict=True)
        self._rec.log(ent.FORCE_THRESHOLD, rr.SeriesLines(names=_THRESHOLD_NAME, colors=[_RED], widths=[2.0]),
                      static=True, strict=True)
        skipped = []
        for body_path, body_name, body_id in zip(self._body_paths, body_names, self._body_ids, strict=True):
            first = int(model.body_geomadr[body_id])
            for k, geom_id in enumerate(range(first, first + int(model.body_geomnum[body_id]))):
                rgba = geom_rgba(model, geom_id)
                if int(model.geom_group[geom_id]) not in geom_groups or rgba[3] == 0.0:
                    continue
                geom_name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, geom_id) or f"geom_{k}"
                mesh = geom_mesh_in_body(model, geom_id)
                if mesh is None:
                    skipped.append(f"{body_name}/{geom_name}")
                    continue
                self._rec.log(
                    f"{body_path}/{rr.escape_entity_path_part(geom_name)}",
                    rr.Mesh3D(
                        vertex_positions=mesh.vertices,
                        triangle_indices=mesh.triangles,
                        vertex_normals=mesh.normals,
                        albedo_factor=np.round(rgba * 255.0).astype(np.uint8),
                    ),
                    static=True,
                    strict=True,
                )
        if skipped:
            # Said in the recording itself, where whoever looks for the missing geometry looks.
            message = f"geoms not drawn (height field / SDF types are not tessellated): {', '.join(skipped)}"
            self._rec.log(ent.RECORDER_LOG, rr.TextLog(message, level=rr.TextLogLevel.WARN), static=True, strict=True)

    def _extra_blueprint_tabs(self) -> list[rrb.View | rrb.Container]:
        """More views for the blueprint's tab group (a subclass that logs more adds them)."""
        return []

    def _send_buffered_ticks(self) -> None:
        self._series.send(self._rec)
        if self._setpoints:
            times = np.array([t for t, _ in self._setpoints])
            points = rr.Points3D.columns(positions=np.array([p for _, p in self._setpoints]),
                                         radii=np.full(len(times), _SETPOINT_RADIUS_M))
            self._rec.send_columns(ent.SETPOINT, indexes=[rr.TimeColumn(SIM_TIMELINE, duration=times)],
                                   columns=points, strict=True)
            self._setpoints = []

    def _send_buffered_steps(self) -> None:
        n = self._n_buffered
        if n == 0:
            return
        time_column = [rr.TimeColumn(SIM_TIMELINE, duration=self._time_s[:n])]
        for k, body_path in enumerate(self._body_paths):
            transforms = rr.Transform3D.columns(
                translation=self._pos_world_body[:n, k],
                quaternion=self._quat_world_body_wxyz[:n, k][:, _WXYZ_TO_XYZW],
            )
            self._rec.send_columns(body_path, indexes=time_column, columns=transforms, strict=True)
        wrench = self._wrench_tared[:n]
        for component, (entity, _) in enumerate(_WRENCH_SERIES):
            columns = rr.Scalars.columns(scalars=wrench[:, component])
            self._rec.send_columns(entity, indexes=time_column, columns=columns, strict=True)
        norm = rr.Scalars.columns(scalars=np.linalg.norm(wrench[:, :3], axis=1))
        self._rec.send_columns(_FORCE_NORM_PATH, indexes=time_column, columns=norm, strict=True)
        if self._camera_id is not None:
            transforms = rr.Transform3D.columns(
                translation=self._pos_world_camera[:n],
                quaternion=self._quat_world_camera_wxyz[:n][:, _WXYZ_TO_XYZW],
            )
            self._rec.send_columns(ent.CAMERA, indexes=time_column, columns=transforms, strict=True)
        planned = np.isfinite(self._threshold_n[:n])
        if planned.any():
            threshold_time = [rr.TimeColumn(SIM_TIMELINE, duration=self._time_s[:n][planned])]
            columns = rr.Scalars.columns(scalars=self._threshold_n[:n][planned])
            self._rec.send_columns(ent.FORCE_THRESHOLD, indexes=threshold_time, columns=columns, strict=True)
        self._n_buffered = 0


class _SeriesBuffer:
    """Scalar samples per entity, sent as one column per entity; each series' name, colour and
    width are logged (static) with its first sample."""

    def __init__(self) -> None:
        self._samples: dict[str, tuple[list[float], list[float]]] = {}
        self._styles: dict[str, rr.SeriesLines] = {}
        self._declared: set[str] = set()

    def add(self, entity: str, time_s: float, value: float, name: str, color: tuple[int, int, int],
            width: float) -> None:
        samples = self._samples.get(entity)
        if samples is None:
            samples = self._samples[entity] = ([], [])
            if entity not in self._declared:
                self._styles[entity] = rr.SeriesLines(names=name, colors=[color], widths=[width])
        samples[0].append(time_s)
        samples[1].append(float(value))

    def send(self, rec: rr.RecordingStream) -> None:
        for entity, style in self._styles.items():
            rec.log(entity, style, static=True, strict=True)
            self._declared.add(entity)
        self._styles = {}
        for entity, (times, values) in self._samples.items():
            rec.send_columns(entity, indexes=[rr.TimeColumn(SIM_TIMELINE, duration=np.array(times))],
                             columns=rr.Scalars.columns(scalars=np.array(values)), strict=True)
        self._samples = {}


def _element_id(model: mujoco.MjModel, kind: mujoco.mjtObj, what: str, name: str, count: int) -> int:
    """The id of the model's ``kind`` element ``name``; raises InvalidChoice naming the valid ones."""
    element_id = mujoco.mj_name2id(model, kind, name)
    if element_id < 0:
        valid = [mujoco.mj_id2name(model, kind, i) or f"<unnamed {i}>" for i in range(count)]
        raise InvalidChoice(what, name, valid)
    return element_id


def _camera_id(model: mujoco.MjModel, name: str) -> int:
    return _element_id(model, mujoco.mjtObj.mjOBJ_CAMERA, "camera", name, model.ncam)


def _body_id(model: mujoco.MjModel, name: str) -> int:
    return _element_id(model, mujoco.mjtObj.mjOBJ_BODY, "body", name, model.nbody)


def _transform(pos: np.ndarray, quat_wxyz: np.ndarray) -> rr.Transform3D:
    pos, quat_wxyz = np.asarray(pos, dtype=np.float64), np.asarray(quat_wxyz, dtype=np.float64)
    if pos.shape != (3,) or quat_wxyz.shape != (4,) or not math.isclose(np.linalg.norm(quat_wxyz), 1.0, abs_tol=1e-6):
        raise ConfigError(
            f"a pose must be (position (3,) [m], unit quaternion (4,) wxyz), got {pos.shape}, {quat_wxyz.tolist()}"
        )
    return rr.Transform3D(translation=pos, quaternion=rr.Quaternion(xyzw=quat_wxyz[_WXYZ_TO_XYZW]))

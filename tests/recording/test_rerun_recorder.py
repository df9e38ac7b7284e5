"""AttemptRecorder: a complete, verifiable .rrd at the path, or nothing at all."""

from __future__ import annotations

import pathlib
import subprocess
import sys
from collections import Counter

import mujoco
import numpy as np
import pytest
from rerun.chunk import Chunk, RrdReader

from biteband_sim.errors import ConfigError, InvalidChoice, OutputPathError
from biteband_sim.recording import AttemptRecorder

from .rerun_cli import rerun_cli

N_STEPS = 30
IMAGE_HW = (12, 16)
INTRINSICS = (20.0, 20.0, 8.0, 6.0)  # fx, fy, cx, cy [px]

# A fork-like body with primitive and collision geoms, a mesh "food", both free.
XML = """
<mujoco>
  <asset>
    <mesh name="wedge" vertex="0 0 0  0.03 0 0  0 0.02 0  0 0 0.015  0.03 0 0.015  0 0.02 0.015"/>
    <material name="steel" rgba="0.7 0.7 0.75 1"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.1"/>
    <body name="fork" pos="0 0 0.3" quat="0.7071068 0.7071068 0 0">
      <freejoint/>
      <geom name="handle" type="box" size="0.005 0.01 0.06" material="steel"/>
      <geom name="tine" type="capsule" size="0.001 0.01" pos="0 0 -0.07"/>
      <geom name="handle_collision" type="box" size="0.005 0.01 0.06" group="3"/>
      <camera name="wrist" pos="0 0.02 0" xyaxes="1 0 0 0 0 1" fovy="45"/>
    </body>
    <body name="food" pos="0.1 0 0.05">
      <freejoint/>
      <geom name="apple" type="mesh" mesh="wedge" rgba="0.9 0.8 0.5 1"/>
    </body>
  </worldbody>
</mujoco>
"""




def _rrd_verify(path: pathlib.Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*rerun_cli(), "rrd", "verify", str(path)], capture_output=True, text=True, timeout=60)


def _chunks(path: pathlib.Path) -> list[Chunk]:
    return RrdReader(path).stream().to_chunks()


def _temporal_rows(chunks: list[Chunk]) -> Counter[str]:
    rows: Counter[str] = Counter()
    for chunk in chunks:
        if not chunk.is_static:
            rows[chunk.entity_path] += chunk.num_rows
    return rows


def _static_paths(chunks: list[Chunk]) -> set[str]:
    return {chunk.entity_path for chunk in chunks if chunk.is_static}


def _column(chunks: list[Chunk], entity_path: str, component: str) -> list[object]:
    values: list[object] = []
    for chunk in chunks:
        if chunk.entity_path == entity_path and not chunk.is_static:
            batch = chunk.to_record_batch()
            if component in batch.schema.names:
                values += batch.column(component).to_pylist()
    return values


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(XML)


def _record_attempt(model: mujoco.MjModel, path: pathlib.Path, n_steps: int = N_STEPS) -> None:
    data = mujoco.MjData(model)
    rgb = np.full((*IMAGE_HW, 3), 128, dtype=np.uint8)
    depth_m = np.full(IMAGE_HW, 0.25, dtype=np.float32)
    with AttemptRecorder(path, model, ["fork", "food"]) as recorder:
        for step in range(n_steps):
            mujoco.mj_step(model, data)
            wrench_tared = np.array([0.0, 0.0, -0.1 * step, 0.0, 0.01, 0.0])
            recorder.log_step(data, wrench_tared, "approach" if step < n_steps // 2 else "skewer")
            if step % 10 == 0:
                camera_pose = (np.array([0.0, 0.0, 0.5]), np.array([1.0, 0.0, 0.0, 0.0]))
                recorder.log_images(data.time, rgb, depth_m, intrinsics=INTRINSICS, T_world_camera=camera_pose)
        recorder.log_outcome(data.time, {"outcome": "success", "reason": "held", "peak_force_n": 2.9})


@pytest.fixture(scope="module")
def recording(model: mujoco.MjModel, tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    path = tmp_path_factory.mktemp("rec") / "attempt.rrd"
    _record_attempt(model, path)
    return path


def test_recording_passes_rerun_rrd_verify(recording: pathlib.Path) -> None:
    result = _rrd_verify(recording)
    assert result.returncode == 0, result.stderr


def test_verify_rejects_a_file_that_is_not_a_recording(tmp_path: pathlib.Path) -> None:
    # Guards the check above: verify must be able to fail.
    not_rrd = tmp_path / "junk.rrd"
    not_rrd.write_bytes(b"definitely not an rrd file")
    assert _rrd_verify(not_rrd).returncode != 0


def test_only_the_finished_file_is_left_in_the_folder(recording: pathlib.Path) -> None:
    assert [p.name for p in recording.parent.iterdir()] == [recording.name]


def test_the_finished_file_is_readable_like_any_file_the_user_writes(recording: pathlib.Path) -> None:
    import os
    import stat

    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(recording.stat().st_mode) == 0o666 & ~umask


def test_every_visible_geom_is_logged_once_under_its_body(recording: pathlib.Path) -> None:
    static = _static_paths(_chunks(recording))
    assert {"/world/fork/handle", "/world/fork/tine", "/world/food/apple", "/world"} <= static
    assert "/world/fork/handle_collision" not in static  # group 3, hidden as in MuJoCo's viewer
    assert not any(p.startswith("/world/world") for p in static)  # bodies not asked for are left out


def test_each_step_logs_both_poses_and_all_wrench_series(recording: pathlib.Path) -> None:
    rows = _temporal_rows(_chunks(recording))
    series = [f"/wrench/force/{axis}" for axis in ("x", "y", "z", "norm")]
    series += [f"/wrench/torque/{axis}" for axis in ("x", "y", "z")]
    for entity_path in ["/world/fork", "/world/food", *series]:
        assert rows[entity_path] == N_STEPS, entity_path


def test_body_rotation_is_stored_as_xyzw(recording: pathlib.Path) -> None:
    # The fork starts rotated 90 degrees about x: MuJoCo wxyz (0.707, 0.707, 0, 0).
    first_quaternion = _column(_chunks(recording), "/world/fork", "Transform3D:quaternion")[0]
    np.testing.assert_allclose(np.ravel(first_quaternion), [0.7071068, 0.0, 0.0, 0.7071068], atol=1e-3)


def test_force_norm_is_the_length_of_the_force(recording: pathlib.Path) -> None:
    norms = np.ravel(_column(_chunks(recording), "/wrench/force/norm", "Scalars:scalars"))
    np.testing.assert_allclose(norms, 0.1 * np.arange(N_STEPS), atol=1e-9)


def test_phase_is_logged_only_when_it_changes(recording: pathlib.Path) -> None:
    texts = _column(_chunks(recording), "/events/phase", "TextLog:text")
    assert [t[0] for t in texts] == ["phase: approach", "phase: skewer"]


def test_images_camera_and_outcome_are_recorded(recording: pathlib.Path) -> None:
    rows = _temporal_rows(_chunks(recording))
    n_frames = len(range(0, N_STEPS, 10))
    assert rows["/world/camera/rgb"] == n_frames
    assert rows["/world/camera/depth"] == n_frames
    assert rows["/events/outcome"] == 1
    assert rows["/outcome"] == 1


def test_timeline_is_simulated_time_only(recording: pathlib.Path) -> None:
    timelines = {name for chunk in _chunks(recording) if not chunk.is_static for name in chunk.timeline_names}
    assert timelines == {"sim_time"}


def test_steps_beyond_one_buffer_are_all_kept(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    path = tmp_path / "long.rrd"
    n_steps = 1234  # more than two of the recorder's internal buffers
    _record_attempt(model, path, n_steps=n_steps)
    assert _temporal_rows(_chunks(path))["/world/food"] == n_steps


def test_two_recorders_do_not_share_data(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    data = mujoco.MjData(model)
    with (
        AttemptRecorder(tmp_path / "a.rrd", model, ["fork"]) as first,
        AttemptRecorder(tmp_path / "b.rrd", model, ["food"]) as second,
    ):
        first.log_step(data, np.zeros(6), "a")
        second.log_step(data, np.zeros(6), "b")
    first_paths = {chunk.entity_path for chunk in _chunks(tmp_path / "a.rrd")}
    second_paths = {chunk.entity_path for chunk in _chunks(tmp_path / "b.rrd")}
    assert "/world/fork" in first_paths and "/world/food" not in first_paths
    assert "/world/food" in second_paths and "/world/fork" not in second_paths


def test_nothing_is_at_the_path_until_close(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    path = tmp_path / "attempt.rrd"
    recorder = AttemptRecorder(path, model, ["fork"])
    recorder.log_step(mujoco.MjData(model), np.zeros(6), "approach")
    assert not path.exists()
    recorder.close()
    assert path.exists()


def test_exception_inside_with_leaves_no_file(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    with pytest.raises(RuntimeError, match="simulated crash"):
        with AttemptRecorder(tmp_path / "attempt.rrd", model, ["fork", "food"]) as recorder:
            recorder.log_step(mujoco.MjData(model), np.zeros(6), "approach")
            raise RuntimeError("simulated crash")
    assert list(tmp_path.iterdir()) == []


def test_an_unclosed_recorder_leaves_no_file_once_collected(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    recorder = AttemptRecorder(tmp_path / "attempt.rrd", model, ["fork"])
    del recorder
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["attempt.txt", "attempt", "attempt.rrd.tmp"])
def test_wrong_suffix_raises_before_writing(model: mujoco.MjModel, tmp_path: pathlib.Path, name: str) -> None:
    with pytest.raises(OutputPathError, match=r"\.rrd"):
        AttemptRecorder(tmp_path / name, model, ["fork"])
    assert list(tmp_path.iterdir()) == []


def test_missing_folder_raises_before_writing(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    with pytest.raises(OutputPathError, match="does not exist"):
        AttemptRecorder(tmp_path / "no_such_folder" / "attempt.rrd", model, ["fork"])
    assert list(tmp_path.iterdir()) == []


def test_folder_as_path_raises(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    (tmp_path / "taken.rrd").mkdir()
    with pytest.raises(OutputPathError, match="is a folder"):
        AttemptRecorder(tmp_path / "taken.rrd", model, ["fork"])


def test_disabled_rerun_is_an_error_not_an_empty_file(
    model: mujoco.MjModel, tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("RERUN", "off")
    with pytest.raises(OutputPathError, match="RERUN=off"):
        AttemptRecorder(tmp_path / "attempt.rrd", model, ["fork"])
    assert list(tmp_path.iterdir()) == []


def test_unknown_body_names_the_valid_ones(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    with pytest.raises(InvalidChoice, match="fork, food"):
        AttemptRecorder(tmp_path / "attempt.rrd", model, ["spoon"])
    assert list(tmp_path.iterdir()) == []


def test_bad_inputs_raise_config_error(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    data = mujoco.MjData(model)
    rgb = np.zeros((*IMAGE_HW, 3), dtype=np.uint8)
    depth_m = np.zeros(IMAGE_HW, dtype=np.float32)
    with AttemptRecorder(tmp_path / "attempt.rrd", model, ["fork"]) as recorder:
        with pytest.raises(ConfigError, match="wrench_tared"):
            recorder.log_step(data, np.zeros(3), "approach")
        with pytest.raises(ConfigError, match="rgb"):
            recorder.log_images(0.0, rgb.astype(np.float32), depth_m)
        with pytest.raises(ConfigError, match="depth_m"):
            recorder.log_images(0.0, rgb, depth_m[:, :-1])
        with pytest.raises(ConfigError, match="pose"):
            recorder.log_images(0.0, rgb, depth_m, T_world_camera=(np.zeros(3), np.zeros(4)))


def test_closed_recorder_refuses_more_data(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    recorder = AttemptRecorder(tmp_path / "attempt.rrd", model, ["fork"])
    recorder.close()
    recorder.close()  # idempotent
    with pytest.raises(RuntimeError, match="closed"):
        recorder.log_step(mujoco.MjData(model), np.zeros(6), "approach")


def test_importing_the_package_does_not_import_rerun() -> None:
    code = "import sys, biteband_sim.recording; assert 'rerun' not in sys.modules, 'rerun imported'"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr


# -- the camera, the blueprint and the optional hooks ------------------------------------------

JOINTS = ("joint_1", "joint_2")
HOLD = {"lateral_n": 0.1, "lateral_cap_n": 2.0, "axial_n": -0.3, "axial_cap_n": 1.0,
        "torque_n_m": np.array([0.01, -0.02, 0.0]), "torque_cap_n_m": np.array([0.1, 0.1, 0.1])}


def _tick(recorder: AttemptRecorder, time_s: float, touched: list[bool], pierced: list[bool], hold: bool) -> None:
    recorder.log_tick(
        time_s, joint_names=JOINTS, q_measured_rad=np.array([0.1, 0.2]), q_command_rad=np.array([0.1, 0.25]),
        setpoint_pos_m=np.array([0.0, 0.0, 0.1]), target_pos_m=np.array([0.0, 0.0, 0.05]),
        tool_pos_m=np.array([0.0, 0.0, 0.11]), tine_touching=np.array(touched), tine_touched=np.array(touched),
        tine_pierced=np.array(pierced), tine_inside_m=np.array([0.004, 0.0]), hold=HOLD if hold else None)


@pytest.fixture(scope="module")
def hooked_recording(model: mujoco.MjModel, tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    path = tmp_path_factory.mktemp("hooks") / "hooks.rrd"
    data = mujoco.MjData(model)
    rgb = np.zeros((*IMAGE_HW, 3), dtype=np.uint8)
    depth_m = np.full(IMAGE_HW, 0.25, dtype=np.float32)
    with AttemptRecorder(path, model, ["fork", "food"], camera="wrist") as recorder:
        mujoco.mj_forward(model, data)
        recorder.log_step(data, np.zeros(6), "move_above")  # before the plan: no threshold yet
        recorder.log_plan(data.time, key_positions_m={"above": np.array([0.0, 0.0, 0.2]),
                                                      "deepest": np.array([0.0, 0.0, 0.0])},
                          R_world_tool=np.eye(3), force_threshold_n=5.0)
        states = [([False, False], [False, False]), ([True, False], [False, False]), ([True, False], [True, False]),
                  ([True, False], [False, False])]
        for k, (touched, pierced) in enumerate(states):
            mujoco.mj_step(model, data)
            recorder.log_step(data, np.zeros(6), "skewer")
            _tick(recorder, data.time, touched, pierced, hold=any(pierced))
            recorder.log_images(data.time, rgb, depth_m)
    return path


def test_a_named_camera_is_a_static_pinhole_from_its_fovy(hooked_recording: pathlib.Path) -> None:
    chunks = _chunks(hooked_recording)
    (matrix,) = [row for chunk in chunks if chunk.entity_path == "/world/camera" and chunk.is_static
                 for row in chunk.to_record_batch().column("Pinhole:image_from_camera").to_pylist()]
    f_px = 0.5 * IMAGE_HW[0] / np.tan(np.deg2rad(45.0) / 2)
    np.testing.assert_allclose(np.reshape(matrix, (3, 3)).T, [[f_px, 0, 8.0], [0, f_px, 6.0], [0, 0, 1]], rtol=1e-6)


def test_a_named_camera_has_its_world_pose_at_every_step(model: mujoco.MjModel, hooked_recording: pathlib.Path) -> None:
    chunks = _chunks(hooked_recording)
    assert _temporal_rows(chunks)["/world/camera"] == _temporal_rows(chunks)["/world/fork"] == 5
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    first = _column(chunks, "/world/camera", "Transform3D:translation")[0]
    np.testing.assert_allclose(np.ravel(first), data.cam_xpos[model.camera("wrist").id], atol=1e-6)


def test_a_named_camera_refuses_a_second_source_of_intrinsics(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    rgb = np.zeros((*IMAGE_HW, 3), dtype=np.uint8)
    with AttemptRecorder(tmp_path / "a.rrd", model, ["fork"], camera="wrist") as recorder:
        with pytest.raises(ConfigError, match="intrinsics"):
            recorder.log_images(0.0, rgb, np.zeros(IMAGE_HW, np.float32), intrinsics=INTRINSICS)


def test_an_unknown_camera_names_the_valid_ones(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    with pytest.raises(InvalidChoice, match="wrist"):
        AttemptRecorder(tmp_path / "a.rrd", model, ["fork"], camera="eye")


def test_every_recording_carries_its_blueprint(recording: pathlib.Path) -> None:
    reader = RrdReader(recording)
    assert [store.kind for store in reader.blueprints()] == ["blueprint"]


def test_the_threshold_line_starts_with_the_plan(hooked_recording: pathlib.Path) -> None:
    chunks = _chunks(hooked_recording)
    assert list(np.ravel(_column(chunks, "/wrench/force/threshold", "Scalars:scalars"))) == [5.0] * 4
    assert _temporal_rows(chunks)["/world/plan/path"] == 1


def test_tine_events_are_logged_when_a_tine_changes(hooked_recording: pathlib.Path) -> None:
    texts = [t[0] for t in _column(_chunks(hooked_recording), "/events/tines", "TextLog:text")]
    assert texts == ["tine 0 touched the item", "tine 0 pierced the item", "tine 0 came out of the item"]


def test_tick_series_hold_only_while_a_tine_is_in(hooked_recording: pathlib.Path) -> None:
    rows = _temporal_rows(_chunks(hooked_recording))
    assert rows["/joints/joint_1/measured"] == rows["/joints/joint_2/command"] == 4
    assert rows["/tines/pierced/1"] == rows["/tool/z/setpoint"] == rows["/world/setpoint"] == 4
    assert rows["/hold/force/axial_cap"] == rows["/hold/torque/z_cap"] == 1
    axial = np.ravel(_column(_chunks(hooked_recording), "/hold/force/axial", "Scalars:scalars"))
    assert list(axial) == [0.3]  # |load along the tines|, against its cap


def test_bad_tick_inputs_raise_config_error(model: mujoco.MjModel, tmp_path: pathlib.Path) -> None:
    with AttemptRecorder(tmp_path / "a.rrd", model, ["fork"]) as recorder:
        with pytest.raises(ConfigError, match="one value per joint"):
            recorder.log_tick(0.0, joint_names=("a",), q_measured_rad=np.zeros(2), q_command_rad=np.zeros(2),
                              setpoint_pos_m=np.zeros(3), target_pos_m=np.zeros(3), tool_pos_m=np.zeros(3),
                              tine_touching=np.zeros(4), tine_touched=np.zeros(4), tine_pierced=np.zeros(4),
                              tine_inside_m=np.zeros(4))
        with pytest.raises(ConfigError, match="force_threshold_n"):
            recorder.log_plan(0.0, key_positions_m={"a": np.zeros(3), "b": np.ones(3)}, R_world_tool=np.eye(3),
                              force_threshold_n=0.0)


def test_the_3d_view_starts_looking_at_the_given_point_from_the_eye_offset() -> None:
    from biteband_sim.recording.blueprint import EYE_OFFSET_M, _eye_on, attempt_blueprint

    eye = _eye_on((0.42, 0.0, 0.009))
    assert np.allclose(np.ravel(eye.look_target.as_arrow_array().to_pylist()), [0.42, 0.0, 0.009])
    assert np.allclose(np.ravel(eye.position.as_arrow_array().to_pylist()),
                       np.add((0.42, 0.0, 0.009), EYE_OFFSET_M))
    attempt_blueprint(look_at_m=(0.42, 0.0, 0.009))  # builds with and without the eye
    attempt_blueprint()

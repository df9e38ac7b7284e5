"""A real attempt recorded end to end: the .rrd holds what a user looks for, in a fixed layout.

One ground-truth attempt (apple, seed 0, VS-90: it touches, pierces, lifts and holds), wrist
images at 1 Hz to keep the rendering cheap; the file is read back with rerun's own reader.
"""

from __future__ import annotations

import pathlib
import subprocess
from collections import Counter
from dataclasses import dataclass

import numpy as np
import pytest
import rerun as rr
from rerun.chunk import Chunk, RrdReader

from biteband_sim.actions import parse_action
from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.recording import AttemptRecorder
from biteband_sim.runner.simulator import AttemptConfig, AttemptRecord, Simulator
from biteband_sim.scene.camera import D415_HEIGHT_PX, D415_WIDTH_PX, d415_intrinsics

from .rerun_cli import rerun_cli

pytestmark = pytest.mark.slow  # builds a Simulator and runs two attempts (~40 s on 2 cores)

FOOD, SEED, ACTION = "apple", 0, "VS-90"
CONFIG = AttemptConfig(perception=PerceptionConfig(mode="ground_truth"), image_hz=1.0)


@dataclass(frozen=True)
class Recorded:
    path: pathlib.Path
    record: AttemptRecord
    sim: Simulator
    chunks: list[Chunk]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    sim = Simulator(FOOD, SEED, CONFIG)
    names = sim.scene.names
    path = tmp_path_factory.mktemp("attempt") / "attempt.rrd"
    with AttemptRecorder(path, sim.model, [names.fork_body, names.food_body, names.plate_body],
                         camera=names.camera) as recorder:
        record = sim.attempt(parse_action(ACTION), recorder=recorder)
    return Recorded(path, record, sim, RrdReader(path).stream().to_chunks())




def _rows(chunks: list[Chunk]) -> Counter[str]:
    rows: Counter[str] = Counter()
    for chunk in chunks:
        if not chunk.is_static:
            rows[chunk.entity_path] += chunk.num_rows
    return rows


def _values(chunks: list[Chunk], entity_path: str, component: str, static: bool = False) -> list[object]:
    values: list[object] = []
    for chunk in chunks:
        if chunk.entity_path == entity_path and chunk.is_static == static:
            batch = chunk.to_record_batch()
            if component in batch.schema.names:
                values += batch.column(component).to_pylist()
    return values


def _texts(chunks: list[Chunk], entity_path: str) -> list[str]:
    return [row[0] for row in _values(chunks, entity_path, "TextLog:text")]


def _scalars(chunks: list[Chunk], entity_path: str) -> np.ndarray:
    return np.ravel(_values(chunks, entity_path, "Scalars:scalars")).astype(float)


def test_recording_an_attempt_changes_nothing_in_it(recorded: Recorded) -> None:
    unrecorded = Simulator(FOOD, SEED, CONFIG).attempt(parse_action(ACTION)).to_json_dict()
    with_recorder = recorded.record.to_json_dict()
    unrecorded.pop("wall_time_s")
    with_recorder.pop("wall_time_s")
    assert with_recorder == unrecorded


def test_the_attempt_exercises_what_is_recorded(recorded: Recorded) -> None:
    # Guards the checks below: contact, pierce and hold must happen in this attempt.
    assert recorded.record.outcome == "success" and recorded.record.tines_pierced >= 2


def test_the_file_passes_rerun_rrd_verify(recorded: Recorded) -> None:
    result = subprocess.run([*rerun_cli(), "rrd", "verify", str(recorded.path)], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr


def test_a_blueprint_travels_in_the_file(recorded: Recorded) -> None:
    reader = RrdReader(recorded.path)
    (blueprint,) = reader.blueprints()
    assert blueprint.application_id == reader.recordings()[0].application_id
    origins = {row[0] for chunk in reader.stream(store=blueprint).to_chunks()
               for row in _values([chunk], chunk.entity_path, "ViewBlueprint:space_origin", static=chunk.is_static)}
    assert {"/world", "/world/camera/rgb", "/world/camera/depth", "/perception/crop_rgb", "/wrench/force",
            "/wrench/torque", "/joints", "/hold/force", "/tines/pierced", "/outcome"} <= origins


def test_the_wrist_camera_is_a_pinhole_with_the_d415_intrinsics(recorded: Recorded) -> None:
    (pinhole,) = _values(recorded.chunks, "/world/camera", "Pinhole:image_from_camera", static=True)
    (resolution,) = _values(recorded.chunks, "/world/camera", "Pinhole:resolution", static=True)
    (camera_xyz,) = _values(recorded.chunks, "/world/camera", "Pinhole:camera_xyz", static=True)
    intrinsics = d415_intrinsics()
    K = np.reshape(pinhole, (3, 3)).T  # stored column-major
    np.testing.assert_allclose(K, [[intrinsics.fx_px, 0, intrinsics.cx_px], [0, intrinsics.fy_px, intrinsics.cy_px],
                                   [0, 0, 1]], rtol=1e-6)
    assert list(np.ravel(resolution)) == [D415_WIDTH_PX, D415_HEIGHT_PX]
    # MuJoCo's camera frame: x right, y up, looking along -z (back).
    assert list(np.ravel(camera_xyz)) == [axis.value for axis in rr.ViewCoordinates.RUB.coordinates]


def test_the_camera_pose_follows_the_wrist_at_every_step(recorded: Recorded) -> None:
    rows = _rows(recorded.chunks)
    assert rows["/world/camera"] == rows["/world/jaco\\/forque\\/fork"] > 100
    sim = recorded.sim
    camera = sim.model.camera(sim.scene.names.camera).id
    last_translation = _values(recorded.chunks, "/world/camera", "Transform3D:translation")[-1]
    np.testing.assert_allclose(np.ravel(last_translation), sim.data.cam_xpos[camera], atol=1e-6)


def test_the_wrist_images_sit_under_the_camera(recorded: Recorded) -> None:
    rows = _rows(recorded.chunks)
    n_images = int(np.ceil(recorded.record.sim_time_s * CONFIG.image_hz))
    assert rows["/world/camera/rgb"] == rows["/world/camera/depth"] >= n_images


def test_force_torque_and_the_threshold_line_are_series(recorded: Recorded) -> None:
    rows = _rows(recorded.chunks)
    n_steps = rows["/world/jaco\\/forque\\/fork"]
    for axis in ("x", "y", "z", "norm", "threshold"):
        assert rows[f"/wrench/force/{axis}"] == n_steps, axis
    for axis in ("x", "y", "z"):
        assert rows[f"/wrench/torque/{axis}"] == n_steps, axis
    threshold = _scalars(recorded.chunks, "/wrench/force/threshold")
    assert set(threshold) == {parse_action(ACTION).skewer_force_n}


def test_phases_plan_and_outcome_are_logged(recorded: Recorded) -> None:
    phases = _texts(recorded.chunks, "/events/phase")
    assert phases[0] == "phase: move_above" and phases[-1] == "phase: done"
    assert "phase: skewer" in phases and "phase: hold" in phases
    (plan,) = _texts(recorded.chunks, "/events/plan")
    assert "force threshold" in plan and "reachable" in plan
    assert _texts(recorded.chunks, "/events/outcome") == ["outcome: success (held)"]
    (document,) = _values(recorded.chunks, "/outcome", "TextDocument:text")
    assert "tines_pierced" in document[0]


def test_tine_events_match_the_record(recorded: Recorded) -> None:
    events = _texts(recorded.chunks, "/events/tines")
    touched = {text.split()[1] for text in events if text.endswith("touched the item")}
    pierced = {text.split()[1] for text in events if text.endswith("pierced the item")}
    assert len(touched) == recorded.record.tines_touched
    assert len(pierced) == recorded.record.tines_pierced and pierced <= touched
    rows = _rows(recorded.chunks)
    for k in range(4):
        for series in ("touching", "pierced", "inside_mm"):
            assert rows[f"/tines/{series}/{k}"] == rows["/joints/joint_1/measured"], (series, k)
        assert set(_scalars(recorded.chunks, f"/tines/pierced/{k}")) <= {0.0, 1.0}
    assert max(_scalars(recorded.chunks, f"/tines/pierced/{k}").max() for k in range(4)) == 1.0


def test_the_planned_path_and_the_setpoints_are_in_the_scene(recorded: Recorded) -> None:
    (strip,) = _values(recorded.chunks, "/world/plan/path", "LineStrips3D:strips")
    assert np.shape(strip) == (1, 4, 3)
    (labels,) = _values(recorded.chunks, "/world/plan/key_positions", "Points3D:labels")
    assert labels == ["above", "approach", "deepest", "lift"]
    (vectors,) = _values(recorded.chunks, "/world/plan/tool_axes", "Arrows3D:vectors")
    np.testing.assert_allclose(np.linalg.norm(vectors, axis=1), 0.03, rtol=1e-6)  # the tool's unit axes
    rows = _rows(recorded.chunks)
    assert rows["/world/setpoint"] == rows["/tool/z/setpoint"] == rows["/tool/z/measured"] > 100


def test_joint_angles_measured_and_commanded_are_series(recorded: Recorded) -> None:
    rows = _rows(recorded.chunks)
    joints = sorted({path.split("/")[2] for path in rows if path.startswith("/joints/")})
    assert len(joints) == len(recorded.sim.scene.names.arm_joints)
    for joint in joints:
        assert rows[f"/joints/{joint}/measured"] == rows[f"/joints/{joint}/command"] > 100
    measured = _scalars(recorded.chunks, f"/joints/{joints[0]}/measured")
    command = _scalars(recorded.chunks, f"/joints/{joints[0]}/command")
    assert np.max(np.abs(measured - command)) < 0.5  # the servos track their targets


def test_the_hold_force_and_its_caps_are_series_while_tines_are_in(recorded: Recorded) -> None:
    rows = _rows(recorded.chunks)
    paths = [f"/hold/force/{name}" for name in ("lateral", "lateral_cap", "axial", "axial_cap")]
    paths += [f"/hold/torque/{axis}{cap}" for axis in "xyz" for cap in ("", "_cap")]
    n_held = rows[paths[0]]
    assert 0 < n_held < rows["/joints/joint_1/measured"]
    assert all(rows[path] == n_held for path in paths)
    assert (_scalars(recorded.chunks, "/hold/force/axial_cap") > 0.0).all()
    # Hanging from the tines, the item's weight is the weld's load along them.
    weight_n = recorded.record.food_mass_kg * 9.81
    assert _scalars(recorded.chunks, "/hold/force/axial")[-1] == pytest.approx(weight_n, rel=0.2)


import mujoco
import numpy as np
import pytest

from biteband_sim.control.ik import ArmIK
from biteband_sim.primitives import tool_rotation
from biteband_sim.scene.compose import build_scene


@pytest.fixture(scope="module")
def arm():
    scene = build_scene(None)
    return scene, ArmIK(scene.model, scene.names.tool_site, scene.home_qpos_rad)


@pytest.mark.parametrize("tilt", [0.0, 0.4, 0.5])
@pytest.mark.parametrize("yaw", [0.0, 1.2, -1.2])
def test_the_ik_reaches_a_tool_pose_above_the_plate_within_a_millimetre(arm, tilt, yaw):
    scene, ik = arm
    target = np.array([0.43, 0.02, 0.06])
    R = tool_rotation(yaw, tilt)
    res = ik.solve(scene.home_qpos_rad, target, R, 0.05, max_iterations=300)
    pos, R_got = ik.tool_pose(res.q_rad)
    assert res.converged
    assert np.linalg.norm(pos - target) < 1e-3
    assert np.arccos(np.clip((np.trace(R_got.T @ R) - 1) / 2, -1, 1)) < 5e-3


def test_the_servoed_arm_brings_the_tool_to_the_ik_pose_within_a_millimetre(arm):
    scene, ik = arm
    target = np.array([0.40, -0.03, 0.08])
    res = ik.solve(scene.home_qpos_rad, target, tool_rotation(0.5, 0.4), 0.05, max_iterations=300)
    m = scene.model
    d = mujoco.MjData(m)
    d.qpos[:] = scene.home_qpos_rad
    d.ctrl[:] = res.q_rad
    for _ in range(2000):
        mujoco.mj_step(m, d)
    assert np.linalg.norm(d.site(scene.names.tool_site).xpos - target) < 1e-3


def test_a_target_out_of_reach_does_not_converge(arm):
    scene, ik = arm
    res = ik.solve(scene.home_qpos_rad, np.array([1.5, 0.0, 0.1]), tool_rotation(0, 0), 0.05,
                   max_iterations=100)
    assert not res.converged and res.position_error_m > 0.1


def test_each_ik_step_is_exactly_minks_own_solve(arm):
    # The IK builds its QP with mink and hands it to daqp itself; the velocity must be what
    # mink.solve_ik returns with the same tasks and limits (a fresh velocity limit), to the bit.
    import mink

    from biteband_sim.control.ik import SOLVER

    scene, ik = arm
    rng = np.random.default_rng(0)
    reference_limits = [mink.ConfigurationLimit(ik.model),
                        mink.VelocityLimit(ik.model, dict(zip(
                            [ik.model.joint(j).name for j in range(ik.model.njnt)],
                            ik.limits[1].limit.tolist())))]
    for k in range(20):
        q = scene.home_qpos_rad + rng.normal(0.0, 0.2, ik.model.nq)
        target = np.array([0.40, 0.0, 0.06]) + rng.normal(0.0, 0.03, 3)
        ik.configuration.update(q)
        ik.frame_task.set_target(mink.SE3.from_rotation_and_translation(
            mink.SO3.from_matrix(tool_rotation(rng.uniform(-1.5, 1.5), 0.4 * (k % 2))), target))
        dt = (0.016, 0.05)[k % 2]
        expected = mink.solve_ik(ik.configuration, [ik.frame_task, ik.posture_task], dt, SOLVER,
                                 damping=ik.config.damping, limits=reference_limits)
        np.testing.assert_array_equal(ik._velocity(dt), expected)

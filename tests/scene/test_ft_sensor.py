import mujoco
import numpy as np
import pytest

from biteband_sim.actions import parse_action
from biteband_sim.primitives import tool_rotation
from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.runner.simulator import AttemptConfig, Simulator
from biteband_sim.scene.compose import build_scene
from biteband_sim.scene.ft_sensor import ForceTorqueSensor


def _arm_at(q):
    scene = build_scene(None)
    m = scene.model
    d = mujoco.MjData(m)
    d.qpos[:] = q
    d.ctrl[:] = q
    n = scene.names
    ft = ForceTorqueSensor(m, n.force_sensor, n.torque_sensor, n.ft_site, n.fork_body,
                           np.random.default_rng(0), 0.0, 0.0)
    return scene, m, d, ft


def test_the_raw_reading_at_rest_is_the_forks_own_weight():
    scene, m, d, ft = _arm_at(build_scene(None).home_qpos_rad)
    for _ in range(500):
        mujoco.mj_step(m, d)
    np.testing.assert_allclose(ft.raw(d), ft.own_weight(d), atol=2e-3)
    assert np.linalg.norm(ft.raw(d)[:3]) == pytest.approx(
        m.body_subtreemass[m.body(scene.names.fork_body).id] * 9.81, rel=1e-2)


def test_a_tilted_fork_tared_upright_still_reads_zero():
    scene, m, d, ft = _arm_at(build_scene(None).home_qpos_rad)
    for _ in range(300):
        mujoco.mj_step(m, d)
    ft.tare(d)
    # Turn the wrist joints: the fork's weight now loads other sensor axes.
    q = d.qpos.copy()
    q[4] += 0.6
    q[5] += 0.9
    d.ctrl[:] = q
    for _ in range(1500):
        mujoco.mj_step(m, d)
    assert np.linalg.norm(ft.raw(d)[:3] - ft.raw(d)[:3] * 0) > 0.3  # the weight is there raw
    assert np.linalg.norm(ft.read(d)[:3]) < 0.02
    assert np.linalg.norm(ft.read(d)[3:]) < 2e-3


def test_noise_comes_from_the_given_generator():
    scene, m, d, _ = _arm_at(build_scene(None).home_qpos_rad)
    mujoco.mj_forward(m, d)
    n = scene.names
    a = ForceTorqueSensor(m, n.force_sensor, n.torque_sensor, n.ft_site, n.fork_body,
                          np.random.default_rng(7))
    b = ForceTorqueSensor(m, n.force_sensor, n.torque_sensor, n.ft_site, n.fork_body,
                          np.random.default_rng(7))
    np.testing.assert_array_equal(a.raw(d), b.raw(d))
    assert not np.array_equal(a.raw(d), a.raw(d))


@pytest.mark.slow
def test_an_item_hanging_still_on_the_fork_reads_its_weight_within_five_percent():
    # Ground-truth aiming: a sensor test that needs this seed's skewer to hold the item.
    sim = Simulator("apple", 0, AttemptConfig(
        ft_noise=False, perception=PerceptionConfig(mode="ground_truth")))
    record = sim.attempt(parse_action("VS-90"))
    assert record.outcome == "success", record
    readings = []
    for i in range(600):
        sim.skewer.apply(sim.data)
        mujoco.mj_step(sim.model, sim.data)
        if i >= 300:
            readings.append(sim.ft.read(sim.data)[:3])
    weight_n = sim.item.mass_kg * 9.81
    assert np.linalg.norm(np.mean(readings, axis=0)) == pytest.approx(weight_n, rel=0.05)
    assert record.hold_force_n == pytest.approx(weight_n, rel=0.05)

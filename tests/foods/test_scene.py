import mujoco
import numpy as np
import pytest

from biteband_sim.foods import FOOD_NAMES, get_food
from biteband_sim.scene.compose import build_scene

SETTLE_STEPS = 250  # 0.5 s at 2 ms


@pytest.mark.slow
@pytest.mark.parametrize("name", FOOD_NAMES)
def test_every_type_settles_on_the_plate_without_mujoco_warnings(name):
    item = get_food(name).sample(np.random.default_rng(5))
    scene = build_scene(item)
    m = scene.model
    d = mujoco.MjData(m)
    qadr = [m.joint(j).qposadr[0] for j in scene.names.arm_joints]
    d.qpos[qadr] = scene.home_qpos_rad
    for act in scene.names.arm_actuators:
        d.actuator(act).ctrl[:] = scene.home_qpos_rad[scene.names.arm_actuators.index(act)]
    for _ in range(SETTLE_STEPS):
        mujoco.mj_step(m, d)
    assert all(w.number == 0 for w in d.warning), [(i, w.number) for i, w in enumerate(d.warning) if w.number]
    body = d.body(scene.names.food_body)
    assert np.all(np.isfinite(d.qpos))
    # The body's mass is what the item says (MuJoCo integrates the same parts at the same density).
    assert m.body(scene.names.food_body).mass[0] == pytest.approx(item.mass_kg, rel=1e-3)
    # Resting on the plate: not sunk through it, not thrown off it, nearly still.
    low = min((d.geom(g).xpos[2] for g in scene.names.food_geoms))
    assert scene.plate_surface_z_m - 0.002 < low < scene.plate_surface_z_m + 0.05
    assert abs(body.xpos[2] - (scene.plate_surface_z_m + item.half_extent_z_m)) < 0.004
    jnt = m.joint(scene.names.food_joint)
    v = d.qvel[jnt.dofadr[0]: jnt.dofadr[0] + 6]
    assert np.linalg.norm(v[:3]) < 0.02  # m/s

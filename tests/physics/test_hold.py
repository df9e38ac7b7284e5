"""The weld that holds inserted tines: its wrench, and how it gives way (a two-body model)."""

import mujoco
import numpy as np
import pytest

from biteband_sim.physics.hold import (
    WELD_MIN_MASS_KG, WELD_SOLIMP, WELD_SOLREF, WeldHold, weld_solref)

_XML = """
<mujoco>
  <option timestep="0.002" integrator="implicitfast" cone="pyramidal"/>
  <worldbody>
    <body name="fork" pos="0 0 0.3" mocap="true"><geom type="box" size="0.005 0.005 0.02"
      contype="0" conaffinity="0"/></body>
    <body name="food" pos="0 0 0.25"><freejoint/>
      <geom type="box" size="0.01 0.01 0.01" mass="{mass}" contype="0" conaffinity="0"/></body>
  </worldbody>
  <equality>
    <weld name="w" body1="fork" body2="food" active="false" solref="{solref}"
      solimp="{solimp}"/>
  </equality>
</mujoco>
"""


def _rig(mass_kg=0.01, solref=WELD_SOLREF):
    xml = _XML.format(solref=" ".join(map(str, solref)), solimp=" ".join(map(str, WELD_SOLIMP)),
                      mass=mass_kg)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    fork, food = model.body("fork").id, model.body("food").id
    weld = WeldHold(model, model.equality("w").id, fork, food,
                    int(model.jnt_dofadr[model.body_jntadr[food]]))
    return model, data, weld


@pytest.fixture()
def rig():
    return _rig()


def _run(model, data, seconds):
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)


def test_an_engaged_weld_carries_the_item_and_reports_its_weight(rig):
    model, data, weld = rig
    weld.engage(data)
    assert weld.is_engaged(data)
    np.testing.assert_allclose(weld.wrench_on_item(data)[0], 0.0)  # nothing measured yet
    _run(model, data, 1.0)
    force, torque = weld.wrench_on_item(data)
    # The fork frame is the world frame here: the weld holds the item up against gravity.
    np.testing.assert_allclose(force, [0.0, 0.0, 0.01 * 9.81], atol=2e-4)
    np.testing.assert_allclose(torque, 0.0, atol=1e-6)
    assert abs(data.xpos[model.body("food").id][2] - 0.25) < 5e-3  # hangs near its rest pose


def test_a_released_weld_lets_the_item_fall(rig):
    model, data, weld = rig
    weld.engage(data)
    _run(model, data, 0.2)
    weld.release(data)
    _run(model, data, 0.2)
    assert data.xpos[model.body("food").id][2] < 0.25 - 0.1


def test_giving_way_keeps_the_asked_share_of_the_offset(rig):
    model, data, weld = rig
    weld.engage(data)
    _run(model, data, 0.5)  # the item sags below its rest position under its weight
    eq = model.eq_data[weld.eq_id]
    pos = data.xpos[model.body("food").id] - data.xpos[model.body("fork").id]
    offset = pos - eq[3:6]
    assert offset[2] < 0.0
    move = weld.give_way(data, np.array([1.0, 1.0, 0.25]))
    np.testing.assert_allclose(move, [0.0, 0.0, 0.75 * offset[2]], atol=1e-12)
    np.testing.assert_allclose(pos - eq[3:6], [offset[0], offset[1], 0.25 * offset[2]],
                               atol=1e-12)


def test_a_weld_given_way_every_step_lets_an_overloaded_item_slide_off(rig):
    model, data, weld = rig
    weld.engage(data)
    z0 = data.xpos[model.body("food").id][2]
    for _ in range(250):  # 0.5 s, a cap of a tenth of the item's weight
        mujoco.mj_step(model, data)
        force, _ = weld.wrench_on_item(data)
        cap = 0.1 * 0.01 * 9.81
        if abs(force[2]) > cap:
            weld.give_way(data, np.array([1.0, 1.0, cap / abs(force[2])]))
    # The weld's residual damping limits the slide to a few centimetres per second (free fall
    # would be 1.2 m): enough to leave 3 cm tines within a second or so of a hold.
    slid = z0 - data.xpos[model.body("food").id][2]
    assert slid > 0.01
    assert -data.cvel[model.body("food").id][5] > 0.02  # still sliding at > 2 cm/s


def test_turning_moves_the_rest_pose_only_about_the_overloaded_axis(rig):
    model, data, weld = rig
    weld.engage(data)
    eq = model.eq_data[weld.eq_id]
    before = eq[6:10].copy()
    assert not weld.turn_to(data, np.array([0.01, 0.0, 0.0]), (1.0, 1.0, 1.0))
    np.testing.assert_allclose(eq[6:10], before)
    # Tilt the item 0.1 rad about x by hand; a torque above its cap turns the rest pose half-way.
    mujoco.mju_axisAngle2Quat(data.qpos[3:7], np.array([1.0, 0.0, 0.0]), 0.1)
    mujoco.mj_forward(model, data)
    assert weld.turn_to(data, np.array([0.02, 0.0, 0.0]), (0.01, 1.0, 1.0))
    angle = np.zeros(3)
    mujoco.mju_quat2Vel(angle, eq[6:10], 1.0)
    np.testing.assert_allclose(angle, [0.05, 0.0, 0.0], atol=1e-9)


def test_the_weld_keeps_its_solref_from_one_gram_up_and_is_stiffened_below():
    assert weld_solref(0.01) == WELD_SOLREF
    assert weld_solref(WELD_MIN_MASS_KG) == WELD_SOLREF
    k, b = weld_solref(0.25 * WELD_MIN_MASS_KG)
    assert k == pytest.approx(4.0 * WELD_SOLREF[0]) and b == pytest.approx(2.0 * WELD_SOLREF[1])


def _give_under_push_m(mass_kg, solref, push_n):
    """How far a welded item of ``mass_kg`` gives under a steady push (gravity off)."""
    model, data, weld = _rig(mass_kg, solref)
    model.opt.gravity[:] = 0.0
    weld.engage(data)
    food = model.body("food").id
    data.xfrc_applied[food, 2] = push_n
    _run(model, data, 1.0)
    return float(data.xpos[food][2] - 0.25)


def test_a_light_item_gives_no_more_under_a_push_than_a_one_gram_one():
    # MuJoCo scales the weld's force by the mass it moves: with one solref, a 0.3 g leaf gives
    # about twice as far as a 1 g item under the same 0.1 N (not 3.3 times: the impedance rises
    # with the offset over solimp's 1 mm width).
    one_gram = _give_under_push_m(WELD_MIN_MASS_KG, WELD_SOLREF, 0.1)
    leaf_plain = _give_under_push_m(0.0003, WELD_SOLREF, 0.1)
    leaf = _give_under_push_m(0.0003, weld_solref(0.0003), 0.1)
    assert one_gram > 0.0
    assert leaf_plain > 1.7 * one_gram
    assert leaf == pytest.approx(one_gram, rel=0.05)


def test_the_skewer_weld_goes_into_the_spec_and_is_off_until_a_tine_pierces():
    from biteband_sim.foods import get_food
    from biteband_sim.physics.hold import SKEWER_WELD, add_skewer_weld
    from biteband_sim.scene.compose import compose_scene

    item = get_food("apple").sample(np.random.default_rng(0))
    composed = compose_scene(item)
    names = composed.names
    add_skewer_weld(composed.spec, names.fork_body, names.food_body, item.mass_kg)
    model = composed.compile().model
    eq = model.equality(SKEWER_WELD)
    assert not model.eq_active0[eq.id]
    assert model.eq_type[eq.id] == mujoco.mjtEq.mjEQ_WELD
    assert tuple(model.eq_solref[eq.id]) == weld_solref(item.mass_kg)

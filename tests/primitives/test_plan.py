"""Planning the geometry of one attempt: fork orientation and poses on the skewer line."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biteband_sim.actions import ACTIONS, Action, Pitch
from biteband_sim.errors import ConfigError
from biteband_sim.primitives import PrimitiveConfig, SkewerPlan, plan_skewer, tool_rotation
from biteband_sim.primitives.plan import TA_AIM_SHORT_M

from .scripted import ITEM_CENTER_M, ITEM_TOP_Z_M, ITEM_YAW_RAD, make_plan

CONFIG = PrimitiveConfig()
BY_NAME = {a.name: a for a in ACTIONS}


def each_action(test):  # type: ignore[no-untyped-def]
    return pytest.mark.parametrize("action", ACTIONS, ids=lambda a: a.name)(test)


def row_yaw(action: Action) -> float:
    return ITEM_YAW_RAD + math.radians(action.roll_deg)


@each_action
@pytest.mark.parametrize("yaw_rad", [-3.0, -0.7, 0.0, 0.3, 1.9, 6.5])
def test_the_tool_orientation_is_a_proper_rotation(action: Action, yaw_rad: float) -> None:
    R = plan_skewer(action, ITEM_CENTER_M, ITEM_TOP_Z_M, yaw_rad, CONFIG).R_world_tool
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)


def test_a_vertical_skewer_points_the_tines_straight_down() -> None:
    R = make_plan(BY_NAME["VS-0"]).R_world_tool
    np.testing.assert_allclose(R[:, 2], [0.0, 0.0, -1.0], atol=1e-12)


@each_action
def test_the_tine_row_is_horizontal_at_the_major_axis_yaw_plus_the_roll(action: Action) -> None:
    x = make_plan(action).R_world_tool[:, 0]
    yaw = row_yaw(action)
    # The row is a line: its direction is defined up to sign.
    assert abs(x @ [math.cos(yaw), math.sin(yaw), 0.0]) == pytest.approx(1.0, abs=1e-12)
    assert x[2] == pytest.approx(0.0, abs=1e-12)


@each_action
def test_the_tine_row_yaw_is_taken_within_a_quarter_turn_of_home(action: Action) -> None:
    for item_yaw in (-3.0, -1.6, 0.0, 1.6, 3.0):
        x = plan_skewer(action, ITEM_CENTER_M, ITEM_TOP_Z_M, item_yaw,
                        PrimitiveConfig()).R_world_tool[:, 0]
        assert x[0] >= -1e-12  # yaw in [-pi/2, pi/2)


def test_roll_0_is_parallel_and_roll_90_perpendicular_to_the_major_axis() -> None:
    axis = np.array([math.cos(ITEM_YAW_RAD), math.sin(ITEM_YAW_RAD), 0.0])
    parallel = make_plan(BY_NAME["TA-0"]).R_world_tool[:, 0]
    perpendicular = make_plan(BY_NAME["TA-90"]).R_world_tool[:, 0]
    assert abs(parallel @ axis) == pytest.approx(1.0)
    assert perpendicular @ axis == pytest.approx(0.0, abs=1e-12)


@each_action
def test_the_tines_lean_from_the_vertical_by_the_tilt(action: Action) -> None:
    z = make_plan(action).R_world_tool[:, 2]
    assert math.acos(-z[2]) == pytest.approx(action.tilt_rad, abs=1e-12)


def test_the_tilt_turns_the_vertical_tool_about_its_own_x_axis_by_plus_tilt() -> None:
    yaw, tilt = 0.0, 0.4
    R = tool_rotation(yaw, tilt)
    # Row along world x: the vertical tool has y = (0, -1, 0), z = (0, 0, -1); a turn of
    # +tilt about x maps y -> cos y + sin z and z -> -sin y + cos z.
    np.testing.assert_allclose(R[:, 0], [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(R[:, 2], [0.0, math.sin(tilt), -math.cos(tilt)], atol=1e-12)
    np.testing.assert_allclose(R[:, 1], [0.0, -math.cos(tilt), -math.sin(tilt)], atol=1e-12)


@each_action
def test_vs_and_tv_move_straight_down_and_ta_moves_along_its_tines(action: Action) -> None:
    plan = make_plan(action)
    if action.pitch is Pitch.TA:
        np.testing.assert_allclose(plan.approach_dir, plan.R_world_tool[:, 2])
    else:
        np.testing.assert_allclose(plan.approach_dir, [0.0, 0.0, -1.0])
    assert np.linalg.norm(plan.approach_dir) == pytest.approx(1.0)


def aim_point(action: Action, plan: SkewerPlan) -> np.ndarray:
    """The point the skewer line must pass through: the centre for VS and TV; for TA the
    point at the top's height TA_AIM_SHORT_M short of the centre, on the side it comes from."""
    if action.pitch is not Pitch.TA:
        return ITEM_CENTER_M
    across = plan.approach_dir[:2] / np.linalg.norm(plan.approach_dir[:2])
    return np.array([*(ITEM_CENTER_M[:2] - TA_AIM_SHORT_M * across), ITEM_TOP_Z_M])


@each_action
def test_the_skewer_line_passes_through_the_aim_point(action: Action) -> None:
    plan = make_plan(action)
    for pose in (plan.above_pos_m, plan.approach_start_pos_m, plan.lift_pos_m):
        to_aim = aim_point(action, plan) - pose
        np.testing.assert_allclose(np.cross(to_aim, plan.approach_dir), 0.0, atol=1e-12)
        assert to_aim @ plan.approach_dir > 0.0  # the aim lies ahead


def test_the_ta_aim_is_the_lab_code_s_12_6_mm_short_of_the_centre() -> None:
    # 0.5 h (sin 45 - cos 45 * 0.1 / 0.18) with h = 0.08 m.
    assert TA_AIM_SHORT_M == pytest.approx(0.01257, abs=1e-5)


@pytest.mark.parametrize("name", ["TA-0", "TA-90"])
def test_a_tilted_angled_line_crosses_the_top_short_of_the_centre(name: str) -> None:
    plan = make_plan(BY_NAME[name])
    s = (ITEM_TOP_Z_M - plan.approach_start_pos_m[2]) / plan.approach_dir[2]
    at_top = plan.approach_start_pos_m + s * plan.approach_dir
    to_center = ITEM_CENTER_M[:2] - at_top[:2]
    assert np.linalg.norm(to_center) == pytest.approx(TA_AIM_SHORT_M, abs=1e-12)
    assert to_center @ plan.approach_dir[:2] > 0.0  # still ahead: the line comes from that side


@each_action
def test_the_poses_sit_at_their_heights_over_the_item_top(action: Action) -> None:
    plan = make_plan(action)
    assert plan.above_pos_m[2] == pytest.approx(ITEM_TOP_Z_M + CONFIG.above_height_m)
    clearance_m = CONFIG.approach_clearance_m
    assert plan.approach_start_pos_m[2] == pytest.approx(ITEM_TOP_Z_M + clearance_m)
    assert plan.lift_pos_m[2] == pytest.approx(ITEM_TOP_Z_M + CONFIG.lift_height_m)


def test_a_tilted_angled_approach_starts_offset_sideways_up_its_line() -> None:
    action = BY_NAME["TA-0"]
    plan = make_plan(action)
    height_m = plan.approach_start_pos_m[2] - ITEM_TOP_Z_M
    offset_m = np.linalg.norm(plan.approach_start_pos_m[:2] - ITEM_CENTER_M[:2])
    assert offset_m == pytest.approx(TA_AIM_SHORT_M + height_m * math.tan(action.tilt_rad))


@pytest.mark.parametrize("name", ["VS-0", "TV-90"])
def test_vertical_motions_start_right_above_the_centre(name: str) -> None:
    plan = make_plan(BY_NAME[name])
    np.testing.assert_allclose(plan.above_pos_m[:2], ITEM_CENTER_M[:2])


def deepest_point(plan: SkewerPlan) -> np.ndarray:
    return plan.approach_start_pos_m + plan.max_travel_m * plan.approach_dir


def item_bottom_z(center: np.ndarray, top_z: float) -> float:
    return 2.0 * float(center[2]) - top_z  # mirrored from the top through the centre


@each_action
def test_the_plan_carries_the_travel_limit_and_the_strategy_force(action: Action) -> None:
    plan = make_plan(action)
    # The default apple slice (1.5 cm) is short enough that the item, not the config, binds.
    assert 0.0 < plan.max_travel_m < CONFIG.max_travel_m
    assert plan.skewer_force_n == action.skewer_force_n
    deep_m = deepest_point(plan)
    assert deep_m[2] < item_bottom_z(ITEM_CENTER_M, ITEM_TOP_Z_M)  # past the item's bottom


@each_action
def test_the_deepest_point_lies_below_bottom_m_under_the_item_bottom(action: Action) -> None:
    plan = make_plan(action)
    bottom_z = item_bottom_z(ITEM_CENTER_M, ITEM_TOP_Z_M)
    assert bottom_z == pytest.approx(0.02)  # the 1.5 cm slice of the scripted scene
    deep_m = deepest_point(plan)
    assert deep_m[2] == pytest.approx(bottom_z - CONFIG.below_bottom_m, abs=1e-12)
    # ... on the skewer line through the aim point.
    np.testing.assert_allclose(np.cross(deep_m - aim_point(action, plan), plan.approach_dir),
                               0.0, atol=1e-12)


@pytest.mark.parametrize("name", ["VS-0", "VS-90", "TV-0", "TV-90"])
def test_a_vertical_motion_travels_clearance_plus_height_plus_below_bottom(name: str) -> None:
    plan = make_plan(BY_NAME[name])
    height_m = 2.0 * (ITEM_TOP_Z_M - ITEM_CENTER_M[2])
    expected_m = CONFIG.approach_clearance_m + height_m + CONFIG.below_bottom_m
    assert expected_m == pytest.approx(0.028)
    assert plan.max_travel_m == pytest.approx(expected_m, abs=1e-12)


@pytest.mark.parametrize("name", ["TA-0", "TA-90"])
def test_a_tilted_angled_travel_is_the_vertical_drop_over_cos_tilt(name: str) -> None:
    action = BY_NAME[name]
    assert action.tilt_rad > 0.0
    plan = make_plan(action)
    vertical = make_plan(BY_NAME["VS-0"])
    assert plan.max_travel_m == pytest.approx(
        vertical.max_travel_m / math.cos(action.tilt_rad), abs=1e-12
    )
    assert plan.max_travel_m > vertical.max_travel_m


@each_action
def test_below_bottom_m_sets_how_far_under_the_bottom_the_tines_go(action: Action) -> None:
    config = PrimitiveConfig(below_bottom_m=0.008)
    plan = plan_skewer(action, ITEM_CENTER_M, ITEM_TOP_Z_M, ITEM_YAW_RAD, config)
    bottom_z = item_bottom_z(ITEM_CENTER_M, ITEM_TOP_Z_M)
    assert deepest_point(plan)[2] == pytest.approx(bottom_z - 0.008, abs=1e-12)
    assert plan.max_travel_m > make_plan(action).max_travel_m


@each_action
def test_a_flat_item_is_travelled_through_the_clearance_and_below_bottom_only(
    action: Action,
) -> None:
    center = np.array([0.5, 0.0, 0.01])
    plan = plan_skewer(action, center, 0.01, 0.0, CONFIG)
    drop_m = CONFIG.approach_clearance_m + CONFIG.below_bottom_m
    assert plan.max_travel_m * -plan.approach_dir[2] == pytest.approx(drop_m, abs=1e-12)


@each_action
def test_config_max_travel_caps_the_travel_for_a_very_tall_item(action: Action) -> None:
    center, top_z = np.array([0.5, 0.0, 0.05]), 0.09  # 8 cm tall
    plan = plan_skewer(action, center, top_z, 0.0, CONFIG)
    assert plan.max_travel_m == CONFIG.max_travel_m
    # The deepest point then stays inside the item, well above its bottom.
    assert deepest_point(plan)[2] > item_bottom_z(center, top_z)


def test_the_cap_applies_to_the_travel_along_the_tilted_line() -> None:
    # 3.5 cm tall: vertically 1 + 3.5 + 0.3 = 4.8 cm fits under the 5 cm cap, but along the
    # TA line 4.8 cm / cos(0.4) = 5.2 cm does not.
    center, top_z = np.array([0.5, 0.0, 0.02]), 0.0375
    vertical = plan_skewer(BY_NAME["VS-0"], center, top_z, 0.0, CONFIG)
    tilted = plan_skewer(BY_NAME["TA-0"], center, top_z, 0.0, CONFIG)
    assert vertical.max_travel_m == pytest.approx(0.048, abs=1e-12)
    assert tilted.max_travel_m == CONFIG.max_travel_m


@each_action
@pytest.mark.parametrize("top_z", [0.0275, 0.035, 0.05, 0.09, 0.3])
def test_the_travel_never_exceeds_config_max_travel(action: Action, top_z: float) -> None:
    plan = plan_skewer(action, ITEM_CENTER_M, top_z, ITEM_YAW_RAD, CONFIG)
    assert 0.0 < plan.max_travel_m <= CONFIG.max_travel_m
    # So the config's descend timeout, checked against max_travel_m, covers every plan.
    assert plan.max_travel_m / CONFIG.insert_speed_m_s < CONFIG.timeout_descend_s


def test_the_plan_arrays_are_read_only() -> None:
    plan = make_plan()
    for array in (plan.R_world_tool, plan.above_pos_m, plan.approach_start_pos_m,
                  plan.approach_dir, plan.lift_pos_m):
        with pytest.raises(ValueError):
            array[0] = 1.0


def test_the_plan_does_not_alias_the_caller_s_centre() -> None:
    center = ITEM_CENTER_M.copy()
    plan = plan_skewer(ACTIONS[0], center, ITEM_TOP_Z_M, 0.0, CONFIG)
    center[:] = 99.0
    assert plan.above_pos_m[0] == pytest.approx(ITEM_CENTER_M[0])


@pytest.mark.parametrize(
    "center, top_z, yaw, match",
    [
        ([0.5, 0.0], 0.03, 0.0, "item_center_m"),
        ([0.5, math.nan, 0.02], 0.03, 0.0, "item_center_m"),
        ([0.5, 0.0, 0.02], 0.01, 0.0, "item_top_z_m"),
        ([0.5, 0.0, 0.02], math.inf, 0.0, "item_top_z_m"),
        ([0.5, 0.0, 0.02], 0.03, math.nan, "major_axis_yaw_rad"),
    ],
)
def test_bad_item_geometry_is_refused(
    center: list[float], top_z: float, yaw: float, match: str
) -> None:
    with pytest.raises(ConfigError, match=match):
        plan_skewer(ACTIONS[0], np.array(center), top_z, yaw, CONFIG)


def test_a_strategy_force_at_the_safety_limit_is_refused() -> None:
    config = PrimitiveConfig(safety_force_n=20.0)
    with pytest.raises(ConfigError, match="VS-0 skewer_force_n must be in"):
        plan_skewer(BY_NAME["VS-0"], ITEM_CENTER_M, ITEM_TOP_Z_M, 0.0, config)


def test_a_ta_action_without_tilt_is_refused() -> None:
    # TA moves toward the side its tines lean to: without a tilt there is no such side.
    with pytest.raises(ConfigError, match="TA action moves along tilted tines"):
        Action(action_id=4, pitch=Pitch.TA, roll_deg=0, tilt_rad=0.0, skewer_force_n=10.0)

"""The perception chain on rendered scenes: the crop holds the item, depth is metric, the
localization is accurate, and everything is seeded."""

import dataclasses

import mujoco
import numpy as np
import pytest

from biteband_sim.actions import parse_action
from biteband_sim.perception.context import CROP_SIZE_PX
from biteband_sim.perception.detect import box_iou
from biteband_sim.runner.simulator import Simulator

pytestmark = pytest.mark.slow  # builds Simulators and renders


def _true_item_mask(sim: Simulator) -> np.ndarray:
    """(H, W) item pixels from a full-resolution segmentation render (MuJoCo's renderer)."""
    cfg = sim.config.perception
    r = mujoco.Renderer(sim.model, cfg.height_px, cfg.width_px)
    r.enable_segmentation_rendering()
    r.update_scene(sim.data, camera=sim.scene.names.camera)
    seg = r.render()
    r.close()
    food = sim.model.body(sim.scene.names.food_body).id
    geoms = np.flatnonzero(sim.model.geom_bodyid == food)
    return (seg[..., 1] == mujoco.mjtObj.mjOBJ_GEOM) & np.isin(seg[..., 0], geoms)


def _true_pose(sim: Simulator) -> tuple[np.ndarray, float, float]:
    """Ground truth: centre (3,), top z, yaw of the item."""
    fid = sim.model.body(sim.scene.names.food_body).id
    R = sim.data.xmat[fid].reshape(3, 3)
    pos = sim.data.xpos[fid].copy()
    verts = np.concatenate([p.vertices_m for p in sim.item.parts])
    return pos, float(np.max(verts @ R.T[:, 2] + pos[2])), float(np.arctan2(R[1, 0], R[0, 0]))


@pytest.fixture(scope="module", params=[("carrot", 0), ("celery", 1), ("apple", 2)])
def seen(request):
    food, seed = request.param
    sim = Simulator(food, seed)
    ctx = sim.observe_context()
    return sim, ctx


def test_the_crop_has_the_shape_spanet_takes(seen):
    _, ctx = seen
    assert ctx.detected
    assert ctx.crop_rgb.shape == (CROP_SIZE_PX, CROP_SIZE_PX, 3) and ctx.crop_rgb.dtype == np.uint8
    assert ctx.crop_depth_m.shape == (CROP_SIZE_PX, CROP_SIZE_PX)
    assert ctx.crop_depth_m.dtype == np.float32
    assert ctx.crop_rgbd.shape == (CROP_SIZE_PX, CROP_SIZE_PX, 4)


def test_the_detection_box_holds_the_target_item(seen):
    sim, ctx = seen
    mask = _true_item_mask(sim)
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    true_box = (cols[0], rows[0], cols[-1] + 1, rows[-1] + 1)
    assert box_iou(ctx.box_px, true_box) > 0.5
    x0, y0, x1, y1 = ctx.box_px
    assert mask[y0:y1, x0:x1].sum() > 0.8 * mask.sum()


def test_depth_is_metric_at_the_plate_and_at_the_item_top(seen):
    sim, ctx = seen
    p = sim.last_perception
    frame = p.frame
    intr = frame.intrinsics
    wx0, wy0 = p.window_origin_px
    h, w = p.noisy_window_depth_m.shape
    vv, uu = np.mgrid[wy0:wy0 + h, wx0:wx0 + w]
    # The ray of each pixel in the world; depth along the optical axis to the plate plane.
    ray_cam = np.stack([(uu + 0.5 - intr.cx_px) / intr.fx_px, -(vv + 0.5 - intr.cy_px) / intr.fy_px,
                        -np.ones_like(uu, dtype=float)], axis=-1)
    ray_world = ray_cam @ frame.R_world_camera.T
    expected = (sim.scene.plate_surface_z_m - frame.pos_world_camera_m[2]) / ray_world[..., 2]
    seg = _true_item_mask(sim)[wy0:wy0 + h, wx0:wx0 + w]
    well = sim.model.geom("plate_well").id
    r = mujoco.Renderer(sim.model, sim.config.perception.height_px, sim.config.perception.width_px)
    r.enable_segmentation_rendering()
    r.update_scene(sim.data, camera=sim.scene.names.camera)
    plate = r.render()[wy0:wy0 + h, wx0:wx0 + w, 0] == well
    r.close()
    noisy = p.noisy_window_depth_m
    on_plate = plate & (noisy > 0)
    assert on_plate.sum() > 50
    err = noisy[on_plate] - expected[on_plate]
    assert abs(np.median(err)) < 0.5e-3 and np.percentile(np.abs(err), 95) < 2e-3
    assert 0.2 < np.median(noisy[on_plate]) < 0.5  # the camera is some 30 cm above the plate
    assert not seg[on_plate].any()
    _, true_top, _ = _true_pose(sim)
    assert abs(ctx.top_z_m - true_top) < 3e-3


def test_an_isolated_item_is_localized_within_a_few_millimetres(seen):
    sim, ctx = seen
    centre, _, yaw = _true_pose(sim)
    assert np.linalg.norm(ctx.centre_m[:2] - centre[:2]) < 5e-3
    assert abs(ctx.centre_m[2] - centre[2]) < 5e-3
    if sim.item.food in ("carrot", "celery"):  # elongated: the major axis is defined
        d_yaw = (ctx.yaw_rad - yaw + 0.5 * np.pi) % np.pi - 0.5 * np.pi
        assert abs(d_yaw) < np.deg2rad(10.0)


def test_the_same_seed_gives_identical_crops_and_another_seed_another_domain():
    a = Simulator("carrot", 11).observe_context()
    b_sim = Simulator("carrot", 11)
    b = b_sim.observe_context()
    np.testing.assert_array_equal(a.crop_rgb, b.crop_rgb)
    np.testing.assert_array_equal(a.crop_depth_m, b.crop_depth_m)
    assert a.box_px == b.box_px
    c_sim = Simulator("carrot", 12)
    c = c_sim.observe_context()
    assert c_sim.domain != b_sim.domain
    assert not np.array_equal(a.crop_rgb, c.crop_rgb)


def test_an_item_out_of_view_is_not_detected_and_the_attempt_is_discarded():
    sim = Simulator("carrot", 3)
    joint = sim.model.joint(sim.scene.names.food_joint)
    sim.data.qpos[joint.qposadr[0]:joint.qposadr[0] + 3] = (0.42, 0.6, 0.02)  # far off the plate
    mujoco.mj_forward(sim.model, sim.data)
    ctx = sim.observe_context()
    assert not ctx.detected and ctx.box_px == (0, 0, 0, 0)
    assert not ctx.crop_rgb.any() and not ctx.crop_depth_m.any()
    record = sim.attempt(parse_action("VS-0"), context=ctx)
    assert record.outcome == "discarded"
    assert record.reason.startswith("planning_failed: not_detected")
    assert record.tines_touched == 0 and record.physics_steps == 0


def test_the_ground_truth_mode_renders_nothing():
    from biteband_sim.perception.config import PerceptionConfig
    from biteband_sim.runner.simulator import AttemptConfig

    cfg = AttemptConfig(perception=PerceptionConfig(mode="ground_truth"))
    sim = Simulator("apple", 0, cfg)
    sim.attempt(parse_action("VS-0"))
    assert sim.last_perception is None


def test_a_context_from_an_earlier_item_is_refused():
    sim = Simulator("apple", 0)
    ctx = sim.observe_context()
    sim._replace_pending = True  # as after a success
    from biteband_sim.errors import ConfigError

    with pytest.raises(ConfigError, match="stale"):
        sim.attempt(parse_action("VS-0"), context=dataclasses.replace(ctx))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_flat_leaf_is_located_on_the_plate_where_its_box_is(seed):
    # A spinach leaf (~0.5 mm) does not stand out of the depth noise: it is located where its
    # detection box meets the support, not reported as "not detected".
    sim = Simulator("spinach", seed)
    ctx = sim.observe_context()
    assert ctx.detected
    centre, _, _ = _true_pose(sim)
    assert np.linalg.norm(ctx.centre_m[:2] - centre[:2]) < 10e-3
    assert abs(ctx.top_z_m - centre[2]) < 5e-3

import numpy as np
import pytest

from biteband_sim.errors import InvalidChoice
from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.runner.simulator import AttemptConfig, Simulator
from biteband_sim.scene.background import (BACKGROUNDS, LEAF_HEIGHT_M, LEAF_SEMI_AXES_RANGE_M,
                                           LEAF_SINK_M, check_background, depth_below_dome_m,
                                           in_dome, in_leaf_frame, sample_layout)
from biteband_sim.scene.environment import PLATE_WELL_RADIUS_M

GROUND_TRUTH = AttemptConfig(perception=PerceptionConfig(mode="ground_truth"))


@pytest.mark.slow
@pytest.mark.parametrize("background", BACKGROUNDS)
@pytest.mark.parametrize("food", ["carrot", "banana", "broccoli"])
def test_every_background_builds_and_settles_with_the_item_resting_on_the_plate(food, background):
    sim = Simulator(food, 4, GROUND_TRUTH, background=background)
    # A coin placed against the rim can slide down its slope for a second or so first.
    sim._step_for(2.0)
    assert sim.warnings() == {}
    assert sim.observer.item_on_support(sim.data)
    assert not sim.observer.item_left_plate(sim.data)
    fid = sim.model.body(sim.scene.names.food_body).id
    before = sim.data.xpos[fid].copy()
    sim._step_for(0.5)
    # At rest: it drifts under a millimetre in half a second (contact creep, not sliding).
    assert np.linalg.norm(sim.data.xpos[fid] - before) < 1e-3
    assert sim.warnings() == {}
    xy = sim.data.xpos[fid][:2] - np.asarray(sim.scene.plate_centre_xy_m)
    if background == "wall":
        assert np.linalg.norm(xy) > PLATE_WELL_RADIUS_M - 0.05  # out by the rim
    if background == "lettuce":
        leaves = [n for n in sim.scene.names.support_geoms if n.startswith("lettuce_leaf")]
        assert len(leaves) >= 4
        contacts = {tuple(sorted((sim.model.geom(int(g1)).name, sim.model.geom(int(g2)).name)))
                    for g1, g2 in sim.data.contact.geom[:sim.data.ncon]}
        assert any(name in pair for pair in contacts for name in leaves)
        assert sim.data.xpos[fid][2] > sim.scene.plate_surface_z_m + LEAF_HEIGHT_M


def test_an_unknown_background_names_the_valid_ones():
    with pytest.raises(InvalidChoice, match="isolated, wall, lettuce"):
        check_background("tablecloth")
    with pytest.raises(InvalidChoice, match="isolated, wall, lettuce"):
        Simulator("apple", 0, background="tablecloth")


def test_a_layout_is_a_seeded_draw():
    a = sample_layout("lettuce", np.random.default_rng(5))
    b = sample_layout("lettuce", np.random.default_rng(5))
    c = sample_layout("lettuce", np.random.default_rng(6))
    assert a == b and a != c
    assert sample_layout("isolated", np.random.default_rng(0)).leaves == ()
    for leaf in a.leaves:
        (lo_a, hi_a), (lo_b, hi_b) = LEAF_SEMI_AXES_RANGE_M
        fa, fb = leaf.footprint_m
        assert lo_a <= fa <= hi_a and lo_b <= fb <= hi_b


@pytest.mark.slow
def test_each_bed_leaf_is_a_dome_on_the_plate_whose_ellipsoid_lies_deep_in_the_plate():
    sim = Simulator("banana", 2, GROUND_TRUTH, background="lettuce")
    m, surface = sim.model, sim.scene.plate_surface_z_m
    leaves = sim.scene.names.soft_support_geoms
    assert len(leaves) >= 4
    for name in leaves:
        g = m.geom(name).id
        a, b, c = m.geom_size[g]
        top = sim.data.geom_xpos[g][2] + c
        assert top == pytest.approx(surface + LEAF_HEIGHT_M, abs=1e-4)
        assert sim.data.geom_xpos[g][2] < surface - LEAF_SINK_M + 1e-4  # the mid-plane
        # The dome's outline on the plate is a footprint of the sampled size.
        shrink = np.sqrt(1.0 - ((surface - sim.data.geom_xpos[g][2]) / c) ** 2)
        (lo_a, hi_a), (lo_b, hi_b) = LEAF_SEMI_AXES_RANGE_M
        assert lo_a - 1e-4 <= a * shrink <= hi_a + 1e-4
        assert lo_b - 1e-4 <= b * shrink <= hi_b + 1e-4


@pytest.mark.slow
def test_points_are_placed_in_a_leafs_dome_by_its_frame_and_the_plates_surface():
    sim = Simulator("banana", 2, GROUND_TRUTH, background="lettuce")
    m, d, surface = sim.model, sim.data, sim.scene.plate_surface_z_m
    g = m.geom(sim.scene.names.soft_support_geoms[0]).id
    axes = tuple(float(v) for v in m.geom_size[g])
    a, b, c = axes
    R, centre = d.geom_xmat[g].reshape(3, 3), d.geom_xpos[g].copy()
    # A point given in the leaf's frame comes back from the world.
    local = np.array([0.3 * a, -0.2 * b, c - 0.001])
    assert in_leaf_frame(d.geom_xmat[g], centre, centre + R @ local) == pytest.approx(local)
    top = centre + R @ np.array([0.0, 0.0, c])
    assert top[2] == pytest.approx(surface + LEAF_HEIGHT_M, abs=1e-4)

    def frame(dz: float) -> tuple[float, float, float]:
        return in_leaf_frame(d.geom_xmat[g], centre, top + np.array([0.0, 0.0, dz]))

    # Over the leaf's middle: 1 mm into the dome, just above it, and under the plate's surface
    # (inside the ellipsoid, but in the static plate, not the dome).
    assert in_dome(frame(-0.001), axes)
    assert depth_below_dome_m(frame(-0.001), axes) == pytest.approx(0.001, abs=1e-9)
    assert not in_dome(frame(0.0005), axes)
    assert depth_below_dome_m(frame(0.0005), axes) == pytest.approx(-0.0005, abs=1e-9)
    assert not in_dome(frame(-LEAF_HEIGHT_M - 0.001), axes)
    # Beyond the ellipsoid's outline there is no dome to be under.
    assert depth_below_dome_m((1.01 * a, 0.0, c - 0.001), axes) is None
    assert not in_dome((1.01 * a, 0.0, c - 0.001), axes)


@pytest.mark.slow
@pytest.mark.parametrize("food", ["spinach", "kale"])
def test_a_leaf_dropped_onto_the_bed_is_pushed_up_and_stays_above_the_plate(food):
    # A leaf slipping off the fork lands on the bed at about half a metre per second. It sinks
    # into the soft leaves by a couple of millimetres; every contact must push it back up (on
    # the thin leaves of before, its parts passed their mid-plane and were driven through the
    # plate: the stress test's spinach leaves).
    import mujoco

    sim = Simulator(food, 1, GROUND_TRUTH, background="lettuce")
    m, d = sim.model, sim.data
    body = m.body(sim.scene.names.food_body)
    qadr, vadr = m.jnt_qposadr[body.jntadr[0]], m.jnt_dofadr[body.jntadr[0]]
    food_geoms = {m.geom(g).id for g in sim.scene.names.food_geoms}
    leaves = {m.geom(g).id for g in sim.scene.names.soft_support_geoms}
    d.qpos[qadr + 2] += 0.02  # 2 cm above where it rested
    d.qvel[vadr:vadr + 6] = [0.0, 0.0, -0.5, 0.0, 0.0, 0.0]
    lowest, down = np.inf, 0
    for _ in range(150):
        mujoco.mj_step(m, d)
        lowest = min(lowest, d.xpos[body.id][2] - sim.scene.plate_surface_z_m)
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom[0]), int(c.geom[1])
            if c.dist > -1e-4:
                continue  # grazing: the normal of a contact at zero depth has either sign
            if g1 in leaves and g2 in food_geoms:
                down += c.frame[2] < 0.0  # the normal points from geom 1 to geom 2
            elif g2 in leaves and g1 in food_geoms:
                down += c.frame[2] > 0.0
    assert down == 0
    assert lowest > 0.0
    assert sim.warnings() == {}

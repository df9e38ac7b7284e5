import numpy as np
import pytest

from biteband_sim.errors import InvalidChoice
from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.runner.simulator import AttemptConfig, Simulator
from biteband_sim.scene.background import (BACKGROUNDS, LEAF_HALF_THICKNESS_M, check_background,
                                           sample_layout)
from biteband_sim.scene.environment import PLATE_WELL_RADIUS_M

GROUND_TRUTH = AttemptConfig(perception=PerceptionConfig(mode="ground_truth"))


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
        assert sim.data.xpos[fid][2] > sim.scene.plate_surface_z_m + 2 * LEAF_HALF_THICKNESS_M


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

"""Small physical tests of the skewer model, each on an apple-shaped item of chosen material."""

from dataclasses import replace
from functools import partial

import numpy as np
import pytest

from biteband_sim.actions import parse_action
from biteband_sim.foods.apple import APPLE_MATERIAL, Apple
from biteband_sim.foods.base import FoodItem
from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.physics.hold_kernel import N_OUT, TORQUE, hold_load
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.simulator import AttemptConfig, Simulator

pytestmark = pytest.mark.slow  # every test runs skewering physics on a built scene

# These tests are about the skewer physics: the strategies aim from the item's true pose (plus
# the small aim noise), not from the camera, whose errors have tests of their own.
GROUND_TRUTH = PerceptionConfig(mode="ground_truth")


class _Variant(Apple):
    """An apple slice with a different material: the geometry and pose stay the same."""

    def __init__(self, **material) -> None:
        self._material = replace(APPLE_MATERIAL, **material)

    def sample(self, rng: np.random.Generator) -> FoodItem:
        return replace(super().sample(rng), material=self._material)


def _attempt(food, action="VS-90", seed=0):
    sim = Simulator(food, seed, AttemptConfig(ft_noise=False, perception=GROUND_TRUTH))
    return sim, sim.attempt(parse_action(action))


@pytest.mark.parametrize("seed", [0, 1])
def test_an_item_harder_than_the_force_cap_is_not_pierced(seed):
    # 12 N per tine: VS-0 lays the four tines along the slice, which share the 25 N cap
    # (about 6 N each), so the skin holds.
    sim, record = _attempt(_Variant(puncture_force_n=12.0, cutting_force_n=4.0), "VS-0", seed)
    assert record.tines_touched >= 3
    assert record.tines_pierced == 0
    assert record.outcome == "failure" and record.reason == "not_pierced"


def test_the_same_item_with_ordinary_skin_is_pierced_and_held():
    sim, record = _attempt(Apple())
    assert record.tines_pierced >= 2
    assert record.outcome == "success" and record.reason == "held"


def test_an_item_whose_grip_is_below_its_weight_slides_off_vertical_tines():
    # Grip 0.5 N/m per tine: 3-4 tines x ~1.5 cm hold ~0.03 N, a fifth of the slice's weight.
    sim, record = _attempt(_Variant(grip_n_per_m=0.5))
    assert record.tines_pierced >= 2
    assert record.outcome == "failure"
    assert record.reason in {"slipped_off_during_lift", "fell_during_hold", "not_lifted"}


def test_skewer_forces_reach_the_force_torque_sensor_while_the_item_is_carried():
    sim, record = _attempt(Apple())
    assert record.outcome == "success"
    weight_n = sim.item.mass_kg * 9.81
    assert record.hold_force_n == pytest.approx(weight_n, rel=0.05)
    assert sim.skewer.tines_pierced >= 2


class _Shape(Apple):
    """A test item of given convex shape and material, centred on the plate, fixed yaw."""

    def __init__(self, part, material, yaw_rad: float = 0.0) -> None:
        self._part = part
        self._material = material
        self._yaw = yaw_rad

    def sample(self, rng: np.random.Generator) -> FoodItem:
        z = self._part.vertices_m[:, 2]
        return FoodItem(food="apple", parts=(self._part,), material=self._material,
                        rgba=(0.9, 0.5, 0.2, 1.0), pos_m=np.array([0.0, 0.0, -z.min()]),
                        yaw_rad=self._yaw)


def _steady(food, action, seed=0):
    """An attempt with a near-perfect aim, for mechanism tests that must not hinge on noise."""
    sim = Simulator(food, seed, AttemptConfig(ft_noise=False, perception=GROUND_TRUTH,
                                              aim_noise_m=1e-4, axis_noise_rad=1e-3))
    return sim, sim.attempt(parse_action(action))


def test_a_stick_too_hard_for_four_tines_at_the_force_cap_yields_to_two():
    from biteband_sim.foods.base import box_part

    # 9 N per tine: VS-0 puts all four tines on the stick (25 N / 4 = 6 N each), VS-90 only the
    # two middle ones (6.5 mm apart across a 9 mm stick: 12 N each).
    hard = replace(APPLE_MATERIAL, puncture_force_n=9.0, cutting_force_n=3.0, grip_n_per_m=200.0)
    stick = _Shape(box_part((0.07, 0.009, 0.009)), hard)
    _, along = _steady(stick, "VS-0")
    _, across = _steady(stick, "VS-90")
    assert along.tines_touched >= 3 and along.tines_pierced == 0
    assert 1 <= across.tines_pierced <= 2


def test_a_ball_rolls_away_from_an_angled_push_but_is_pierced_by_a_vertical_one():
    import trimesh

    from biteband_sim.foods.base import ConvexPart

    # A grape-sized ball whose skin gives at 2 N per tine, far below either strategy's cap. It
    # rests on one of its faces: placed on a vertex, the polyhedron would topple and roll a few
    # millimetres on its own before the fork arrived, and the push would not be what moved it.
    ball = trimesh.creation.icosphere(subdivisions=2, radius=0.009)
    ball.apply_transform(trimesh.geometry.align_vectors(ball.face_normals[0], [0.0, 0.0, -1.0]))
    soft_ball = replace(APPLE_MATERIAL, puncture_force_n=2.0, rolling_friction_m=5e-5,
                        friction_plate=0.3)
    food = _Shape(ConvexPart(np.asarray(ball.vertices), np.asarray(ball.faces)), soft_ball)
    at_rest = Simulator(food, 0, AttemptConfig(ft_noise=False, perception=GROUND_TRUTH))
    body = at_rest.model.body(at_rest.scene.names.food_body).id
    start = at_rest.data.xpos[body].copy()
    at_rest._step_for(2.0)
    assert np.linalg.norm(at_rest.data.xpos[body][:2] - start[:2]) < 1e-4
    moved, records = {}, {}
    for action in ("TA-0", "VS-0"):
        sim = Simulator(food, 0, AttemptConfig(ft_noise=False, perception=GROUND_TRUTH,
                                                  aim_noise_m=1e-4))
        start = sim.data.xpos[body].copy()
        records[action] = sim.attempt(parse_action(action))
        moved[action] = float(np.linalg.norm(sim.data.xpos[body][:2] - start[:2]))
    # The TA line reaches the ball near its equator, 9 mm over the plate: the contact normal is
    # nearly horizontal, so the tip cannot press the skin hard enough before the ball rolls over
    # its lower edge (about 1.1 mm; the polyhedron tips from face to face).
    assert records["TA-0"].tines_pierced == 0
    assert moved["TA-0"] > 5e-4
    # Pressed from above, the ball is held against the plate and pierced, hardly moving.
    assert records["VS-0"].tines_pierced >= 2
    assert records["VS-0"].outcome == Outcome.SUCCESS.value
    assert moved["VS-0"] < 0.25 * moved["TA-0"]


def test_ta_pushes_a_slice_met_across_its_width_and_carries_one_entered_along_its_length():
    import math

    from biteband_sim.foods.base import box_part

    # A 6 x 1.8 x 1.5 cm apple slab. TA's line crosses the top 12.6 mm short of the centre:
    # approached across its 9 mm half-width (TA-0, yaw 0) the tips meet its near side and push
    # it; approached along its 30 mm half-length (TA-90, yaw 90 deg: the same fork motion in
    # the world) they enter its top and run through it.
    slab = box_part((0.06, 0.018, 0.015))
    _, across = _steady(_Shape(slab, APPLE_MATERIAL, 0.0), "TA-0")
    _, along = _steady(_Shape(slab, APPLE_MATERIAL, 0.5 * math.pi), "TA-90")
    assert across.tines_touched >= 2 and across.tines_pierced == 0
    assert across.outcome == Outcome.FAILURE.value and across.reason == "not_pierced"
    assert along.tines_pierced >= 2
    assert along.outcome == Outcome.SUCCESS.value


def _assert_slides_off_and_stays_on(slides, stays):
    """Both (food, action) attempts pierce with 3-4 tines; the first loses the item, the
    second carries it."""
    _, lost = _steady(*slides)
    _, held = _steady(*stays)
    assert lost.tines_pierced >= 3 and held.tines_pierced >= 3
    assert lost.outcome == Outcome.FAILURE.value
    assert lost.reason in {"slipped_off_during_lift", "fell_during_hold"}
    assert held.outcome == Outcome.SUCCESS.value


def test_an_item_whose_grip_is_below_its_weight_slides_off_vertical_tines_but_stays_on_tilted_ones():
    from biteband_sim.foods.base import box_part

    # A 6 x 4 x 1.5 cm, 30 g slab, four tines through its top either way. On vertical tines
    # through its centre (VS-0) the whole weight pulls along them. On TA's tines, 0.4 rad from
    # vertical, 92 % of it does, over a 1/cos(0.4) longer channel; the 39 % across them adds
    # Coulomb friction, and so does the bearing couple of the weight's lever: TA enters the
    # top 12.6 mm short of the centre. A grip of 5.25 N/m per tine lets the slab slide off the
    # vertical tines (measured threshold 5.5-6.0 N/m) and keeps it on the tilted ones (held
    # down to 0.25 N/m, the lowest tried: the slab slides a few millimetres and jams).
    slab = _Shape(box_part((0.06, 0.04, 0.015)), replace(APPLE_MATERIAL, grip_n_per_m=5.25))
    _assert_slides_off_and_stays_on((slab, "VS-0"), (slab, "TA-0"))


def test_an_item_pierced_off_its_centre_of_mass_is_pried_against_the_tines_and_stays_on():
    from biteband_sim.foods.base import ConvexPart, box_part

    # The same 6 x 4 x 1.5 cm, 30 g slab on vertical tines (VS-0), grip 4 N/m per tine: about
    # 0.24 N along four 1.5 cm channels against its 0.29 N weight. Pierced through its centre
    # it slides off (measured threshold 5.5-6.0 N/m). With its body shifted 12 mm across the
    # tine row from the point the fork aims at, its weight pries at the tines with a 3.5 mN m
    # lever, which the flesh carries as a bearing couple pressing 3 M / L on the channels:
    # 0.7 N over 15 mm, whose friction (0.25) adds 0.18 N to the grip. As the slab slides the
    # channels shorten and the couple grows, so it jams within millimetres and stays on (held
    # down to 0.25 N/m, the lowest grip tried).
    slab = box_part((0.06, 0.04, 0.015))
    shifted = ConvexPart(slab.vertices_m + np.array([0.0, 0.012, 0.0]), slab.faces)
    material = replace(APPLE_MATERIAL, grip_n_per_m=4.0)
    _assert_slides_off_and_stays_on((_Shape(slab, material), "VS-0"),
                                    (_Shape(shifted, material), "VS-0"))


def test_the_moment_about_the_channels_is_the_weld_torque_plus_the_lever_of_its_force():
    # The per-step scalar arithmetic must equal the vector formula M = T + (o - c) x F, with c
    # the mean of the inserted channels' middles (fork frame), to the bit.
    sim, record = _attempt(Apple())
    assert record.outcome == "success"  # the item still hangs from the tines
    skewer, data = sim.skewer, sim.data
    tines = [int(t) for t in np.flatnonzero(skewer.inserted)]
    assert len(tines) >= 2
    rng = np.random.default_rng(0)
    for _ in range(20):
        force, torque = rng.normal(size=3), rng.normal(size=3) * 1e-2
        R_fork = data.xmat[skewer._fork].reshape(3, 3)
        origin = R_fork.T @ (data.xpos[skewer._food] - data.xpos[skewer._fork])
        mids = skewer._tips_fork[tines].copy()
        mids[:, 2] -= skewer.depth_m[tines] - 0.5 * skewer.inside_m[tines]
        expected = torque + np.cross(origin - mids.mean(axis=0), force)
        out = np.zeros(N_OUT)
        hold_load(skewer.inserted, skewer.inside_m, skewer.depth_m, skewer._tip_in,
                  skewer._tips_fork, origin, force, torque, float(np.hypot(force[0], force[1])),
                  1.0, 0.0, 100.0, 0.0, 1.0, 0.5, 0.25, 0.0015, 3.0, out)
        np.testing.assert_array_equal(out[TORQUE], expected)


def _per_part_clip(planes, p0, p1):
    """Cyrus-Beck clipping part by part (the reference the stacked planes must reproduce)."""
    direction = p1 - p0
    first, last, total = 1.0, 0.0, 0.0
    for n, d in zip(planes.normals, planes.offsets):
        denom, num = n @ direction, d - n @ p0
        entering, leaving = denom < -1e-12, denom > 1e-12
        if (~entering & ~leaving & (num < 0.0)).any():
            continue
        t0 = max(0.0, float(np.max(num[entering] / denom[entering]))) if entering.any() else 0.0
        t1 = min(1.0, float(np.min(num[leaving] / denom[leaving]))) if leaving.any() else 1.0
        if t1 > t0:
            first, last, total = min(first, t0), max(last, t1), total + (t1 - t0)
    return first, last, total


def test_the_stacked_face_planes_clip_and_contain_exactly_as_part_by_part():
    from types import SimpleNamespace

    from biteband_sim.foods.base import ConvexPart, box_part
    from biteband_sim.physics.skewer import _planes

    rng = np.random.default_rng(3)
    parts = []
    for k in range(5):  # five boxes side by side along x, each turned about z
        box = box_part((0.01, 0.012 + 0.002 * k, 0.008))
        c, s = np.cos(0.3 * k), np.sin(0.3 * k)
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        parts.append(ConvexPart(box.vertices_m @ R.T + [0.011 * k, 0.0, 0.0], box.faces))
    planes = _planes(SimpleNamespace(parts=parts))
    hits = 0
    for i in range(3000):
        p0 = rng.uniform([-0.01, -0.01, -0.006], [0.055, 0.01, 0.006])
        p1 = p0 + (np.array([0.0, 0.0, 0.003]) if i % 10 == 0 else rng.normal(0.0, 0.01, 3))
        expected = _per_part_clip(planes, p0, p1)
        assert planes.clip(p0, p1) == expected
        inside = any(bool(np.all(n @ p0 <= d + 1e-9))
                     for n, d in zip(planes.normals, planes.offsets))
        assert planes.contains(p0) == inside
        hits += expected[2] > 0.0
    assert 300 < hits < 2700  # both cases are exercised


def _lettuce(vein_m: float, width_m: float = 0.010):
    from biteband_sim.foods.catalogue import LETTUCE
    from biteband_sim.foods.library import LibraryFood
    from biteband_sim.foods.shapes import lettuce_leaf

    shape = partial(lettuce_leaf, vein_m=(vein_m, vein_m), vein_width_m=(width_m, width_m),
                    vein_offset_share=0.0)
    return LibraryFood(replace(LETTUCE, shape=shape))


def test_tines_pierce_and_carry_a_lettuce_piece_by_its_vein_but_not_a_flat_one():
    # VS-0 lays the row along the vein, which runs along the piece through its middle. A 4.5 mm
    # vein has flesh ahead of the tips; a flat 1.5 mm sheet pressed on the plate has not. A tip
    # that lands on the vein's shoulder (aim and axis noise) slides down it: not every try holds.
    veined = [_attempt(_lettuce(0.0045), "VS-0", seed)[1] for seed in range(8)]
    flat = [_attempt(_lettuce(0.0015), "VS-0", seed)[1] for seed in range(8)]
    held = [r for r in veined if r.outcome == "success" and r.reason == "held"]
    assert len(held) >= 5
    assert all(r.tines_pierced >= 2 for r in held)
    assert all(r.tines_pierced == 0 and r.outcome == "failure" for r in flat)


def test_a_pepper_strips_arch_gives_so_ta90s_four_tines_share_the_push_and_none_pierces():
    # TA-90 lays the row across the strip's arch: the middle two tines meet the crown first.
    # Without the arch's give they take TA's 10 N as a pair (5 N each, over the 3.3 N skin) and
    # pierce before the outer two touch; with it all four press (2.5 N each) and none pierces.
    from biteband_sim.evaluation.trials import TrialSpec
    from biteband_sim.foods.catalogue import BELL_PEPPER
    from biteband_sim.foods.library import LibraryFood

    class Unbending(LibraryFood):
        def sample(self, rng):
            return replace(super().sample(rng), arch_give_m=0.0)

    seeds = [TrialSpec("bell_pepper", 5, trial, 0).seed for trial in range(6)]
    arched = [Simulator(LibraryFood(BELL_PEPPER), s).attempt(parse_action("TA-90")) for s in seeds]
    rigid = [Simulator(Unbending(BELL_PEPPER), s).attempt(parse_action("TA-90")) for s in seeds]
    assert sum(r.outcome == "success" for r in rigid) >= 5
    assert sum(r.outcome == "success" for r in arched) <= 2
    assert sum(r.reason == "not_pierced" for r in arched) >= 3


def test_a_leaf_on_a_bed_of_leaves_is_punched_through_but_not_on_the_bare_plate():
    # A leaf's punch strength is measured over a die: the bed gives under the tip like the die's
    # hole, the hard plate does not. Kale pieces have no vein: on the plate no flesh lies ahead.
    from biteband_sim.evaluation.trials import TrialSpec

    seeds = [TrialSpec("kale", 0, trial, 7).seed for trial in range(4)]
    on_bed = [Simulator("kale", s, background="lettuce").attempt(parse_action("VS-0")) for s in seeds]
    on_plate = [Simulator("kale", s).attempt(parse_action("VS-0")) for s in seeds]
    assert sum(r.outcome == "success" and r.tines_pierced >= 2 for r in on_bed) >= 3
    assert all(r.tines_pierced == 0 and r.outcome != "success" for r in on_plate)

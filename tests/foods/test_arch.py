"""The arch's give: how far a strip resting on its edges bends under one tine at its crown."""

import numpy as np
import pytest

from biteband_sim.foods import FOOD_NAMES, arch, geometry, get_food, shapes


def _strip(length_m=0.055, radius_m=0.035, wall_m=0.006, width_m=0.02):
    return geometry.to_item_frame(shapes._shell(length_m, radius_m, wall_m, width_m / radius_m, 3, 6))


def test_a_strip_rests_on_its_two_edges_and_its_crown_is_as_thick_as_its_wall():
    strip = _strip()
    span = arch.support_span_m(strip.vertices)
    # The radial cuts make the inner corners the lowest points: the chord between the inner
    # bottom edges of a 20 mm wide arc of a 35 mm radius shell (inner radius 32 mm).
    inner = 0.035 - 0.003
    assert span == pytest.approx(2.0 * inner * np.sin(0.5 * 0.02 / 0.035), rel=0.02)
    assert geometry.vertical_chord_m(strip.vertices, strip.faces, 0.0, 0.0) == pytest.approx(0.006, rel=0.01)


def test_the_give_is_that_of_a_beam_across_the_span_under_a_central_load():
    strip = _strip()
    span = arch.support_span_m(strip.vertices)
    give = arch.crown_give_m(strip.vertices, strip.faces, 3.0, 3.0e6)
    assert give == pytest.approx(3.0 * span**2 / (4.0 * 3.0e6 * 0.006**3), rel=0.03)
    # Thinner walls give with the cube of the thickness.
    thin = _strip(wall_m=0.003)
    ratio = arch.crown_give_m(thin.vertices, thin.faces, 3.0, 3.0e6) / give
    assert ratio == pytest.approx(8.0, rel=0.1)


def test_a_mesh_missing_the_vertical_through_its_middle_gives_nothing():
    ring = geometry.to_item_frame(shapes._shell(0.055, 0.01, 0.002, 1.5 * np.pi, 3, 9))
    far = ring.copy()
    far.apply_translation([0.0, 0.05, 0.0])
    assert arch.crown_give_m(far.vertices, far.faces, 3.0, 3.0e6) == 0.0


@pytest.mark.slow
def test_only_arching_cuts_give_and_pepper_strips_give_a_fraction_of_a_millimetre():
    for name in FOOD_NAMES:
        food = get_food(name)
        gives = [food.sample(np.random.default_rng(seed)).arch_give_m for seed in range(6)]
        if name in ("bell_pepper", "celery"):
            assert food.spec.arches
            assert all(g > 0.0 for g in gives)
        else:
            assert not food.spec.arches
            assert gives == [0.0] * 6
    pepper = [get_food("bell_pepper").sample(np.random.default_rng(s)).arch_give_m for s in range(20)]
    assert 0.0001 < min(pepper) and max(pepper) < 0.0015

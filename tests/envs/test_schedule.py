"""Each episode's food: drawn with the environment's generator, or cycled."""

import numpy as np
import pytest

from biteband_sim.envs.schedule import draw_food
from biteband_sim.errors import InvalidChoice

FOODS = ("banana", "carrot", "grape")


def test_cycle_goes_through_the_foods_in_order_and_draws_nothing():
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    assert [draw_food(FOODS, "cycle", rng, t) for t in range(4)] == [*FOODS, "banana"]
    assert rng.bit_generator.state == state


def test_random_is_one_draw_from_the_generator_per_episode():
    rng, ref = np.random.default_rng(5), np.random.default_rng(5)
    drawn = [draw_food(FOODS, "random", rng, t) for t in range(30)]
    assert drawn == [FOODS[int(ref.integers(len(FOODS)))] for _ in range(30)]
    assert set(drawn) == set(FOODS)


def test_an_unknown_order_names_the_valid_ones():
    with pytest.raises(InvalidChoice, match="valid: random, cycle"):
        draw_food(FOODS, "shuffled", np.random.default_rng(0), 0)

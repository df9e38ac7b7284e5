"""Which food each episode is on: drawn with the environment's generator, or cycled."""

from __future__ import annotations

import numpy as np

from biteband_sim.envs.config import FOOD_ORDERS
from biteband_sim.errors import InvalidChoice


def draw_food(foods: tuple[str, ...], order: str, rng: np.random.Generator, turn: int) -> str:
    """The food of episode ``turn`` (0-based, counted from the last seeded reset).

    "random": uniform over ``foods``, one ``rng.integers`` draw per episode (a single food
    too); "cycle": ``foods[turn % len(foods)]``, no draw.

    Raises:
        InvalidChoice: an unknown ``order``.
    """
    if order == "random":
        return foods[int(rng.integers(len(foods)))]
    if order == "cycle":
        return foods[turn % len(foods)]
    raise InvalidChoice("food order", order, FOOD_ORDERS)


__all__ = ["draw_food"]

"""Attempt schedules: which food each counted attempt is made on."""

from __future__ import annotations

from collections.abc import Sequence

from biteband_sim.errors import ConfigError
from biteband_sim.foods import get_food


def cycle_schedule(foods: Sequence[str], cycles: int) -> tuple[str, ...]:
    """``foods`` in turn, ``cycles`` times (Experiment 1: apple, banana, grape x 20).

    Raises:
        InvalidChoice: an unknown food.  ConfigError: no food or ``cycles < 1``.
    """
    if not foods or cycles < 1:
        raise ConfigError(f"a schedule needs at least one food and cycles >= 1, got {cycles}")
    for food in foods:
        get_food(food)
    return tuple(foods) * int(cycles)


def block_schedule(blocks: Sequence[tuple[str, int]]) -> tuple[str, ...]:
    """Blocks of consecutive attempts, e.g. ``(("banana", 20), ("grape", 5), ("banana", 5))``.

    Raises:
        InvalidChoice: an unknown food.  ConfigError: an empty schedule or a block < 1.
    """
    out: list[str] = []
    for food, n in blocks:
        get_food(food)
        if int(n) < 1:
            raise ConfigError(f"block {food!r} needs >= 1 attempts, got {n}")
        out.extend([food] * int(n))
    if not out:
        raise ConfigError("the schedule is empty")
    return tuple(out)

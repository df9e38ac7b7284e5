"""The cells a calibration is scored on: (food, background, strategy) with real trials.

A cell pairs the real robot's successes ``k`` of ``n`` trials on one background with the
simulated successes ``s`` of ``m`` counted attempts (discarded attempts do not count, as in the
success table) at one point of the parameter space. The real counts are read per background from
the shipped SPANet outcomes (``calibration.load_real_rates``), ten (five for the grapes) trials
a cell.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.backgrounds import BACKGROUNDS
from biteband_sim.calibration import load_real_rates
from biteband_sim.errors import ConfigError, InvalidChoice

CellKey = tuple[str, str, str]  # (food, background, action)


@dataclass(frozen=True)
class RealCounts:
    """Real successes and trials per cell: ``counts[(food, background, action)] = (k, n)``."""

    counts: dict[CellKey, tuple[int, int]]

    @property
    def keys(self) -> tuple[CellKey, ...]:
        return tuple(self.counts)

    @property
    def foods(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(key[0] for key in self.counts))

    def to_json_list(self) -> list[list[object]]:
        return [[*key, k, n] for key, (k, n) in self.counts.items()]


def calibration_foods() -> tuple[str, ...]:
    """The foods with real trials in the shipped data (the calibration foods), sorted."""
    return load_real_rates(BACKGROUNDS).foods


def real_counts(foods: Sequence[str], backgrounds: Sequence[str] = BACKGROUNDS,
                actions: Sequence[str] = ACTION_NAMES) -> RealCounts:
    """The cells of ``foods`` x ``backgrounds`` x ``actions`` with real trials, in that order
    (actions in ``ACTION_NAMES`` order).

    Raises:
        InvalidChoice: a food without real trials (the message lists the calibration foods).
        ConfigError: no cell has real trials.
    """
    valid = calibration_foods()
    for food in foods:
        if food not in valid:
            raise InvalidChoice("calibration food", food, valid)
    counts: dict[CellKey, tuple[int, int]] = {}
    for food in foods:
        for background in backgrounds:
            real = load_real_rates((background,))
            for action in (a for a in ACTION_NAMES if a in actions):
                n = real.trials.get(food, {}).get(action, 0)
                if n:
                    counts[(food, background, action)] = (real.successes[food][action], n)
    if not counts:
        raise ConfigError("no cell of these foods, backgrounds and actions has real trials")
    return RealCounts(counts)


@dataclass(frozen=True)
class Cell:
    """One cell at one evaluated point: real ``k`` of ``n``, simulated ``s`` of ``m``."""

    food: str
    background: str
    action: str
    real_successes: int
    real_trials: int
    sim_successes: int
    sim_counted: int

    @property
    def key(self) -> CellKey:
        return (self.food, self.background, self.action)

    @property
    def real_rate(self) -> float:
        return self.real_successes / self.real_trials

    @property
    def sim_rate(self) -> float | None:
        """Simulated successes / counted attempts; None when every attempt was discarded."""
        return None if self.sim_counted == 0 else self.sim_successes / self.sim_counted


def make_cells(real: RealCounts, simulated: dict[CellKey, tuple[int, int]]) -> tuple[Cell, ...]:
    """The cells of ``real`` with the simulated ``(successes, counted)`` of each.

    Raises:
        ConfigError: a cell the simulation did not return.
    """
    missing = [key for key in real.counts if key not in simulated]
    if missing:
        raise ConfigError(f"the simulation returned no counts for {len(missing)} cells, e.g. "
                          f"{'/'.join(missing[0])}")
    return tuple(Cell(*key, k, n, *simulated[key]) for key, (k, n) in real.counts.items())


def check_backgrounds(backgrounds: Sequence[str]) -> tuple[str, ...]:
    """``backgrounds`` as a tuple, each a valid name, at least one.

    Raises:
        InvalidChoice / ConfigError.
    """
    if not backgrounds:
        raise ConfigError(f"name at least one background of {', '.join(BACKGROUNDS)}")
    for b in backgrounds:
        if b not in BACKGROUNDS:
            raise InvalidChoice("background", b, BACKGROUNDS)
    return tuple(backgrounds)


__all__ = ["Cell", "CellKey", "RealCounts", "calibration_foods", "check_backgrounds",
           "make_cells", "real_counts"]

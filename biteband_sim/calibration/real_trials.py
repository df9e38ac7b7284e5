"""Load the real JACO skewering outcomes (SPANet data set) as success counts per cell."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.backgrounds import BACKGROUNDS, check_background

_CSV = "real_robot_trials.csv"


@dataclass(frozen=True)
class RealRates:
    """Real successes and trials per (food, action name), for the chosen backgrounds."""

    backgrounds: tuple[str, ...]
    successes: dict[str, dict[str, int]]
    trials: dict[str, dict[str, int]]

    def rate(self, food: str, action: str) -> float | None:
        n = self.trials.get(food, {}).get(action, 0)
        return None if n == 0 else self.successes[food][action] / n

    @property
    def foods(self) -> tuple[str, ...]:
        return tuple(sorted(self.trials))


def load_real_rates(backgrounds: tuple[str, ...] = ("isolated",)) -> RealRates:
    """Counts from the shipped CSV, restricted to ``backgrounds`` (default: bare plate only).

    Raises:
        InvalidChoice: for a background that is not in the data set.
    """
    for b in backgrounds:
        check_background(b)
    successes: dict[str, dict[str, int]] = {}
    trials: dict[str, dict[str, int]] = {}
    text = resources.files("biteband_sim.calibration").joinpath("data", _CSV).read_text()
    for row in csv.DictReader(text.splitlines()):
        if row["background"] not in backgrounds:
            continue
        action = f"{row['pitch']}-{row['roll_deg']}"
        if action not in ACTION_NAMES:
            continue
        food = row["food"]
        trials.setdefault(food, {}).setdefault(action, 0)
        successes.setdefault(food, {}).setdefault(action, 0)
        trials[food][action] += 1
        successes[food][action] += int(row["success"])
    return RealRates(tuple(backgrounds), successes, trials)

"""What one Gymnasium environment is: its foods, background, observation and food order.

A frozen dataclass, validated at construction, so a bad ``gymnasium.make`` argument fails
before any world is built, with the project's errors naming what is valid.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from biteband_sim.backgrounds import check_background
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.online.defaults import STUCK_DISCARDS

# "crop": the 4 x 144 x 144 RGBD crop; "context": the featurizer's phi(x) of that crop.
OBSERVATIONS: tuple[str, ...] = ("crop", "context")
# "random": each episode's food drawn uniformly with the env's np_random; "cycle": in order.
FOOD_ORDERS: tuple[str, ...] = ("random", "cycle")


def check_foods(foods: str | Iterable[str] | None) -> tuple[str, ...]:
    """``foods`` as a non-empty tuple of modelled food names (None: all of them; a single name
    is one food). Raises InvalidChoice for an unknown name, ConfigError for none or a repeat."""
    names = FOOD_NAMES if foods is None else (foods,) if isinstance(foods, str) else tuple(foods)
    if not names:
        raise ConfigError("foods must name at least one food; valid: " + ", ".join(FOOD_NAMES))
    for name in names:
        if name not in FOOD_NAMES:
            raise InvalidChoice("food", name, FOOD_NAMES)
    if len(set(names)) != len(names):
        raise ConfigError(f"foods must not repeat a name, got {list(names)}")
    return names


@dataclass(frozen=True)
class EnvConfig:
    """The environment's choices (``BiteAcquisitionEnv`` builds one from its arguments).

    Attributes:
        foods: the foods the episodes are drawn from (modelled names, ``foods.FOOD_NAMES``).
        background: the items' background (``backgrounds.BACKGROUNDS``; default the bare plate).
        observation: "crop" (RGBD crop) or "context" (the featurizer's phi(x), needs
            ``checkpoint``).
        checkpoint: path of a featurizer checkpoint (``models/*.pt``); only with "context".
        food_order: "random" or "cycle" (see ``FOOD_ORDERS``).
        stuck_discards: discarded attempts in a row on one item before it is re-placed on a
            fresh plate (the experiments' rule, ``online.worlds.FoodWorlds``).
    """

    foods: tuple[str, ...] = FOOD_NAMES
    background: str = "isolated"
    observation: str = "crop"
    checkpoint: str | Path | None = None
    food_order: str = "random"
    stuck_discards: int = STUCK_DISCARDS

    def __post_init__(self) -> None:
        object.__setattr__(self, "foods", check_foods(self.foods))
        check_background(self.background)
        if self.observation not in OBSERVATIONS:
            raise InvalidChoice("observation", self.observation, OBSERVATIONS)
        if self.food_order not in FOOD_ORDERS:
            raise InvalidChoice("food order", self.food_order, FOOD_ORDERS)
        self._check_checkpoint()
        if isinstance(self.stuck_discards, bool) or not isinstance(self.stuck_discards, int) \
                or self.stuck_discards < 1:
            raise ConfigError(f"stuck_discards must be an integer >= 1, got {self.stuck_discards!r}")

    def _check_checkpoint(self) -> None:
        if self.checkpoint is not None:
            object.__setattr__(self, "checkpoint", str(self.checkpoint))
        if self.observation == "context":
            if self.checkpoint is None:
                raise ConfigError("observation='context' needs checkpoint=PATH of a featurizer "
                                  "checkpoint, e.g. models/spanet_no_banana.pt")
            if not Path(self.checkpoint).is_file():
                raise ConfigError(f"checkpoint {self.checkpoint!r} is not a file")
        elif self.checkpoint is not None:
            raise ConfigError("checkpoint is only used with observation='context'")


__all__ = ["EnvConfig", "FOOD_ORDERS", "OBSERVATIONS", "check_foods"]

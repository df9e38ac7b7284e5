"""One persistent simulated world per food, for one trial of an experiment.

Each food keeps its own ``Simulator`` (its own plate and item) between its turns, so the world
persists as in the paper: after a failure the same item, wherever it ended up, is attempted
again at that food's next turn; the simulator starts a fresh item only after a success (or
when the item left the plate, where a person would put a new one down). One more rule, the
experimenter's: an item that gives ``stuck_discards`` discarded attempts in a row (e.g. it
rests where the camera cannot see it) is re-placed on a fresh plate; the log says so.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from biteband_sim.online.seeding import world_seed
from biteband_sim.primitives.types import Outcome

# Why an item was replaced after an attempt (the ``replaced`` column of the attempts table).
REPLACED_SUCCESS = "success"
REPLACED_LEFT_PLATE = "left_plate"
REPLACED_STUCK = "stuck"


@dataclass
class _FoodState:
    sim: Any  # a biteband_sim.runner.simulator.Simulator
    generation: int = 0
    item_index: int = 0  # items this food has had in the trial (0-based id of the current one)
    discards_in_a_row: int = 0


@dataclass
class FoodWorlds:
    """Lazily built persistent worlds of one trial (seed index ``seed_index``).

    ``make_sim(food, seed)`` builds a world (default: ``Simulator(food, seed,
    background=background)``); tests inject scripted worlds through it.
    """

    seed: int
    seed_index: int
    stuck_discards: int
    background: str = "isolated"
    make_sim: Callable[[str, int], Any] | None = None
    _states: dict[str, _FoodState] = field(default_factory=dict)

    def _build(self, food: str, generation: int) -> Any:
        seed = world_seed(self.seed, self.seed_index, food, generation)
        if self.make_sim is not None:
            return self.make_sim(food, seed)
        from biteband_sim.runner.simulator import Simulator  # mujoco: only when a world is built

        return Simulator(food, seed, background=self.background)

    def sim(self, food: str) -> Any:
        """The food's current simulator (built on first use)."""
        if food not in self._states:
            self._states[food] = _FoodState(self._build(food, 0))
        return self._states[food].sim

    def item_index(self, food: str) -> int:
        """Id of the food's item the next attempt is made on."""
        self.sim(food)
        return self._states[food].item_index

    def generation(self, food: str) -> int:
        self.sim(food)
        return self._states[food].generation

    def after_attempt(self, food: str, record: Any) -> str:
        """Account for ``record`` (an ``AttemptRecord``); returns why the item is replaced
        ('' when it stays)."""
        state = self._states[food]
        outcome = Outcome(record.outcome)
        if outcome is Outcome.DISCARDED:
            state.discards_in_a_row += 1
        else:
            state.discards_in_a_row = 0
        if record.item_replaced:
            state.item_index += 1
            state.discards_in_a_row = 0
            return REPLACED_SUCCESS if outcome is Outcome.SUCCESS else REPLACED_LEFT_PLATE
        if state.discards_in_a_row >= self.stuck_discards:
            state.sim.close()
            state.generation += 1
            state.sim = self._build(food, state.generation)
            state.item_index += 1
            state.discards_in_a_row = 0
            return REPLACED_STUCK
        return ""

    def close(self) -> None:
        """Free every renderer."""
        for state in self._states.values():
            state.sim.close()

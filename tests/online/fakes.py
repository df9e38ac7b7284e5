"""Scripted stand-ins for the simulator: outcomes per food come from a script, no physics."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biteband_sim.primitives.types import Outcome


@dataclass
class FakeRecord:
    outcome: Outcome
    reason: str
    tines_touched: int
    item_replaced: bool
    haptic: tuple[float, ...] = ()


@dataclass
class FakeContext:
    food: str
    item: int


class FakeSim:
    """Outcome of a try = ``script[food][n]`` ('s' success, 'f' failure, 'd' discarded); a
    success replaces the item at the next observation, as the real simulator does."""

    def __init__(self, food: str, seed: int, script: dict[str, str],
                 haptic: tuple[float, ...] = ()) -> None:
        self.food, self.seed, self.script = food, seed, script
        self.haptic = haptic  # every record's post hoc haptic features
        self.tries = 0
        self.item = 0
        self._pending = False
        self.actions: list[int] = []
        self.closed = False

    def observe_context(self) -> FakeContext:
        if self._pending:
            self.item += 1
            self._pending = False
        return FakeContext(self.food, self.item)

    def attempt(self, action, recorder=None, context=None) -> FakeRecord:  # type: ignore[no-untyped-def]
        code = self.script[self.food][self.tries % len(self.script[self.food])]
        self.tries += 1
        self.actions.append(action.action_id)
        outcome = {"s": Outcome.SUCCESS, "f": Outcome.FAILURE, "d": Outcome.DISCARDED}[code]
        if outcome is Outcome.SUCCESS:
            self._pending = True
        return FakeRecord(outcome, outcome.value, 0 if code == "d" else 4,
                          outcome is Outcome.SUCCESS, self.haptic)

    def close(self) -> None:
        self.closed = True


def featurize(ctx: FakeContext) -> np.ndarray:
    """A distinct feature vector per food (d = 4)."""
    table = {"apple": [1.0, 0, 0, 0.2], "banana": [0, 1.0, 0, 0.2], "grape": [0, 0, 1.0, 0.2]}
    return np.array(table[ctx.food])

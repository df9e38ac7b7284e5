"""Work units and chunks: which attempts a collection makes, with which seed and action.

Unit (food, background, k), for k in ``range(6 * attempts_per_action)``, is a pure function of
the collection seed: its world seed comes from
``SeedSequence(collection_seed, spawn_key=(food index, background index, k))`` and its logged
action is drawn uniformly (propensity 1/6) from a stream of that world seed. So the data do not
depend on the order units run in, the number of workers, or how a collection was split into
resumed and appended runs.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from biteband_sim.dataset.layout import ChunkId, row_id
from biteband_sim.dataset.names import BACKGROUNDS, N_ACTIONS
from biteband_sim.foods import FOOD_NAMES

# Units per chunk: one commit (crops + Parquet) per this many consecutive k. Chunks are aligned
# to multiples of it, so a resumed run plans the same chunk names as the interrupted one.
CHUNK_UNITS = 30
LOGGING_PROPENSITY = 1.0 / N_ACTIONS
_ACTION_STREAM = 1  # spawn key of the action draw under the unit's world seed


@dataclass(frozen=True)
class WorkUnit:
    """One logged attempt to make: (food, background, k) of a collection."""

    food: str
    background: str
    k: int
    collection_seed: int

    @property
    def seed(self) -> int:
        """The world seed (uint32) of ``Simulator(food, seed, background=...)``."""
        seq = np.random.SeedSequence(self.collection_seed, spawn_key=(
            FOOD_NAMES.index(self.food), BACKGROUNDS.index(self.background), self.k))
        return int(seq.generate_state(1, dtype=np.uint32)[0])

    @property
    def action_id(self) -> int:
        """The logged action, uniform over the six (propensity ``LOGGING_PROPENSITY``)."""
        rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(_ACTION_STREAM,)))
        return int(rng.integers(N_ACTIONS))

    @property
    def row_id(self) -> int:
        return row_id(self.food, self.background, self.k)


@dataclass(frozen=True)
class ChunkPlan:
    """A chunk to collect: its id and the collection seed (its units follow)."""

    chunk: ChunkId
    collection_seed: int

    def units(self) -> list[WorkUnit]:
        c = self.chunk
        return [WorkUnit(c.food, c.background, k, self.collection_seed) for k in c.units]


def plan_chunks(foods: Sequence[str], backgrounds: Sequence[str], attempts_per_action: int,
                collection_seed: int, committed: Iterable[ChunkId],
                chunk_units: int = CHUNK_UNITS) -> list[ChunkPlan]:
    """The chunks still to collect, so that units ``k < 6 * attempts_per_action`` of every
    (food, background) end up committed exactly once.

    Units already inside a committed chunk are skipped (append-only: nothing is rewritten).
    The missing units of each (food, background) are cut at multiples of ``chunk_units`` and
    at committed units, giving deterministic names for a given committed set.
    """
    n_units = N_ACTIONS * attempts_per_action
    done: dict[tuple[str, str], set[int]] = {}
    for chunk in committed:
        done.setdefault((chunk.food, chunk.background), set()).update(chunk.units)
    plans = []
    for food in foods:
        for background in backgrounds:
            have = done.get((food, background), set())
            start = None
            for k in range(n_units + 1):
                missing = k < n_units and k not in have
                boundary = k % chunk_units == 0
                if start is not None and (not missing or boundary):
                    plans.append(ChunkPlan(ChunkId(food, background, start, k), collection_seed))
                    start = None
                if missing and start is None:
                    start = k
    return plans

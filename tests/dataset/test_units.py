from __future__ import annotations

import numpy as np

from biteband_sim.dataset.layout import ChunkId
from biteband_sim.dataset.units import WorkUnit, plan_chunks


def test_seeds_are_distinct_and_reproducible() -> None:
    units = [WorkUnit(f, b, k, 5) for f in ("apple", "kiwi") for b in ("isolated", "wall")
             for k in range(50)]
    seeds = [u.seed for u in units]
    assert len(set(seeds)) == len(seeds)
    assert seeds == [WorkUnit(u.food, u.background, u.k, 5).seed for u in units]
    assert WorkUnit("apple", "isolated", 0, 6).seed != WorkUnit("apple", "isolated", 0, 5).seed


def test_logged_action_is_uniform() -> None:
    actions = np.array([WorkUnit("apple", "wall", k, 0).action_id for k in range(6000)])
    counts = np.bincount(actions, minlength=6)
    chi2 = float(np.sum((counts - 1000.0) ** 2 / 1000.0))
    assert chi2 < 20.5  # chi-square, 5 dof, p = 0.001


def test_plan_covers_every_unit_once_in_aligned_chunks() -> None:
    plans = plan_chunks(("apple",), ("isolated", "wall"), 7, 0, [], chunk_units=30)
    names = [p.chunk.name for p in plans]
    assert names == ["apple__isolated__000000-000030", "apple__isolated__000030-000042",
                     "apple__wall__000000-000030", "apple__wall__000030-000042"]


def test_plan_skips_committed_units_and_appends_only_new_ones() -> None:
    committed = [ChunkId("apple", "isolated", 0, 30), ChunkId("apple", "isolated", 30, 42)]
    plans = plan_chunks(("apple",), ("isolated",), 12, 0, committed, chunk_units=30)
    assert [(p.chunk.k0, p.chunk.k1) for p in plans] == [(42, 60), (60, 72)]
    assert plan_chunks(("apple",), ("isolated",), 7, 0, committed) == []
    # a gap (a chunk lost in a crash) is filled without touching its neighbours
    gap = plan_chunks(("apple",), ("isolated",), 7, 0, committed[1:], chunk_units=30)
    assert [(p.chunk.k0, p.chunk.k1) for p in gap] == [(0, 30)]


def test_chunk_name_round_trips() -> None:
    c = ChunkId("cherry_tomato", "lettuce", 30, 60)
    assert ChunkId.parse(c.name) == c
    assert ChunkId.parse("nonsense") is None
    assert ChunkId.parse("moon__isolated__000000-000030") is None

"""Run one work unit (one logged attempt, or all six with ``--all-actions``) and one chunk.

A unit is a fresh ``Simulator(food, seed, config, background=...)``: the arm holds the view
pose, the wrist camera renders, the detector crops (``sim.observe_context()``), then the
strategy plans from that perceived context and runs (``sim.attempt(action, context=ctx)``).

Counterfactual ground truth (``all_actions``): a Simulator is a pure function of (food, seed,
background, config), so the state before the attempt is reached again by building a fresh one
with the same seed for each of the six actions. That the six contexts (crops, box, pose) are
identical is checked, not assumed: a difference raises ``NondeterministicContext``.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from biteband_sim.actions import ACTIONS
from biteband_sim.dataset.chunk_io import write_chunk
from biteband_sim.dataset.layout import ChunkId
from biteband_sim.dataset.rows import depth_to_mm, make_row
from biteband_sim.dataset.units import ChunkPlan, WorkUnit
from biteband_sim.errors import BitebandError
from biteband_sim.primitives.types import Outcome


class NondeterministicContext(BitebandError, RuntimeError):
    """Two Simulators built from the same (food, seed, background, config) perceived
    different contexts: the counterfactual attempts would not share a state."""


@dataclass(frozen=True)
class UnitResult:
    """A unit's table row and its crops (rgb (144,144,3) uint8, depth_mm (144,144) uint16)."""

    row: dict[str, Any]
    rgb: np.ndarray
    depth_mm: np.ndarray


def _same_context(a: Any, b: Any) -> bool:
    return (np.array_equal(a.crop_rgb, b.crop_rgb)
            and np.array_equal(a.crop_depth_m, b.crop_depth_m, equal_nan=True)
            and tuple(a.box_px) == tuple(b.box_px) and a.detected == b.detected
            and np.array_equal(a.centre_m, b.centre_m, equal_nan=True)
            and np.array_equal([a.top_z_m, a.yaw_rad], [b.top_z_m, b.yaw_rad], equal_nan=True))


def _attempt_from_context(unit: WorkUnit, action_id: int, config: Any) -> tuple[Any, Any]:
    """(context, record) of ``action_id`` in a fresh world of ``unit``."""
    from biteband_sim.runner.simulator import Simulator  # mujoco: only in the workers

    sim = Simulator(unit.food, unit.seed, config, background=unit.background)
    try:
        ctx = sim.observe_context()
        return ctx, sim.attempt(ACTIONS[action_id], context=ctx)
    finally:
        sim.close()  # the renderer's GL resources: one world per unit, thousands per worker


def run_unit(unit: WorkUnit, config: Any, config_hash: str, all_actions: bool) -> UnitResult:
    """Run ``unit``'s logged attempt (and with ``all_actions`` the other five from the same
    state) and build its row.

    Args:
        config: the ``AttemptConfig`` of every attempt.
        config_hash: the manifest's hash of ``config``.

    Raises:
        NondeterministicContext: with ``all_actions``, a context differing between the six.
    """
    wall0 = time.perf_counter()
    logged = unit.action_id
    if all_actions:
        contexts, records = [], []
        for a in range(len(ACTIONS)):
            ctx, rec = _attempt_from_context(unit, a, config)
            if contexts and not _same_context(contexts[0], ctx):
                raise NondeterministicContext(
                    f"{unit.food}/{unit.background}/k={unit.k} (seed {unit.seed}): the context "
                    f"before action {ACTIONS[a].name} differs from the one before "
                    f"{ACTIONS[0].name}")
            contexts.append(ctx)
            records.append(rec)
        ctx, record, full = contexts[logged], records[logged], records
    else:
        ctx, record = _attempt_from_context(unit, logged, config)
        full = None
    wall_s = time.perf_counter() - wall0
    row = make_row(unit, ctx, record, wall_s, config_hash, full)
    return UnitResult(row, np.asarray(ctx.crop_rgb, dtype=np.uint8), depth_to_mm(ctx.crop_depth_m))


@dataclass(frozen=True)
class ChunkJob:
    """Everything a worker process needs to collect and commit one chunk (picklable)."""

    root: str
    plan: ChunkPlan
    config: Any  # AttemptConfig
    config_hash: str
    all_actions: bool


@dataclass(frozen=True)
class ChunkSummary:
    """What a committed chunk holds, for the collection's summary."""

    chunk: ChunkId
    rows: int
    attempts: int
    wall_time_s: float
    outcomes: dict[Outcome, int] = field(default_factory=dict)


@dataclass(frozen=True)
class ChunkData:
    """One chunk's attempts as a worker returns them to the driver, which commits them."""

    plan: ChunkPlan
    rows: list[dict[str, Any]]
    rgb: np.ndarray  # (n, 144, 144, 3) uint8
    depth_mm: np.ndarray  # (n, 144, 144) uint16
    all_actions: bool


def run_chunk(job: ChunkJob) -> ChunkData:
    """Run every unit of ``job.plan``; nothing is written (``commit_chunk`` writes it).

    Module-level so that ``map_trials`` can send it to a worker process or a Ray task, which
    need no file system shared with the driver.
    """
    results = [run_unit(u, job.config, job.config_hash, job.all_actions)
               for u in job.plan.units()]
    return ChunkData(job.plan, [r.row for r in results], np.stack([r.rgb for r in results]),
                     np.stack([r.depth_mm for r in results]), job.all_actions)


def commit_chunk(root: Path, data: ChunkData) -> ChunkSummary:
    """Write ``data`` into the data set at ``root`` (crops, then Parquet, each atomically) and
    summarize it. Called in the driver as each chunk arrives: an interruption loses at most the
    chunks not yet arrived."""
    rows = data.rows
    write_chunk(root, data.plan.chunk, rows, data.rgb, data.depth_mm, data.all_actions)
    per_unit = len(ACTIONS) if data.all_actions else 1
    return ChunkSummary(data.plan.chunk, len(rows), len(rows) * per_unit,
                        float(sum(r["wall_time_s"] for r in rows)),
                        dict(Counter(Outcome(r["outcome"]) for r in rows)))

"""One table row from a work unit, its perceived context and its attempt record(s)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from biteband_sim.dataset.columns import HAPTIC_COLUMNS
from biteband_sim.dataset.names import DEPTH_MM_PER_M, MAX_DEPTH_MM, N_ACTIONS
from biteband_sim.dataset.units import LOGGING_PROPENSITY, WorkUnit
from biteband_sim.perception.context import PerceivedContext
from biteband_sim.primitives.types import Outcome

_LOSS = {Outcome.SUCCESS: 0.0, Outcome.FAILURE: 1.0, Outcome.DISCARDED: math.nan}


class RecordLike(Protocol):
    """What a row needs of ``biteband_sim.runner.simulator.AttemptRecord``."""

    action: str
    action_id: int
    outcome: Outcome
    reason: str
    tines_touched: int
    tines_pierced: int
    peak_force_n: float
    food_mass_kg: float
    sim_time_s: float
    # haptic: tuple[float, ...], the post hoc haptic features; read with getattr (a record
    # without it, or an empty one, gives NaN columns)


def loss_of(outcome: Outcome) -> float:
    """The paper's binary loss: 0 success, 1 failure, NaN for a discarded attempt.

    Raises:
        ValueError: an outcome that is none of the three (its string is accepted).
    """
    try:
        return _LOSS[Outcome(outcome)]
    except ValueError:
        raise ValueError(f"unknown outcome {outcome!r}; valid: {', '.join(_LOSS)}") from None


def depth_to_mm(depth_m: np.ndarray) -> np.ndarray:
    """Metric depth [m] (0 = invalid) as whole millimetres, uint16 (0 stays invalid)."""
    d = np.nan_to_num(np.asarray(depth_m, dtype=np.float64), nan=0.0, posinf=0.0, neginf=0.0)
    mm = np.rint(np.clip(d, 0.0, None) * DEPTH_MM_PER_M)
    return np.clip(mm, 0, MAX_DEPTH_MM).astype(np.uint16)


def haptic_values(record: object) -> dict[str, float]:
    """The haptic columns of ``record`` (``AttemptRecord.haptic``); NaN for a record without
    them (code before the haptic features, a fabricated record).

    Raises:
        ValueError: a haptic vector of another length than ``HAPTIC_COLUMNS``.
    """
    values = tuple(getattr(record, "haptic", ()) or ())
    if not values:
        return {name: math.nan for name in HAPTIC_COLUMNS}
    if len(values) != len(HAPTIC_COLUMNS):
        raise ValueError(f"a record's haptic vector must have {len(HAPTIC_COLUMNS)} values, "
                         f"got {len(values)}")
    return {name: float(v) for name, v in zip(HAPTIC_COLUMNS, values)}


def make_row(unit: WorkUnit, ctx: PerceivedContext, record: RecordLike, wall_time_s: float,
             config_hash: str, full: Sequence[RecordLike] | None = None) -> dict[str, Any]:
    """The row of ``columns.schema`` for one unit; ``full``: the six records, by action id,
    of an ``--all-actions`` unit (``full[unit.action_id]`` is ``record``). Outcomes are
    written as their strings."""
    outcome = Outcome(record.outcome)
    row: dict[str, Any] = {
        "row_id": unit.row_id, "food": unit.food, "background": unit.background,
        "unit": unit.k, "seed": unit.seed, "action": record.action,
        "action_id": int(record.action_id), "propensity": LOGGING_PROPENSITY,
        "loss": loss_of(outcome), "outcome": outcome.value, "reason": record.reason,
        "discarded": outcome is Outcome.DISCARDED, "detected": bool(ctx.detected),
        "tines_touched": int(record.tines_touched), "tines_pierced": int(record.tines_pierced),
        "peak_force_n": float(record.peak_force_n), "food_mass_kg": float(record.food_mass_kg),
        "sim_time_s": float(record.sim_time_s), "box_px": [int(v) for v in ctx.box_px],
        "centre_m": [float(v) for v in np.asarray(ctx.centre_m).reshape(3)],
        "top_z_m": float(ctx.top_z_m), "yaw_rad": float(ctx.yaw_rad),
        "wall_time_s": float(wall_time_s), "config_hash": config_hash,
        **haptic_values(record),
    }
    if full is not None:
        if len(full) != N_ACTIONS or any(r.action_id != a for a, r in enumerate(full)):
            raise ValueError("full must hold the six records in action-id order")
        row["full_loss"] = [loss_of(r.outcome) for r in full]
        row["full_outcome"] = [Outcome(r.outcome).value for r in full]
        row["full_reason"] = [r.reason for r in full]
    return row

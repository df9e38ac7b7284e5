"""The attempts table (``attempts.parquet``): one row per try of every trial.

Columns: learner, seed (the trial's seed index), step (try index, discards included),
counted_step (-1 for a discarded try), counted, food, item, action, action_name, probs
(list of K: the distribution the draw used, after any tie was broken), propensity (the
probability with which the action was drawn, a random tie-break included: 1/k for greedy or
LinUCB choosing among k tied actions), loss (null when discarded), outcome, reason,
tines_touched, replaced, features_checksum, cost_estimates (list of K), cost_lower_bounds
(list of K, LinUCB only), world_seed, wall_time_s, haptic (list of H: the attempt's post hoc
haptic features, ``primitives.haptics.HAPTIC_FEATURES`` order and units; a run folder written
before them has no such column). Rows are sorted by (learner order, seed, step), so the file does not
depend on the number of workers; only ``wall_time_s`` differs between identical runs.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from biteband_sim.atomic import atomic_write

COLUMNS: tuple[str, ...] = (
    "learner", "seed", "step", "counted_step", "counted", "food", "item", "action",
    "action_name", "probs", "propensity", "loss", "outcome", "reason", "tines_touched", "replaced",
    "features_checksum", "cost_estimates", "cost_lower_bounds", "world_seed", "wall_time_s",
    "haptic",
)
WALL_TIME_COLUMNS: tuple[str, ...] = ("wall_time_s",)


def _schema():  # type: ignore[no-untyped-def]
    import pyarrow as pa

    return pa.schema([
        ("learner", pa.string()), ("seed", pa.int32()), ("step", pa.int32()),
        ("counted_step", pa.int32()), ("counted", pa.bool_()), ("food", pa.string()),
        ("item", pa.int32()), ("action", pa.int8()), ("action_name", pa.string()),
        ("probs", pa.list_(pa.float64())), ("propensity", pa.float64()), ("loss", pa.float64()), ("outcome", pa.string()),
        ("reason", pa.string()), ("tines_touched", pa.int8()), ("replaced", pa.string()),
        ("features_checksum", pa.string()), ("cost_estimates", pa.list_(pa.float64())),
        ("cost_lower_bounds", pa.list_(pa.float64())), ("world_seed", pa.int64()),
        ("wall_time_s", pa.float64()), ("haptic", pa.list_(pa.float64())),
    ])


def write_attempts(rows: list[dict[str, Any]], path: Path) -> None:
    """Write ``rows`` (dicts with ``COLUMNS``) to ``path`` atomically as Parquet."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    columns = {c: [r.get(c, ()) if c == "haptic" else r[c] for r in rows] for c in COLUMNS}
    table = pa.table(columns, schema=_schema())
    buffer = io.BytesIO()
    pq.write_table(table, buffer)
    with atomic_write(path) as handle:
        handle.write(buffer.getvalue())


def read_attempts(path: str | Path) -> list[dict[str, Any]]:
    """The rows of an attempts table, as dicts."""
    import pyarrow.parquet as pq

    return pq.read_table(path).to_pylist()

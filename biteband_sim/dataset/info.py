"""``dataset info``: what a data set holds (counts per food, action, background, outcome)."""

from __future__ import annotations

from typing import Any

from biteband_sim.dataset.names import ACTION_NAMES, BACKGROUNDS
from biteband_sim.dataset.reader import AttemptDataset
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.primitives.types import Outcome

OUTCOMES: tuple[str, ...] = tuple(o.value for o in Outcome)  # as the table's column holds them


def _counts(values: Any, order: tuple[str, ...]) -> dict[str, int]:
    counts = values.value_counts()
    return {k: int(counts.get(k, 0)) for k in order if int(counts.get(k, 0)) > 0}


def summarize(ds: AttemptDataset) -> dict[str, Any]:
    """Counts of the committed rows; JSON-ready.

    Keys: ``path``, ``format``, ``seed``, ``config_hash``, ``all_actions``, ``total``,
    ``discarded``, ``attempts`` (physical attempts: 6 per row with all_actions),
    ``wall_time_s`` (collection time summed over rows, i.e. worker-seconds), ``chunks``,
    ``per_food``, ``per_action``, ``per_background``, ``per_outcome``, and
    ``per_food_outcome`` (food -> outcome -> count).
    """
    t = ds.table
    m = ds.manifest
    per_food_outcome = {}
    for food in FOOD_NAMES:
        sub = t[t["food"] == food]
        if len(sub):
            per_food_outcome[food] = _counts(sub["outcome"], OUTCOMES)
    return {
        "path": str(ds.root),
        "format": f"{m.format} v{m.version}",
        "seed": m.seed,
        "config_hash": m.config_hash,
        "package_version": m.package_version,
        "all_actions": m.all_actions,
        "total": int(len(t)),
        "discarded": int(t["discarded"].sum()),
        "attempts": int(len(t)) * (len(ACTION_NAMES) if m.all_actions else 1),
        "wall_time_s": float(t["wall_time_s"].sum()),
        "chunks": len(ds.chunks),
        "per_food": _counts(t["food"], FOOD_NAMES),
        "per_action": _counts(t["action"], ACTION_NAMES),
        "per_background": _counts(t["background"], BACKGROUNDS),
        "per_outcome": _counts(t["outcome"], OUTCOMES),
        "per_food_outcome": per_food_outcome,
    }


def format_summary(info: dict[str, Any]) -> str:
    """A human-readable rendering of ``summarize``'s result."""
    def line(title: str, counts: dict[str, int]) -> str:
        return f"{title:<11}" + ", ".join(f"{k} {v}" for k, v in counts.items())

    lines = [
        f"{info['path']}: {info['format']}, seed {info['seed']}, config {info['config_hash']}"
        f"{', all actions' if info['all_actions'] else ''}",
        f"rows {info['total']} ({info['discarded']} discarded), {info['attempts']} physical "
        f"attempts, {info['wall_time_s']:.1f} s of collection (worker-seconds), "
        f"{info['chunks']} chunks",
        line("outcome", info["per_outcome"]),
        line("action", info["per_action"]),
        line("background", info["per_background"]),
        line("food", info["per_food"]),
    ]
    for food, counts in info["per_food_outcome"].items():
        lines.append(f"  {food:<14}" + "  ".join(f"{k} {v}" for k, v in counts.items()))
    return "\n".join(lines)

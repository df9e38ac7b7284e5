"""The best strategy set of each food, from the simulator's own success table.

Definition (written into every summary): a strategy is in a food's best set when its measured
success rate is at least the lower end of the 95 % Wilson score interval of the top strategy's
rate (n = the top strategy's counted trials); equivalently, its rate lies within the top rate's
95 % Wilson interval (no rate exceeds the top one). Rates count successes / (successes +
failures) over fresh items on a bare plate ("isolated" background); discarded attempts do not
count. The table is computed once by ``biteband best-sets`` and shipped as
``biteband_sim/online/data/best_sets.json``; experiments read it and record its sha256.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.errors import InvalidChoice
from biteband_sim.evaluation.proportions import wilson_interval
from biteband_sim.online.errors import ExperimentInputError

FORMAT_NAME = "biteband-best-sets"
FORMAT_VERSION = 1
DEFINITION = (
    "best set of a food = every strategy whose simulated success rate lies within the 95% Wilson "
    "score interval of the top strategy's rate, i.e. rate >= Wilson lower bound (z = 1.96) of "
    "the top rate over the top strategy's counted trials; rates are successes / (successes + "
    "failures) on fresh items on a bare plate (isolated background), discards not counted"
)


@dataclass(frozen=True)
class BestSet:
    """One food's best set: ``actions`` (names, canonical order) and how it was decided."""

    food: str
    actions: tuple[str, ...]
    top: str
    top_rate: float
    wilson_low: float
    rates: dict[str, float | None]
    counts: dict[str, int]

    def contains(self, action: int | str) -> bool:
        name = ACTION_NAMES[action] if isinstance(action, int) else action
        return name in self.actions


def best_set_from_rates(food: str, rates: dict[str, float | None], counts: dict[str, int]) -> BestSet:
    """Apply ``DEFINITION`` to one food's rates and counted trials per strategy.

    Raises:
        ExperimentInputError: no strategy with a measured rate.
    """
    measured = {a: r for a, r in rates.items() if r is not None and counts.get(a, 0) > 0}
    if not measured:
        raise ExperimentInputError(f"no strategy of {food!r} has a measured success rate")
    # Ties go to the lower action id, as everywhere in the project.
    top = max(measured, key=lambda a: (measured[a], -ACTION_NAMES.index(a)))
    low, _ = wilson_interval(measured[top], counts[top])
    members = tuple(a for a in ACTION_NAMES if a in measured and measured[a] >= low - 1e-12)
    return BestSet(food, members, top, float(measured[top]), float(low),
                   {a: rates.get(a) for a in ACTION_NAMES}, {a: int(counts.get(a, 0)) for a in ACTION_NAMES})


def best_sets_payload(table: dict[str, Any], provenance: dict[str, Any]) -> dict[str, Any]:
    """The JSON document of a success table (``SuccessTable.to_json_dict()``)."""
    foods = {}
    for food, rates in table["rates"].items():
        bs = best_set_from_rates(food, rates, table["counts"][food])
        foods[food] = {"best_set": list(bs.actions), "top": bs.top, "top_rate": bs.top_rate,
                       "wilson_low": bs.wilson_low, "rates": bs.rates, "counts": bs.counts,
                       "discarded": table.get("discarded", {}).get(food, {})}
    return {"format": FORMAT_NAME, "format_version": FORMAT_VERSION, "definition": DEFINITION,
            "provenance": provenance, "foods": foods}


@dataclass(frozen=True)
class BestSetTable:
    """A loaded best-set table, with its file path and sha256 (recorded in config.json)."""

    sets: dict[str, BestSet]
    path: str
    sha256: str
    provenance: dict[str, Any]

    def for_food(self, food: str) -> BestSet:
        if food not in self.sets:
            raise InvalidChoice(f"food in best-set table {self.path}", food, sorted(self.sets))
        return self.sets[food]

    def require(self, foods: tuple[str, ...] | list[str]) -> None:
        """Raises ExperimentInputError naming the foods the table lacks."""
        missing = [f for f in foods if f not in self.sets]
        if missing:
            raise ExperimentInputError(
                f"best-set table {self.path} has no {', '.join(missing)}; it has "
                f"{', '.join(sorted(self.sets))} (recompute with biteband best-sets --foods ...)")


def load_best_sets(path: str | Path) -> BestSetTable:
    """Read a best-set table; the sets are recomputed from its rates (the file cannot disagree).

    Raises:
        ExperimentInputError: a missing, unreadable or malformed file.
    """
    source = Path(path)
    if not source.is_file():
        raise ExperimentInputError(f"best-set table {source} does not exist (make it with biteband best-sets)")
    raw = source.read_bytes()
    try:
        doc = json.loads(raw)
        if doc.get("format") != FORMAT_NAME or doc.get("format_version") != FORMAT_VERSION:
            raise ValueError(f"not a {FORMAT_NAME} v{FORMAT_VERSION} file")
        sets = {f: best_set_from_rates(f, entry["rates"], entry["counts"])
                for f, entry in doc["foods"].items()}
    except (ValueError, KeyError, TypeError, AttributeError) as exc:
        raise ExperimentInputError(f"best-set table {source} is malformed ({exc})") from None
    return BestSetTable(sets, str(source), hashlib.sha256(raw).hexdigest(), dict(doc.get("provenance", {})))

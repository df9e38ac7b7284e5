"""Two success tables side by side: which cells a change moved, and whether by more than chance.

The inputs are two ``biteband success-table --json`` documents, typically the same trials run
before and after a change to the physics. Cells are compared where both tables counted
attempts. A difference is judged by the two-sided Fisher exact p-value of the two cells'
success counts. That treats the attempts as independent. Tables run with the same seed have
paired trials, so the test is conservative there.

The error against the real robot (mean and summed absolute difference) is taken over the cells
that have real data and a rate in *both* tables, so the two figures cover the same cells.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from biteband_sim.errors import ConfigError
from biteband_sim.primitives.types import Outcome

TABLE_KEYS = ("rates", "outcomes", "real", "real_backgrounds")


@dataclass(frozen=True)
class CellChange:
    """One food x strategy cell in both tables."""

    food: str
    action: str
    base_successes: int
    base_counted: int
    new_successes: int
    new_counted: int
    real: float | None
    p_value: float

    @property
    def base_rate(self) -> float | None:
        return None if self.base_counted == 0 else self.base_successes / self.base_counted

    @property
    def new_rate(self) -> float | None:
        return None if self.new_counted == 0 else self.new_successes / self.new_counted

    @property
    def changed(self) -> bool:
        return self.base_rate != self.new_rate


@dataclass(frozen=True)
class Comparison:
    cells: tuple[CellChange, ...]
    base_best_agree: int
    new_best_agree: int
    paired: bool  # same seed and trial count: the cells hold the same attempts' seeds

    def _with_real(self) -> list[CellChange]:
        return [c for c in self.cells if c.real is not None and c.base_rate is not None
                and c.new_rate is not None]

    @property
    def real_cells(self) -> int:
        return len(self._with_real())

    def summed_error(self, which: str) -> float:
        """Summed |sim - real| over the cells with real data and a rate in both tables."""
        total = 0.0
        for c in self._with_real():
            r = c.base_rate if which == "base" else c.new_rate
            assert r is not None and c.real is not None
            total += abs(r - c.real)
        return total

    def mae(self, which: str) -> float | None:
        n = self.real_cells
        return None if n == 0 else self.summed_error(which) / n

    def to_json_dict(self) -> dict[str, object]:
        return {
            "paired": self.paired,
            "real_cells": self.real_cells,
            "mae": {"base": self.mae("base"), "new": self.mae("new")},
            "summed_error": {"base": self.summed_error("base"), "new": self.summed_error("new")},
            "best_agree_count": {"base": self.base_best_agree, "new": self.new_best_agree},
            "cells": [{"food": c.food, "action": c.action, "base_rate": c.base_rate,
                       "base_counted": c.base_counted, "new_rate": c.new_rate,
                       "new_counted": c.new_counted, "real": c.real, "p_value": c.p_value}
                      for c in self.cells],
        }


def fisher_exact_p(successes_1: int, n_1: int, successes_2: int, n_2: int) -> float:
    """Two-sided Fisher exact p-value for successes_1 / n_1 against successes_2 / n_2.

    The sum of the hypergeometric probabilities of every table with the observed margins that
    is no more likely than the observed one (with a relative tolerance of 1e-7, as is usual).
    """
    if not (0 <= successes_1 <= n_1 and 0 <= successes_2 <= n_2):
        raise ValueError("successes must lie in [0, n]")
    total = successes_1 + successes_2
    n = n_1 + n_2
    if n_1 == 0 or n_2 == 0 or total in (0, n):
        return 1.0

    def log_p(k: int) -> float:  # k successes in group 1
        return (math.lgamma(n_1 + 1) - math.lgamma(k + 1) - math.lgamma(n_1 - k + 1)
                + math.lgamma(n_2 + 1) - math.lgamma(total - k + 1)
                - math.lgamma(n_2 - total + k + 1) - math.lgamma(n + 1)
                + math.lgamma(total + 1) + math.lgamma(n - total + 1))

    lo, hi = max(0, total - n_2), min(total, n_1)
    observed = log_p(successes_1)
    cutoff = observed + math.log1p(1e-7)
    logs = [log_p(k) for k in range(lo, hi + 1)]
    p = sum(math.exp(x) for x in logs if x <= cutoff)
    return min(1.0, p)


def load_table(path: str | Path) -> dict[str, Any]:
    """Read a success-table JSON document.

    Raises:
        ConfigError: the file is missing, not JSON, or not a success-table document.
    """
    p = Path(path)
    try:
        doc = json.loads(p.read_text())
    except FileNotFoundError:
        raise ConfigError(f"{p}: no such file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ConfigError(f"{p}: not readable JSON ({e})") from None
    missing = [k for k in TABLE_KEYS if not isinstance(doc, dict) or k not in doc]
    if missing:
        raise ConfigError(f"{p}: not a 'biteband success-table --json' document (missing "
                          f"{', '.join(missing)})")
    return doc


def compare_tables(base: dict[str, Any], new: dict[str, Any]) -> Comparison:
    """Compare two success-table documents cell by cell.

    Raises:
        ConfigError: the tables were scored against different real rows, or share no cell.
    """
    if list(base["real_backgrounds"]) != list(new["real_backgrounds"]):
        raise ConfigError(f"the tables use different real rows ({base['real_backgrounds']} "
                          f"against {new['real_backgrounds']}); their errors do not compare")
    b_out, n_out, real = base["outcomes"], new["outcomes"], base["real"]
    cells = []
    for food, row in b_out.items():
        for action, b in row.items():
            n = n_out.get(food, {}).get(action)
            if n is None:
                continue
            b_counted = b[Outcome.SUCCESS] + b[Outcome.FAILURE]
            n_counted = n[Outcome.SUCCESS] + n[Outcome.FAILURE]
            cells.append(CellChange(
                food=food, action=action, base_successes=b[Outcome.SUCCESS], base_counted=b_counted,
                new_successes=n[Outcome.SUCCESS], new_counted=n_counted,
                real=real.get(food, {}).get(action),
                p_value=fisher_exact_p(b[Outcome.SUCCESS], b_counted, n[Outcome.SUCCESS], n_counted)))
    if not cells:
        raise ConfigError("the two tables share no food x strategy cell")
    b_cfg, n_cfg = base.get("config", {}), new.get("config", {})
    paired = all(b_cfg.get(k) is not None and b_cfg.get(k) == n_cfg.get(k)
                 for k in ("seed", "trials"))
    return Comparison(tuple(cells), int(base.get("best_agree_count", 0)),
                      int(new.get("best_agree_count", 0)), paired)


def format_comparison(cmp: Comparison, show_all: bool = False, alpha: float = 0.05) -> str:
    """Changed cells (or all of them) and the summary lines."""

    def rate(r: float | None, n: int) -> str:
        return f"{'  -- ' if r is None else f'{r:5.2f}'} ({n:>3})"

    lines = [f"{'food':<14}{'action':<7}{'base (n)':>12}{'new (n)':>12}{'real':>6}{'p':>8}"]
    for c in cmp.cells:
        if not (show_all or c.changed):
            continue
        real = "  -- " if c.real is None else f"{c.real:5.2f}"
        mark = " *" if c.p_value < alpha else ""
        lines.append(f"{c.food:<14}{c.action:<7}{rate(c.base_rate, c.base_counted):>12}"
                     f"{rate(c.new_rate, c.new_counted):>12} {real}{c.p_value:8.2g}{mark}")
    changed = [c for c in cmp.cells if c.changed]
    significant = [c for c in changed if c.p_value < alpha]
    mb, mn = cmp.mae("base"), cmp.mae("new")
    fmt = lambda x: "--" if x is None else f"{x:.3f}"  # noqa: E731
    lines.append(f"{len(changed)} of {len(cmp.cells)} cells changed, {len(significant)} with "
                 f"p < {alpha:g} (* above; Fisher exact, attempts as independent"
                 f"{', trials paired by seed' if cmp.paired else ''})")
    lines.append(f"over the {cmp.real_cells} cells with real data: MAE {fmt(mb)} -> {fmt(mn)}, "
                 f"summed |error| {cmp.summed_error('base'):.2f} -> "
                 f"{cmp.summed_error('new'):.2f}; best strategy agrees for "
                 f"{cmp.base_best_agree} -> {cmp.new_best_agree} foods")
    return "\n".join(lines)

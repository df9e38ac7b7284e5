"""Success tables of several backgrounds pooled, against the real trials of all backgrounds.

The food-physics issue lets the table be scored against the real robot's isolated rows or all
of its rows. Two thirds of the real rows were made against the plate's rim or on a lettuce bed,
so a bare-plate table scored against all rows compares different set-ups. Pooling compares
like with like: one success table per background, each scored against the real rows of its own
background (``biteband success-table --background B --json``), and for every food x strategy
cell the counted simulated attempts of each background that has real trials of the cell are
summed, as its real trials are. A background whose table has no counted attempt in a cell is
left out of that cell on both sides, as ``noise_floor.table_cells`` leaves out such a cell.

The pooled cells are ordinary ``RealCell``s: ``perfect_simulator_floor`` and ``format_floor``
score them as they score one table (``experiments/mae_floor.py`` given several tables).
"""

from __future__ import annotations

from typing import Any

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.backgrounds import BACKGROUNDS
from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.noise_floor import RealCell, cells_with_real_data


def table_background(doc: dict[str, Any]) -> str:
    """The background a success-table document was simulated on (documents written before the
    ``--background`` option have none: the bare plate)."""
    name = doc.get("config", {}).get("background", "isolated")
    if name not in BACKGROUNDS:
        raise ConfigError(f"unknown background {name!r} in a table; valid: "
                          f"{', '.join(BACKGROUNDS)}")
    return str(name)


def pool_tables(docs: list[dict[str, Any]]) -> list[RealCell]:
    """The cells of ``docs`` (one success table per background) pooled over the backgrounds.

    Raises:
        ConfigError: no table, two tables of one background, a table scored against other
            real rows than its own background's, or no cell with real data and a counted
            attempt in any of them.
    """
    if not docs:
        raise ConfigError("give at least one success table")
    pooled: dict[tuple[str, str], list[int]] = {}
    seen: list[str] = []
    for doc in docs:
        background = table_background(doc)
        if background in seen:
            raise ConfigError(f"two tables simulated on the {background!r} background; give one "
                              "per background")
        seen.append(background)
        real_rows = list(doc.get("real_backgrounds", ["isolated"]))
        if real_rows != [background]:
            raise ConfigError(f"the {background!r} table is scored against the real rows of "
                              f"{'+'.join(real_rows)}; pool tables scored against their own "
                              f"background's rows (the success table's default)")
        for c in cells_with_real_data(doc):
            acc = pooled.setdefault((c.food, c.action), [0, 0, 0, 0])
            acc[0] += c.real_successes
            acc[1] += c.real_trials
            acc[2] += c.sim_successes
            acc[3] += c.sim_counted
    if not pooled:
        raise ConfigError("the tables have no cell with real data and a counted attempt")
    order = sorted(pooled, key=lambda fa: (fa[0], ACTION_NAMES.index(fa[1])))
    return [RealCell(food, action, *pooled[(food, action)]) for food, action in order]


__all__ = ["pool_tables", "table_background"]

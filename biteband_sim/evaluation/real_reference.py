"""How well the real robot's own rows on other backgrounds predict its rows on one background.

The real trials were made on three set-ups (bare plate, against the plate's rim, on lettuce),
ten or five to a cell. A simulator of the bare plate is scored against the bare-plate rows,
but those rows carry both the set-up's own effects and their sampling noise. Two references
put a table's MAE in proportion (``experiments/mae_floor.py`` prints them for one table):

- ``other``: each cell's real rate on the other backgrounds (their trials pooled), as a
  prediction of the cell's rate on this one: what a simulator would score that got the real
  robot exactly right on the rim and the bed and knew nothing of what the bare plate changes;
- ``all``: the cell's rate over all backgrounds' rows (this one's included), as a prediction of
  this one's: a simulator with the real robot's average over set-ups.

Both are taken over the table's cells (``noise_floor.RealCell``) that the other backgrounds
have trials of.
"""

from __future__ import annotations

from dataclasses import dataclass

from biteband_sim.calibration.real_trials import BACKGROUNDS, load_real_rates
from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.noise_floor import RealCell


@dataclass(frozen=True)
class CrossBackground:
    """The two references for one background's cells."""

    background: str
    others: tuple[str, ...]
    cells: int  # the table's cells that the other backgrounds have real trials of
    other_mae: float  # the other backgrounds' pooled rate against this background's
    all_mae: float  # all backgrounds' pooled rate against this background's
    table_mae: float  # the table's own simulated rates against this background's, same cells

    def describe(self) -> str:
        return (f"the real robot's own rows as a prediction of its {self.background} rows, "
                f"over the {self.cells} cells with trials on {'+'.join(self.others)}: "
                f"{'+'.join(self.others)} alone MAE {self.other_mae:.3f}, all rows "
                f"{self.all_mae:.3f}; this table {self.table_mae:.3f} over the same cells")


def cross_background(cells: list[RealCell], background: str) -> CrossBackground:
    """Score the other backgrounds' (and all) real rates against ``cells``' real rates.

    Raises:
        ConfigError: an unknown background, or no cell with trials on another background.
    """
    if background not in BACKGROUNDS:
        raise ConfigError(f"unknown background {background!r}; valid: {', '.join(BACKGROUNDS)}")
    others = tuple(b for b in BACKGROUNDS if b != background)
    other = load_real_rates(others)
    other_err, all_err, table_err = [], [], []
    for c in cells:
        n = other.trials.get(c.food, {}).get(c.action, 0)
        if n == 0:
            continue
        k = other.successes[c.food][c.action]
        other_err.append(abs(k / n - c.real_rate))
        pooled = (k + c.real_successes) / (n + c.real_trials)
        all_err.append(abs(pooled - c.real_rate))
        table_err.append(abs(c.sim_rate - c.real_rate))
    if not other_err:
        raise ConfigError(f"no cell of the table has real trials on {'+'.join(others)}")
    n_cells = len(other_err)
    return CrossBackground(background, others, n_cells, sum(other_err) / n_cells,
                           sum(all_err) / n_cells, sum(table_err) / n_cells)


__all__ = ["CrossBackground", "cross_background"]

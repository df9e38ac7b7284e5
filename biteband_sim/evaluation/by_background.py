"""A logged data set's success rates against the real robot's, background by background.

The success table compares fresh items on a bare plate only. The logged data set
(``biteband collect``) holds attempts on all three of the real data set's backgrounds
(isolated, wall, lettuce), about 25 per food, background and strategy, so it can be scored
against the real rows of each background. Per background this gives the MAE over the cells
with real data and counted attempts, the MAE a perfect simulator would score on the same cells
(``noise_floor``), and the cells that differ from the real counts at p < alpha.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from biteband_sim.backgrounds import BACKGROUNDS
from biteband_sim.calibration import load_real_rates
from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.noise_floor import Floor, RealCell, perfect_simulator_floor
from biteband_sim.primitives.types import Outcome


@dataclass(frozen=True)
class BackgroundScore:
    background: str
    floor: Floor

    @property
    def cells(self) -> tuple[RealCell, ...]:
        return self.floor.cells

    def off(self, alpha: float) -> list[RealCell]:
        return sorted((c for c in self.cells if c.p_value < alpha), key=lambda c: c.p_value)


def background_cells(table: Any, background: str) -> list[RealCell]:
    """The (food, strategy) cells of ``background`` with real trials and counted attempts.

    ``table`` is a data set's row table (``AttemptDataset.table``): columns food, background,
    action, outcome, discarded.
    """
    real = load_real_rates((background,))
    rows = table[(table["background"] == background) & ~table["discarded"].astype(bool)]
    counted = rows.groupby(["food", "action"]).size()
    successes = rows[rows["outcome"] == Outcome.SUCCESS.value].groupby(["food", "action"]).size()
    cells = []
    for (food, action), n_sim in counted.items():
        n_real = real.trials.get(food, {}).get(action, 0)
        if n_real == 0:
            continue
        cells.append(RealCell(food, action, real.successes[food][action], n_real,
                              int(successes.get((food, action), 0)), int(n_sim)))
    return cells


def score_backgrounds(table: Any, draws: int = 20000, seed: int = 0) -> list[BackgroundScore]:
    """Each background of the data set that has cells with real data, in ``BACKGROUNDS`` order.

    Raises:
        ConfigError: no background has such a cell.
    """
    scores = []
    for background in BACKGROUNDS:
        cells = background_cells(table, background)
        if cells:
            scores.append(BackgroundScore(background,
                                          perfect_simulator_floor(cells, draws, seed)))
    if not scores:
        raise ConfigError("the data set has no attempt in a cell with real trials")
    return scores


def format_scores(scores: list[BackgroundScore], alpha: float = 0.05,
                  list_cells: bool = True) -> str:
    """One line per background, then (``list_cells``) the cells that differ at p < alpha."""
    lines = [f"{'background':<11}{'cells':>6}{'MAE':>7}  {'perfect simulator (90 %)':<26}"
             f"{'off at p < ' + format(alpha, 'g'):>14}"]
    for s in scores:
        f = s.floor
        lines.append(f"{s.background:<11}{len(s.cells):>6}{f.observed_mae:7.3f}  "
                     f"{f.mean:.3f} ({f.quantile(0.05):.3f}-{f.quantile(0.95):.3f})"
                     f"{'':<5}{len(s.off(alpha)):>14}")
    if list_cells:
        for s in scores:
            off = s.off(alpha)
            if not off:
                continue
            lines.append(f"{s.background}: sim (n) / real (n), p")
            for c in off:
                lines.append(f"  {c.food:<13}{c.action:<7}{c.sim_rate:5.2f} ({c.sim_counted:>2}) / "
                             f"{c.real_rate:4.2f} ({c.real_trials:>2})  {c.p_value:.2g}")
    return "\n".join(lines)


def scores_json(scores: list[BackgroundScore], alpha: float = 0.05) -> dict[str, object]:
    return {s.background: s.floor.to_json_dict(alpha) for s in scores}

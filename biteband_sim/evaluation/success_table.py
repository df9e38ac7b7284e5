"""The success-rate table: N fresh attempts per food x strategy, beside the real robot's rates.

The items lie on one background (the bare plate unless told otherwise) and, by default, the
real rates are those of the real trials on the same background.

Rates are successes / (successes + failures); discarded attempts (fewer than 2 tines touched)
do not count, as in the paper. For every cell with real data the table shows the real rate,
and summarises the mean absolute difference over those cells and, per food, whether the
simulated best strategy agrees with the real one *within the real data's noise*: the real rate
of the simulator's best strategy lies inside the 95 % Wilson interval of the real best
strategy's rate.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from biteband_sim.actions import ACTION_NAMES, ACTIONS
from biteband_sim.backgrounds import BACKGROUNDS, check_background
from biteband_sim.calibration import RealRates, load_real_rates
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.evaluation.partial_results import PartialResults, map_resumable
from biteband_sim.evaluation.proportions import wilson_interval
from biteband_sim.evaluation.trials import TrialSpec, run_trial
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.physics_params import DEFAULT_PHYSICS, PhysicsParams
from biteband_sim.seed import check_seed
from biteband_sim.worker_pool import LOCAL, Backend

OUTCOMES: tuple[Outcome, ...] = tuple(Outcome)  # success, failure, discarded: the JSON's key order


@dataclass(frozen=True)
class TableConfig:
    foods: tuple[str, ...]
    actions: tuple[str, ...] = ACTION_NAMES
    trials: int = 30
    seed: int = 0
    workers: int = 1
    real_backgrounds: tuple[str, ...] = ("isolated",)
    background: str = "isolated"
    physics: PhysicsParams = DEFAULT_PHYSICS  # the global physics parameters (calibration)

    def __post_init__(self) -> None:
        check_background(self.background)
        check_seed(self.seed)
        for food in self.foods:
            if food not in FOOD_NAMES:
                raise InvalidChoice("food", food, FOOD_NAMES)
        for action in self.actions:
            if action not in ACTION_NAMES:
                raise InvalidChoice("action", action, ACTION_NAMES)
        if not self.real_backgrounds:
            raise ConfigError("real_backgrounds must name at least one of "
                              f"{', '.join(BACKGROUNDS)}")
        for b in self.real_backgrounds:
            if b not in BACKGROUNDS:
                raise InvalidChoice("real background", b, BACKGROUNDS)
        if self.trials < 1:
            raise ConfigError(f"trials must be >= 1, got {self.trials}")
        if self.workers < 1:
            raise ConfigError(f"workers must be >= 1, got {self.workers}")
        if not self.foods or not self.actions:
            raise ConfigError("foods and actions must not be empty")


@dataclass
class SuccessTable:
    config: TableConfig
    counts: dict[str, dict[str, dict[Outcome, int]]]  # food -> action -> outcome -> attempts
    reasons: dict[str, dict[str, dict[str, int]]]
    real: dict[str, dict[str, float]] = field(default_factory=dict)
    real_trials: dict[str, dict[str, int]] = field(default_factory=dict)

    def rate(self, food: str, action: str) -> float | None:
        c = self.counts[food][action]
        n = c[Outcome.SUCCESS] + c[Outcome.FAILURE]
        return None if n == 0 else c[Outcome.SUCCESS] / n

    @property
    def rates(self) -> dict[str, dict[str, float | None]]:
        return {f: {a: self.rate(f, a) for a in self.config.actions} for f in self.config.foods}

    @property
    def mae(self) -> float | None:
        diffs = [abs(self.rate(f, a) - r) for f, row in self.real.items() for a, r in row.items()
                 if f in self.counts and a in self.counts[f] and self.rate(f, a) is not None]
        return float(np.mean(diffs)) if diffs else None

    def best_agrees(self, food: str) -> bool | None:
        """Does the simulated best strategy agree with the real best, within the real noise?"""
        real = self.real.get(food)
        if not real:
            return None
        sim = {a: self.rate(food, a) for a in real if self.rate(food, a) is not None}
        if not sim:
            return None
        sim_best = max(sim, key=lambda a: (sim[a], -ACTION_NAMES.index(a)))
        real_best = max(real, key=lambda a: (real[a], -ACTION_NAMES.index(a)))
        low, _ = wilson_interval(real[real_best], self.real_trials[food][real_best])
        return real[sim_best] >= low

    def to_json_dict(self) -> dict[str, object]:
        agree = {f: self.best_agrees(f) for f in self.config.foods if f in self.real}
        return {
            "config": asdict(self.config),
            "rates": self.rates,
            "counts": {f: {a: c[Outcome.SUCCESS] + c[Outcome.FAILURE] for a, c in row.items()}
                       for f, row in self.counts.items()},
            "outcomes": {f: {a: {o.value: n for o, n in c.items()} for a, c in row.items()}
                         for f, row in self.counts.items()},
            "discarded": {f: {a: c[Outcome.DISCARDED] for a, c in row.items()}
                          for f, row in self.counts.items()},
            "reasons": self.reasons,
            "real": self.real,
            "real_trials": self.real_trials,
            "real_backgrounds": list(self.config.real_backgrounds),
            "mae": self.mae,
            "best_agrees": agree,
            "best_agree_count": sum(1 for v in agree.values() if v),
        }


def _outcome_and_reason(spec: TrialSpec) -> tuple[Outcome, str]:
    record = run_trial(spec)
    return Outcome(record.outcome), record.reason


def trial_key(spec: TrialSpec) -> str:
    """A trial's identity in a partial-results file: ``food:action:background:trial``."""
    return f"{spec.food}:{ACTION_NAMES[spec.action_id]}:{spec.background}:{spec.trial}"


def partial_config(config: TableConfig) -> dict[str, object]:
    """What determines the table's trials (the worker count does not; the physics parameters
    only where they are not the defaults, so partial files written before they existed
    resume)."""
    return {k: v for k, v in asdict(config).items()
            if k != "workers" and not (k == "physics" and config.physics.is_default)}


def _decode(value: list[str]) -> tuple[Outcome, str]:
    return Outcome(value[0]), value[1]


def run_success_table(config: TableConfig, progress: bool = True,
                      real: RealRates | None = None, backend: Backend = LOCAL,
                      partial: PartialResults | None = None) -> SuccessTable:
    """Run every trial (in parallel when ``config.workers`` > 1, or on ``backend``) and
    tabulate. With ``partial`` (opened), the trials it holds are reused and each fresh one is
    appended to it as it finishes."""
    ids = {a.name: a.action_id for a in ACTIONS}
    specs = [TrialSpec(f, ids[a], t, config.seed, config.background, config.physics)
             for f in config.foods for a in config.actions for t in range(config.trials)]
    results = map_resumable(_outcome_and_reason, specs, [trial_key(s) for s in specs], partial,
                            lambda r: [r[0].value, r[1]], _decode, config.workers,
                            "success-table", progress, backend)
    counts = {f: {a: {o: 0 for o in OUTCOMES} for a in config.actions} for f in config.foods}
    reasons: dict[str, dict[str, dict[str, int]]] = {
        f: {a: {} for a in config.actions} for f in config.foods}
    for spec, (outcome, reason) in zip(specs, results):
        a = ACTION_NAMES[spec.action_id]
        counts[spec.food][a][outcome] += 1
        key = reason.split(":")[0]
        reasons[spec.food][a][key] = reasons[spec.food][a].get(key, 0) + 1
    real = real or load_real_rates(config.real_backgrounds)
    real_rates = {f: {a: real.rate(f, a) for a in config.actions if real.rate(f, a) is not None}
                  for f in config.foods if f in real.trials}
    real_trials = {f: {a: real.trials[f][a] for a in real_rates[f]} for f in real_rates}
    return SuccessTable(config, counts, reasons, real_rates, real_trials)


def format_table(table: SuccessTable) -> str:
    """A human-readable table: sim rate (n, discarded) and real rate per cell."""
    acts = table.config.actions
    lines = ["food          " + "".join(f"{a:>17}" for a in acts) + "   best agrees"]
    for f in table.config.foods:
        cells = []
        for a in acts:
            c = table.counts[f][a]
            r = table.rate(f, a)
            real = table.real.get(f, {}).get(a)
            sim = "  -  " if r is None else f"{r:.2f}"
            real_s = "" if real is None else f"|{real:.2f}"
            cells.append(f"{sim}({c[Outcome.SUCCESS] + c[Outcome.FAILURE]},{c[Outcome.DISCARDED]})"
                         f"{real_s:>6}"
                         .rjust(17))
        agree = table.best_agrees(f)
        lines.append(f"{f:14s}" + "".join(cells) + f"   {'' if agree is None else agree}")
    mae = table.mae
    lines.append(f"sim rate on {table.config.background} (counted, discarded)|real rate "
                 f"({'+'.join(table.config.real_backgrounds)} rows); MAE over cells with real "
                 f"data: {'-' if mae is None else f'{mae:.3f}'}")
    return "\n".join(lines)

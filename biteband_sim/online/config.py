"""The experiment configuration: everything a run depends on, validated at construction."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.online import defaults
from biteband_sim.online.learners import LearnerParams, check_learners
from biteband_sim.online.schedule import block_schedule, cycle_schedule
from biteband_sim.seed import check_seed

EXPERIMENTS: tuple[str, ...] = ("exp1", "exp2")


def file_sha256(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for chunk in iter(lambda: handle.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


@dataclass(frozen=True)
class ExperimentConfig:
    """One experiment (every trial of every learner).

    Attributes:
        experiment: "exp1" or "exp2".
        food: Experiment 2's unseen food ("banana" or "carrot"); None for Experiment 1.
        blocks: the schedule as (food, counted attempts) blocks.
        learners: learner names (canonical order).
        seeds: trials per learner (seed indices 0..seeds-1).
        seed: the experiment seed every generator flows from (see ``seeding``).
        checkpoint: featurizer checkpoint path.
        logged: logged data set for pretraining (Experiment 2); None: theta_0 = 0.
        pretrain_foods: foods whose logged rows pretrain theta (empty: no pretraining).
        pretrain_rows: deterministic subsample size of those rows (None: all of them).
        best_sets: best-set table path.
        params: learner hyper-parameters.
        max_tries_factor: tries allowed per counted attempt (discards included).
        stuck_discards: consecutive discards before an item is re-placed.
        background: the plate's surroundings (the paper: isolated items).
    """

    experiment: str
    blocks: tuple[tuple[str, int], ...]
    learners: tuple[str, ...] = defaults.LEARNERS
    seeds: int = defaults.DEFAULT_SEEDS
    seed: int = 0
    checkpoint: str = defaults.EXP1_CHECKPOINT
    food: str | None = None
    logged: str | None = None
    pretrain_foods: tuple[str, ...] = ()
    pretrain_rows: int | None = None
    best_sets: str = str(defaults.BEST_SETS_PATH)
    params: LearnerParams = field(default_factory=LearnerParams)
    max_tries_factor: int = defaults.MAX_TRIES_FACTOR
    stuck_discards: int = defaults.STUCK_DISCARDS
    background: str = "isolated"

    def __post_init__(self) -> None:
        if self.experiment not in EXPERIMENTS:
            raise InvalidChoice("experiment", self.experiment, EXPERIMENTS)
        object.__setattr__(self, "learners", check_learners(self.learners))
        object.__setattr__(self, "blocks", tuple((str(f), int(n)) for f, n in self.blocks))
        block_schedule(self.blocks)  # validates foods and counts
        if self.seeds < 1:
            raise ConfigError(f"seeds must be >= 1, got {self.seeds}")
        check_seed(self.seed)
        if self.max_tries_factor < 1 or self.stuck_discards < 1:
            raise ConfigError("max_tries_factor and stuck_discards must be >= 1")
        if self.pretrain_foods and self.logged is None:
            raise ConfigError("pretrain_foods need a logged data set")
        if self.pretrain_rows is not None and self.pretrain_rows < 1:
            raise ConfigError(f"pretrain_rows must be >= 1, got {self.pretrain_rows}")

    @property
    def schedule(self) -> tuple[str, ...]:
        return block_schedule(self.blocks)

    @property
    def foods(self) -> tuple[str, ...]:
        """Foods of the schedule, in order of first appearance."""
        return tuple(dict.fromkeys(self.schedule))

    @property
    def max_tries(self) -> int:
        return self.max_tries_factor * len(self.schedule)

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["blocks"] = [list(b) for b in self.blocks]
        out["params"] = self.params.to_dict()
        return out

    @classmethod
    def from_dict(cls, raw: dict[str, Any]) -> ExperimentConfig:
        raw = dict(raw)
        params = dict(raw.pop("params"))
        params.pop("source", None)
        return cls(**{**raw, "blocks": tuple(tuple(b) for b in raw["blocks"]),
                      "learners": tuple(raw["learners"]),
                      "pretrain_foods": tuple(raw["pretrain_foods"]),
                      "params": LearnerParams(**params)})


def exp1_config(cycles: int = defaults.EXP1_CYCLES, **kw: Any) -> ExperimentConfig:
    """Experiment 1: cycle apple, banana, grape ``cycles`` times; theta_0 = 0."""
    foods = cycle_schedule(defaults.EXP1_FOODS, cycles)
    kw.setdefault("checkpoint", defaults.EXP1_CHECKPOINT)
    return ExperimentConfig("exp1", tuple((f, 1) for f in foods), **kw)


def exp2_config(food: str, **kw: Any) -> ExperimentConfig:
    """Experiment 2 for ``food`` ("banana" or "carrot"): pretrained theta, block schedule."""
    if food not in defaults.EXP2_FOODS:
        raise InvalidChoice("Experiment 2 food", food, defaults.EXP2_FOODS)
    excluded = defaults.EXP2_EXCLUDED[food]
    kw.setdefault("checkpoint", defaults.EXP2_CHECKPOINTS[food])
    kw.setdefault("logged", defaults.EXP2_LOGGED[food])
    kw.setdefault("pretrain_foods", tuple(f for f in defaults.PAPER_16 if f not in excluded))
    kw.setdefault("pretrain_rows", defaults.EXP2_PRETRAIN_ROWS[food])
    blocks = kw.pop("blocks", defaults.EXP2_SCHEDULES[food])
    return ExperimentConfig("exp2", tuple(blocks), food=food, **kw)


def canonical_key(payload: dict[str, Any]) -> str:
    """sha256 of a canonical JSON form (the run folder's experiment identity)."""
    return hashlib.sha256(json.dumps(payload, sort_keys=True, separators=(",", ":")).encode()).hexdigest()

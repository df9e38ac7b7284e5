"""The experiment configuration: everything a run depends on, validated at construction."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.online import defaults
from biteband_sim.online.learner_names import linucb_sweep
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
        warm_start: how theta is pretrained on those rows (``defaults.WARM_STARTS``):
            ``"bandit"``, each learner run in the doubly robust environment with its own
            choices (``bandit.warm_start_bandit``), or ``"full"``, every action fitted on every
            row's DR loss vector (``bandit.warm_start``). None without pretraining; with
            pretraining, None means ``"bandit"``.
        pretrain_rounds: rounds of the bandit warm start (None: one pass over the rows).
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
    warm_start: str | None = None
    pretrain_rounds: int | None = None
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
        self._check_warm_start()

    def _check_warm_start(self) -> None:
        if not self.pretrain_foods:
            if self.warm_start is not None or self.pretrain_rounds is not None:
                raise ConfigError("a warm start or pretraining rounds need pretrain_foods")
            return
        if self.warm_start is None:
            object.__setattr__(self, "warm_start", defaults.EXP2_WARM_START)
        if self.warm_start not in defaults.WARM_STARTS:
            raise InvalidChoice("warm start", self.warm_start, defaults.WARM_STARTS)
        if self.pretrain_rounds is not None:
            if self.warm_start != "bandit":
                raise ConfigError(f"pretraining rounds apply to the bandit warm start only, "
                                  f"not --warm-start {self.warm_start}")
            if isinstance(self.pretrain_rounds, bool) or not isinstance(self.pretrain_rounds, int) \
                    or self.pretrain_rounds < 1:
                raise ConfigError(f"pretraining rounds must be an integer >= 1, got {self.pretrain_rounds!r}")

    @property
    def warm_start_label(self) -> str:
        """The warm start in words, for every output: "bandit-feedback warm start, one pass"."""
        if self.warm_start is None:
            return "no warm start (theta_0 = 0)"
        if self.warm_start == "full":
            return "full-feedback warm start (DR vectors, every action on every row)"
        rounds = "one pass" if self.pretrain_rounds is None else f"{self.pretrain_rounds} rounds"
        return f"bandit-feedback warm start ({rounds} in the DR environment)"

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
        if raw.get("pretrain_foods") and "warm_start" not in raw:
            raw["warm_start"] = "full"  # written before the bandit warm start: it was the full one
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


def exp2_config(food: str, linucb_alphas: tuple[float, ...] = defaults.EXP2_LINUCB_ALPHAS,
                **kw: Any) -> ExperimentConfig:
    """Experiment 2 for ``food`` ("banana" or "carrot"): pretrained theta, block schedule.

    ``linucb_alphas`` adds LinUCB's alpha sweep to the learners (``learner_names.linucb_sweep``:
    the alpha of ``params.alpha`` is the ``linucb`` learner itself, the others are
    ``linucb_a<alpha>``); ``()`` adds none. The warm start defaults to ``"bandit"``.
    """
    if food not in defaults.EXP2_FOODS:
        raise InvalidChoice("Experiment 2 food", food, defaults.EXP2_FOODS)
    if linucb_alphas:
        if any(not a >= 0 for a in linucb_alphas):
            raise ConfigError(f"LinUCB alphas must be >= 0, got {', '.join(f'{a:g}' for a in linucb_alphas)}")
        alpha = kw.get("params", LearnerParams()).alpha
        kw["learners"] = (*kw.get("learners", defaults.LEARNERS), *linucb_sweep(linucb_alphas, alpha))
    excluded = defaults.EXP2_EXCLUDED[food]
    kw.setdefault("checkpoint", defaults.EXP2_CHECKPOINTS[food])
    kw.setdefault("logged", defaults.EXP2_LOGGED[food])
    kw.setdefault("pretrain_foods", tuple(f for f in defaults.PAPER_16 if f not in excluded))
    kw.setdefault("pretrain_rows", defaults.EXP2_PRETRAIN_ROWS[food])
    kw.setdefault("warm_start", defaults.EXP2_WARM_START)
    blocks = kw.pop("blocks", defaults.EXP2_SCHEDULES[food])
    return ExperimentConfig("exp2", tuple(blocks), food=food, **kw)


def canonical_key(payload: dict[str, Any]) -> str:
    """sha256 of a canonical JSON form (the run folder's experiment identity)."""
    return hashlib.sha256(json.dumps(payload, sort_keys=True, separators=(",", ":")).encode()).hexdigest()

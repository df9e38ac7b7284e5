"""Train the SPANet-like featurizer on the doubly robust targets of a logged data set.

``train_featurizer(dataset, config)`` does, in this order and all from ``config.seed``:

1. keep the attempts with an outcome (discarded ones carry none), drop the excluded foods;
2. split the contexts (one table row each) into training and validation, stratified by
   food (every food keeps ``ceil(val_fraction * n)`` of its contexts, at least one, for
   validation); ``max_train`` then subsamples the training contexts;
3. build the targets: DR success estimates (``targets.dr_success_targets``), leave-one-out
   herding on the training split, the training split's herding for validation rows;
4. fit with AdamW and a cosine learning-rate schedule on the masked MSE, ``torch.manual_seed``
   for the initial weights and a seeded ``torch.Generator`` for the batch order (same seed and
   thread count: the same weights, bit for bit);
5. evaluate per food: the DR success estimate of the network's greedy action on the held-out
   contexts, against uniform-random and the best fixed action; the same on the excluded foods'
   attempts (which it never saw), and the true success when the data set has ``full_loss``.

Training uses ``config.num_threads`` torch threads (default 2, this machine's cores) and puts
the previous setting back afterwards.
"""

from __future__ import annotations

import math
import platform
import time
from dataclasses import asdict, dataclass, field
from typing import Any, Protocol

import numpy as np
import pandas as pd
import torch

import biteband_sim
from biteband_sim.actions import ACTION_NAMES, N_ACTIONS
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.features.checkpoint import CheckpointMeta
from biteband_sim.features.defaults import (DEFAULT_BATCH_SIZE, DEFAULT_DIM, DEFAULT_EPOCHS,
                                           DEFAULT_LEARNING_RATE, DEFAULT_NUM_THREADS,
                                           DEFAULT_VAL_FRACTION, DEFAULT_WEIGHT_DECAY)
from biteband_sim.features.errors import TrainingDataError
from biteband_sim.features.inputs import depth_mm_to_m, to_tensor
from biteband_sim.features.model import ModelConfig, SpanetLike, count_parameters
from biteband_sim.features.targets import dr_success_targets, masked_mse, placeholder_log, usable_rows
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.seed import check_seed

_EVAL_BATCH = 256


class CropSource(Protocol):
    """What training reads of ``biteband_sim.dataset.AttemptDataset``."""

    table: pd.DataFrame

    def crops(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


@dataclass(frozen=True)
class TrainConfig:
    """Everything a training run depends on besides the data.

    Attributes:
        dim: feature dimension d (penultimate width).
        epochs / batch_size / learning_rate / weight_decay: the optimiser's schedule.
        seed: seed of the split, the subsample, the initial weights and the batch order.
        val_fraction: share of each food's contexts held out, in (0, 1).
        max_train: cap on the training contexts (None: all), for data-size studies.
        exclude: foods left out of training (each a ``FOOD_NAMES`` entry).
        num_threads: torch threads while training.
        widths: the backbone's channel widths (``ModelConfig.widths``).
        dropout: dropout on phi while training.
    """

    dim: int = DEFAULT_DIM
    epochs: int = DEFAULT_EPOCHS
    batch_size: int = DEFAULT_BATCH_SIZE
    learning_rate: float = DEFAULT_LEARNING_RATE
    weight_decay: float = DEFAULT_WEIGHT_DECAY
    seed: int = 0
    val_fraction: float = DEFAULT_VAL_FRACTION
    max_train: int | None = None
    exclude: tuple[str, ...] = ()
    num_threads: int = DEFAULT_NUM_THREADS
    widths: tuple[int, ...] = field(default=ModelConfig().widths)
    dropout: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "exclude", tuple(dict.fromkeys(self.exclude)))
        object.__setattr__(self, "widths", tuple(self.widths))
        for food in self.exclude:
            if food not in FOOD_NAMES:
                raise InvalidChoice("food in --exclude", food, FOOD_NAMES)
        check_seed(self.seed)
        if self.epochs < 1:
            raise ConfigError(f"epochs must be >= 1, got {self.epochs}")
        if self.batch_size < 2:
            raise ConfigError(f"batch_size must be >= 2 (batch norm), got {self.batch_size}")
        if not (self.learning_rate > 0.0) or self.weight_decay < 0.0:
            raise ConfigError("learning_rate must be > 0 and weight_decay >= 0")
        if not (0.0 < self.val_fraction < 1.0):
            raise ConfigError(f"val_fraction must be in (0, 1), got {self.val_fraction}")
        if self.max_train is not None and self.max_train < 2:
            raise ConfigError(f"max_train must be >= 2, got {self.max_train}")
        if self.num_threads < 1:
            raise ConfigError(f"num_threads must be >= 1, got {self.num_threads}")
        self.model_config()  # validates dim, widths, dropout

    def model_config(self) -> ModelConfig:
        return ModelConfig(dim=self.dim, widths=self.widths, dropout=self.dropout)

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["exclude"] = list(self.exclude)
        out["widths"] = list(self.widths)
        return out


@dataclass
class TrainResult:
    """The trained network (eval mode), its checkpoint metadata and the model-card report."""

    model: SpanetLike
    meta: CheckpointMeta
    report: dict[str, Any]


@dataclass(frozen=True)
class _Split:
    train: np.ndarray  # table positions
    val: np.ndarray
    excluded: np.ndarray


def split_contexts(table: pd.DataFrame, config: TrainConfig) -> tuple[_Split, tuple[str, ...], tuple[str, ...]]:
    """Table positions of the training, validation and excluded-food evaluation rows, plus the
    included and the present excluded foods (``FOOD_NAMES`` order).

    Raises:
        TrainingDataError: no usable attempt, nothing left after ``exclude``, or a food with
            too few contexts to hold one out.
    """
    keep = usable_rows(table)
    if not keep.any():
        raise TrainingDataError("the data set has no usable (non-discarded) attempts")
    foods = table["food"].astype(str).to_numpy()
    present = tuple(f for f in FOOD_NAMES if f in set(foods[keep]))
    included = tuple(f for f in present if f not in config.exclude)
    excluded_present = tuple(f for f in present if f in config.exclude)
    if not included:
        raise TrainingDataError(
            f"--exclude {','.join(config.exclude)} leaves no food to train on; "
            f"the data set has: {', '.join(present)}"
        )
    rng = np.random.default_rng(np.random.SeedSequence(config.seed, spawn_key=(1,)))
    train_parts, val_parts = [], []
    for food in included:
        rows = np.flatnonzero(keep & (foods == food))
        if rows.size < 2:
            raise TrainingDataError(f"food {food} has {rows.size} usable attempt(s); need >= 2 to validate")
        rows = rng.permutation(rows)
        n_val = min(rows.size - 1, max(1, math.ceil(config.val_fraction * rows.size)))
        val_parts.append(rows[:n_val])
        train_parts.append(rows[n_val:])
    train = np.sort(np.concatenate(train_parts))
    if config.max_train is not None and train.size > config.max_train:
        train = np.sort(rng.choice(train, size=config.max_train, replace=False))
    val = np.sort(np.concatenate(val_parts))
    excluded = np.flatnonzero(keep & np.isin(foods, excluded_present))
    return _Split(train, val, excluded), included, excluded_present


def _full_loss(table: pd.DataFrame, rows: np.ndarray) -> np.ndarray | None:
    """(len(rows), 6) counterfactual losses (NaN where discarded), or None without them."""
    if "full_loss" not in table.columns:
        return None
    return np.stack(table["full_loss"].to_numpy()[rows]).astype(np.float64).reshape(len(rows), N_ACTIONS)


def _predict(model: SpanetLike, rgb: np.ndarray, depth_mm: np.ndarray) -> np.ndarray:
    model.eval()
    out = np.empty((rgb.shape[0], model.config.n_actions), np.float32)
    with torch.inference_mode():
        for s in range(0, rgb.shape[0], _EVAL_BATCH):
            x = to_tensor(rgb[s:s + _EVAL_BATCH], depth_mm_to_m(depth_mm[s:s + _EVAL_BATCH]))
            out[s:s + _EVAL_BATCH] = model(x.contiguous(memory_format=torch.channels_last)).numpy()
    return out


def greedy_report(food: np.ndarray, pred: np.ndarray, dr_success: np.ndarray,
                  full_loss: np.ndarray | None) -> dict[str, dict[str, Any]]:
    """Per food: the DR estimate of the success of the network's greedy action, of a uniform
    random action and of the best fixed action; plus the true success of the greedy action
    when the counterfactual losses are known (rows with a discarded counterfactual skipped)."""
    choice = np.argmax(pred, axis=1)
    rows = np.arange(len(food))
    out: dict[str, dict[str, Any]] = {}
    for name in dict.fromkeys(food.tolist()):
        m = food == name
        mean_dr = dr_success[m].mean(axis=0)  # (6,)
        best = int(np.argmax(mean_dr))
        entry: dict[str, Any] = {
            "n": int(m.sum()),
            "greedy_success_dr": float(dr_success[rows[m], choice[m]].mean()),
            "random_success_dr": float(mean_dr.mean()),
            "best_action_dr": ACTION_NAMES[best],
            "best_success_dr": float(mean_dr[best]),
            "greedy_action_counts": {ACTION_NAMES[a]: int((choice[m] == a).sum()) for a in range(N_ACTIONS)
                                     if (choice[m] == a).any()},
        }
        if full_loss is not None:
            fm = m & np.isfinite(full_loss).all(axis=1)
            if fm.any():
                entry["greedy_success_true"] = float(1.0 - full_loss[rows[fm], choice[fm]].mean())
                entry["random_success_true"] = float(1.0 - full_loss[fm].mean())
                entry["best_success_true"] = float(1.0 - full_loss[fm].mean(axis=0).min())
                entry["n_true"] = int(fm.sum())
        out[str(name)] = entry
    return out


def _mean_over_foods(report: dict[str, dict[str, Any]], key: str) -> float | None:
    vals = [v[key] for v in report.values() if key in v]
    return float(np.mean(vals)) if vals else None


def train_featurizer(dataset: CropSource, config: TrainConfig, *, data_path: str = "memory",
                     progress: bool = True) -> TrainResult:
    """Train a featurizer (see the module docstring for the steps).

    Raises:
        TrainingDataError: see ``split_contexts``.
        DatasetError: an action never logged in the training split (nothing to impute), or
            crops that cannot be read.
    """
    t_start = time.perf_counter()
    table = dataset.table
    split, included, excluded_present = split_contexts(table, config)
    foods = table["food"].astype(str).to_numpy()
    train_log = placeholder_log(table.iloc[split.train], included)
    val_log = placeholder_log(table.iloc[split.val], included)
    train_t = torch.from_numpy(dr_success_targets(train_log).astype(np.float32))
    val_t = dr_success_targets(val_log, reference=train_log)

    rgb, depth_mm = dataset.crops(split.train)
    val_rgb, val_depth = dataset.crops(split.val)
    t_loaded = time.perf_counter()

    previous_threads = torch.get_num_threads()
    torch.set_num_threads(config.num_threads)
    try:
        torch.manual_seed(config.seed)
        model = SpanetLike(config.model_config()).to(memory_format=torch.channels_last)
        history, initial_val_loss, val_pred = _fit(
            model, config, int(split.train.size), (rgb, depth_mm, train_t),
            (val_rgb, val_depth, val_t), progress)
        model.eval()
        val_report = greedy_report(foods[split.val], val_pred, val_t, _full_loss(table, split.val))
        excluded_report: dict[str, dict[str, Any]] = {}
        if split.excluded.size:
            excluded_report = _excluded_report(model, dataset, split, excluded_present, train_log,
                                               foods)
    finally:
        torch.set_num_threads(previous_threads)
    model = model.to(memory_format=torch.contiguous_format)

    wall = time.perf_counter() - t_start
    report = _train_report(
        table, split, config, data_path, included, excluded_present, model, history,
        initial_val_loss, val_report, excluded_report,
        {"wall_time_s": wall, "load_s": t_loaded - t_start})
    meta = CheckpointMeta(
        model_config=config.model_config(), excluded_foods=config.exclude, included_foods=included,
        train_config=config.to_dict(),
        metrics={"train_loss": report["train_loss"], "val_loss": report["val_loss"],
                 "n_train": report["data"]["n_train"], "data_path": data_path,
                 "wall_time_s": wall},
    )
    return TrainResult(model=model, meta=meta, report=report)


def _fit(model: SpanetLike, config: TrainConfig, n: int,
         train: tuple[np.ndarray, np.ndarray, torch.Tensor],
         val: tuple[np.ndarray, np.ndarray, np.ndarray],
         progress: bool) -> tuple[list[dict[str, float]], float, np.ndarray]:
    """AdamW with a cosine schedule for ``config.epochs`` epochs on the ``n`` training crops and
    targets (rgb, depth [mm], targets); returns the per-epoch history, the validation loss
    before training and the last epoch's validation predictions."""
    from tqdm.auto import tqdm

    rgb, depth_mm, train_t = train
    val_rgb, val_depth, val_t = val
    optimiser = torch.optim.AdamW(model.parameters(), lr=config.learning_rate,
                                  weight_decay=config.weight_decay, fused=True)
    batches = [(s, min(s + config.batch_size, n)) for s in range(0, n, config.batch_size)]
    if len(batches) > 1 and batches[-1][1] - batches[-1][0] < 2:
        batches.pop()  # a batch of one cannot be batch-normalised
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, T_max=config.epochs * len(batches))
    order_gen = torch.Generator().manual_seed(config.seed)
    val_t32 = torch.from_numpy(val_t.astype(np.float32))
    initial_val_loss = float(masked_mse(torch.from_numpy(_predict(model, val_rgb, val_depth)), val_t32))
    history: list[dict[str, float]] = []
    bar = tqdm(total=config.epochs * len(batches), desc="train-featurizer", unit="batch",
               disable=not progress, leave=False)
    for epoch in range(config.epochs):
        t_epoch, cpu_epoch = time.perf_counter(), time.process_time()
        model.train()
        perm = torch.randperm(n, generator=order_gen).numpy()
        loss_sum, seen = 0.0, 0
        for s, e in batches:
            idx = np.sort(perm[s:e])  # sorted: contiguous-ish reads, same set per batch
            x = to_tensor(rgb[idx], depth_mm_to_m(depth_mm[idx])).contiguous(memory_format=torch.channels_last)
            loss = masked_mse(model(x), train_t[idx])
            optimiser.zero_grad(set_to_none=True)
            loss.backward()
            optimiser.step()
            schedule.step()
            loss_sum += float(loss.detach()) * (e - s)
            seen += e - s
            bar.update(1)
            bar.set_postfix(epoch=epoch + 1, loss=f"{loss_sum / seen:.4f}")
        train_wall = time.perf_counter() - t_epoch
        train_cpu = time.process_time() - cpu_epoch
        val_pred = _predict(model, val_rgb, val_depth)
        val_loss = float(masked_mse(torch.from_numpy(val_pred), val_t32))
        history.append({"epoch": epoch + 1, "train_loss": loss_sum / seen, "val_loss": val_loss,
                        "train_wall_s": train_wall, "train_cpu_s": train_cpu})
    bar.close()
    return history, initial_val_loss, val_pred


def _excluded_report(model: SpanetLike, dataset: CropSource, split: _Split,
                     excluded_present: tuple[str, ...], train_log: Any,
                     foods: np.ndarray) -> dict[str, dict[str, Any]]:
    """``greedy_report`` on the excluded foods' attempts, which training never saw."""
    table = dataset.table
    ex_log = placeholder_log(table.iloc[split.excluded], excluded_present)
    # A strategy whose every try on the excluded foods was discarded has no outcome
    # there: it is imputed with its mean over the training foods.
    ex_t = dr_success_targets(ex_log, fallback_from=train_log)
    ex_rgb, ex_depth = dataset.crops(split.excluded)
    ex_pred = _predict(model, ex_rgb, ex_depth)
    return greedy_report(foods[split.excluded], ex_pred, ex_t, _full_loss(table, split.excluded))


def _train_report(table: pd.DataFrame, split: _Split, config: TrainConfig, data_path: str,
                  included: tuple[str, ...], excluded_present: tuple[str, ...],
                  model: SpanetLike, history: list[dict[str, float]], initial_val_loss: float,
                  val_report: dict[str, dict[str, Any]],
                  excluded_report: dict[str, dict[str, Any]],
                  times: dict[str, float]) -> dict[str, Any]:
    """The training report (``TrainResult.report``); ``times``: wall_time_s and load_s."""
    train_wall = sum(h["train_wall_s"] for h in history)
    train_cpu = sum(h["train_cpu_s"] for h in history)
    per_1000 = 1000.0 / config.epochs / max(split.train.size, 1)
    return {
        "data": {"path": data_path, "n_rows": int(len(table)), "n_usable": int(usable_rows(table).sum()),
                 "n_train": int(split.train.size), "n_val": int(split.val.size),
                 "n_excluded_eval": int(split.excluded.size),
                 "has_full_loss": "full_loss" in table.columns},
        "excluded_foods": list(config.exclude),
        "excluded_foods_present": list(excluded_present),
        "included_foods": list(included),
        "dim": config.dim,
        "model": {"config": config.model_config().to_dict(), "n_parameters": count_parameters(model)},
        "train_config": config.to_dict(),
        "history": history,
        "initial_val_loss": initial_val_loss,
        "train_loss": history[-1]["train_loss"],
        "val_loss": history[-1]["val_loss"],
        "validation": _food_means(val_report),
        "excluded": _food_means(excluded_report),
        "timing": {"wall_time_s": times["wall_time_s"], "load_s": times["load_s"],
                   "train_s": train_wall,
                   "s_per_epoch": train_wall / config.epochs,
                   "s_per_epoch_per_1000": train_wall * per_1000,
                   # CPU seconds (all threads): on a shared machine, CPU / threads estimates the
                   # wall time the same run takes when the cores are free
                   "train_cpu_s": train_cpu, "cpu_s_per_epoch_per_1000": train_cpu * per_1000,
                   "num_threads": config.num_threads},
        "versions": {"torch": torch.__version__, "numpy": np.__version__,
                     "biteband_sim": biteband_sim.__version__, "python": platform.python_version()},
        "seed": config.seed,
    }


def _food_means(report: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """A per-food ``greedy_report`` with its means over the foods."""
    return {"per_food": report,
            "mean_greedy_success_dr": _mean_over_foods(report, "greedy_success_dr"),
            "mean_random_success_dr": _mean_over_foods(report, "random_success_dr"),
            "mean_greedy_success_true": _mean_over_foods(report, "greedy_success_true")}

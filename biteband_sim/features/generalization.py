"""The study behind the paper's Figs. 2 and 3: how well does the featurizer generalize?

Gordon et al. (2020, Sec. II, Figs. 2-3) trained SPANet with some foods left out and scored the
network's greedy strategy on each food with the unbiased (doubly robust) estimator:

* **Fig. 2 (in vs. excluded):** per study food, the DR success of the greedy choice when the
  food was in training (held-out contexts of a network trained on every food) against when it
  was excluded (a network trained without it).
* **Fig. 3 (more out-of-class data):** the study foods are all left out; the network is
  trained on a growing number of the other foods (all their attempts), and on a growing number
  of attempts (of all the other foods); the out-of-class DR success of each study food and its
  mean, against the number.

Every run is ``train.train_featurizer`` with its own ``TrainConfig`` and reads the model-card
report it returns (``validation`` / ``excluded`` per-food greedy success). Crops are loaded
once and shared by the runs. The study's networks use a smaller ``dim`` and fewer epochs than
the shipped checkpoints (CPU time: about 15 trainings); both are recorded in the output.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from biteband_sim.atomic import atomic_write
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.features.train import TrainConfig, train_featurizer
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.worker_pool import LOCAL, Backend, map_trials

# The paper's Fig. 2 foods that exist here, plus the Experiment 1/2 foods.
DEFAULT_STUDY_FOODS = ("apple", "banana", "carrot", "grape", "kiwi", "strawberry")
DEFAULT_FOOD_COUNTS = (3, 6, 9, 12)
DEFAULT_ATTEMPT_COUNTS = (500, 1000, 2000, 4000)


class _CachedCrops:
    """A ``train.CropSource`` that reads every crop of the data set once."""

    def __init__(self, dataset: Any) -> None:
        self.table: pd.DataFrame = dataset.table
        rgb, depth = dataset.crops(np.arange(len(self.table)))
        self._rgb, self._depth = rgb, depth

    def crops(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rows = np.asarray(rows, dtype=np.int64)
        return self._rgb[rows], self._depth[rows]


@dataclass(frozen=True)
class StudyConfig:
    """What the study trains (see the module docstring).

    Attributes:
        study_foods: foods scored in and out of training.
        food_counts: numbers of other foods trained on (Fig. 3, left).
        attempt_counts: numbers of training attempts of all other foods (Fig. 3, right).
        train: the training settings shared by every run (its ``exclude`` / ``max_train``
            are set per run).
        seed: seed of the food subsets (each run's training seed is ``train.seed``).
    """

    study_foods: tuple[str, ...] = DEFAULT_STUDY_FOODS
    food_counts: tuple[int, ...] = DEFAULT_FOOD_COUNTS
    attempt_counts: tuple[int, ...] = DEFAULT_ATTEMPT_COUNTS
    train: TrainConfig = field(default_factory=lambda: TrainConfig(dim=256, epochs=3))
    seed: int = 0

    def __post_init__(self) -> None:
        for food in self.study_foods:
            if food not in FOOD_NAMES:
                raise InvalidChoice("study food", food, FOOD_NAMES)
        if not self.study_foods:
            raise ConfigError("study_foods must not be empty")
        if any(n < 1 for n in self.food_counts) or any(n < 2 for n in self.attempt_counts):
            raise ConfigError("food_counts must be >= 1 and attempt_counts >= 2")


def _run(source: _CachedCrops, config: TrainConfig, label: str) -> dict[str, Any]:
    t0 = time.perf_counter()
    result = train_featurizer(source, config, progress=False)
    report = result.report
    return {"label": label, "exclude": list(config.exclude), "max_train": config.max_train,
            "n_train": report["data"]["n_train"], "wall_s": round(time.perf_counter() - t0, 1),
            "val_loss": report["val_loss"],
            "validation": report["validation"]["per_food"],
            "excluded": report["excluded"]["per_food"]}


@dataclass(frozen=True)
class _Training:
    """One training of the study: its label, the foods it leaves out, its attempt cap."""

    label: str
    exclude: tuple[str, ...]
    max_train: int | None = None
    n_foods: int | None = None  # Fig. 3 by foods: how many other foods it trains on


def _plan(config: StudyConfig, present: list[str], others: list[str],
          order: list[str]) -> list[_Training]:
    """Every training, in the study's order: Fig. 2 (every food in, then each study food left
    out), then Fig. 3 (the study foods all left out; more other foods, or more attempts)."""
    plan = [_Training("all_foods", ())]
    plan += [_Training(f"without_{food}", (food,)) for food in config.study_foods]
    for k in config.food_counts:
        if k <= len(others):
            keep = set(order[:k])
            plan.append(_Training(f"{k}_other_foods", tuple(f for f in present if f not in keep),
                                  n_foods=k))
    plan += [_Training(f"{n}_attempts", tuple(config.study_foods), max_train=n)
             for n in config.attempt_counts]
    return plan


# Each process reads a data set's crops once (the driver's copy is put here before it maps).
_SOURCES: dict[str, _CachedCrops] = {}


def _train_task(item: tuple[str, TrainConfig, str]) -> dict[str, Any]:
    """One training, as a worker task: (data set directory, its training config, label)."""
    root, train_config, label = item
    if root not in _SOURCES:
        from biteband_sim.dataset.reader import AttemptDataset

        _SOURCES.clear()
        _SOURCES[root] = _CachedCrops(AttemptDataset.open(root))
    return _run(_SOURCES[root], train_config, label)


def run_study(dataset: Any, config: StudyConfig, log: Any = print, workers: int = 1,
              backend: Backend = LOCAL) -> dict[str, Any]:
    """Run every training of the study (over ``workers`` processes or Ray tasks, each
    training one task; every training's seed is ``config.train.seed``, so where they run does
    not change them beyond the CPU's rounding); return the table as a JSON-able dict."""
    source = _CachedCrops(dataset)
    present = [f for f in FOOD_NAMES if f in set(source.table["food"])]
    missing = [f for f in config.study_foods if f not in present]
    if missing:
        raise ConfigError(f"study foods without attempts in the data set: {', '.join(missing)}")
    others = [f for f in present if f not in config.study_foods]
    order = list(np.random.default_rng(config.seed).permutation(others))
    plan = _plan(config, present, others, order)
    root = str(Path(dataset.root).resolve())
    _SOURCES.clear()
    _SOURCES[root] = source
    items = [(root, replace(config.train, exclude=t.exclude, max_train=t.max_train), t.label)
             for t in plan]
    for t in plan:
        log(f"[generalization] {t.label}: excluding {len(t.exclude)} foods, "
            f"max_train={t.max_train}")
    runs = map_trials(_train_task, items, workers=workers, desc="generalization",
                      progress=False, unit="training", backend=backend,
                      on_result=lambda i, r: log(f"[generalization] {r['label']}: done in "
                                                 f"{r['wall_s']} s"), chunksize=1)
    return _assemble(config, plan, runs, order)


def _assemble(config: StudyConfig, plan: list[_Training], runs: list[dict[str, Any]],
              order: list[str]) -> dict[str, Any]:
    """The study's table from its trainings' results (in plan order)."""
    by_label = dict(zip((t.label for t in plan), runs))
    all_in = by_label["all_foods"]
    fig2 = {}
    for food in config.study_foods:
        out = by_label[f"without_{food}"]
        fig2[food] = {
            "in_training_dr": all_in["validation"][food]["greedy_success_dr"],
            "excluded_dr": out["excluded"][food]["greedy_success_dr"],
            "random_dr": out["excluded"][food]["random_success_dr"],
            "best_fixed_dr": out["excluded"][food]["best_success_dr"],
            "best_fixed_action": out["excluded"][food]["best_action_dr"],
        }
    n_others = len(order)
    by_foods = [_out_of_class(by_label[t.label], config.study_foods, n_foods=t.n_foods,
                              n_train=by_label[t.label]["n_train"])
                for t in plan if t.n_foods is not None]
    by_attempts = [_out_of_class(by_label[t.label], config.study_foods, n_foods=n_others,
                                 n_train=by_label[t.label]["n_train"])
                   for t in plan if t.max_train is not None]
    return {"config": {"study_foods": list(config.study_foods),
                       "food_counts": list(config.food_counts),
                       "attempt_counts": list(config.attempt_counts),
                       "train": config.train.to_dict(), "seed": config.seed,
                       "other_foods_order": order,
                       "estimator": "doubly robust success of the network's greedy strategy "
                                    "(herding imputation from the scored food's own attempts; a "
                                    "strategy never logged on it takes the training foods' mean)"},
            "fig2": fig2, "fig3_by_foods": by_foods, "fig3_by_attempts": by_attempts,
            "runs": runs}


def _out_of_class(run: dict, foods: tuple[str, ...], n_foods: int, n_train: int) -> dict:
    per = {f: run["excluded"][f]["greedy_success_dr"] for f in foods}
    return {"n_foods": n_foods, "n_train": n_train, "per_food": per,
            "mean": float(np.mean(list(per.values())))}


def write_outputs(result: dict[str, Any], out_dir: Path) -> list[Path]:
    """``generalization.json``, ``generalization.md`` (tables) and the two PNG figures."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / "generalization.json", out_dir / "generalization.md"]
    with atomic_write(paths[0], "w") as fh:
        json.dump(result, fh, indent=2)
    with atomic_write(paths[1], "w") as fh:
        fh.write(markdown(result))
    paths += _figures(result, out_dir)
    return paths


def markdown(result: dict[str, Any]) -> str:
    lines = ["| food | in training | excluded | uniform random | best fixed strategy |",
             "|---|---|---|---|---|"]
    for food, r in result["fig2"].items():
        lines.append(f"| {food} | {r['in_training_dr']:.2f} | {r['excluded_dr']:.2f} | "
                     f"{r['random_dr']:.2f} | {r['best_fixed_dr']:.2f} ({r['best_fixed_action']}) |")
    lines += ["", "| other foods in training | training attempts | mean out-of-class | "
              + " | ".join(result["config"]["study_foods"]) + " |",
              "|---|---|---|" + "---|" * len(result["config"]["study_foods"])]
    for row in result["fig3_by_foods"] + result["fig3_by_attempts"]:
        per = " | ".join(f"{row['per_food'][f]:.2f}" for f in result["config"]["study_foods"])
        lines.append(f"| {row['n_foods']} | {row['n_train']} | {row['mean']:.2f} | {per} |")
    return "\n".join(lines) + "\n"


def _figures(result: dict[str, Any], out_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    foods = list(result["fig2"])
    x = np.arange(len(foods))
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.bar(x - 0.2, [result["fig2"][f]["in_training_dr"] for f in foods], 0.4, label="in training")
    ax.bar(x + 0.2, [result["fig2"][f]["excluded_dr"] for f in foods], 0.4, label="excluded")
    ax.scatter(x, [result["fig2"][f]["random_dr"] for f in foods], color="k", marker="_", s=400,
               label="uniform random", zorder=3)
    ax.set_xticks(x, foods)
    ax.set_ylabel("greedy success (DR estimate)")
    ax.set_title("Featurizer generalization (cf. paper Fig. 2)")
    ax.legend(fontsize=8)
    p2 = out_dir / "generalization_fig2.png"
    fig.tight_layout()
    _save_png(fig, p2)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
    for ax, rows, key, xlabel in ((axes[0], result["fig3_by_foods"], "n_foods", "other foods in training"),
                                  (axes[1], result["fig3_by_attempts"], "n_train", "training attempts")):
        xs = [r[key] for r in rows]
        for food in result["config"]["study_foods"]:
            ax.plot(xs, [r["per_food"][food] for r in rows], color="0.3", lw=0.8)
            if rows:
                ax.annotate(food, (xs[-1], rows[-1]["per_food"][food]), fontsize=7)
        ax.plot(xs, [r["mean"] for r in rows], color="tab:red", lw=2.5, label="mean")
        ax.set_xlabel(xlabel)
    axes[0].set_ylabel("out-of-class greedy success (DR)")
    axes[0].legend(fontsize=8)
    fig.suptitle("More out-of-class data (cf. paper Fig. 3)")
    p3 = out_dir / "generalization_fig3.png"
    fig.tight_layout()
    _save_png(fig, p3)
    plt.close(fig)
    return [p2, p3]


def _save_png(fig: Any, path: Path) -> None:
    """Save a figure atomically (a half-written PNG is never left behind)."""
    with atomic_write(path, "wb") as fh:
        fig.savefig(fh, dpi=120, format="png")

"""Why does the post hoc learner end where LinUCB ends? A diagnosis of one Experiment 2 run.

    python experiments/posthoc_diagnosis.py RUN [--reference linucb] [--out F.json]

``RUN`` is a run folder of ``biteband exp2`` with the ``posthoc`` learner in it (its
``attempts.parquet``, ``config.json`` and ``summary.json``). For each food of the run it prints

1. how often the post hoc learner chose another strategy than ``--reference`` on the same seed
   and step, and how often the loss differed;
2. the haptic model, fitted as the run fitted it (``online.haptic``: the logged rows of the
   pretraining foods), read on the post hoc learner's own attempts of the food: the mean
   predicted loss per strategy, beside the food's simulated loss per strategy (one minus the
   best-set table's rates, bare plate);
3. the training foods whose haptic signature is nearest to the food's (mean standardized haptic
   features of the rows logged with the strategies the learner tried most), with their loss per
   strategy: a haptic model predicts what those foods' losses were;
4. the largest margin by which any training food prefers the food's best set: the best loss
   outside the set minus the best loss inside it. A model trained on foods that never prefer
   the set cannot read, from a trace, that the set would have worked.

Nothing here reruns physics; the fit takes seconds.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.atomic import write_text_atomic
from biteband_sim.bandit import HapticModel, LoggedDataset
from biteband_sim.bandit.haptic_model import HapticModelConfig, food_action_losses
from biteband_sim.online.best_sets import load_best_sets
from biteband_sim.online.config import ExperimentConfig
from biteband_sim.online.defaults import POSTHOC
from biteband_sim.online.haptic import haptic_model, training_foods
from biteband_sim.online.pretrain import load_logged

NEAREST = 3  # training foods listed as the nearest in haptic signature


def _rows(run: Path) -> Any:
    import pandas as pd

    return pd.read_parquet(run / "attempts.parquet")


def agreement(rows: Any, food: str, reference: str) -> dict[str, Any]:
    """Choices and losses of ``posthoc`` against ``reference`` on ``food``, paired by seed and
    step."""
    keys = ["seed", "step"]
    mine = rows[(rows.learner == POSTHOC) & (rows.food == food)]
    theirs = rows[(rows.learner == reference) & (rows.food == food)]
    paired = mine.merge(theirs, on=keys, suffixes=("_p", "_r"))
    return {"pairs": int(len(paired)),
            "other_choice": int((paired.action_p != paired.action_r).sum()),
            "other_loss": int((paired.loss_p != paired.loss_r).sum()),
            "mean_loss_posthoc": float(mine.loss.mean()),
            "mean_loss_reference": float(theirs.loss.mean())}


def predicted_losses(model: HapticModel, rows: Any, food: str) -> np.ndarray:
    """The haptic model's mean predicted loss per strategy over ``posthoc``'s attempts of
    ``food``. (K,)"""
    mine = rows[(rows.learner == POSTHOC) & (rows.food == food)]
    return np.mean([model.predict(int(a), np.asarray(h, dtype=float))
                    for a, h in zip(mine.action, mine.haptic)], axis=0)


def _standardizer(data: LoggedDataset, actions: Sequence[int]) -> tuple[np.ndarray, ...]:
    """The rows logged with one of ``actions`` whose haptic features are known: their
    features (m, H), foods (m,), and the features' mean and scale (H,) over them."""
    assert data.haptic is not None
    known = np.isfinite(data.haptic).all(axis=1) & np.isin(data.action, list(actions))
    h = data.haptic[known]
    scale = h.std(axis=0)
    return h, data.food[known], h.mean(axis=0), np.where(scale > 0, scale, 1.0)


def signatures(data: LoggedDataset, actions: Sequence[int]) -> dict[str, np.ndarray]:
    """Each logged food's mean standardized haptic features over its rows logged with one of
    ``actions``. (H,) per food"""
    h, food, mean, scale = _standardizer(data, actions)
    z = (h - mean) / scale
    return {name: z[food == i].mean(axis=0) for i, name in enumerate(data.food_names)
            if (food == i).any()}


def _standardize_like(data: LoggedDataset, actions: Sequence[int],
                      haptic: np.ndarray) -> np.ndarray:
    _, _, mean, scale = _standardizer(data, actions)
    return (haptic - mean) / scale


def loss_table(data: LoggedDataset) -> dict[str, np.ndarray]:
    """Each logged food's loss per strategy, as the haptic model's targets are made. (K,)"""
    table = food_action_losses(data.food, data.action, data.loss, len(data.food_names),
                               data.n_actions, HapticModelConfig().prior_count, data.full_loss)
    return dict(zip(data.food_names, table))


def preference_margin(losses: np.ndarray, best: Sequence[int]) -> float:
    """Best loss outside ``best`` minus best loss inside it (> 0: the food prefers the set)."""
    inside = [losses[a] for a in best]
    outside = [losses[a] for a in range(len(losses)) if a not in best]
    return float(min(outside) - min(inside)) if outside else 0.0


def diagnose_food(food: str, rows: Any, data: LoggedDataset, model: HapticModel,
                  foods: Sequence[str], rates: dict[str, float | None], best: Sequence[str],
                  reference: str) -> dict[str, Any]:
    """Points 1-4 of the module docstring for one food of the run."""
    sim = np.array([1.0 - r if r is not None else np.nan for r in
                    (rates.get(n) for n in ACTION_NAMES)])
    best_ids = [ACTION_NAMES.index(n) for n in best]
    mine = rows[(rows.learner == POSTHOC) & (rows.food == food)]
    tried = [int(a) for a in mine.action.value_counts().index[:2]]
    sig = signatures(data, tried)
    own = _standardize_like(data, tried, np.mean(np.stack(mine.haptic.map(np.asarray)), axis=0))
    near = sorted((f for f in foods if f in sig), key=lambda f: float(np.linalg.norm(sig[f] - own)))
    table = loss_table(data)
    margins = {f: preference_margin(table[f], best_ids) for f in foods}
    top = max(margins, key=margins.__getitem__)
    return {"food": food, "agreement": agreement(rows, food, reference),
            "predicted_loss": predicted_losses(model, rows, food).round(3).tolist(),
            "simulated_loss": sim.round(3).tolist(), "best_set": list(best),
            "tried_most": [ACTION_NAMES[a] for a in tried],
            "nearest": [{"food": f, "distance": round(float(np.linalg.norm(sig[f] - own)), 2),
                         "loss": table[f].round(2).tolist()} for f in near[:NEAREST]],
            "own_margin": preference_margin(sim, best_ids),
            "largest_training_margin": {"food": top, "margin": round(margins[top], 3)}}


def diagnose(run: Path, reference: str) -> list[dict[str, Any]]:
    """Every food of the run (see the module docstring)."""
    doc = json.loads((run / "config.json").read_text())
    config = ExperimentConfig.from_dict(doc["config"])
    rows = _rows(run)
    if POSTHOC not in set(rows.learner) or reference not in set(rows.learner):
        raise SystemExit(f"error: {run} needs the learners {POSTHOC} and {reference}; it has "
                         f"{', '.join(sorted(set(rows.learner)))}")
    data = load_logged(config.logged)
    foods = training_foods(config, data.food_names)
    train = data.subset(data.mask_foods(foods))
    table = load_best_sets(config.best_sets) if config.best_sets else None
    summary = json.loads((run / "summary.json").read_text())
    out = []
    for food in config.foods:
        rates = table.for_food(food).rates if table is not None else {}
        out.append(diagnose_food(food, rows, train, haptic_model(config), foods, rates,
                                 summary["best_sets"][food], reference))
    return out


def _print(result: dict[str, Any]) -> None:
    a = result["agreement"]
    print(f"{result['food']}: {a['other_choice']} of {a['pairs']} choices differ from the "
          f"reference, {a['other_loss']} losses; mean loss {a['mean_loss_posthoc']:.3f} against "
          f"{a['mean_loss_reference']:.3f}")
    print("  strategy        " + " ".join(f"{n:>6s}" for n in ACTION_NAMES))
    print("  haptic model    " + " ".join(f"{v:6.2f}" for v in result["predicted_loss"]))
    print("  simulated       " + " ".join(f"{v:6.2f}" for v in result["simulated_loss"]))
    print(f"  best set {', '.join(result['best_set'])}; tried most "
          f"{', '.join(result['tried_most'])}")
    for n in result["nearest"]:
        print(f"  near in haptics: {n['food']:14s} d {n['distance']:5.2f}  loss "
              + " ".join(f"{v:4.2f}" for v in n["loss"]))
    m = result["largest_training_margin"]
    print(f"  the food prefers its best set by {result['own_margin']:.2f}; the training food "
          f"that prefers it most: {m['food']} by {m['margin']:.2f}")


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="an exp2 run folder with the posthoc learner")
    ap.add_argument("--reference", default="linucb", help="the learner to compare against")
    ap.add_argument("--out", type=Path, default=None, help="write the results here (JSON)")
    args = ap.parse_args(argv)
    for name in ("attempts.parquet", "config.json", "summary.json"):
        if not (args.run / name).is_file():
            print(f"error: {args.run} has no {name} (give a finished exp2 run folder)",
                  file=sys.stderr)
            return 2
    results = diagnose(args.run, args.reference)
    for result in results:
        _print(result)
    if args.out is not None:
        write_text_atomic(args.out, json.dumps(results, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Is a calibration's best point better on fresh trials too? Re-simulate points on a new seed.

    MUJOCO_GL=egl python experiments/confirm_point.py --study runs/cal/shipped
        [--evaluations 0,best] [--seed 1] [--trials N] [--workers 2] [--out F.json]

A study evaluates every point on the same trial seeds (common random numbers), so its best
point is chosen, among others, on that one draw of the simulation: with a few trials a cell its
in-sample figures are optimistic. This runs the named evaluated points again on the study's
cells with another seed (and, optionally, another trial count), with the study's contact
setting, and prints each point's log-likelihood, MAE, Spearman rho and best-strategy agreement
on the study's seed (stored) and on the new one, side by side, with the noise floor of the new
run's trial counts (``fitting.floor``: a simulator with the real robot's true rates).

With two or more points, each later point is also compared with the first on the new draw
(``paired``): the difference of log-likelihood, how many foods it raises, and the spread of
that difference that the simulation's own sampling gives (``sim_sd``: every cell's simulated
successes of both points redrawn from a binomial at their Jeffreys rates, independently, which
over-states the spread of a common-random-numbers difference). The adoption rule of
docs/validation.md reads these figures.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from dataclasses import astuple
from pathlib import Path

import numpy as np

from biteband_sim.atomic import write_text_atomic
from biteband_sim.fitting.cells import Cell
from biteband_sim.fitting.evaluations import Evaluation, best_evaluation
from biteband_sim.fitting.floor import noise_floor
from biteband_sim.fitting.likelihood import cell_log_likelihood, predicted_rate
from biteband_sim.fitting.physics_model import PhysicsModel
from biteband_sim.fitting.scores import figures
from biteband_sim.fitting.study import StudyFolder
from biteband_sim.runner.physics_params import PhysicsParams


def _points(evaluations: list[Evaluation], text: str) -> list[Evaluation]:
    out = []
    for item in text.split(","):
        if item == "best":
            out.append(best_evaluation(evaluations))
            continue
        try:
            out.append(next(e for e in evaluations if e.index == int(item)))
        except (ValueError, StopIteration):
            raise SystemExit(f"confirm_point: --evaluations takes best or indices 0-"
                             f"{len(evaluations) - 1}, got {item!r}") from None
    return out


def _summary(cells: Sequence[Cell]) -> dict[str, object]:
    return figures(cells).to_json_dict()


def confirm(evaluation: Evaluation, model: PhysicsModel) -> dict[str, object]:
    """The point's figures on the study's draw and on ``model``'s."""
    keys = [c.key for c in evaluation.cells]
    counts = model.simulate(PhysicsParams.from_dict(evaluation.params), keys)
    fresh = [Cell(*c.key, c.real_successes, c.real_trials, *counts[c.key])
             for c in evaluation.cells]
    floor = {k: v.to_json_dict() for k, v in noise_floor(fresh, 2000, model.seed).items()}
    return {"evaluation": evaluation.index, "params": evaluation.params,
            "study_seed": _summary(evaluation.cells), "new_seed": _summary(fresh),
            "new_seed_floor": floor, "new_cells": [list(astuple(c)) for c in fresh]}


def _cells(result: dict[str, object]) -> list[Cell]:
    return [Cell(*c) for c in result["new_cells"]]  # type: ignore[union-attr]


def _redrawn_log_likelihood(cells: Sequence[Cell], draws: int,
                            rng: np.random.Generator) -> np.ndarray:
    """(draws,) the summed log-likelihood with each cell's simulated successes redrawn."""
    m = np.array([c.sim_counted for c in cells])
    p = predicted_rate(np.array([c.sim_successes for c in cells]), m)
    s = rng.binomial(m, p, size=(draws, len(cells)))
    k = np.array([c.real_successes for c in cells])
    n = np.array([c.real_trials for c in cells])
    return cell_log_likelihood(k, n, s, m).sum(axis=1)


def paired(base: Sequence[Cell], other: Sequence[Cell], draws: int = 2000,
           seed: int = 0) -> dict[str, object]:
    """``other`` against ``base`` on the same cells: the log-likelihood difference, per food
    and in all, the foods it raises, and the difference's simulation-sampling sd."""
    a = Evaluation(0, 0, {}, tuple(base)).food_log_likelihoods()
    b = Evaluation(0, 0, {}, tuple(other)).food_log_likelihoods()
    delta = {food: b[food] - a[food] for food in a}
    rng = np.random.default_rng(seed)
    spread = _redrawn_log_likelihood(other, draws, rng) - _redrawn_log_likelihood(base, draws, rng)
    return {"delta_log_likelihood": float(sum(delta.values())),
            "sim_sd": float(np.std(spread)),
            "foods_raised": sum(1 for v in delta.values() if v > 0), "foods": len(delta),
            "by_food": delta}


def _line(label: str, s: dict) -> str:
    return (f"  {label:10s} log-lik {s['log_likelihood']:8.2f}  MAE {s['mae']:.3f}  Spearman "
            f"{s['spearman']:.3f}  best agrees {s['best_agree']}")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--study", type=Path, required=True)
    parser.add_argument("--evaluations", default="0,best", help="indices or best (default 0,best)")
    parser.add_argument("--seed", type=int, default=1, help="the new trial seed (default 1)")
    parser.add_argument("--trials", type=int, help="attempts a cell (default: the study's)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, help="also write the results as JSON (atomically)")
    args = parser.parse_args(argv)
    folder = StudyFolder(args.study)
    identity = folder.read_config()["identity"]["model"]
    if args.seed == identity["seed"] and args.trials in (None, identity["trials"]):
        parser.error(f"--seed {args.seed} is the study's own: its draw is already stored")
    model = PhysicsModel(args.trials or identity["trials"], args.seed, args.workers,
                         progress=False, contact_fixes=bool(identity.get("contact_fixes")))
    results = []
    for evaluation in _points(folder.load_evaluations(), args.evaluations):
        r = confirm(evaluation, model)
        results.append(r)
        print(f"evaluation {evaluation.index}: "
              + ", ".join(f"{k} {v:.3g}" for k, v in evaluation.params.items()))
        print(_line(f"seed {identity['seed']}", r["study_seed"]))
        print(_line(f"seed {args.seed}", r["new_seed"]))
        print("  floor      " + "  ".join(f"{k} {v['mean']:.3f} ({v['q05']:.3f}-{v['q95']:.3f})"
                                          for k, v in r["new_seed_floor"].items()), flush=True)
    comparisons = [{"evaluation": r["evaluation"], "against": results[0]["evaluation"],
                    **paired(_cells(results[0]), _cells(r), seed=args.seed)}
                   for r in results[1:]]
    for c in comparisons:
        print(f"evaluation {c['evaluation']} against {c['against']} on seed {args.seed}: "
              f"log-lik {c['delta_log_likelihood']:+.2f} (simulation sd {c['sim_sd']:.2f}), "
              f"raises {c['foods_raised']} of {c['foods']} foods")
    if args.out is not None:
        doc = {"study": str(args.study), "seed": args.seed, "trials": model.trials,
               "results": results, "paired": comparisons}
        write_text_atomic(args.out, json.dumps(doc, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

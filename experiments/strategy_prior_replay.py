"""Can a prior over strategies learned across foods solve an unseen food in <= 3 failures?

    python experiments/strategy_prior_replay.py [--food banana] [--replays 30] [--seed 0]
        [--scales 1,3,10,30] [--out F.json]

Issue 31's moonshot, replayed without physics and without images, to see how far the idea of a
prior learned across foods can get before a learner is built on it. Each food of Experiment 2's
pretraining set (the paper's 16 types minus ``online.defaults.EXP2_EXCLUDED``) gives a vector of
per-strategy success logits from the logged data set (Jeffreys rates, clipped to [0.05, 0.95]:
an item-level rate is never certain). Across those foods the logits have a mean ``mu`` and a
covariance ``S``; the prior of an unseen food is ``N(mu, scale * S + 0.05 I)``. The learner is
greedy on the posterior predictive success (Laplace approximation of the logistic posterior,
probit-corrected): it tries what the prior deems best and, after a failure, what the
correlations across foods then favour. An attempt succeeds with the unseen food's own logged
rate (a Bernoulli draw, the replay's only randomness); failures are counted until the choices
stay in the food's best set (``online.convergence``), over ``--attempts`` attempts.

``scale`` is chosen out of sample: leave one pretraining food out, replay it on the prior of
the others, and take the scale with the fewest mean failures over those foods. The unseen
food's figure is then read at that scale (and, for the record, at every scale: reading the
best of those would be tuning on the test food).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from scipy.special import expit

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.atomic import write_text_atomic
from biteband_sim.bandit import LoggedDataset, load_dataset
from biteband_sim.online import defaults
from biteband_sim.online.best_sets import BestSet, best_set_from_rates, load_best_sets
from biteband_sim.online.convergence import convergence

CLIP = 0.95  # no food-level rate is taken as surer than 1 in 20
FLOOR = 0.05  # prior variance added on every logit


def food_counts(data: LoggedDataset, food: str) -> tuple[np.ndarray, np.ndarray]:
    """(K,) successes and (K,) counted attempts of ``food`` in ``data``."""
    rows = data.food == data.food_names.index(food)
    actions = data.action[rows]
    k = np.bincount(actions, weights=1.0 - data.loss[rows], minlength=data.n_actions)
    n = np.bincount(actions, minlength=data.n_actions).astype(float)
    return k, n


def jeffreys(k: np.ndarray, n: np.ndarray) -> np.ndarray:
    return (k + 0.5) / (n + 1.0)


def logit(p: np.ndarray) -> np.ndarray:
    p = np.clip(p, 1.0 - CLIP, CLIP)
    return np.log(p / (1.0 - p))


def prior(logits: np.ndarray, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """``(mu, scale * S + FLOOR I)`` of the (F, K) logits of F foods."""
    return logits.mean(axis=0), scale * np.cov(logits.T) + FLOOR * np.eye(logits.shape[1])


def posterior(mu: np.ndarray, cov: np.ndarray, actions: Sequence[int],
              successes: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """The Laplace approximation (mode, covariance) of the logits after the attempts."""
    precision = np.linalg.inv(cov)
    theta, a, y = mu.copy(), np.asarray(actions, int), np.asarray(successes, float)
    hessian = precision
    for _ in range(50):
        p = expit(theta[a])
        grad = -precision @ (theta - mu)
        hessian = precision.copy()
        np.add.at(grad, a, y - p)
        np.add.at(hessian, (a, a), p * (1.0 - p))
        step = np.linalg.solve(hessian, grad)
        theta += step * min(1.0, 2.0 / max(np.abs(step).max(), 1e-300))  # damped Newton
        if np.abs(step).max() < 1e-9:
            break
    return theta, np.linalg.inv(hessian)


def predictive(theta: np.ndarray, cov: np.ndarray) -> np.ndarray:
    """(K,) posterior predictive success, probit-corrected."""
    return expit(theta / np.sqrt(1.0 + np.pi * np.diag(cov) / 8.0))


def replay(mu: np.ndarray, cov: np.ndarray, rates: np.ndarray, best: BestSet, attempts: int,
           rng: np.random.Generator) -> int:
    """Failures before convergence of one greedy replay on a food of true ``rates``."""
    actions: list[int] = []
    successes: list[float] = []
    for _ in range(attempts):
        a = int(np.argmax(predictive(*posterior(mu, cov, actions, successes))))
        actions.append(a)
        successes.append(float(rng.random() < rates[a]))
    losses = [1.0 - s for s in successes]
    return convergence(best.food, actions, losses, list(range(attempts)), best).failures_before


def _best(food: str, k: np.ndarray, n: np.ndarray) -> BestSet:
    """The food's best set by the project's rule, on its logged rates."""
    rates = {a: (float(s / m) if m > 0 else None) for a, s, m in zip(ACTION_NAMES, k, n)}
    return best_set_from_rates(food, rates, dict(zip(ACTION_NAMES, map(int, n))))


def choose_scale(data: LoggedDataset, foods: Sequence[str], scales: Sequence[float],
                 replays: int, attempts: int, seed: int) -> dict[float, dict[str, float]]:
    """Per scale, over the leave-one-food-out replays of ``foods``: the mean failures (what
    chooses the scale) and the worst food's median (for the record)."""
    counts = {f: food_counts(data, f) for f in foods}
    out = {}
    for scale in scales:
        rng = np.random.default_rng(seed)
        failures: list[int] = []
        worst = 0.0
        for food in foods:
            mu, cov = prior(np.array([logit(jeffreys(*counts[g])) for g in foods if g != food]),
                            scale)
            best = _best(food, *counts[food])
            own = [replay(mu, cov, jeffreys(*counts[food]), best, attempts, rng)
                   for _ in range(replays)]
            failures += own
            worst = max(worst, float(np.median(own)))
        out[scale] = {"mean": float(np.mean(failures)), "worst_food_median": worst}
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--food", default="banana", choices=defaults.EXP2_FOODS)
    p.add_argument("--replays", type=int, default=30)
    p.add_argument("--attempts", type=int, default=25, help="attempts a replay (Exp 2: 20 + 5)")
    p.add_argument("--scales", default="1,3,10,30")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, help="also write the results as JSON (atomically)")
    args = p.parse_args(argv)
    try:
        scales = [float(s) for s in args.scales.split(",")]
    except ValueError:
        p.error(f"--scales takes comma-separated numbers > 0, got {args.scales!r}")
    if min(scales) <= 0 or args.replays < 1 or args.attempts < 1:
        p.error("--scales must be > 0, --replays and --attempts at least 1")
    data = load_dataset(defaults.EXP2_LOGGED[args.food])
    pool = [f for f in defaults.PAPER_16 if f not in defaults.EXP2_EXCLUDED[args.food]
            and f in data.food_names]
    lofo = choose_scale(data, pool, scales, max(1, args.replays // 3), args.attempts, args.seed)
    chosen = min(lofo, key=lambda s: lofo[s]["mean"])
    rates = jeffreys(*food_counts(data, args.food))
    best = load_best_sets(defaults.BEST_SETS_PATH).for_food(args.food)
    logits = np.array([logit(jeffreys(*food_counts(data, f))) for f in pool])
    test = {}
    for scale in scales:
        rng = np.random.default_rng(args.seed + 1)
        f = [replay(*prior(logits, scale), rates, best, args.attempts, rng)
             for _ in range(args.replays)]
        test[scale] = {"median": float(np.median(f)), "mean": float(np.mean(f))}
        mark = "  <- chosen out of sample" if scale == chosen else ""
        print(f"scale {scale:g}: pretraining foods (leave one out) mean "
              f"{lofo[scale]['mean']:.2f} failures, worst food's median "
              f"{lofo[scale]['worst_food_median']:g}; {args.food}: median "
              f"{test[scale]['median']:g}, mean "
              f"{test[scale]['mean']:.2f}{mark}")
    if args.out is not None:
        doc = {"food": args.food, "pretraining_foods": pool, "best_set": list(best.actions),
               "replays": args.replays, "attempts": args.attempts, "seed": args.seed,
               "leave_one_out": lofo, "chosen_scale": chosen, "test": test}
        write_text_atomic(args.out, json.dumps(doc, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""``summary.json``: cumulative losses, convergence, survival of seen foods, tests, claims.

Everything is computed from the attempts table (counted attempts only), the configuration and
the best-set table; the bootstrap and permutation generators flow from the experiment seed.
Every learner runs on the same seeds (the same worlds), so learners are compared seed by seed
(``paired_tests``: paired permutation test, primary, and Wilcoxon signed-rank, each with Holm's
correction across every pair of the run; ``biteband_sim.stats``).
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from typing import Any

import numpy as np

from biteband_sim.actions import ACTION_NAMES, Pitch
from biteband_sim.online import defaults
from biteband_sim.online.best_sets import DEFINITION, BestSetTable
from biteband_sim.online.config import ExperimentConfig
from biteband_sim.online.convergence import CONVERGENCE_DEFINITION, convergence
from biteband_sim.online.learners import linucb_alpha
from biteband_sim.online.seeding import stats_generator
from biteband_sim.stats import PRIMARY_TEST, bootstrap_mean_ci, paired_compare, with_holm

# Paper claims checked (Gordon et al. 2020, Sec. V).
EXP1_LOSS_RANGE = (10.0, 15.0)  # "All algorithms suffered a cumulative loss between 10 and 15"
EXP1_FAILURES = 10.0  # "converged to the best strategy set within ~10 failures per new food item"
# "Converges" is read over seeds: at least this share of the seeds converge (the paper reports
# no per-seed rule; requiring every seed would get stricter the more seeds are run).
CONVERGED_SEEDS_GOAL = 0.9
SIGNIFICANCE = 0.05  # on the Holm-adjusted p-value of the primary test
HOLM_FAMILY = "every pair of learners in the run"
# The seen food "survives" when at least 4 of its 5 block attempts pick its best set on average.
SURVIVAL_FRACTION = 0.8
EXP2_PAIRS = (("linucb", "greedy"), ("linucb", "epsilon_greedy"), ("epsilon_greedy", "greedy"))


def _ci(x: np.ndarray, rng: np.random.Generator) -> dict[str, Any]:
    mean, low, high = bootstrap_mean_ci(np.asarray(x, float), rng, defaults.BOOTSTRAP_RESAMPLES)
    return {"mean": float(mean), "ci_low": float(low), "ci_high": float(high), "n": int(len(x))}


def trials_of(rows: list[dict[str, Any]]) -> dict[tuple[str, int], list[dict[str, Any]]]:
    """Counted rows per (learner, seed index), in counted order."""
    out: dict[tuple[str, int], list[dict[str, Any]]] = defaultdict(list)
    for r in rows:
        if r["counted"]:
            out[(r["learner"], int(r["seed"]))].append(r)
    for v in out.values():
        v.sort(key=lambda r: r["counted_step"])
    return dict(out)


def loss_curves(config: ExperimentConfig, rows: list[dict[str, Any]], learner: str) -> np.ndarray:
    """(seeds, T) cumulative loss per counted attempt; NaN after a trial that ended early."""
    T = len(config.schedule)
    trials = trials_of(rows)
    out = np.full((config.seeds, T), np.nan)
    for s in range(config.seeds):
        losses = [r["loss"] for r in trials.get((learner, s), [])]
        if losses:
            out[s, : len(losses)] = np.cumsum(losses)
    return out


def curve_stats(curves: np.ndarray, rng: np.random.Generator) -> dict[str, list[float]]:
    """Mean and bootstrap 95 % band per step over the trials that reached it."""
    mean, low, high = [], [], []
    for t in range(curves.shape[1]):
        col = curves[:, t][np.isfinite(curves[:, t])]
        if col.size == 0:
            mean.append(None); low.append(None); high.append(None)  # noqa: E702
            continue
        m, lo, hi = bootstrap_mean_ci(col, rng, defaults.BOOTSTRAP_RESAMPLES // 10)
        mean.append(float(m)); low.append(float(lo)); high.append(float(hi))  # noqa: E702
    return {"mean": mean, "ci_low": low, "ci_high": high}


def ucb_per_pitch(trial_rows: list[dict[str, Any]]) -> dict[str, list[float]]:
    """Fig. 8: LinUCB's upper confidence bound on success per pitch (max over the two rolls),
    1 - lower bound on the loss, before each counted attempt."""
    out: dict[str, list[float]] = {p.value: [] for p in Pitch}
    for r in trial_rows:
        lcb = r["cost_lower_bounds"]
        for p in Pitch:
            ids = [i for i, name in enumerate(ACTION_NAMES) if name.startswith(p.value + "-")]
            out[p.value].append(float(max(1.0 - lcb[i] for i in ids)))
    return out


def summarize(config: ExperimentConfig, rows: list[dict[str, Any]], best: BestSetTable,
              trial_info: list[dict[str, Any]]) -> dict[str, Any]:
    """The summary document (see the module docstring)."""
    trials = trials_of(rows)
    per_learner: dict[str, Any] = {}
    finals: dict[str, dict[int, float]] = {}
    for li, learner in enumerate(config.learners):
        per_learner[learner], finals[learner] = _learner_entry(config, rows, trials, li, best)
    tests = paired_tests(config, finals)
    summary: dict[str, Any] = {
        "experiment": config.experiment,
        "food": config.food,
        "warm_start": warm_start_entry(config, trial_info),
        "best_set_definition": DEFINITION,
        "convergence_definition": CONVERGENCE_DEFINITION,
        "best_sets": {f: list(best.for_food(f).actions) for f in config.foods},
        "best_set_table": {"path": best.path, "sha256": best.sha256},
        "counted_attempts_per_trial": len(config.schedule),
        "learners": per_learner,
        "statistics": {"paired_over": "seed index (every learner runs the same worlds)",
                       "primary_test": PRIMARY_TEST,
                       "secondary_test": "Wilcoxon signed-rank (two-sided, zero differences dropped)",
                       "multiple_comparisons": f"Holm, across {HOLM_FAMILY}",
                       "significance": SIGNIFICANCE, "converged_seeds_goal": CONVERGED_SEEDS_GOAL},
        "paired_tests": tests,
        "incomplete_trials": [t for t in trial_info if not t["completed"]],
        "paper_claims": _claims(config, per_learner, tests),
    }
    sweep = alpha_sweep(config, per_learner)
    if sweep:
        summary["linucb_alpha_sweep"] = sweep
    if config.experiment == "exp2" and "linucb" in config.learners and (("linucb", 0) in trials):
        summary["fig8"] = {"learner": "linucb", "seed": 0,
                           "foods": [r["food"] for r in trials[("linucb", 0)]],
                           "success_ucb_per_pitch": ucb_per_pitch(trials[("linucb", 0)])}
    return summary


def paired_tests(config: ExperimentConfig, finals: dict[str, dict[int, float]]) -> list[dict[str, Any]]:
    """Paired tests of the final cumulative losses (seed index -> loss of the completed trials)
    of every pair of learners, Holm-adjusted across the pairs; their generator flows from the
    experiment seed."""
    rng = stats_generator(config.seed, 1)
    tests = [paired_compare(a, finals[a], b, finals[b], rng, defaults.PERMUTATION_RESAMPLES)
             for a, b in itertools.combinations(config.learners, 2)]
    return [t.to_dict() for t in with_holm([t for t in tests if t is not None])]


def warm_start_entry(config: ExperimentConfig, trial_info: list[dict[str, Any]]) -> dict[str, Any]:
    """How theta was pretrained: mode, rounds run and the label every output carries; per
    learner, how often each action was tried (bandit) or fitted (full) in the pretraining."""
    counts = {t["learner"]: t.get("pretrain_action_counts") for t in trial_info}
    rounds = max((int(t.get("pretrain_rounds", 0)) for t in trial_info), default=0)
    return {"mode": config.warm_start, "rounds_option": config.pretrain_rounds,
            "rounds": rounds if config.warm_start == "bandit" else None,
            "label": config.warm_start_label, "action_counts": counts}


def alpha_sweep(config: ExperimentConfig, per_learner: dict[str, Any]) -> list[dict[str, Any]]:
    """LinUCB's cumulative loss per alpha, over every LinUCB learner run (by alpha); empty when
    fewer than two alphas ran."""
    runs = sorted((linucb_alpha(n, config.params), n) for n in config.learners
                  if linucb_alpha(n, config.params) is not None)
    if len(runs) < 2:
        return []
    return [{"alpha": a, "learner": n, "cumulative_loss": per_learner[n]["cumulative_loss"]}
            for a, n in runs]


def _learner_entry(config: ExperimentConfig, rows: list[dict[str, Any]],
                   trials: dict[tuple[str, int], list[dict[str, Any]]], li: int,
                   best: BestSetTable) -> tuple[dict[str, Any], dict[int, float]]:
    """The summary of learner ``config.learners[li]`` and its final cumulative losses of the
    completed trials by seed index; its bootstrap generator flows from the experiment seed
    and ``li``."""
    learner = config.learners[li]
    rng = stats_generator(config.seed, 10 + li)
    curves = loss_curves(config, rows, learner)
    complete = np.isfinite(curves[:, -1])
    final = curves[complete, -1]
    entry: dict[str, Any] = {
        "trials": config.seeds,
        "completed_trials": int(complete.sum()),
        "cumulative_loss": _ci(final, rng) if final.size else None,
        "cumulative_loss_per_seed": [None if not np.isfinite(v) else float(v) for v in curves[:, -1]],
        "curve": curve_stats(curves, rng),
        "discarded_tries": int(sum(1 for r in rows if r["learner"] == learner and not r["counted"])),
    }
    conv_food = {food: _food_convergence(config, trials, learner, food, best, rng)
                 for food in config.foods}
    entry["convergence"] = conv_food
    # All foods at once: the counted attempt after which every choice is in its food's set.
    overall = np.max([conv_food[f]["counted_step_per_seed"] for f in config.foods], axis=0)
    entry["convergence_all_foods"] = {"counted_step": _ci(overall.astype(float), rng),
                                      "counted_step_per_seed": [int(v) for v in overall]}
    if config.experiment == "exp2":
        entry["blocks"] = _blocks(config, trials, learner, best, rng)
    return entry, {int(s): float(curves[s, -1]) for s in np.flatnonzero(complete)}


def _food_convergence(config: ExperimentConfig, trials: dict[tuple[str, int], list[dict[str, Any]]],
                      learner: str, food: str, best: BestSetTable,
                      rng: np.random.Generator) -> dict[str, Any]:
    """When ``learner`` converged to ``food``'s best set, per seed and over the seeds."""
    bs = best.for_food(food)
    per_seed = []
    for s in range(config.seeds):
        tr = [r for r in trials.get((learner, s), []) if r["food"] == food]
        c = convergence(food, [r["action"] for r in tr], [r["loss"] for r in tr],
                        [r["counted_step"] for r in tr], bs)
        per_seed.append(c)
    att = np.array([c.attempt for c in per_seed], float)
    fails = np.array([c.failures_before for c in per_seed], float)
    converged = np.array([c.converged for c in per_seed], float)
    return {
        "attempt": _ci(att, rng), "failures_before": _ci(fails, rng),
        "converged_fraction": float(np.mean(converged)),
        "converged_fraction_ci": _ci(converged, rng),  # bootstrap over seeds
        "converged_per_seed": [bool(c.converged) for c in per_seed],
        "counted_step_per_seed": [c.counted_step for c in per_seed],
        "attempt_per_seed": [c.attempt for c in per_seed],
        "failures_before_per_seed": [c.failures_before for c in per_seed],
    }


def _blocks(config: ExperimentConfig, trials: dict, learner: str, best: BestSetTable,
            rng: np.random.Generator) -> list[dict[str, Any]]:
    """Per schedule block: loss and the fraction of choices in the block food's best set."""
    out, start = [], 0
    for food, n in config.blocks:
        bs = best.for_food(food)
        losses, in_set = [], []
        for s in range(config.seeds):
            tr = trials.get((learner, s), [])[start: start + n]
            if len(tr) == n:
                losses.append(sum(r["loss"] for r in tr))
                in_set.append(np.mean([bs.contains(int(r["action"])) for r in tr]))
        out.append({"food": food, "attempts": n, "first_counted_step": start,
                    "loss": _ci(np.array(losses), rng) if losses else None,
                    "in_best_set_fraction": _ci(np.array(in_set), rng) if in_set else None})
        start += n
    return out


def _test(tests: list[dict[str, Any]], a: str, b: str) -> dict[str, Any] | None:
    for t in tests:
        if {t["a"], t["b"]} == {a, b}:
            return t
    return None


def _claims(config: ExperimentConfig, per: dict[str, Any], tests: list[dict[str, Any]]) -> list[dict[str, Any]]:
    paper3 = [x for x in ("greedy", "epsilon_greedy", "linucb") if x in per]
    if config.experiment == "exp1":
        return _exp1_claims(config, per, paper3)
    claims = [c for a, b in EXP2_PAIRS if (c := _pair_claim(tests, a, b)) is not None]
    seen_block = config.blocks[1] if len(config.blocks) > 1 else None
    if seen_block is not None:
        for x in paper3:
            frac = per[x]["blocks"][1]["in_best_set_fraction"]
            claims.append({"claim": f"{x} keeps choosing {seen_block[0]}'s best set in its seen-food block",
                           "value": frac,
                           "holds": None if frac is None else bool(frac["mean"] >= SURVIVAL_FRACTION)})
    return claims


def _exp1_claims(config: ExperimentConfig, per: dict[str, Any], paper3: list[str]) -> list[dict[str, Any]]:
    """The cumulative-loss range and, per food, convergence: mean failures before it within
    ~10 and at least ``CONVERGED_SEEDS_GOAL`` of the seeds converged."""
    claims = []
    lo, hi = EXP1_LOSS_RANGE
    for x in paper3:
        cl = per[x]["cumulative_loss"]
        claims.append({"claim": f"{x}: cumulative loss over {len(config.schedule)} attempts between {lo:g} and {hi:g}",
                       "value": cl, "holds": None if cl is None else bool(lo <= cl["mean"] <= hi)})
    for x in paper3:
        for food, c in per[x]["convergence"].items():
            m = c["failures_before"]["mean"]
            claims.append({"claim": f"{x} converges on {food} within ~{EXP1_FAILURES:g} failures "
                                    f"in >= {CONVERGED_SEEDS_GOAL:.0%} of seeds",
                           "value": c["failures_before"], "converged_fraction": c["converged_fraction"],
                           "converged_fraction_ci": c["converged_fraction_ci"],
                           "holds": bool(m <= EXP1_FAILURES
                                         and c["converged_fraction"] >= CONVERGED_SEEDS_GOAL)})
    return claims


def _pair_claim(tests: list[dict[str, Any]], a: str, b: str) -> dict[str, Any] | None:
    """"``a`` has a lower cumulative loss than ``b``": the mean paired difference is negative
    and the primary test's Holm-adjusted p-value is below ``SIGNIFICANCE``."""
    t = _test(tests, a, b)
    if t is None:
        return None
    flip = t["a"] != a
    diff = -t["mean_difference"] if flip else t["mean_difference"]
    return {"claim": f"{a} has a lower cumulative loss than {b}", "mean_difference": diff,
            "n_pairs": t["n_pairs"], "permutation_p": t["permutation_p"],
            "permutation_p_holm": t["permutation_p_holm"], "wilcoxon_p": t["wilcoxon_p"],
            "wilcoxon_p_holm": t["wilcoxon_p_holm"],
            "holds": bool(diff < 0 and t["permutation_p_holm"] < SIGNIFICANCE)}

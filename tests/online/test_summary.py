"""The summary on a hand-made attempts log (no physics)."""

import pytest

from biteband_sim.online.best_sets import load_best_sets
from biteband_sim.online.config import exp1_config
from biteband_sim.online.report import format_summary
from biteband_sim.online.summary import summarize

# Best sets of the hand-made table: apple {TV-90 = 3}, banana {TA-0 = 4, TA-90 = 5}, grape {VS-0 = 0, VS-90 = 1}.


def _row(learner, seed, counted_step, food, action, loss, step=None):
    return {"learner": learner, "seed": seed, "step": counted_step if step is None else step,
            "counted_step": counted_step, "counted": loss is not None, "food": food, "action": action,
            "loss": loss, "outcome": "discarded" if loss is None else ("success" if loss == 0 else "failure")}


def _rows():
    foods = ["apple", "banana", "grape"] * 2
    # greedy seed 0: wrong on the first apple and banana, right after; seed 1: right from the start
    # except grape's last attempt.
    s0 = [(0, 1.0), (0, 1.0), (0, 0.0), (3, 0.0), (4, 0.0), (1, 0.0)]
    s1 = [(3, 0.0), (5, 0.0), (1, 0.0), (3, 0.0), (4, 0.0), (2, 1.0)]
    rows = [_row("greedy", 0, i, f, a, l) for i, (f, (a, l)) in enumerate(zip(foods, s0))]
    rows.insert(1, {**_row("greedy", 0, -1, "banana", 2, None, step=1)})  # a discard, not counted
    rows += [_row("greedy", 1, i, f, a, l) for i, (f, (a, l)) in enumerate(zip(foods, s1))]
    return rows


def test_summary_of_a_hand_made_log(best_sets_file):
    cfg = exp1_config(cycles=2, learners=("greedy",), seeds=2, best_sets=str(best_sets_file))
    s = summarize(cfg, _rows(), load_best_sets(best_sets_file), [])
    g = s["learners"]["greedy"]
    assert g["cumulative_loss_per_seed"] == [2.0, 1.0]
    assert g["cumulative_loss"]["mean"] == pytest.approx(1.5)
    assert g["curve"]["mean"][:2] == [0.5, 1.0]
    assert g["discarded_tries"] == 1
    conv = g["convergence"]
    assert conv["apple"]["attempt_per_seed"] == [1, 0] and conv["apple"]["failures_before_per_seed"] == [1, 0]
    assert conv["banana"]["attempt_per_seed"] == [1, 0] and conv["banana"]["counted_step_per_seed"] == [2, 0]
    assert conv["grape"]["attempt_per_seed"] == [0, 2] and conv["grape"]["converged_fraction"] == 0.5
    assert g["convergence_all_foods"]["counted_step_per_seed"] == [2, 6]
    claims = [c for c in s["paper_claims"] if "converges on grape" in c["claim"]]
    assert claims and claims[0]["holds"] is False
    assert "greedy" in format_summary(s)


def test_convergence_reports_the_share_of_seeds_with_its_bootstrap_interval(best_sets_file):
    cfg = exp1_config(cycles=2, learners=("greedy",), seeds=2, best_sets=str(best_sets_file))
    s = summarize(cfg, _rows(), load_best_sets(best_sets_file), [])
    grape = s["learners"]["greedy"]["convergence"]["grape"]
    assert grape["converged_per_seed"] == [True, False]
    ci = grape["converged_fraction_ci"]
    assert ci["mean"] == 0.5 and 0.0 <= ci["ci_low"] <= 0.5 <= ci["ci_high"] <= 1.0 and ci["n"] == 2
    claim = next(c for c in s["paper_claims"] if "converges on grape" in c["claim"])
    assert "in >= 90% of seeds" in claim["claim"] and claim["converged_fraction_ci"] == ci


def _per_food(failures: float, fraction: float) -> dict:
    ci = {"mean": fraction, "ci_low": fraction, "ci_high": fraction, "n": 30}
    return {"failures_before": {"mean": failures, "ci_low": 0.0, "ci_high": 1.0, "n": 30},
            "converged_fraction": fraction, "converged_fraction_ci": ci}


@pytest.mark.parametrize("fraction, holds", [(27 / 30, True), (26 / 30, False), (1.0, True)])
def test_a_food_counts_as_converged_when_90_percent_of_seeds_converge(best_sets_file, fraction, holds):
    from biteband_sim.online.summary import _claims

    cfg = exp1_config(cycles=2, learners=("greedy",), seeds=30, best_sets=str(best_sets_file))
    per = {"greedy": {"cumulative_loss": None, "convergence": {"banana": _per_food(4.0, fraction)}}}
    claim = next(c for c in _claims(cfg, per, []) if "converges" in c["claim"])
    assert claim["holds"] is holds


def test_learners_are_compared_seed_by_seed_with_holm_adjusted_p_values(best_sets_file):
    rows = _rows()
    # uniform: the same choices as greedy, one more failure on every seed
    worse = [{**r, "learner": "uniform"} for r in rows]
    for seed in (0, 1):
        first_success = next(r for r in worse if r["seed"] == seed and r["loss"] == 0.0)
        first_success["loss"] = 1.0
    cfg = exp1_config(cycles=2, learners=("greedy", "uniform"), seeds=2, best_sets=str(best_sets_file))
    s = summarize(cfg, rows + worse, load_best_sets(best_sets_file), [])
    (t,) = s["paired_tests"]
    assert (t["a"], t["b"], t["seeds"], t["n_pairs"]) == ("greedy", "uniform", [0, 1], 2)
    assert t["mean_difference"] == -1.0
    assert t["permutation_p"] == pytest.approx(0.5)  # exact: 2 of the 4 sign flips
    assert t["permutation_p_holm"] == t["permutation_p"]  # a family of one pair
    assert t["wilcoxon_p"] is not None and "permutation" in s["statistics"]["primary_test"]
    assert "Holm-adjusted" in format_summary(s)


def test_an_experiment_2_summary_names_its_warm_start_and_linucbs_alpha_sweep(best_sets_file):
    from biteband_sim.online.config import exp2_config

    cfg = exp2_config("banana", blocks=(("banana", 1), ("grape", 1), ("banana", 1)), seeds=1,
                      learners=("linucb",), linucb_alphas=(0.01, 3.0), best_sets=str(best_sets_file),
                      logged="unused.npz")
    foods = ["banana", "grape", "banana"]
    rows = [{**_row(name, 0, i, f, 4, float(i == 0 and name == "linucb")), "cost_lower_bounds": [0.5] * 6}
            for name in cfg.learners for i, f in enumerate(foods)]
    info = [{"learner": n, "seed": 0, "completed": True, "pretrain_rounds": 40,
             "pretrain_action_counts": [30, 2, 2, 2, 2, 2]} for n in cfg.learners]
    s = summarize(cfg, rows, load_best_sets(best_sets_file), info)
    assert s["warm_start"]["mode"] == "bandit" and s["warm_start"]["rounds"] == 40
    assert s["warm_start"]["action_counts"]["linucb_a3"] == [30, 2, 2, 2, 2, 2]
    assert [(x["alpha"], x["learner"], x["cumulative_loss"]["mean"]) for x in s["linucb_alpha_sweep"]] == [
        (0.01, "linucb", 1.0), (3.0, "linucb_a3", 0.0)]
    text = format_summary(s)
    assert "theta_0: bandit-feedback warm start (one pass in the DR environment), 40 rounds" in text
    assert "LinUCB a=3" in text
    full = exp2_config("banana", blocks=cfg.blocks, seeds=1, learners=("linucb",), linucb_alphas=(),
                       best_sets=str(best_sets_file), logged="unused.npz", warm_start="full")
    s = summarize(full, rows[:3], load_best_sets(best_sets_file), info[:1])
    assert s["warm_start"]["rounds"] is None and "linucb_alpha_sweep" not in s
    assert "theta_0: full-feedback warm start" in format_summary(s)

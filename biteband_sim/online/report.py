"""A terminal table of an experiment's summary (what ``biteband exp1/exp2`` prints)."""

from __future__ import annotations

from typing import Any

from biteband_sim.online.learners import label


def _ci(x: dict[str, Any] | None, digits: int = 1) -> str:
    if x is None:
        return "n/a"
    return f"{x['mean']:.{digits}f} [{x['ci_low']:.{digits}f}, {x['ci_high']:.{digits}f}]"


def _percent(x: dict[str, Any]) -> dict[str, Any]:
    return {k: 100 * x[k] for k in ("mean", "ci_low", "ci_high")}


def _p(p: float | None) -> str:
    return "n/a" if p is None else f"{p:.3g}"


def format_summary(summary: dict[str, Any]) -> str:
    """Per learner: cumulative loss with its 95 % CI; per food: convergence attempt and the
    failures before it (Experiment 1) or per block: loss and best-set fraction (Experiment 2)."""
    lines = []
    title = summary["experiment"] + (f" ({summary['food']})" if summary.get("food") else "")
    T = summary["counted_attempts_per_trial"]
    lines.append(f"{title}: cumulative loss over {T} counted attempts, mean [bootstrap 95% CI]")
    warm = summary.get("warm_start")
    if warm and warm.get("mode"):
        one_pass = warm.get("rounds") and warm.get("rounds_option") is None
        rounds = f", {warm['rounds']} rounds" if one_pass else ""
        lines.append(f"theta_0: {warm['label']}{rounds}")
    foods = list(summary["best_sets"])
    for learner, e in summary["learners"].items():
        row = f"  {label(learner):15s} {_ci(e['cumulative_loss']):>20s}"
        row += f"  ({e['completed_trials']}/{e['trials']} trials complete, {e['discarded_tries']} discards)"
        lines.append(row)
        if summary["experiment"] == "exp1":
            lines.append(f"      all foods converged after counted attempt "
                         f"{_ci(e['convergence_all_foods']['counted_step'])}")
            for food in foods:
                c = e["convergence"][food]
                lines.append(f"      {food:8s} converged after attempt {_ci(c['attempt'])}, failures "
                             f"before {_ci(c['failures_before'])}, converged in "
                             f"{_ci(_percent(c['converged_fraction_ci']), 0)}% of trials")
        else:
            for b in e["blocks"]:
                lines.append(f"      {b['food']:8s} x{b['attempts']:<3d} loss {_ci(b['loss'])}, in best set "
                             f"{_ci(b['in_best_set_fraction'], 2)}")
    lines.append("best sets: " + "; ".join(f"{f}: {', '.join(s)}" for f, s in summary["best_sets"].items()))
    if summary.get("paired_tests"):
        lines.append("paired over seeds (p raw / Holm-adjusted across the pairs; permutation "
                     "test primary):")
    for t in summary.get("paired_tests", []):
        lines.append(f"  {t['a']} vs {t['b']} ({t['n_pairs']} seeds): mean diff "
                     f"{t['mean_difference']:+.2f}, permutation p {_p(t['permutation_p'])} / "
                     f"{_p(t['permutation_p_holm'])}, Wilcoxon p {_p(t['wilcoxon_p'])} / "
                     f"{_p(t['wilcoxon_p_holm'])}")
    for c in summary["paper_claims"]:
        lines.append(f"  claim: {c['claim']}: {'holds' if c['holds'] else 'does not hold'}")
    return "\n".join(lines)

"""experiments/write_results.py on a tiny hand-made run folder (no simulation)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from script_loader import load_script


def _script():
    return load_script("write_results")


def _ci(mean: float) -> dict:
    return {"mean": mean, "ci_low": mean - 0.5, "ci_high": mean + 0.5, "n": 2}


def _learner(loss: float, discarded: int) -> dict:
    return {"trials": 2, "completed_trials": 2, "cumulative_loss": _ci(loss),
            "discarded_tries": discarded}


def _claim(a: str, b: str, diff: float, perm: float, mw: float | None) -> dict:
    return {"claim": f"{a} has a lower cumulative loss than {b}", "mean_difference": diff,
            "permutation_p": perm, "mann_whitney_p": mw, "holds": False}


def _rows() -> list[dict]:
    """Two learners, two seeds, three tries each on banana (best set TA-0, TA-90)."""
    rows = []
    for learner, actions in (("greedy", (0, 4, 4)), ("linucb", (0, 4, 5))):
        for seed in (0, 1):
            rows += [{"learner": learner, "seed": seed, "step": step, "food": "banana",
                      "action": a} for step, a in enumerate(actions)]
    return rows


@pytest.fixture
def run_folder(tmp_path: Path) -> Path:
    """A finished exp2 run: identical losses for linucb and greedy (no Mann-Whitney p-value:
    null, as summary.json writes it, and NaN, as a hand-edited or older one may)."""
    run = tmp_path / "runs" / "exp2_banana"
    run.mkdir(parents=True)
    summary = {
        "experiment": "exp2", "food": "banana",
        "best_set_definition": "the strategies within the top one's Wilson interval",
        "best_sets": {"banana": ["TA-0", "TA-90"], "grape": ["VS-0"]},
        "counted_attempts_per_trial": 3,
        "learners": {"greedy": _learner(2.0, 0), "linucb": _learner(2.0, 1)},
        "paper_claims": [
            _claim("linucb", "greedy", 0.0, 1.0, None),
            _claim("linucb", "epsilon_greedy", float("nan"), float("nan"), float("nan")),
            {"claim": "greedy keeps choosing grape's best set in its seen-food block",
             "value": _ci(1.0), "holds": True},
        ],
        "incomplete_trials": [],
        "timing": {"workers": 2, "wall_time_s": 12.0, "trial_wall_time_s": [2.0, 3.0, 4.0, 9.0],
                   "resumed_trials": 0},
    }
    config = {"command": "biteband exp2 --food banana --seeds 2 --out /scratch/me/runs/exp2_banana",
              "config": {"seeds": 2}, "package_version": "0.1.0",
              "inputs": {"checkpoint": {"path": "/scratch/me/models/spanet_no_banana.pt",
                                        "dim": 8, "excluded_foods": ["banana"]}}}
    (run / "summary.json").write_text(json.dumps(summary))  # NaN written as JSON's NaN token
    (run / "config.json").write_text(json.dumps(config))
    (run / "fig7_cumulative_loss.png").write_bytes(b"\x89PNG not really")
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = _rows()
    pq.write_table(pa.table({k: [r[k] for r in rows] for k in rows[0]}), run / "attempts.parquet")
    return run


def _write(run: Path, out: Path, *extra: str) -> str:
    out.mkdir(parents=True, exist_ok=True)
    assert _script().main(["--run", str(run), "--out", str(out), *extra]) == 0
    return (out / "RESULTS.md").read_text()


def test_an_undefined_p_value_is_written_as_undefined_not_a_crash(run_folder, tmp_path):
    text = _write(run_folder, tmp_path / "out")
    assert "permutation p = 1.000, Mann-Whitney p = undefined" in text
    assert "mean difference undefined, permutation p = undefined, Mann-Whitney p = undefined" in text


def test_the_p_value_formatter_accepts_none_nan_and_numbers():
    p = _script()._p
    assert (p(None), p(math.nan), p(0.0024)) == ("undefined", "undefined", "0.002")


def test_the_preamble_figures_are_counted_from_the_run(run_folder, tmp_path):
    text = _write(run_folder, tmp_path / "out")
    assert "2 learners x 2 seeds, 4 of 4 trials complete, 3 counted attempts per trial" in text
    assert "featurizer `spanet_no_banana.pt` (d = 8, excluded: banana)" in text
    assert "12 s wall with 2 workers; 3.5 s per trial on one core, median (2.0-9.0 s)" in text
    # greedy: TA-0 twice per seed (4 of 6); linucb: TA-0 and TA-90 (4 of 6)
    assert "tries on banana choosing its best set (TA-0, TA-90): greedy 4 of 6 (66.7%); " \
           "linucb 4 of 6 (66.7%)" in text
    # linucb differs from greedy only at step 2 of each seed
    assert "linucb chose what greedy chose (same seed and try): banana 4 of 6 (66.7%)" in text


def test_results_name_no_machine_path(run_folder, tmp_path):
    text = _write(run_folder, tmp_path / "out")
    assert "Command: `biteband exp2 --food banana --seeds 2 --out runs/exp2_banana`" in text
    assert "/scratch" not in text and str(tmp_path) not in text


def test_a_given_command_is_made_portable_too():
    portable = _script().portable_command
    assert portable("MUJOCO_GL=egl biteband exp1 --out=/x/y/exp1_n30 --checkpoint /m/a.pt",
                    "exp1_n30") == "MUJOCO_GL=egl biteband exp1 --out=runs/exp1_n30 --checkpoint a.pt"


def test_published_documents_name_no_machine_path(tmp_path):
    s = _script()
    repo = tmp_path / "repo"
    doc = {"best_sets": str(repo / "biteband_sim" / "data" / "b.json"),
           "inputs": [{"path": "/scratch/m/a.pt", "sha256": "ab"}, "an /abs path in a sentence"],
           "command": "biteband exp1 --out /scratch/runs/x --seeds 2", "n": 3}
    assert s.portable_document(doc, "x", repo) == {
        "best_sets": "biteband_sim/data/b.json",
        "inputs": [{"path": "a.pt", "sha256": "ab"}, "an /abs path in a sentence"],
        "command": "biteband exp1 --out runs/x --seeds 2", "n": 3}


def test_the_published_folder_writes_the_same_results_again(run_folder, tmp_path):
    out = tmp_path / "out"
    first = _write(run_folder, out)
    published = out / "results" / run_folder.name
    assert sorted(p.name for p in published.iterdir()) == [
        "choices.json", "config.json", "fig7_cumulative_loss.png", "summary.json"]
    assert _write(published, out) == first
    assert "![fig7_cumulative_loss](results/exp2_banana/fig7_cumulative_loss.png)" in first


def test_a_run_folder_without_a_summary_is_refused_in_one_line(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert _script().main(["--run", str(tmp_path / "empty"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "has no summary.json" in err and len(err.strip().splitlines()) == 1


def test_a_run_folder_without_paired_tests_says_so_instead_of_inventing_them(run_folder, tmp_path):
    text = _write(run_folder, tmp_path / "out")
    assert "Paired tests: not available in this run folder" in text
    assert "(unpaired and uncorrected: paired tests not available in this run folder)" in text


def _paired_run(tmp_path: Path) -> Path:
    """An exp2 run as the current summary writes it: paired tests, Holm, paired claims."""
    import numpy as np

    from biteband_sim.online.summary import _pair_claim
    from biteband_sim.stats import paired_compare, with_holm

    rng = np.random.default_rng(0)
    linucb = {s: float(s % 3) for s in range(10)}
    greedy = {s: float(s % 3) + 2 for s in range(10)}
    pairs = [paired_compare("linucb", linucb, "greedy", greedy, rng, 999),
             paired_compare("linucb", linucb, "uniform", dict(linucb), rng, 999)]
    tests = [t.to_dict() for t in with_holm(pairs)]
    run = tmp_path / "exp2_paired"
    run.mkdir()
    summary = {"experiment": "exp2", "food": "banana", "best_set_definition": "top set",
               "best_sets": {"banana": ["TA-0"]}, "counted_attempts_per_trial": 3,
               "learners": {"linucb": _learner(1.0, 0), "greedy": _learner(3.0, 0)},
               "statistics": {"primary_test": "paired permutation test",
                              "secondary_test": "Wilcoxon signed-rank",
                              "multiple_comparisons": "Holm, across every pair of learners in the run"},
               "paired_tests": tests, "paper_claims": [_pair_claim(tests, "linucb", "greedy")],
               "incomplete_trials": []}
    (run / "summary.json").write_text(json.dumps(summary))
    (run / "config.json").write_text(json.dumps({"config": {"seeds": 10}}))
    return run


def test_paired_tests_are_reported_with_raw_and_holm_adjusted_p_values(tmp_path):
    text = _write(_paired_run(tmp_path), tmp_path / "out")
    assert "primary: paired permutation test" in text and "Holm, across every pair" in text
    # ten seeds, two worse on every one: exact p = 2 / 2^10; Holm doubles it (family of two)
    assert "| linucb vs greedy | 10 | -2.00 | 0.002 (Holm 0.004) |" in text
    assert "| linucb vs uniform | 10 | +0.00 | 1.000 (Holm 1.000) | undefined (Holm undefined) |" in text
    assert "paired over 10 seeds: mean difference -2.00, permutation p = 0.002 (Holm 0.004)" in text
    assert "| linucb has a lower cumulative loss than greedy |" in text and "| holds |" in text


def test_exp1_convergence_shows_the_share_of_seeds_with_its_interval(tmp_path):
    run = tmp_path / "exp1_conv"
    run.mkdir()
    ci = {"mean": 0.9, "ci_low": 0.8, "ci_high": 1.0, "n": 30}
    conv = {"failures_before": _ci(3.0), "converged_fraction": 0.9, "converged_fraction_ci": ci}
    learner = {**_learner(12.0, 0), "convergence": {"banana": conv}}
    summary = {"experiment": "exp1", "best_set_definition": "top set", "convergence_definition": "k",
               "best_sets": {"banana": ["TA-0"]}, "counted_attempts_per_trial": 60,
               "learners": {"greedy": learner}, "paired_tests": [], "incomplete_trials": [],
               "paper_claims": [{"claim": "greedy converges on banana within ~10 failures in >= 90% of seeds",
                                 "value": _ci(3.0), "converged_fraction": 0.9,
                                 "converged_fraction_ci": ci, "holds": True}]}
    (run / "summary.json").write_text(json.dumps(summary))
    (run / "config.json").write_text(json.dumps({"config": {"seeds": 30}}))
    text = _write(run, tmp_path / "out")
    assert "| greedy | 3.0 [2.5, 3.5] (90% [80%, 100%]) |" in text
    assert "mean 3.0 [2.5, 3.5], converged in 90% [80%, 100%] of seeds | holds |" in text


def test_an_experiment_2_section_names_its_warm_start(tmp_path):
    run = _paired_run(tmp_path)
    text = _write(run, tmp_path / "out")
    assert "theta_0: full-feedback warm start (written before the warm start was labelled)." in text
    summary = json.loads((run / "summary.json").read_text())
    summary["warm_start"] = {"mode": "bandit", "rounds": 6200,
                             "label": "bandit-feedback warm start (one pass in the DR environment)"}
    (run / "summary.json").write_text(json.dumps(summary))
    text = _write(run, tmp_path / "out2")
    assert "theta_0: bandit-feedback warm start (one pass in the DR environment), 6200 rounds." in text


def test_experiment_2_reports_the_unseen_food_against_the_moonshot(tmp_path):
    run = _paired_run(tmp_path)
    summary = json.loads((run / "summary.json").read_text())
    summary["convergence_definition"] = "k"

    def conv(fails: list[int], converged: list[bool]) -> dict:
        return {"failures_before": _ci(sum(fails) / len(fails)), "converged_fraction": 0.5,
                "failures_before_per_seed": fails, "converged_per_seed": converged}

    # linucb: 2 of 4 seeds converged, with 1 and 5 failures; the others never did, so its median
    # lies between 5 and infinity. greedy: every seed converged within 3 but one.
    summary["learners"]["linucb"]["convergence"] = {"banana": conv([1, 5, 9, 9], [True, True, False, False])}
    summary["learners"]["greedy"]["convergence"] = {"banana": conv([0, 2, 3, 7], [True] * 4)}
    (run / "summary.json").write_text(json.dumps(summary))
    text = _write(run, tmp_path / "out")
    assert "The unseen food, banana: failures before convergence (k)." in text
    assert "| linucb | not reached | 6.0 [5.5, 6.5] | 2 of 4 (50.0%) | 1 of 4 (25.0%) | not met |" in text
    assert "| greedy | 2.5 | 3.0 [2.5, 3.5] | 4 of 4 (100.0%) | 3 of 4 (75.0%) | met |" in text


def test_experiment_2_without_per_seed_convergence_says_so(run_folder, tmp_path):
    text = _write(run_folder, tmp_path / "out")
    assert "Failures on banana before convergence: not available in this run folder." in text

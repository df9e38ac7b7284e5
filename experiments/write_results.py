"""Write experiments/RESULTS.md from finished run folders (summary.json, config.json, figures).

    python experiments/write_results.py --run runs/exp1_n30 --run runs/exp2_banana \
        --run runs/exp2_carrot [--command "..."] [--preamble "caveats"] [--out experiments]

Every figure in RESULTS.md is read from the run folders; nothing is typed in by hand. Per run the
script reads ``summary.json`` and ``config.json`` and, when the folder has it,
``attempts.parquet``, from which it counts the learners' choices (``choices.json``). It copies
``summary.json``, ``config.json`` (machine paths taken out, as below), ``choices.json`` and the
PNG figures to ``<out>/results/<run name>/``, so the published folder is itself a run folder this script can
read again: ``--run experiments/results/exp1_n30`` rewrites the same RESULTS.md without the
(large, unshipped) attempts tables.

RESULTS.md holds a generated preamble (per run: the inputs, the trials, the wall time, and the
choices counted from the attempts), then per experiment the command that produced it, the
cumulative-loss table with 95 % bootstrap intervals, convergence (Exp. 1: failures before it
and the share of seeds that converged, each with its interval; Exp. 2: the unseen food's
failures before it, median and mean, against issue 31's moonshot of at most 3), the paired
tests of every pair of learners (raw and Holm-adjusted p-values), the paper's claims with their
verdicts, and the figures. A run folder written before the paired tests and the convergence
intervals existed gets "not available in this run folder" in their place; nothing is filled in
by hand. ``--preamble`` adds free text (caveats) under the title.

The command shown for a run is ``--command`` if given, else the one its config.json recorded;
either way machine paths are taken out (an absolute ``--out`` becomes ``runs/<run name>``, any
other absolute path its file name), so RESULTS.md names no directory of the machine it ran on.
A p-value that is undefined (a test of identical samples gives none: null or NaN) is written
as "undefined" rather than failing.
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import shutil
import statistics
import sys
from pathlib import Path
from typing import Any

from biteband_sim.atomic import write_text_atomic

RUN_FILES = ("summary.json", "config.json")
CHOICES = "choices.json"
ACTION_NAMES = ("VS-0", "VS-90", "TV-0", "TV-90", "TA-0", "TA-90")  # ids 0..5 (actions.py)
# The learner compared against greedy when both are in a run (paper Sec. V: LinUCB's bonus is
# what should make it differ from greedy).
AGREEMENT_PAIR = ("linucb", "greedy")


# --- formatting ---------------------------------------------------------------------------------

def _ci(v: dict[str, Any] | None) -> str:
    if not v:
        return "n/a"
    return f"{v['mean']:.1f} [{v['ci_low']:.1f}, {v['ci_high']:.1f}]"


def _p(value: float | None) -> str:
    """A p-value, or "undefined" when the test gave none (None, NaN)."""
    if value is None or not math.isfinite(float(value)):
        return "undefined"
    return f"{float(value):.3f}"


def _verdict(holds: bool | None) -> str:
    return {True: "holds", False: "does not hold", None: "not measurable"}[holds]


def _pct(v: dict[str, Any]) -> str:
    return f"{v['mean']:.0%} [{v['ci_low']:.0%}, {v['ci_high']:.0%}]"


def _converged(fraction: float, ci: dict[str, Any] | None) -> str:
    """The share of seeds that converged, with its bootstrap interval when the run has it."""
    if ci is None:
        return f"{fraction:.0%} (interval not available in this run folder)"
    return _pct(ci)


def _p_holm(raw: float | None, holm: float | None) -> str:
    return f"{_p(raw)} (Holm {_p(holm)})"


def _shows(claim: dict[str, Any]) -> str:
    if "permutation_p" in claim:
        diff = claim.get("mean_difference")
        diff_text = "undefined" if diff is None or not math.isfinite(diff) else f"{diff:+.2f}"
        if "permutation_p_holm" in claim:
            return (f"paired over {claim['n_pairs']} seeds: mean difference {diff_text}, "
                    f"permutation p = {_p_holm(claim['permutation_p'], claim['permutation_p_holm'])}, "
                    f"Wilcoxon p = {_p_holm(claim.get('wilcoxon_p'), claim.get('wilcoxon_p_holm'))}")
        return (f"mean difference {diff_text}, permutation p = {_p(claim['permutation_p'])}, "
                f"Mann-Whitney p = {_p(claim.get('mann_whitney_p'))} (unpaired and uncorrected: "
                f"paired tests not available in this run folder)")
    value = claim.get("value")
    if isinstance(value, dict) and "mean" in value:
        text = f"mean {_ci(value)}"
        if "converged_fraction" in claim:
            text += (", converged in "
                     f"{_converged(claim['converged_fraction'], claim.get('converged_fraction_ci'))}"
                     " of seeds")
        return text
    return json.dumps(value)


def _n(count: Any, noun: str) -> str:
    return f"{count} {noun}" + ("" if count == 1 else "s")


def _share(k: int, n: int) -> str:
    return f"{k} of {n}" + (f" ({k / n:.1%})" if n else "")


# --- reading a run folder -----------------------------------------------------------------------

def portable_command(command: str, run_name: str) -> str:
    """``command`` with machine paths taken out: an absolute ``--out`` becomes
    ``runs/<run_name>``, any other absolute path its last component."""
    try:
        tokens = shlex.split(command)
    except ValueError:  # unbalanced quotes: leave the words as they are
        tokens = command.split()
    out = []
    for i, tok in enumerate(tokens):
        flag, eq, value = tok.partition("=") if tok.startswith("--") else ("", "", tok)
        path = value if eq else tok
        if path.startswith("/"):
            after_out = flag == "--out" if eq else (i > 0 and tokens[i - 1] == "--out")
            path = f"runs/{run_name}" if after_out else Path(path).name
            tok = f"{flag}={path}" if eq else path
        out.append(tok)
    return shlex.join(out)


REPO = Path(__file__).resolve().parents[1]


def portable_document(value: Any, run_name: str, repo: Path = REPO) -> Any:
    """A run document (parsed JSON) with machine paths taken out: an absolute path inside the
    repository becomes relative to it, any other its last component, and a ``"command"``
    string goes through ``portable_command``."""
    if isinstance(value, dict):
        return {k: portable_command(v, run_name) if k == "command" and isinstance(v, str)
                else portable_document(v, run_name, repo) for k, v in value.items()}
    if isinstance(value, list):
        return [portable_document(v, run_name, repo) for v in value]
    if isinstance(value, str) and value.startswith("/") and not any(c.isspace() for c in value):
        path = Path(value)
        return path.relative_to(repo).as_posix() if path.is_relative_to(repo) else path.name
    return value


def count_choices(rows: list[dict[str, Any]], best_sets: dict[str, list[str]]) -> dict[str, Any]:
    """What the learners chose, counted from the attempts table's rows.

    Returns ``{"per_learner": {learner: {food: {"tries", "in_best_set", "by_action"}}},
    "agreement": {...} | None}``; a try is any row (discarded tries included). The agreement
    counts, on every try of the pair's second learner, whether the first chose the same
    strategy at the same seed and step.
    """
    per: dict[str, dict[str, dict[str, Any]]] = {}
    for r in rows:
        food = r["food"]
        entry = per.setdefault(r["learner"], {}).setdefault(
            food, {"tries": 0, "in_best_set": 0, "by_action": {a: 0 for a in ACTION_NAMES}})
        name = ACTION_NAMES[int(r["action"])]
        entry["tries"] += 1
        entry["by_action"][name] += 1
        entry["in_best_set"] += int(name in best_sets.get(food, ()))
    agreement = None
    a, b = AGREEMENT_PAIR
    if a in per and b in per:
        chosen = {(int(r["seed"]), int(r["step"])): (r["food"], int(r["action"]))
                  for r in rows if r["learner"] == a}
        by_food: dict[str, list[int]] = {}
        for r in rows:
            if r["learner"] == b:
                same = chosen.get((int(r["seed"]), int(r["step"]))) == (r["food"], int(r["action"]))
                counts = by_food.setdefault(r["food"], [0, 0])
                counts[0] += int(same)
                counts[1] += 1
        agreement = {"learner": a, "reference": b,
                     "per_food": {f: {"same": s, "tries": n} for f, (s, n) in by_food.items()}}
    return {"per_learner": per, "agreement": agreement}


def load_run(run: Path) -> dict[str, Any]:
    """A run folder's documents: summary, config and the learners' choices (from
    attempts.parquet when present, else from a published choices.json, else None).

    Raises:
        FileNotFoundError: summary.json or config.json is missing.
    """
    for name in RUN_FILES:
        if not (run / name).is_file():
            raise FileNotFoundError(f"{run} has no {name}")
    summary = json.loads((run / "summary.json").read_text())
    config = json.loads((run / "config.json").read_text())
    choices = None
    if (run / "attempts.parquet").is_file():
        import pyarrow.parquet as pq

        rows = pq.read_table(run / "attempts.parquet",
                             columns=["learner", "seed", "step", "food", "action"]).to_pylist()
        choices = count_choices(rows, summary["best_sets"])
    elif (run / CHOICES).is_file():
        choices = json.loads((run / CHOICES).read_text())
    return {"name": run.name, "path": run, "summary": summary, "config": config,
            "choices": choices}


def publish(run: dict[str, Any], out: Path) -> list[str]:
    """Copy the run's documents and figures to ``out/results/<name>/``; returns the figures'
    paths relative to ``out``."""
    dest = out / "results" / run["name"]
    dest.mkdir(parents=True, exist_ok=True)
    src: Path = run["path"]
    same = src.resolve() == dest.resolve()
    figures = []
    for png in sorted(src.glob("*.png")):
        if not same:
            shutil.copy2(png, dest / png.name)
        figures.append(f"results/{run['name']}/{png.name}")
    if not same:
        for name in RUN_FILES:
            doc = portable_document(json.loads((src / name).read_text()), run["name"])
            write_text_atomic(dest / name, json.dumps(doc, indent=1) + "\n")
        if run["choices"] is not None:
            write_text_atomic(dest / CHOICES, json.dumps(run["choices"], indent=1) + "\n")
    return figures


# --- the document -------------------------------------------------------------------------------

def _title(summary: dict[str, Any]) -> str:
    return summary["experiment"] + (f" ({summary['food']})" if summary.get("food") else "")


def _seeds(config: dict[str, Any]) -> Any:
    return config.get("seeds", config.get("config", {}).get("seeds"))


def _timing(summary: dict[str, Any]) -> str:
    t = summary.get("timing")
    if not t:
        return "no timing recorded"
    per_trial = [v for v in t.get("trial_wall_time_s", []) if v is not None]
    text = f"{t['wall_time_s']:,.0f} s wall with {_n(t['workers'], 'worker')}"
    if t.get("resumed_trials"):
        text += f" for the trials run in that sitting ({t['resumed_trials']} taken from an earlier one)"
    if per_trial:
        text += (f"; {statistics.median(per_trial):.1f} s per trial on one core, median "
                 f"({min(per_trial):.1f}-{max(per_trial):.1f} s)")
    return text


def _inputs(config: dict[str, Any]) -> str:
    inputs = config.get("inputs", {})
    parts = []
    ck = inputs.get("checkpoint")
    if ck:
        parts.append(f"featurizer `{Path(ck['path']).name}` (d = {ck.get('dim')}, excluded: "
                     f"{', '.join(ck.get('excluded_foods', [])) or 'none'})")
    if inputs.get("logged"):
        parts.append(f"pretraining data `{Path(inputs['logged']['path']).name}`")
    if inputs.get("best_set_table"):
        parts.append(f"best sets `{Path(inputs['best_set_table']['path']).name}`")
    if config.get("package_version"):
        parts.append(f"biteband-sim {config['package_version']}")
    return "; ".join(parts) or "not recorded"


def _choices_lines(run: dict[str, Any]) -> list[str]:
    choices = run["choices"]
    if choices is None:
        return ["  - choices: not counted (the folder has no attempts.parquet or choices.json)"]
    summary = run["summary"]
    food = summary.get("food")
    foods = [food] if food else list(summary["best_sets"])
    lines = []
    for f in foods:
        best = ", ".join(summary["best_sets"].get(f, [])) or "none"
        cells = []
        for learner, per_food in choices["per_learner"].items():
            e = per_food.get(f)
            if e:
                cells.append(f"{learner} {_share(e['in_best_set'], e['tries'])}")
        lines.append(f"  - tries on {f} choosing its best set ({best}): " + "; ".join(cells))
    agr = choices.get("agreement")
    if agr:
        cells = [f"{f} {_share(c['same'], c['tries'])}" for f, c in agr["per_food"].items()
                 if f in foods]
        lines.append(f"  - {agr['learner']} chose what {agr['reference']} chose (same seed and "
                     f"try): " + "; ".join(cells))
    return lines


def preamble(runs: list[dict[str, Any]]) -> list[str]:
    """The generated preamble: per run its inputs, trials, timing and counted choices."""
    lines = ["Written by `python experiments/write_results.py` from the run folders of the "
             "commands below; every figure here is read from them (`results/<run>/`: "
             "`summary.json`, `config.json`, `choices.json` counted from `attempts.parquet`).", ""]
    for run in runs:
        s, c = run["summary"], run["config"]
        learners = s["learners"]
        trials = sum(int(e.get("trials", 0)) for e in learners.values())
        completed = sum(int(e.get("completed_trials", 0)) for e in learners.values())
        lines.append(f"- **{_title(s)}**: {_n(len(learners), 'learner')} x {_n(_seeds(c), 'seed')}, "
                     f"{completed} of {trials} trials complete, "
                     f"{s['counted_attempts_per_trial']} counted attempts per trial; "
                     f"{_inputs(c)}; {_timing(s)}.")
        lines += _choices_lines(run)
    lines.append("")
    return lines


def convergence_lines(summary: dict[str, Any]) -> list[str]:
    """Exp. 1's convergence table: per learner and food the failures before convergence and
    the share of seeds that converged, each with its 95 % bootstrap interval."""
    foods = list(summary["best_sets"])
    lines = ["Convergence (" + summary["convergence_definition"] + "): failures before "
             "convergence, mean [95 % CI], and the share of seeds that converged [95 % "
             "bootstrap CI].", "",
             "| learner | " + " | ".join(foods) + " |", "|---|" + "---|" * len(foods)]
    for learner, entry in summary["learners"].items():
        cells = []
        for f in foods:
            c = entry["convergence"][f]
            cells.append(f"{_ci(c['failures_before'])} "
                         f"({_converged(c['converged_fraction'], c.get('converged_fraction_ci'))})")
        lines.append(f"| {learner} | " + " | ".join(cells) + " |")
    return lines + [""]


# Issue 31's moonshot: an unseen food solved within this many failures (median over seeds).
MOONSHOT_FAILURES = 3


def _median_until_converged(failures: list[int], converged: list[bool]) -> float:
    """The median failures before convergence, a seed that never converged counting as
    infinitely many (its failures within the horizon are only a lower bound)."""
    return statistics.median(f if c else math.inf for f, c in zip(failures, converged))


def unseen_food_lines(summary: dict[str, Any]) -> list[str]:
    """Exp. 2's unseen food: per learner the failures before its choices stay in the food's
    best set (median, mean [95 % CI]), the share of seeds that converged and the seeds solved
    within MOONSHOT_FAILURES failures; or a line saying the run folder has no per-seed counts."""
    food = summary["food"]
    entries = {lr: e.get("convergence", {}).get(food) for lr, e in summary["learners"].items()}
    if any(c is None or "failures_before_per_seed" not in c for c in entries.values()):
        return [f"Failures on {food} before convergence: not available in this run folder.", ""]
    lines = [f"The unseen food, {food}: failures before convergence ("
             + summary.get("convergence_definition", "see summary.json") + "). The median counts a seed that never "
             f"converged as infinitely many; the moonshot is a median of at most "
             f"{MOONSHOT_FAILURES}.", "",
             "| learner | median | mean [95 % CI] | seeds converged | seeds solved within "
             f"{MOONSHOT_FAILURES} failures | moonshot |", "|---|---:|---|---:|---:|---|"]
    for learner, c in entries.items():
        fails, conv = c["failures_before_per_seed"], c["converged_per_seed"]
        median = _median_until_converged(fails, conv)
        solved = sum(1 for f, ok in zip(fails, conv) if ok and f <= MOONSHOT_FAILURES)
        shown = "not reached" if math.isinf(median) else f"{median:g}"
        lines.append(f"| {learner} | {shown} | {_ci(c['failures_before'])} | "
                     f"{_share(sum(conv), len(conv))} | {_share(solved, len(conv))} | "
                     f"{'met' if median <= MOONSHOT_FAILURES else 'not met'} |")
    return lines + [""]


def paired_test_lines(summary: dict[str, Any]) -> list[str]:
    """The paired tests of the final cumulative losses (raw and Holm-adjusted p-values), or a
    line saying the run folder has none."""
    tests = summary.get("paired_tests")
    if tests is None:
        return ["Paired tests: not available in this run folder (its summary.json predates "
                "them; a run of the current code writes them).", ""]
    stats = summary.get("statistics", {})
    lines = [f"Paired tests of the cumulative loss, seed by seed (primary: "
             f"{stats.get('primary_test', 'paired permutation test')}; beside it "
             f"{stats.get('secondary_test', 'Wilcoxon signed-rank')}; p-values raw and "
             f"adjusted by {stats.get('multiple_comparisons', 'Holm')}).", "",
             "| a vs b | seeds | mean difference (a - b) | permutation p (Holm) | "
             "Wilcoxon p (Holm) |", "|---|---:|---:|---|---|"]
    for t in tests:
        lines.append(f"| {t['a']} vs {t['b']} | {t['n_pairs']} | {t['mean_difference']:+.2f} | "
                     f"{_p_holm(t['permutation_p'], t['permutation_p_holm'])} | "
                     f"{_p_holm(t['wilcoxon_p'], t['wilcoxon_p_holm'])} |")
    return lines + [""]


def warm_start_lines(summary: dict[str, Any]) -> list[str]:
    """How theta_0 was pretrained (Experiment 2), as the summary labels it; an Experiment 2
    summary written before the label existed ran the full-feedback warm start."""
    warm = summary.get("warm_start")
    if warm and warm.get("label"):
        rounds = f", {warm['rounds']} rounds" if warm.get("rounds") else ""
        return [f"theta_0: {warm['label']}{rounds}.", ""]
    if summary["experiment"] == "exp2":
        return ["theta_0: full-feedback warm start (written before the warm start was labelled).",
                ""]
    return []


def section(run: dict[str, Any], command: str, figures: list[str]) -> str:
    """One experiment's part of RESULTS.md."""
    summary, config = run["summary"], run["config"]
    learners = summary["learners"]
    lines = [f"## {_title(summary)}", "", f"Command: `{command}`", "",
             f"Seeds per learner: {_seeds(config)}. Counted attempts per trial: "
             f"{summary['counted_attempts_per_trial']}.", "",
             f"Best sets ({summary['best_set_definition']}): "
             + "; ".join(f"{f}: {', '.join(a)}" for f, a in summary["best_sets"].items()), ""]
    lines += warm_start_lines(summary)
    lines += ["| learner | cumulative loss (mean [95 % CI]) | discarded tries |", "|---|---|---|"]
    for learner, entry in learners.items():
        lines.append(f"| {learner} | {_ci(entry['cumulative_loss'])} | {entry['discarded_tries']} |")
    lines.append("")
    if summary["experiment"] == "exp1":
        lines += convergence_lines(summary)
    else:
        lines += unseen_food_lines(summary)
    lines += paired_test_lines(summary)
    lines += ["| paper claim | what the simulation shows | verdict |", "|---|---|---|"]
    for claim in summary["paper_claims"]:
        lines.append(f"| {claim['claim']} | {_shows(claim)} | {_verdict(claim.get('holds'))} |")
    lines.append("")
    if summary.get("incomplete_trials"):
        lines += [f"Incomplete trials: {len(summary['incomplete_trials'])} (see summary.json).", ""]
    lines += [f"![{Path(f).stem}]({f})" for f in figures] + [""]
    return "\n".join(lines)


def render(runs: list[dict[str, Any]], commands: list[str], figures: list[list[str]],
           note: str = "") -> str:
    """The whole of RESULTS.md."""
    parts = ["# Results: Experiments 1 and 2 in the simulator", ""]
    if note:
        parts += [note, ""]
    parts += preamble(runs)
    parts += [section(r, c, f) for r, c, f in zip(runs, commands, figures)]
    return "\n".join(parts)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", action="append", required=True, help="a finished run folder")
    p.add_argument("--command", action="append", default=None,
                   help="the command that produced the run (one per --run, same order; "
                        "default: the one its config.json recorded)")
    p.add_argument("--preamble", default="", help="free text (caveats) placed under the title")
    p.add_argument("--out", default="experiments", help="folder of RESULTS.md")
    args = p.parse_args(argv)
    if args.command is not None and len(args.run) != len(args.command):
        print("write_results: error: give one --command per --run, or none", file=sys.stderr)
        return 2
    out = Path(args.out)
    runs = []
    for run in args.run:
        try:
            runs.append(load_run(Path(run)))
        except FileNotFoundError as exc:
            print(f"write_results: error: {exc}", file=sys.stderr)
            return 2
    commands = []
    for i, run in enumerate(runs):
        raw = args.command[i] if args.command is not None else run["config"].get("command")
        commands.append(portable_command(raw, run["name"]) if raw else "not recorded")
    figures = [publish(run, out) for run in runs]
    write_text_atomic(out / "RESULTS.md", render(runs, commands, figures, args.preamble.strip()))
    print(out / "RESULTS.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Write experiments/RESULTS.md from finished run folders (summary.json + figures).

    python experiments/write_results.py --run runs/exp1 --run runs/exp2_banana \
        --command "biteband exp1 --seeds 5 --workers 2" --command "..." [--out experiments]

Copies each run's PNG figures to ``<out>/results/<run name>/`` and writes ``<out>/RESULTS.md``:
per experiment the command that produced it, the cumulative-loss table with 95 % bootstrap
intervals, convergence (Exp. 1) or the seen-food block (Exp. 2), the pairwise tests, and the
table "paper claim / what the simulation shows / verdict" built from summary.json's
``paper_claims``. Nothing is typed in by hand: rerun the experiments, rerun this script.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path
from typing import Any


def _ci(v: dict[str, Any] | None) -> str:
    if not v:
        return "n/a"
    return f"{v['mean']:.1f} [{v['ci_low']:.1f}, {v['ci_high']:.1f}]"


def _verdict(holds: bool | None) -> str:
    return {True: "holds", False: "does not hold", None: "not measurable"}[holds]


def _shows(claim: dict[str, Any]) -> str:
    if "permutation_p" in claim:
        return (f"mean difference {claim['mean_difference']:+.2f}, permutation p = "
                f"{claim['permutation_p']:.3f}, Mann-Whitney p = {claim['mann_whitney_p']:.3f}")
    value = claim.get("value")
    if isinstance(value, dict) and "mean" in value:
        text = f"mean {_ci(value)}"
        if "converged_fraction" in claim:
            text += f", converged in {claim['converged_fraction']:.0%} of seeds"
        return text
    return json.dumps(value)


def section(run: Path, command: str, out: Path) -> str:
    summary = json.loads((run / "summary.json").read_text())
    config = json.loads((run / "config.json").read_text())
    name = run.name
    fig_dir = out / "results" / name
    fig_dir.mkdir(parents=True, exist_ok=True)
    figs = []
    for png in sorted(run.glob("*.png")):
        shutil.copy2(png, fig_dir / png.name)
        figs.append(f"results/{name}/{png.name}")
    learners = summary["learners"]
    seeds = config.get("seeds", config.get("config", {}).get("seeds"))
    title = summary["experiment"] + (f" ({summary['food']})" if summary.get("food") else "")
    lines = [f"## {title}", "", f"Command: `{command}`", "",
             f"Seeds per learner: {seeds}. Counted attempts per trial: "
             f"{summary['counted_attempts_per_trial']}.", "",
             f"Best sets ({summary['best_set_definition']}): "
             + "; ".join(f"{f}: {', '.join(a)}" for f, a in summary["best_sets"].items()), ""]
    lines += ["| learner | cumulative loss (mean [95 % CI]) | discarded tries |", "|---|---|---|"]
    for learner, entry in learners.items():
        lines.append(f"| {learner} | {_ci(entry['cumulative_loss'])} | {entry['discarded_tries']} |")
    lines.append("")
    if summary["experiment"] == "exp1":
        foods = list(summary["best_sets"])
        lines += ["Convergence (" + summary["convergence_definition"] + "): failures before "
                  "convergence, mean [95 % CI], and the share of seeds that converged.", "",
                  "| learner | " + " | ".join(foods) + " |", "|---|" + "---|" * len(foods)]
        for learner, entry in learners.items():
            cells = [f"{_ci(entry['convergence'][f]['failures_before'])} "
                     f"({entry['convergence'][f]['converged_fraction']:.0%})" for f in foods]
            lines.append(f"| {learner} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += ["| paper claim | what the simulation shows | verdict |", "|---|---|---|"]
    for claim in summary["paper_claims"]:
        lines.append(f"| {claim['claim']} | {_shows(claim)} | {_verdict(claim.get('holds'))} |")
    lines.append("")
    if summary.get("incomplete_trials"):
        lines += [f"Incomplete trials: {len(summary['incomplete_trials'])} (see summary.json).", ""]
    lines += [f"![{Path(f).stem}]({f})" for f in figs] + [""]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", action="append", required=True, help="a finished run folder")
    p.add_argument("--command", action="append", required=True,
                   help="the command that produced the run (one per --run, same order)")
    p.add_argument("--preamble", default="", help="text placed under the title")
    p.add_argument("--out", default="experiments", help="folder of RESULTS.md")
    args = p.parse_args(argv)
    if len(args.run) != len(args.command):
        print("write_results: error: give one --command per --run", file=sys.stderr)
        return 2
    out = Path(args.out)
    parts = ["# Results: Experiments 1 and 2 in the simulator", "", args.preamble, ""]
    for run, command in zip(args.run, args.command):
        run_path = Path(run)
        if not (run_path / "summary.json").is_file():
            print(f"write_results: error: {run} has no summary.json", file=sys.stderr)
            return 2
        parts.append(section(run_path, command, out))
    tmp = out / "RESULTS.md.tmp"
    tmp.write_text("\n".join(parts))
    tmp.replace(out / "RESULTS.md")
    print(out / "RESULTS.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Regenerate every shipped artefact that rests on the food physics, in order.

    MUJOCO_GL=egl python experiments/regenerate.py --data data/attempts --runs runs [--seeds 30]
    python experiments/regenerate.py --data data/attempts --runs runs --dry-run

A change to the physics changes the outcomes of attempts, so everything learned or measured
from attempts must be rebuilt from them:

1. ``collect``: the logged data set (18 foods x 3 backgrounds x 6 strategies x 25; resumable);
2. ``best-sets``: the best-set table the experiments score against;
3. ``train`` / ``export``: the three featurizer checkpoints of ``models/`` and their features in
   ``data/logged/`` (the checkpoints and held-out foods of ``biteband_sim.online.defaults``);
4. ``generalization``: the featurizer study of the paper's Figs. 2 and 3, written to
   ``experiments/results/generalization/`` (docs/featurizer.md);
5. ``exp1``, ``exp2-banana``, ``exp2-carrot``: the study's run folders under ``--runs``; Experiment
   2 runs every learner, the post hoc one (``posthoc``, which reads the haptic features of the
   logged data set) and LinUCB's alpha sweep (issue 31);
6. ``results``: ``experiments/RESULTS.md`` and its figures, written from those run folders.

Each step is a ``biteband`` (or script) command run in a subprocess; the chain stops at the first
that fails. ``--from STEP`` resumes at a step (an experiment step interrupted mid-way keeps its
finished trials: it runs with ``--resume``); ``--to STEP`` stops after a step (a chain longer
than one sitting: e.g. the data set and checkpoints now, the study later with ``--from exp1``);
``--dry-run`` prints the commands only.
"""

from __future__ import annotations

import argparse
import os
import shlex
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from biteband_sim.dataset.names import BACKGROUNDS
from biteband_sim.online import defaults

REPO = Path(__file__).resolve().parent.parent


# The generalization study as docs/featurizer.md reports it (d = 256, 2 epochs, 11 trainings).
GENERALIZATION = ("--foods", "apple,banana,carrot,grape", "--food-counts", "3,7,14",
                  "--attempt-counts", "1000,2500,5000", "--dim", "256", "--epochs", "2")
GENERALIZATION_OUT = "experiments/results/generalization"
EXP2_LEARNERS = ",".join((*defaults.LEARNERS, defaults.POSTHOC))


@dataclass(frozen=True)
class Step:
    name: str
    argv: tuple[str, ...]


def _checkpoints() -> list[tuple[str, tuple[str, ...]]]:
    """(checkpoint path, held-out foods) of every shipped featurizer."""
    out = [(defaults.EXP1_CHECKPOINT, defaults.EXP1_FOODS)]
    out += [(defaults.EXP2_CHECKPOINTS[f], defaults.EXP2_EXCLUDED[f]) for f in defaults.EXP2_FOODS]
    return out


def plan(data: str, runs: str, seeds: int, workers: int, preamble: str | None = None
         ) -> list[Step]:
    """The chain's commands, in order (paths relative to the repository root)."""
    w = ("--workers", str(workers))
    steps = [
        Step("collect", ("biteband", "collect", "--foods", "all", "--attempts-per-action", "25",
                         "--backgrounds", ",".join(BACKGROUNDS), "--seed", "0", *w,
                         "--out", data)),
        Step("best-sets", ("biteband", "best-sets", "--foods", ",".join(defaults.BEST_SET_FOODS),
                           "--trials", str(defaults.BEST_SET_TRIALS), *w,
                           "--out", "biteband_sim/online/data/best_sets.json")),
    ]
    for checkpoint, excluded in _checkpoints():
        name = Path(checkpoint).stem
        steps.append(Step(f"train-{name}", ("biteband", "train-featurizer", "--data", data,
                                            "--exclude", ",".join(excluded),
                                            "--out", checkpoint)))
        steps.append(Step(f"export-{name}", ("biteband", "export-features", "--data", data,
                                             "--checkpoint", checkpoint,
                                             "--out", f"data/logged/{name}.npz")))
    steps.append(Step("generalization", (sys.executable, "experiments/generalization.py",
                                         "--data", data, "--out", GENERALIZATION_OUT,
                                         *GENERALIZATION, *w)))
    exp_runs = [("exp1", f"{runs}/exp1_n{seeds}", ("exp1",))]
    exp_runs += [(f"exp2-{f}", f"{runs}/exp2_{f}",
                  ("exp2", "--food", f, "--learners", EXP2_LEARNERS))
                 for f in defaults.EXP2_FOODS]
    results = [sys.executable, "experiments/write_results.py"]
    for name, out, sub in exp_runs:
        argv = ("biteband", *sub, "--seeds", str(seeds), *w, "--out", out)
        steps.append(Step(name, (*argv, "--resume")))  # an interrupted run picks up its trials
        results += ["--run", out, "--command", "MUJOCO_GL=egl " + shlex.join(argv)]
    if preamble:
        results += ["--preamble", preamble]
    steps.append(Step("results", (*results, "--out", "experiments")))
    return steps


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--data", default="data/attempts", help="logged data set folder")
    p.add_argument("--runs", default="runs", help="folder of the experiments' run folders")
    p.add_argument("--seeds", type=int, default=30, help="trials per learner (default 30)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--from", dest="start", help="resume at this step")
    p.add_argument("--to", dest="stop", help="stop after this step")
    p.add_argument("--preamble", type=Path, metavar="FILE",
                   help="text file placed under RESULTS.md's title (caveats of the runs)")
    p.add_argument("--dry-run", action="store_true", help="print the commands, run nothing")
    args = p.parse_args(argv)
    if args.seeds < 1 or args.workers < 1:
        print("error: --seeds and --workers must be at least 1", file=sys.stderr)
        return 2
    preamble = None
    if args.preamble is not None:
        if not args.preamble.is_file():
            print(f"error: --preamble {args.preamble}: no such file", file=sys.stderr)
            return 2
        preamble = args.preamble.read_text().strip()
    steps = plan(args.data, args.runs, args.seeds, args.workers, preamble)
    names = [s.name for s in steps]
    for option, name in (("--from", args.start), ("--to", args.stop)):
        if name is not None and name not in names:
            print(f"error: {option}: unknown step {name!r}; valid: {', '.join(names)}",
                  file=sys.stderr)
            return 2
    first = names.index(args.start) if args.start is not None else 0
    last = names.index(args.stop) if args.stop is not None else len(names) - 1
    if last < first:
        print(f"error: --to {args.stop} comes before --from {args.start}", file=sys.stderr)
        return 2
    steps = steps[first:last + 1]
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    for step in steps:
        line = shlex.join(step.argv)
        if args.dry_run:
            print(f"{step.name}: {line}")
            continue
        print(f"[{time.strftime('%H:%M:%S')}] {step.name}: {line}", flush=True)
        start = time.perf_counter()
        rc = subprocess.run(step.argv, cwd=REPO, env=env).returncode
        print(f"[{time.strftime('%H:%M:%S')}] {step.name}: rc {rc} in "
              f"{time.perf_counter() - start:.0f} s", flush=True)
        if rc != 0:
            print(f"error: step {step.name} failed (rc {rc}); resume with --from {step.name}",
                  file=sys.stderr)
            return rc
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Is the code slower, or the machine? Attempts per second of two revisions, side by side.

    MUJOCO_GL=egl python experiments/bench_revisions.py --base fb5f7b2 [--new REV]
        [--foods apple,banana] [--rounds 4] [--seed 0] [--out runs/bench_revisions]

A figure such as "the full table takes 20 min" mixes the code's speed with the machine's, and
this machine's speed varies from session to session. This runs two revisions on the same
attempts in one run: each is exported with ``git archive`` into a temporary folder and imported
from there in a child process (``PYTHONPATH``), with this environment's installed
dependencies. ``--new`` defaults to the checkout as it is, uncommitted changes included. The
rounds alternate the two in the order base, new, new, base, base, new, ... (one process at a
time), each running one attempt per food x strategy in fresh worlds (after one untimed
attempt), so that the machine's drift falls on both. Prints each run's attempts per second and
wall time per physics step (revisions whose physics differ may run different numbers of steps
for the same attempts), the new/base ratio of each round, their median and the ratio of the
summed wall times, and whether the two revisions' outcomes agree attempt for attempt.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from collections.abc import Sequence
from io import BytesIO
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_attempt import _write_json_atomic  # noqa: E402

from biteband_sim.foods import FOOD_NAMES  # noqa: E402
from biteband_sim.seed import seed_arg  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
DEFAULT_FOODS = ("apple", "banana", "carrot", "grape", "broccoli", "spinach", "cantaloupe",
                 "lettuce")
WORKTREE = "worktree"

# Run in the child, with the revision first on sys.path: one untimed attempt, then one attempt
# per food x strategy; the last line of its output is the JSON result.
_CHILD = """
import json, sys, time
from biteband_sim.actions import N_ACTIONS
from biteband_sim.evaluation.trials import TrialSpec, run_trial
import biteband_sim
foods, seed = sys.argv[1].split(","), int(sys.argv[2])
specs = [TrialSpec(f, a, 0, seed) for f in foods for a in range(N_ACTIONS)]
run_trial(specs[0])
start = time.perf_counter()
records = [run_trial(s) for s in specs]
wall = time.perf_counter() - start
print(json.dumps({"package": biteband_sim.__file__, "wall_s": wall, "attempts": len(records),
                  "outcomes": [[r.food, r.action, r.outcome, r.reason, r.physics_steps]
                               for r in records]}))
"""


class RevisionError(ValueError):
    pass


def resolve(rev: str) -> str:
    """The full commit id of ``rev`` (``worktree``: the checkout as it is)."""
    if rev == WORKTREE:
        return WORKTREE
    out = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--verify", "--quiet",
                          f"{rev}^{{commit}}"], capture_output=True, text=True)
    if out.returncode != 0:
        raise RevisionError(f"unknown revision {rev!r}: give a commit, branch or tag of "
                            f"{REPO}, or '{WORKTREE}'")
    return out.stdout.strip()


def export(commit: str, dest: Path) -> Path:
    """The source tree of ``commit`` under ``dest`` (the checkout itself for the worktree)."""
    if commit == WORKTREE:
        return REPO
    tar = subprocess.run(["git", "-C", str(REPO), "archive", "--format=tar", commit],
                         capture_output=True, check=True).stdout
    root = dest / commit[:12]
    with tarfile.open(fileobj=BytesIO(tar)) as archive:
        archive.extractall(root, filter="data")
    return root


def run_child(source: Path, foods: Sequence[str], seed: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(source))
    out = subprocess.run([sys.executable, "-c", _CHILD, ",".join(foods), str(seed)],
                         capture_output=True, text=True, env=env, cwd=source)
    if out.returncode != 0:
        tail = out.stderr.strip().splitlines()[-1:] or ["no output"]
        raise RuntimeError(f"the attempts of {source} failed: {tail[0]}")
    result = json.loads(out.stdout.strip().splitlines()[-1])
    if not Path(result["package"]).resolve().is_relative_to(source.resolve()):
        raise RuntimeError(f"the child imported {result['package']}, not the tree {source}")
    return result


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--base", required=True, help="commit, branch or tag to compare against")
    p.add_argument("--new", default=WORKTREE,
                   help=f"commit, branch or tag; default {WORKTREE!r}: the checkout as it is")
    p.add_argument("--foods", default=",".join(DEFAULT_FOODS))
    p.add_argument("--rounds", type=int, default=4)
    p.add_argument("--seed", type=seed_arg, default=0)
    p.add_argument("--out", type=Path)
    args = p.parse_args(argv)
    foods = tuple(f for f in args.foods.split(",") if f)
    bad = [f for f in foods if f not in FOOD_NAMES]
    try:
        if bad or not foods:
            raise RevisionError(f"unknown food {','.join(bad) or '(none)'}: valid foods are "
                                f"{', '.join(FOOD_NAMES)}")
        if args.rounds < 1:
            raise RevisionError(f"--rounds must be >= 1, got {args.rounds}")
        base, new = resolve(args.base), resolve(args.new)
    except RevisionError as exc:
        print(f"bench_revisions: error: {exc}", file=sys.stderr)
        return 2
    runs: dict[str, list[dict]] = {"base": [], "new": []}
    with tempfile.TemporaryDirectory(prefix="bench_revisions_") as tmp:
        trees = {"base": export(base, Path(tmp)), "new": export(new, Path(tmp))}
        for k in range(args.rounds):
            for name in ("base", "new") if k % 2 == 0 else ("new", "base"):
                r = run_child(trees[name], foods, args.seed)
                runs[name].append(r)
                steps = sum(o[4] for o in r["outcomes"])
                print(f"round {k + 1} {name:4s} ({(base if name == 'base' else new)[:12]}): "
                      f"{r['attempts']} attempts in {r['wall_s']:.1f} s = "
                      f"{r['attempts'] / r['wall_s']:.2f} attempts/s, {steps} physics steps, "
                      f"{r['wall_s'] / steps * 1e6:.0f} us a step", flush=True)
    ratios = [b["wall_s"] / n["wall_s"] for b, n in zip(runs["base"], runs["new"])]
    same = runs["base"][0]["outcomes"] == runs["new"][0]["outcomes"]
    overall = sum(r["wall_s"] for r in runs["base"]) / sum(r["wall_s"] for r in runs["new"])
    print(f"new / base attempts per second, per round: "
          f"{', '.join(f'{x:.3f}' for x in ratios)}; median {statistics.median(ratios):.3f}; "
          f"summed wall times {overall:.3f}")
    print(f"outcomes, reasons and physics steps {'identical' if same else 'DIFFER'} "
          f"over {len(runs['base'][0]['outcomes'])} attempts")
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        _write_json_atomic(args.out / "results.json", {
            "base": base, "new": new, "foods": list(foods), "seed": args.seed,
            "wall_s": {k: [r["wall_s"] for r in v] for k, v in runs.items()},
            "ratios_new_over_base": ratios, "summed_ratio_new_over_base": overall,
            "identical_outcomes": same})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

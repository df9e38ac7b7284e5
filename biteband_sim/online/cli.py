"""``biteband exp1``, ``biteband exp2`` and ``biteband best-sets``.

``register(subparsers)`` adds the subcommands; handlers import MuJoCo and torch only when run.
Bad input (an unknown learner or food, a missing checkpoint, an output folder holding a
different experiment) exits with status 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path
from typing import Any

from biteband_sim.cli_support import (EXIT_OK, add_json, add_no_progress, add_seed, add_workers,
                                      backend_of, choice_list, csv_list, fail)
from biteband_sim.errors import BitebandError, OutputPathError
from biteband_sim.online import defaults


def _common(p: argparse.ArgumentParser, default_out: str) -> None:
    p.add_argument("--learners", default=",".join(defaults.LEARNERS),
                   help=f"comma-separated learners (default all six): {', '.join(defaults.LEARNERS)}, "
                        "linucb_a<alpha> (LinUCB at that alpha), or posthoc (LinUCB learning from "
                        "the post hoc haptic features; needs a logged data set that has them)")
    p.add_argument("--seeds", type=int, default=defaults.DEFAULT_SEEDS,
                   help="trials per learner (default %(default)s; the reported study uses >= 30)")
    add_seed(p, "experiment seed")
    add_workers(p)
    p.add_argument("--checkpoint", default=None, help="featurizer checkpoint (.pt)")
    p.add_argument("--best-sets", default=str(defaults.BEST_SETS_PATH),
                   help="best-set table JSON (default: the shipped one)")
    p.add_argument("--lam", type=float, default=defaults.LAMBDA, help="ridge lambda (default %(default)s)")
    p.add_argument("--epsilon", type=float, default=defaults.EPSILON, help="epsilon (default %(default)s)")
    p.add_argument("--alpha", type=float, default=defaults.ALPHA, help="LinUCB alpha (default %(default)s)")
    p.add_argument("--out", type=Path, default=Path(default_out), help="run folder (default %(default)s)")
    p.add_argument("--force", action="store_true", help="rerun into a folder that holds this same experiment")
    p.add_argument("--resume", action="store_true",
                   help="finish an interrupted run in --out: reuse its finished trials, run the rest")
    p.add_argument("--resume-any-code", action="store_true",
                   help="--resume even when --out was written by other code (another package "
                        "version or source hash); config.json records both")
    p.add_argument("--record-dir", type=Path, default=None,
                   help="write rerun recordings of every try of seed index 0 of each learner here")
    add_json(p, "summary.json")
    add_no_progress(p)


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``exp1``, ``exp2`` and ``best-sets`` to the ``biteband`` parser."""
    p1 = subparsers.add_parser(
        "exp1", help="Experiment 1: learn apple, banana, grape online from theta = 0 (paper Fig. 6)",
        description=("Cycle apple, banana and grape (each on its own persistent plate) until "
                     "60 attempts count; every attempt is a full physical skewering chosen by the "
                     "learner from rendered RGBD features. Writes config.json, attempts.parquet, "
                     "summary.json and fig6_cumulative_loss.png into --out."))
    _common(p1, defaults.DEFAULT_OUT["exp1"])
    p1.add_argument("--cycles", type=int, default=defaults.EXP1_CYCLES,
                    help="cycles of apple, banana, grape (default %(default)s: 60 attempts)")
    p1.add_argument("--logged", default=None,
                    help="logged data set (.npz) with haptic features: trains the posthoc "
                         "learner's haptic model on its foods outside the schedule (theta "
                         "still starts at 0)")
    p1.set_defaults(func=_run_exp1, checkpoint_default=defaults.EXP1_CHECKPOINT)

    p2 = subparsers.add_parser(
        "exp2", help="Experiment 2: adapt a pretrained theta to banana or carrot (paper Figs. 7, 8)",
        description=("theta pretrained on the logged attempts of the paper's 16-type food set "
                     "minus the held-out foods (by default each learner is run in the doubly "
                     "robust environment over them with bandit feedback, --warm-start bandit), "
                     "then 20 attempts on the unseen food, 5 on a seen one, 5 more on the unseen "
                     "food. Reports LinUCB at each of --linucb-alphas."))
    p2.add_argument("--food", required=True, help=f"unseen food: {', '.join(defaults.EXP2_FOODS)}")
    _common(p2, defaults.DEFAULT_OUT["exp2"])
    p2.add_argument("--logged", default=None, help="logged data set (.npz) with the checkpoint's features")
    p2.add_argument("--blocks", default=None, metavar="N1,N2,N3",
                    help="counted attempts of the three blocks: unseen food, seen food, unseen "
                         "food again (default: the paper's 20,5,5)")
    p2.add_argument("--warm-start", default=defaults.EXP2_WARM_START, metavar="MODE",
                    help="how theta is pretrained: bandit (each learner run in the doubly robust "
                         "environment over the pretraining rows, seeing only its chosen action's "
                         "DR loss) or full (every action fitted on every row's DR loss vector); "
                         "default %(default)s")
    p2.add_argument("--pretrain-rounds", default=None, metavar="N",
                    help="rounds of the bandit warm start (default: one pass, every pretraining "
                         "row once in a seeded random order; more rounds run further passes)")
    p2.add_argument("--linucb-alphas", default=",".join(f"{a:g}" for a in defaults.EXP2_LINUCB_ALPHAS),
                    metavar="A1,A2,...",
                    help="also report LinUCB at each alpha (learners linucb_a<alpha>; the --alpha "
                         "one is the linucb learner itself); 'none' for no sweep (default %(default)s)")
    p2.set_defaults(func=_run_exp2)

    b = subparsers.add_parser(
        "best-sets", help="the best strategy set per food from the simulator's success table",
        description=("Run the success table (fresh items on a bare plate) and write the best-set "
                     "JSON the experiments read. Definition: every strategy whose rate lies "
                     "within the 95%% Wilson interval of the top strategy's rate."))
    b.add_argument("--foods", default=",".join(defaults.BEST_SET_FOODS), help="comma-separated foods")
    b.add_argument("--trials", type=int, default=defaults.BEST_SET_TRIALS, help="attempts per cell")
    add_seed(b, "study seed")
    add_workers(b)
    b.add_argument("--out", type=Path, default=defaults.BEST_SETS_PATH, help="JSON file to write")
    add_no_progress(b)
    b.set_defaults(func=_run_best_sets)


def _params(args: argparse.Namespace) -> Any:
    from biteband_sim.online.learners import LearnerParams

    return LearnerParams(lam=args.lam, epsilon=args.epsilon, alpha=args.alpha)


def _command() -> str:
    return "biteband " + " ".join(shlex.quote(a) for a in sys.argv[1:])


def _finish(summary: dict[str, Any], args: argparse.Namespace) -> int:
    from biteband_sim.online.report import format_summary

    if args.json:
        json.dump(summary, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        print(format_summary(summary))
        print(f"run folder: {args.out}")
    return EXIT_OK


def _run_online(args: argparse.Namespace, build: Any) -> int:
    """Build the experiment's (config, run folder) with ``build()``, run it, print the result;
    bad input and unwritable output end in one line and exit status 2."""
    try:
        from biteband_sim.online.experiment import run_experiment

        config, out = build()
        summary = run_experiment(config, out, args.workers, args.force, args.record_dir,
                                 not args.no_progress, _command(),
                                 resume=args.resume or args.resume_any_code,
                                 resume_any_code=args.resume_any_code,
                                 backend=backend_of(args))
    except BitebandError as exc:
        return fail(exc)
    except OSError as exc:
        return fail(OutputPathError(f"cannot write output: {exc}"))
    return _finish(summary, args)


def _run_exp1(args: argparse.Namespace) -> int:
    def build() -> tuple[Any, Path]:
        from biteband_sim.online.config import exp1_config

        config = exp1_config(cycles=args.cycles, learners=csv_list(args.learners), seeds=args.seeds,
                             seed=args.seed, checkpoint=args.checkpoint or defaults.EXP1_CHECKPOINT,
                             best_sets=args.best_sets, params=_params(args), logged=args.logged)
        return config, args.out

    return _run_online(args, build)


def _run_exp2(args: argparse.Namespace) -> int:
    def build() -> tuple[Any, Path]:
        from biteband_sim.online.config import exp2_config

        kw: dict[str, Any] = {}
        if args.checkpoint:
            kw["checkpoint"] = args.checkpoint
        if args.logged:
            kw["logged"] = args.logged
        if args.blocks:
            kw["blocks"] = _blocks(args.food, args.blocks)
        config = exp2_config(args.food, linucb_alphas=_alphas(args.linucb_alphas),
                             learners=csv_list(args.learners), seeds=args.seeds, seed=args.seed,
                             best_sets=args.best_sets, params=_params(args),
                             warm_start=_warm_start(args.warm_start),
                             pretrain_rounds=_rounds(args.pretrain_rounds), **kw)
        args.out = Path(str(args.out).format(food=args.food))
        return config, args.out

    return _run_online(args, build)


def _blocks(food: str, text: str) -> tuple[tuple[str, int], ...]:
    """``--blocks N1,N2,N3``: the food's schedule with these counted attempts per block.

    Raises:
        InvalidChoice: an unknown food. ConfigError: not three integers >= 1.
    """
    from biteband_sim.errors import ConfigError, InvalidChoice

    if food not in defaults.EXP2_SCHEDULES:
        raise InvalidChoice("Experiment 2 food", food, defaults.EXP2_FOODS)
    schedule = defaults.EXP2_SCHEDULES[food]
    try:
        counts = [int(n) for n in csv_list(text)]
    except ValueError:
        counts = []
    if len(counts) != len(schedule) or min(counts, default=0) < 1:
        raise ConfigError(f"--blocks takes {len(schedule)} integers >= 1 (e.g. 20,5,5), got {text!r}")
    return tuple((f, n) for (f, _), n in zip(schedule, counts))


def _warm_start(text: str) -> str:
    """``--warm-start``: one of ``defaults.WARM_STARTS``. Raises InvalidChoice."""
    from biteband_sim.errors import InvalidChoice

    if text not in defaults.WARM_STARTS:
        raise InvalidChoice("--warm-start mode", text, defaults.WARM_STARTS)
    return text


def _rounds(text: str | None) -> int | None:
    """``--pretrain-rounds N``: an integer >= 1 (None: one pass). Raises ConfigError."""
    from biteband_sim.errors import ConfigError

    if text is None:
        return None
    try:
        rounds = int(text)
    except ValueError:
        rounds = 0
    if rounds < 1:
        raise ConfigError(f"--pretrain-rounds takes an integer >= 1 (default: one pass over the "
                          f"pretraining rows), got {text!r}")
    return rounds


def _alphas(text: str) -> tuple[float, ...]:
    """``--linucb-alphas A1,A2,...``: numbers >= 0, or ``none``. Raises ConfigError."""
    import math

    from biteband_sim.errors import ConfigError

    if text.strip().lower() in ("none", ""):
        return ()
    try:
        alphas = tuple(float(a) for a in csv_list(text))
    except ValueError:
        alphas = (-1.0,)
    if not alphas or any(not (math.isfinite(a) and a >= 0) for a in alphas):
        raise ConfigError(f"--linucb-alphas takes numbers >= 0 (e.g. 0.01,0.1,1,3,10) or none, got {text!r}")
    return alphas


def _run_best_sets(args: argparse.Namespace) -> int:
    try:
        from biteband_sim.atomic import check_output_file, write_text_atomic
        from biteband_sim.foods import FOOD_NAMES

        foods = choice_list(args.foods, "food", FOOD_NAMES)
        check_output_file(args.out)
        from biteband_sim.evaluation.success_table import TableConfig, run_success_table

        import biteband_sim
        from biteband_sim.online.best_sets import best_sets_payload

        config = TableConfig(foods=foods, trials=args.trials, seed=args.seed, workers=args.workers)
        table = run_success_table(config, progress=not args.no_progress, backend=backend_of(args))
        payload = best_sets_payload(table.to_json_dict(), {
            "command": _command(), "trials": args.trials, "seed": args.seed,
            "background": "isolated", "package_version": biteband_sim.__version__})
        write_text_atomic(args.out, json.dumps(payload, indent=1) + "\n")
    except BitebandError as exc:
        return fail(exc)
    for food, entry in payload["foods"].items():
        print(f"{food:12s} best set {', '.join(entry['best_set'])} (top {entry['top']} "
              f"{entry['top_rate']:.2f}, Wilson low {entry['wilson_low']:.2f})")
    print(f"wrote {args.out}")
    return EXIT_OK

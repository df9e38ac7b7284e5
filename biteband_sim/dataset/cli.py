"""``biteband collect`` and ``biteband dataset info|bias``: the logged-attempt data set.

Heavy imports (mujoco, pandas, pyarrow) happen in the handlers, so ``biteband --help`` stays
fast. Bad input (unknown food or background, N < 1, a DIR that is a file or holds a different
data set, a missing or corrupt data set) is one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from biteband_sim.backgrounds import BACKGROUNDS
from biteband_sim.cli_support import (ALL, EXIT_OK, add_json, add_no_progress, add_seed,
                                      add_workers, backend_of, csv_list, fail)
from biteband_sim.errors import BitebandError


def _run_collect(args: argparse.Namespace) -> int:
    from biteband_sim.dataset.collect import CollectConfig, collect

    try:
        from biteband_sim.foods import FOOD_NAMES

        foods = FOOD_NAMES if args.foods.strip() == ALL else csv_list(args.foods)
        config = CollectConfig(foods=foods, backgrounds=csv_list(args.backgrounds),
                               attempts_per_action=args.attempts_per_action, seed=args.seed,
                               all_actions=args.all_actions, workers=args.workers)
        report = collect(args.out, config, progress=not args.no_progress,
                         any_code=args.resume_any_code, backend=backend_of(args))
    except BitebandError as exc:
        return fail(exc)
    except OSError as exc:
        return fail(f"cannot write {args.out}: {exc}")
    if args.json:
        print(json.dumps(report.to_json_dict(), indent=1))
        return EXIT_OK
    outcomes = ", ".join(f"{k} {v}" for k, v in report.outcomes.items()) or "none"
    print(f"{report.root}: {report.units_collected} new units ({report.attempts} attempts, "
          f"{report.chunks} chunks) in {report.wall_time_s:.1f} s wall with {report.workers} "
          f"worker(s), {report.attempts_per_s:.2f} attempts/s; {report.units_skipped} of "
          f"{report.units_wanted} units were already committed")
    print(f"  logged outcomes now: {outcomes}")
    return EXIT_OK


def _open(path: Path):  # type: ignore[no-untyped-def]
    from biteband_sim.dataset.reader import AttemptDataset

    return AttemptDataset.open(path)


def _run_info(args: argparse.Namespace) -> int:
    from biteband_sim.dataset.info import format_summary, summarize

    try:
        info = summarize(_open(args.dir))
    except BitebandError as exc:
        return fail(exc)
    print(json.dumps(info, indent=1) if args.json else format_summary(info))
    return EXIT_OK


def _run_bias(args: argparse.Namespace) -> int:
    from biteband_sim.dataset.bias import format_bias, measure_bias

    try:
        report = measure_bias(_open(args.dir), replicates=args.replicates, seed=args.seed)
    except BitebandError as exc:
        return fail(exc)
    print(json.dumps(report, indent=1) if args.json else format_bias(report))
    return EXIT_OK


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``collect`` and ``dataset`` (``info``, ``bias``) to the ``biteband`` parser."""
    c = subparsers.add_parser(
        "collect",
        help="collect logged skewering attempts (uniform-random strategies) into a data set",
        description=(
            "Run 6 x N logged attempts per food x background, each in a fresh world: the wrist "
            "camera perceives the item, a strategy drawn uniformly (propensity 1/6) skewers it. "
            "Writes an append-only data set (manifest.json, table/*.parquet, crops/*.npz; see "
            "docs/dataset.md). Re-running resumes; a larger N or more foods/backgrounds append "
            "only the new attempts; the seed and configuration must match the data set's."),
    )
    c.add_argument("--foods", required=True, help="comma-separated foods, or 'all'")
    c.add_argument("--attempts-per-action", type=int, required=True, metavar="N",
                   help="N: 6 x N attempts per food x background")
    c.add_argument("--backgrounds", default="isolated",
                   help=f"comma-separated backgrounds (default isolated): {', '.join(BACKGROUNDS)}")
    c.add_argument("--all-actions", action="store_true",
                   help="also attempt all six strategies from each context's state "
                        "(counterfactual ground truth; 6x the time)")
    add_seed(c, "collection seed")
    add_workers(c)
    c.add_argument("--out", type=Path, required=True, metavar="DIR", help="data set directory")
    c.add_argument("--resume-any-code", action="store_true",
                   help="add to a data set that other code (another package version or source "
                        "hash) collected; manifest.json records both")
    add_json(c, "the summary")
    add_no_progress(c)
    c.set_defaults(func=_run_collect)

    d = subparsers.add_parser("dataset", help="inspect a logged-attempt data set (info, bias)",
                              description="Inspect a data set written by `biteband collect`.")
    sub = d.add_subparsers(dest="dataset_command", required=True, metavar="COMMAND",
                           parser_class=type(d))
    i = sub.add_parser("info", help="counts per food, action, background and outcome",
                       description="Counts of the committed rows per food, action, background "
                                   "and outcome, plus total, discarded and collection time.")
    i.add_argument("dir", type=Path, metavar="DIR")
    i.add_argument("--json", action="store_true", help="print one JSON object")
    i.set_defaults(func=_run_info)
    b = sub.add_parser(
        "bias", help="herding vs doubly robust imputation against the true losses",
        description=("With an --all-actions data set: replay the uniform logging draw R times "
                     "and report the bias (mean, mean absolute, RMS) of herding and doubly "
                     "robust loss imputation against the true loss of every action, per "
                     "context, per food x background and per food x action."))
    b.add_argument("dir", type=Path, metavar="DIR")
    b.add_argument("--replicates", type=int, default=200, help="replayed draws (default 200)")
    add_seed(b, "seed of the replayed draws")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.set_defaults(func=_run_bias)

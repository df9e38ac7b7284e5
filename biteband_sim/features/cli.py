"""``biteband train-featurizer``, ``biteband featurize`` and ``biteband export-features``.

``register(subparsers)`` adds the three subcommands to the main parser. torch, the data set
reader and the simulator are imported inside the handlers, so ``biteband --help`` stays fast.
Bad input (an unknown food in ``--exclude``, a missing data set, a checkpoint that is corrupt
or of another dimension, an unwritable output) is one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from biteband_sim.atomic import check_output_file
from biteband_sim.backgrounds import BACKGROUNDS
from biteband_sim.cli_support import EXIT_OK, add_json, add_seed, csv_list, fail
from biteband_sim.errors import BitebandError, ConfigError
from biteband_sim.features.defaults import (DEFAULT_BATCH_SIZE, DEFAULT_DIM, DEFAULT_EPOCHS,
                                           DEFAULT_EXPORT_MAX_MB, DEFAULT_NUM_THREADS,
                                           DEFAULT_VAL_FRACTION)
from biteband_sim.foods import FOOD_NAMES



def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``train-featurizer``, ``featurize`` and ``export-features`` to ``subparsers``."""

    p = subparsers.add_parser(
        "train-featurizer",
        help="train the SPANet-like featurizer on a logged data set's doubly robust targets",
        description=(
            "Train the SPANet-like RGBD CNN on the doubly robust success estimates of a logged "
            "attempt data set (paper Sec. IV-A), holding out a validation split of contexts, and "
            "write the checkpoint plus its model card (NAME.md, NAME.json). Seeded: same seed and "
            "threads, same weights."
        ),
    )
    p.add_argument("--data", required=True, type=Path, metavar="DIR", help="logged attempt data set (biteband collect)")
    p.add_argument("--exclude", default="", metavar="FOOD,...",
                   help=f"comma-separated foods left out of training; from: {', '.join(FOOD_NAMES)}")
    p.add_argument("--dim", type=int, default=DEFAULT_DIM, metavar="D", help="feature dimension d (default %(default)s)")
    p.add_argument("--epochs", type=int, default=DEFAULT_EPOCHS, help="epochs (default %(default)s)")
    p.add_argument("--batch-size", type=int, default=DEFAULT_BATCH_SIZE, help="batch size (default %(default)s)")
    add_seed(p, "seed of the split, weights and batch order")
    p.add_argument("--val-fraction", type=float, default=DEFAULT_VAL_FRACTION,
                   help="share of each food's contexts held out for validation (default %(default)s)")
    p.add_argument("--max-train", type=int, default=None, metavar="N", help="cap on training contexts (default: all)")
    p.add_argument("--threads", type=int, default=DEFAULT_NUM_THREADS, help="torch threads (default %(default)s)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--out", required=True, type=Path, metavar="models/NAME.pt", help="checkpoint to write")
    p.set_defaults(func=_run_train)

    f = subparsers.add_parser(
        "featurize",
        help="print the feature vector phi(x) of one rendered context",
        description="Render one context with the simulator (wrist camera, detection, crop) and "
                    "print its feature vector (length d) and checksum.",
    )
    f.add_argument("--checkpoint", required=True, type=Path, metavar="models/NAME.pt")
    f.add_argument("--food", required=True, metavar="NAME", help=f"one of: {', '.join(FOOD_NAMES)}")
    f.add_argument("--background", default="isolated", help=f"one of: {', '.join(BACKGROUNDS)} (default %(default)s)")
    add_seed(f, "world seed of the context")
    f.add_argument("--dim", type=int, default=None, metavar="D", help="refuse a checkpoint of another d")
    add_json(f, "the features")
    f.set_defaults(func=_run_featurize)

    e = subparsers.add_parser(
        "export-features",
        help="featurize a logged data set into the learner's LoggedDataset .npz",
        description="Featurize every non-discarded attempt of a logged data set with a checkpoint "
                    "and write the bandit's LoggedDataset .npz (float16, compressed; full_loss when "
                    "the data set has it).",
    )
    e.add_argument("--data", required=True, type=Path, metavar="DIR")
    e.add_argument("--checkpoint", required=True, type=Path, metavar="models/NAME.pt")
    e.add_argument("--dim", type=int, default=None, metavar="D", help="refuse a checkpoint of another d")
    e.add_argument("--max-mb", type=float, default=DEFAULT_EXPORT_MAX_MB,
                   help="size cap; float16 mantissas are rounded to fewer bits only if needed (default %(default)s)")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.add_argument("--out", required=True, type=Path, metavar="data/logged/NAME.npz")
    e.set_defaults(func=_run_export)


def _run_train(args: argparse.Namespace) -> int:
    try:
        from biteband_sim.features.train import TrainConfig

        config = TrainConfig(dim=args.dim, epochs=args.epochs, batch_size=args.batch_size, seed=args.seed,
                             val_fraction=args.val_fraction, max_train=args.max_train,
                             exclude=csv_list(args.exclude), num_threads=args.threads)
        check_output_file(args.out, ".pt")
        from biteband_sim.dataset.reader import AttemptDataset

        dataset = AttemptDataset.open(args.data)
        from biteband_sim.features.card import write_model_card
        from biteband_sim.features.checkpoint import save_checkpoint
        from biteband_sim.features.train import train_featurizer

        result = train_featurizer(dataset, config, data_path=str(args.data), progress=not args.quiet)
        size = save_checkpoint(result.model, result.meta, args.out)
        md_path, json_path = write_model_card(result.report, args.out)
    except BitebandError as exc:
        return fail(exc)
    r = result.report
    print(f"{args.out}: d = {config.dim}, {size / 1e6:.2f} MB; trained on {r['data']['n_train']} contexts of "
          f"{len(r['included_foods'])} foods (excluded: {', '.join(config.exclude) or 'none'}) in "
          f"{r['timing']['wall_time_s']:.1f} s; train / val loss {r['train_loss']:.4f} / {r['val_loss']:.4f}")
    val, ex = r["validation"], r["excluded"]
    print(f"  greedy success (DR), held-out contexts: {val['mean_greedy_success_dr']:.3f} "
          f"(random {val['mean_random_success_dr']:.3f})")
    if ex["mean_greedy_success_dr"] is not None:
        print(f"  greedy success (DR), excluded foods: {ex['mean_greedy_success_dr']:.3f} "
              f"(random {ex['mean_random_success_dr']:.3f})")
    print(f"  model card: {md_path}, {json_path}")
    return EXIT_OK


def _run_featurize(args: argparse.Namespace) -> int:
    try:
        from biteband_sim.foods import get_food

        get_food(args.food)
        from biteband_sim.features.featurize import Featurizer, feature_checksum

        featurizer = Featurizer.load(args.checkpoint, expected_dim=args.dim)
        from biteband_sim.runner.simulator import Simulator  # mujoco: only now

        ctx = Simulator(args.food, args.seed, background=args.background).observe_context()
        phi = featurizer.featurize(ctx)
    except BitebandError as exc:
        return fail(exc)
    if not ctx.detected:
        print("biteband: warning: the item was not detected; features of an empty crop", file=sys.stderr)
    checksum = feature_checksum(phi)
    if args.json:
        json.dump({"checkpoint": str(args.checkpoint), "food": args.food, "background": args.background,
                   "seed": args.seed, "detected": bool(ctx.detected), "dim": int(phi.size),
                   "checksum": checksum, "features": [float(v) for v in phi]}, sys.stdout)
        sys.stdout.write("\n")
        return EXIT_OK
    print(f"{args.food} / {args.background} (seed {args.seed}): d = {phi.size}, checksum {checksum}, "
          f"{100.0 * float((phi == 0).mean()):.0f}% zeros, max {float(phi.max()):.4g}")
    for s in range(0, phi.size, 8):
        print(" ".join(f"{v:.6g}" for v in phi[s:s + 8]))
    return EXIT_OK


def _run_export(args: argparse.Namespace) -> int:
    try:
        if not args.max_mb > 0:
            raise ConfigError(f"--max-mb must be > 0, got {args.max_mb}")
        check_output_file(args.out, ".npz")
        from biteband_sim.features.featurize import Featurizer

        featurizer = Featurizer.load(args.checkpoint, expected_dim=args.dim)
        from biteband_sim.dataset.reader import AttemptDataset

        dataset = AttemptDataset.open(args.data)
        from biteband_sim.features.export import export_features

        summary = export_features(dataset, featurizer, args.out, progress=not args.quiet,
                                  max_bytes=int(args.max_mb * 1e6))
    except BitebandError as exc:
        return fail(exc)
    print(f"{summary.path}: {summary.n_exported} of {summary.n_rows} attempts, d = {summary.dim}, "
          f"{summary.size_bytes / 1e6:.2f} MB ({100.0 * summary.zero_fraction:.0f}% zero features, "
          f"{summary.mantissa_bits} of 10 float16 mantissa bits) in {summary.wall_time_s:.1f} s")
    return EXIT_OK

"""The ``biteband`` command.

Subcommands:

    biteband attempt --food NAME --action ACTION [--seed N] [--background NAME] [--json] [--record FILE.rrd]
    biteband tune ...            (see ``biteband_sim.bandit.cli``)
    biteband success-table ...   (see ``biteband_sim.evaluation.cli``)
    biteband stress ...          (see ``biteband_sim.evaluation.cli``)
    biteband calibrate / cv ...  (see ``biteband_sim.fitting.cli``)
    biteband foods [--json]      (see ``biteband_sim.foods.cli``)
    biteband train-featurizer / featurize / export-features  (see ``biteband_sim.features.cli``)
    biteband collect / dataset info / dataset bias  (see ``biteband_sim.dataset.cli``)
    biteband exp1 / exp2 / best-sets  (see ``biteband_sim.online.cli``)
    biteband scene --xml OUT.xml --food NAME  (see ``biteband_sim.scene.cli``)

Exit status: 0 on success, 2 on bad input (an unknown food or action, an output path that
cannot be written, any other ``BitebandError``), always with one line on stderr and no
traceback. MuJoCo, the simulator and rerun are imported inside the handlers, so
``biteband --help`` stays fast.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from biteband_sim.actions import ACTIONS, parse_action
from biteband_sim.backgrounds import BACKGROUNDS, check_background
from biteband_sim.cli_support import EXIT_OK, PROG, OneLineParser, add_seed, fail
from biteband_sim.errors import BitebandError, OutputPathError
from biteband_sim.foods import FOOD_NAMES, get_food
from biteband_sim.seed import check_seed

if TYPE_CHECKING:
    from biteband_sim.runner.simulator import AttemptRecord

_ACTION_CHOICES = ", ".join(f"{a.action_id} {a.name}" for a in ACTIONS)


# -- attempt ---------------------------------------------------------------------------------


def _register_attempt(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "attempt",
        help="run one simulated skewering attempt headless",
        description=(
            "Run one skewering attempt headless: the JACO arm skewers a food item on the plate "
            "with one of the six strategies and the outcome (success / failure / discarded) is "
            "classified from the physics. Same seed, same result (wall time aside)."
        ),
        epilog=(
            "ACTION ids and names: " + _ACTION_CHOICES + ". "
            "VS: vertical skewer, TV: tilted fork moving vertically, TA: tilted fork moving "
            "along its tines; 0 / 90: tine row parallel / perpendicular to the item's major axis."
        ),
    )
    # --food and --action are validated by get_food / parse_action (not argparse choices) so the
    # error names every valid choice in the project's one-line format, and ACTION may be an id.
    p.add_argument(
        "--food",
        required=True,
        metavar="NAME",
        help=f"food item to skewer; one of: {', '.join(FOOD_NAMES)}",
    )
    p.add_argument(
        "--action",
        required=True,
        metavar="ACTION",
        help=f"strategy, by name or id (case-insensitive): {_ACTION_CHOICES}",
    )
    add_seed(p)
    p.add_argument(
        "--background",
        default="isolated",
        metavar="NAME",
        help=f"what surrounds the item: {', '.join(BACKGROUNDS)} (default %(default)s)",
    )
    p.add_argument(
        "--json", action="store_true", help="print one JSON object (the attempt record) on stdout"
    )
    p.add_argument(
        "--record",
        type=Path,
        default=None,
        metavar="FILE.rrd",
        help="write a rerun recording of the attempt (wrist RGB-D, poses, wrench, phases, outcome)",
    )
    p.set_defaults(func=_run_attempt)


def _summary(record: AttemptRecord) -> str:
    lines = [
        f"{record.food} / {record.action} (seed {record.seed}): {record.outcome} ({record.reason})",
        f"  tines touched {record.tines_touched}/4, pierced {record.tines_pierced}/4; "
        f"peak force {record.peak_force_n:.1f} N; hold force {record.hold_force_n:.3f} N "
        f"(item {record.food_mass_kg * 1e3:.1f} g)",
        f"  {record.sim_time_s:.2f} s simulated in {record.wall_time_s:.2f} s wall "
        f"({record.physics_steps} physics steps)",
    ]
    if record.item_replaced:
        lines.append("  the item was replaced after this attempt")
    return "\n".join(lines)


def _run_attempt(args: argparse.Namespace) -> int:
    """Handler of ``biteband attempt``; every input is checked before anything is simulated."""
    try:
        get_food(args.food)
        action = parse_action(args.action)
        check_background(args.background)
        check_seed(args.seed)
        record_path = None
        if args.record is not None:
            from biteband_sim.recording import check_rrd_path  # no rerun import: cheap

            record_path = check_rrd_path(args.record)

        from biteband_sim.runner.simulator import Simulator  # mujoco, mink: only now

        sim = Simulator(args.food, args.seed, background=args.background)
        if record_path is None:
            record = sim.attempt(action)
        else:
            from biteband_sim.recording import AttemptRecorder  # rerun: only when recording
            from biteband_sim.runner.record_hooks import plate_point_m, recorded_bodies

            recorder = AttemptRecorder(record_path, sim.model, recorded_bodies(sim),
                                       camera=sim.scene.names.camera,
                                       look_at_m=plate_point_m(sim))
            try:
                record = sim.attempt(action, recorder=recorder)
            except BaseException:
                recorder.discard()
                raise
            recorder.close()
    except BitebandError as exc:
        return fail(exc)
    except OSError as exc:  # e.g. a recording folder removed mid-run; still one line
        return fail(OutputPathError(f"cannot write output: {exc}"))

    fired = sim.warnings()
    if fired:
        # A MuJoCo warning means the physics may not be trusted; say so, but keep stdout clean.
        print(f"{PROG}: warning: MuJoCo warnings fired: {fired}", file=sys.stderr)
    if args.json:
        json.dump(record.to_json_dict(), sys.stdout)
        sys.stdout.write("\n")
    else:
        print(_summary(record))
        if record_path is not None:
            print(f"  recording: {record_path}")
    return EXIT_OK


# -- main ------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The ``biteband`` parser with every subcommand; each sets ``func(args) -> exit status``."""
    parser = OneLineParser(
        prog=PROG,
        description="Simulated robot-assisted bite acquisition: a JACO arm skewering food with a fork.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                       parser_class=OneLineParser)
    _register_attempt(subparsers)
    from biteband_sim.bandit.cli import register as register_tune

    register_tune(subparsers)
    from biteband_sim.evaluation.cli import register as register_studies
    from biteband_sim.foods.cli import register as register_foods

    register_studies(subparsers)
    register_foods(subparsers)
    from biteband_sim.fitting.cli import register as register_fitting

    register_fitting(subparsers)
    from biteband_sim.features.cli import register as register_featurizer

    register_featurizer(subparsers)
    from biteband_sim.dataset.cli import register as register_dataset

    register_dataset(subparsers)
    from biteband_sim.online.cli import register as register_online

    register_online(subparsers)
    from biteband_sim.scene.cli import register as register_scene

    register_scene(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``biteband`` command with ``argv`` (default ``sys.argv[1:]``); return the exit status."""
    parser = build_parser()
    args = parser.parse_args(None if argv is None else list(argv))
    try:
        return int(args.func(args))
    except BitebandError as exc:  # a handler that let one through: still one line, no traceback
        return fail(exc)


if __name__ == "__main__":
    raise SystemExit(main())
